"""White furnace and other closed-form images."""
import numpy as np
import pytest

from cudapt.scene import Material
from tests.conftest import furnace_scene, render


def centre(image, half=3):
    h, w = image.shape[:2]
    return image[h // 2 - half:h // 2 + half, w // 2 - half:w // 2 + half, :3]


@pytest.mark.parametrize("albedo", [1.0, 0.5])
def test_diffuse_sphere_in_furnace(albedo):
    # A convex object reflects each path at most once: with BSDF sampling alone the sphere shows
    # albedo x environment exactly (every sample carries the same value).
    image, stats = render(furnace_scene(Material("d", base_color=(albedo,) * 3)), width=32, height=32, samples=16,
                          max_depth=16, russian_roulette=False, next_event_estimation=False)
    np.testing.assert_allclose(centre(image), albedo, rtol=1e-5)
    assert stats["dropped_samples"] == 0


@pytest.mark.parametrize("albedo", [1.0, 0.5])
def test_diffuse_sphere_in_furnace_with_light_sampling(albedo):
    # With NEE the world is also sampled as a light and MIS-weighted: no longer zero-variance, but the
    # mean must still be albedo x environment, and no sample may exceed what MIS can give.
    image, stats = render(furnace_scene(Material("d", base_color=(albedo,) * 3)), width=32, height=32, samples=256,
                          max_depth=16, russian_roulette=False)
    c = centre(image)
    assert c.mean() == pytest.approx(albedo, rel=0.01)
    assert image[..., :3].max() < 2.5 * albedo + 1e-6 and stats["dropped_samples"] == 0


@pytest.mark.parametrize("fresnel", ["exact", "schlick"])
def test_glass_and_mirror_conserve_energy_in_furnace(fresnel):
    for m in (Material("g", kind="dielectric", base_color=(1, 1, 1), ior=1.5),
              Material("m", kind="mirror", specular_color=(1, 1, 1))):
        image, _ = render(furnace_scene(m), width=32, height=32, samples=8, max_depth=64, fresnel=fresnel,
                          russian_roulette=False)
        np.testing.assert_allclose(image[..., :3], 1.0, rtol=1e-5)


def test_russian_roulette_is_unbiased():
    m = Material("d", base_color=(0.8, 0.8, 0.8))
    on, _ = render(furnace_scene(m), width=16, height=16, samples=2048, max_depth=64, rr_start_depth=1,
                   rr_survival=0.5, anti_aliasing=False, next_event_estimation=False)
    off, _ = render(furnace_scene(m), width=16, height=16, samples=64, max_depth=64, russian_roulette=False,
                    anti_aliasing=False, next_event_estimation=False)
    # RR multiplies by 1/p = 2 or kills: each pixel is a mean of 2048 samples in {0, 1.6}: std 0.8/sqrt(2048).
    c_on, c_off = centre(on).mean(), centre(off).mean()
    assert c_off == pytest.approx(0.8, rel=1e-5)
    assert c_on == pytest.approx(0.8, abs=4 * 0.8 / np.sqrt(2048 * 36))


def test_depth_zero_is_black_and_depth_one_sees_only_emitters():
    m = Material("d", base_color=(0.5, 0.5, 0.5))
    black, _ = render(furnace_scene(m), width=8, height=8, samples=2, max_depth=0)
    assert np.all(black[..., :3] == 0)
    direct, _ = render(furnace_scene(m), width=8, height=8, samples=2, max_depth=1)
    # Depth 1: the environment is seen around the sphere, the (non-emitting) sphere is black.
    assert direct[0, 0, 0] == pytest.approx(1.0)
    assert np.all(centre(direct, 1) == 0)


def test_overflowing_samples_are_dropped_and_counted():
    # Emission 3e38 plus the reflected 3e38 environment overflows float32 to Inf: such samples must be
    # dropped and counted, and the image stays finite.
    desc = furnace_scene(Material("e", base_color=(0.5, 0.5, 0.5), emission=(3e38, 3e38, 3e38)), radiance=3e38)
    image, stats = render(desc, width=8, height=8, samples=4)
    assert np.all(np.isfinite(image))
    assert stats["dropped_samples"] > 0


@pytest.mark.parametrize("roughness", [0.3, 1.0])
def test_rough_diffuse_keeps_white_energy_in_furnace(roughness):
    """Oren-Nayar with its multiple-scattering term (the Diffuse BSDF's Roughness): a white sphere in a
    white furnace reflects all it receives at every angle, as Lambert does."""
    from cudapt.shader_build import ProgramBuilder, constant
    b = ProgramBuilder()
    b.closure("oren_nayar", constant(1.0, "float"), [constant((1.0,) * 3, "color"), constant(roughness, "float"), None])
    material = Material("rough", base_color=(1.0,) * 3)
    material.program = b.finish()
    image, stats = render(furnace_scene(material), width=32, height=32, samples=512, max_depth=16,
                          russian_roulette=False, next_event_estimation=False)
    assert stats["dropped_samples"] == 0
    c = centre(image, half=6)  # on the sphere, from head-on to 40 degrees
    assert c.mean() == pytest.approx(1.0, abs=0.01)
    assert np.abs(c.mean(axis=(0, 1)) - 1.0).max() < 0.01


@pytest.mark.parametrize("coat_roughness", [0.0, 0.2, 0.8])
def test_coated_white_principled_keeps_energy_in_furnace(coat_roughness):
    """A clear coat over a white Principled base: what the coat reflects and what reaches the base add up
    to the light received (the layer albedos and the multiple-scattering compensation keep it)."""
    from cudapt.shader_build import ProgramBuilder, constant
    b = ProgramBuilder()
    one, zero = constant(1.0, "float"), constant(0.0, "float")
    (attenuation,) = b.emit("coat", [one, one, constant(coat_roughness, "float"), constant(1.5, "float"),
                                     constant((1.0, 1.0, 1.0), "color"), None], ["color"], flags=("multiscatter",))
    b.closure("principled", attenuation, [constant((1.0,) * 3, "color"), constant(0.0, "float"),
                                          constant(0.5, "float"), constant(1.45, "float"), constant(0.0, "float"),
                                          constant((1.0,) * 3, "color"), zero, None, zero, zero, None, zero,
                                          constant(1.33, "float"), zero, constant((1.0, 0.2, 0.1), "vector"), constant(0.05, "float"), constant(1.4, "float"), zero],
              ("multiscatter",))
    material = Material("coated", kind="principled", base_color=(1.0,) * 3)
    material.program = b.finish()
    image, stats = render(furnace_scene(material), width=32, height=32, samples=512, max_depth=32,
                          russian_roulette=False, next_event_estimation=False)
    c = centre(image, half=6)
    assert stats["dropped_samples"] == 0
    assert c.mean() == pytest.approx(1.0, abs=0.005)  # measured 0.9995-0.9999


@pytest.mark.parametrize("metallic", [0.0, 1.0])
def test_white_principled_under_a_thin_film_reflects_at_most_the_light(metallic):
    """A thin film colours the reflection but makes no light: a white Principled (plastic or metal) under
    a 400 nm film reflects at most what it receives in every channel, and the plastic, whose base takes
    what the coloured layer lets through, loses at most a few percent."""
    from cudapt.shader_build import ProgramBuilder, constant
    b = ProgramBuilder()
    zero = constant(0.0, "float")
    b.closure("principled", constant(1.0, "float"),
              [constant((1.0,) * 3, "color"), constant(metallic, "float"), constant(0.3, "float"),
               constant(1.5, "float"), zero, constant((1.0,) * 3, "color"), zero, None, zero, zero, None,
               constant(400.0, "float"), constant(1.33, "float"), zero, constant((1.0, 0.2, 0.1), "vector"), constant(0.05, "float"), constant(1.4, "float"), zero], ("multiscatter",))
    material = Material("filmed", kind="principled", base_color=(1.0,) * 3)
    material.program = b.finish()
    image, _ = render(furnace_scene(material), width=32, height=32, samples=512, max_depth=32,
                      russian_roulette=False, next_event_estimation=False)
    per_channel = centre(image, half=6).mean(axis=(0, 1))
    print("white Principled under a film, per channel:", per_channel)
    assert per_channel.max() < 1.005
    if metallic == 0.0:
        assert per_channel.min() > 0.95


def _subsurface_node(color=(1.0, 1.0, 1.0), radius=(1.0, 1.0, 1.0), scale=1.0, anisotropy=0.0, method="RANDOM_WALK"):
    """A material of the Subsurface Scattering node alone (entry roughness 1, IOR 1.4)."""
    from cudapt.shader_build import ProgramBuilder, constant
    b = ProgramBuilder()
    b.closure("subsurface", constant(1.0, "float"),
              [constant(color, "color"), constant(scale, "float"), constant(radius, "vector"), constant(1.4, "float"),
               constant(1.0, "float"), constant(anisotropy, "float"), None], mode=method)
    material = Material("wax", base_color=color)
    material.program = b.finish()
    return material


@pytest.mark.parametrize("scale, anisotropy, method", [(1.0, 0.0, "RANDOM_WALK"), (1.0, 0.8, "RANDOM_WALK"),
                                                       (20.0, 0.0, "RANDOM_WALK"), (300.0, 0.0, "RANDOM_WALK_SKIN")],
                         ids=["random_walk", "anisotropic", "thin_medium", "skin"])
def test_white_subsurface_ball_keeps_energy_in_furnace(scale, anisotropy, method):
    """All light that enters a white subsurface ball comes out again: the walk's weights (the flights'
    MIS over channels and over classic, guided and backward-guided sampling, the phase function) keep the
    furnace at 1 (measured 0.9999-1.0000); a wrong pdf in any of them would not. A mean free path of
    0.08 to 1.6 ball diameters (Random Walk's radius / 4 pi, the skin's from the dipole)."""
    image, stats = render(furnace_scene(_subsurface_node(scale=scale, anisotropy=anisotropy, method=method)),
                          width=32, height=32, samples=256, max_depth=32, russian_roulette=False,
                          next_event_estimation=False)
    assert stats["dropped_samples"] == 0
    print("white subsurface ball in the furnace:", centre(image, half=6).mean())
    assert centre(image, half=6).mean() == pytest.approx(1.0, abs=0.003)


def test_channels_too_short_to_walk_stay_diffuse():
    """A channel whose radius is 0 reflects as the diffuse base (Cycles keeps it there): in the furnace
    without light sampling a diffuse ball's channel is its colour, whatever the other channels do."""
    image, _ = render(furnace_scene(_subsurface_node(color=(1.0, 0.6, 0.3), radius=(1.0, 0.0, 0.0))), width=32,
                      height=32, samples=512, max_depth=32, russian_roulette=False, next_event_estimation=False)
    per_channel = centre(image, half=6).mean(axis=(0, 1))
    assert per_channel == pytest.approx([1.0, 0.6, 0.3], abs=0.01)


def test_a_walk_sees_only_its_own_object():
    """The walk traces against the object it entered alone (Cycles' local intersection): a black ball
    hidden inside a subsurface ball changes no pixel."""
    from cudapt.scene import Instance
    outer = furnace_scene(_subsurface_node(color=(0.9, 0.7, 0.5), scale=0.5))
    alone, _ = render(outer, width=24, height=24, samples=16, max_depth=16)
    outer.materials.append(Material("black", base_color=(0.0, 0.0, 0.0)))
    outer.instances.append(Instance("core", "sphere", np.diag([0.6, 0.6, 0.6, 1.0]), [1]))
    hidden, _ = render(outer, width=24, height=24, samples=16, max_depth=16)
    np.testing.assert_array_equal(alone, hidden)


@pytest.mark.parametrize("shape", ["mesh", "sphere"])
def test_the_walk_of_the_gpu_shading_kernels_finds_the_surface(shape):
    """The walk compiled with the feature set the GPU's subsurface shading kernels have (materials, no
    shape bits) still traces both kinds of shape: every walk from the ball's centre comes out on its
    surface (compiled with the shading kernels' bits alone it found nothing, and on the GPU every
    subsurface walk ran out: 0.67-0.82 of the CPU's brightness)."""
    from cudapt import _core
    from tests.conftest import sphere_mesh
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    if shape == "mesh":
        ball = sphere_mesh(rings=16)
        scene.add_instance("ball", "mesh", np.eye(4), [0], mesh=scene.add_mesh("ball", ball.positions, ball.indices))
    else:
        scene.add_instance("ball", "sphere", np.eye(4), [0])
    scene.set_camera(np.eye(4), [-1, 1, -1, 1])
    rng = np.random.default_rng(5)
    for key in range(1, 65):
        direction = rng.normal(size=3)
        exited, point, throughput = _core.probes.subsurface_walk(scene, [0.0, 0.0, 0.0], list(direction), 1.0, key)
        assert exited and np.linalg.norm(point) == pytest.approx(0.5, abs=0.02), (key, point)
        assert np.all(np.isfinite(throughput))
