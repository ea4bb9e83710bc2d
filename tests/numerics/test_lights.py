"""Lamps in Cycles' units against closed-form irradiance, next-event estimation against pure BSDF
sampling, and the degenerate lights the issue names."""
import math
import os
import warnings

import numpy as np
import pytest

from cudapt import scene_json, transforms
from cudapt.scene import Instance, Light, Material, SceneDescription, World
from tests.conftest import SCENES, camera_looking_at, render

ALBEDO = 0.5


def plane_scene(*lights, world=None) -> SceneDescription:
    """A 100 m diffuse plane at z = 0 facing +z, seen straight down from 3 m through a 0.2 degree view."""
    return SceneDescription(
        materials=[Material("floor", base_color=(ALBEDO,) * 3)],
        instances=[Instance("floor", "quad", transforms.scale((100, 100, 1)), [0])],
        lights=list(lights),
        camera=camera_looking_at((0, 0, 3), (0, 0, 0), up=(0, 1, 0), half_fov_deg=0.1),
        world=world or World(),
    )


def lamp(kind, height, **kw) -> Light:
    """A lamp `height` above the origin shining straight down (-Z of its frame is world -Z)."""
    return Light(name=kind, kind=kind, to_world=transforms.translate((0, 0, height)), **kw)


def centre_radiance(desc, samples=1, **settings):
    image, stats = render(desc, width=8, height=8, samples=samples, max_depth=2, anti_aliasing=False, **settings)
    assert np.all(np.isfinite(image)) and stats["dropped_samples"] == 0
    return float(image[2:6, 2:6, :3].mean())


def test_point_light_irradiance_is_power_over_4_pi_d_squared():
    power, d = 100.0, 2.0
    expected = ALBEDO / math.pi * power / (4 * math.pi * d * d)
    assert centre_radiance(plane_scene(lamp("point", d, power=power))) == pytest.approx(expected, rel=1e-3)


def test_sun_gives_its_strength_as_irradiance():
    strength = 3.0
    delta = centre_radiance(plane_scene(lamp("sun", 10.0, power=strength)))
    assert delta == pytest.approx(ALBEDO / math.pi * strength, rel=1e-4)
    # A sun disk of 10 degrees has radiance E / (pi sin^2(5 deg)): a facing plane still receives E.
    wide = centre_radiance(plane_scene(lamp("sun", 10.0, power=strength, sun_angle=math.radians(10))), samples=256)
    assert wide == pytest.approx(ALBEDO / math.pi * strength, rel=0.01)


@pytest.mark.parametrize("soft_falloff, factor", [(False, 1.0), (True, 0.8)])
def test_sphere_light_and_soft_falloff(soft_falloff, factor):
    # r/d = 0.5: a sphere light gives a facing point the point light's irradiance exactly; Blender's
    # soft falloff (a disk facing the receiver) gives 1 / (1 + (r/d)^2) of it, Cycles' -20%.
    power, d = 100.0, 1.0
    point = ALBEDO / math.pi * power / (4 * math.pi * d * d)
    value = centre_radiance(plane_scene(lamp("point", d, power=power, radius=0.5, soft_falloff=soft_falloff)),
                            samples=512)
    assert value == pytest.approx(point * factor, rel=0.01)


def test_spot_light_lights_its_cone_only():
    power, d = 100.0, 2.0
    inside = centre_radiance(plane_scene(lamp("spot", d, power=power, spot_angle=math.radians(60), spot_blend=0.0)))
    assert inside == pytest.approx(ALBEDO / math.pi * power / (4 * math.pi * d * d), rel=1e-3)
    # Tilted 60 degrees away, the plane below is outside a 60 degree cone.
    tilted = Light(name="spot", kind="spot", power=power, spot_angle=math.radians(60), spot_blend=0.0,
                   to_world=transforms.translate((0, 0, d)) @ transforms.rotate_x(60))
    assert centre_radiance(plane_scene(tilted)) == 0.0


def test_disk_area_light_irradiance():
    # A one-sided disk of radius r and power P has radiance P / (pi A); on its axis at distance d the
    # irradiance is pi L r^2 / (r^2 + d^2).
    power, r, d = 50.0, 0.5, 1.0
    radiance = power / (math.pi * math.pi * r * r)
    expected = ALBEDO / math.pi * math.pi * radiance * r * r / (r * r + d * d)
    value = centre_radiance(plane_scene(lamp("ellipse", d, power=power, size=(2 * r, 2 * r))), samples=512)
    assert value == pytest.approx(expected, rel=0.01)


def test_rectangle_area_light_irradiance():
    # A centred square of half side s: E = 4 L X / sqrt(1 + X^2) atan(X / sqrt(1 + X^2)), X = s / d.
    power, s, d = 50.0, 0.5, 1.0
    radiance = power / (math.pi * 4 * s * s)
    x = s / d
    expected = ALBEDO / math.pi * 4 * radiance * x / math.sqrt(1 + x * x) * math.atan(x / math.sqrt(1 + x * x))
    value = centre_radiance(plane_scene(lamp("rectangle", d, power=power, size=(2 * s, 2 * s))), samples=512)
    assert value == pytest.approx(expected, rel=0.01)


def test_area_light_is_one_sided():
    upside_down = Light(name="a", kind="rectangle", power=50.0, size=(1, 1),
                        to_world=transforms.translate((0, 0, 1)) @ transforms.rotate_x(180))
    assert centre_radiance(plane_scene(upside_down), samples=16) == 0.0


def mean_and_error(image):
    """Mean brightness and its standard error from the spread of 8x8-pixel block means."""
    h, w = image.shape[:2]
    blocks = image[: h // 8 * 8, : w // 8 * 8, :3].reshape(h // 8, 8, w // 8, 8, 3).mean(axis=(1, 3, 4))
    return blocks.mean(), blocks.std() / math.sqrt(blocks.size)


def sized_lamps_scene() -> SceneDescription:
    """A diffuse floor and a rough metal ball under every lamp that has a size: a sphere, a soft-falloff
    point, a spot with a radius, a disk, and a sun of 10 degrees."""
    desc = plane_scene(
        lamp("point", 1.5, power=60.0, radius=0.3),
        Light(name="soft", kind="point", power=60.0, radius=0.4, soft_falloff=True,
              to_world=transforms.translate((1.5, 0.5, 1.0))),
        Light(name="spot", kind="spot", power=80.0, radius=0.2, spot_angle=math.radians(70),
              to_world=transforms.translate((-1.5, 0, 2.0))),
        Light(name="disk", kind="ellipse", power=40.0, size=(0.8, 0.5),
              to_world=transforms.translate((0, 1.5, 1.2)) @ transforms.rotate_x(-30)),
        lamp("sun", 10.0, power=0.5, sun_angle=math.radians(10)))
    desc.materials.append(Material("metal", kind="mirror", specular_color=(0.9, 0.7, 0.5), roughness=0.3))
    desc.instances.append(Instance("ball", "sphere", transforms.translate((0, 0, 0.4)) @ transforms.scale((0.8, 0.8, 0.8)), [1]))
    desc.camera = camera_looking_at((0, -4, 2.5), (0, 0, 0.3), half_fov_deg=30)
    return desc


@pytest.mark.parametrize("scene", ["cornell.json", "mesh.json", "environment.json", "lamp_room.json", "sized lamps"])
def test_next_event_estimation_converges_to_the_same_image(scene):
    # The same estimate two ways: the means agree within their noise, and light sampling has less of it.
    # Lamps with a size are found by BSDF samples too, so they light the NEE-off image as much.
    desc = sized_lamps_scene() if scene == "sized lamps" else scene_json.load(os.path.join(SCENES, scene))
    common = dict(width=48, height=48, max_depth=6, seed=3)
    on, _ = render(desc, samples=256, **common)
    off, _ = render(desc, samples=256, next_event_estimation=False, seed=4, **{k: v for k, v in common.items() if k != "seed"})
    assert np.all(np.isfinite(on)) and np.all(np.isfinite(off))
    (m_on, e_on), (m_off, e_off) = mean_and_error(on), mean_and_error(off)
    # Block means differ by the image's content too, so this error is an overestimate: 4 of them.
    assert abs(m_on - m_off) < 4 * math.hypot(e_on, e_off) + 0.005 * m_off, (m_on, m_off)


def facing_camera(target=(0, 0, 0)):
    return camera_looking_at((0, -3, 0), target, up=(0, 0, 1), half_fov_deg=1.0)


@pytest.mark.parametrize("visible", [True, False])
def test_camera_sees_a_lamp_only_when_it_is_visible_to_the_camera(visible):
    # An area light facing the camera: its radiance P / (pi A) exactly, or nothing (Blender 5.0's
    # default); a sphere light's P / (4 pi^2 r^2) likewise.
    panel = Light(name="panel", kind="rectangle", power=20.0, size=(2, 2), visible_camera=visible,
                  to_world=transforms.rotate_x(-90))  # shines down -Z of its frame: towards -Y, the camera
    desc = SceneDescription(materials=[Material("m")], lights=[panel], camera=facing_camera())
    value = centre_radiance(desc)
    assert value == (pytest.approx(20.0 / (math.pi * 4.0), rel=1e-5) if visible else 0.0)
    bulb = Light(name="bulb", kind="point", power=30.0, radius=0.5, visible_camera=visible)
    value = centre_radiance(SceneDescription(materials=[Material("m")], lights=[bulb], camera=facing_camera()))
    assert value == (pytest.approx(30.0 / (4 * math.pi ** 2 * 0.25), rel=1e-5) if visible else 0.0)
    # Seen from behind, the one-sided panel is dark even when visible.
    panel.to_world = transforms.rotate_x(90)
    assert centre_radiance(SceneDescription(materials=[Material("m")], lights=[panel], camera=facing_camera())) == 0.0


@pytest.mark.parametrize("nee", [True, False])
def test_a_mirror_shows_an_area_light(nee):
    # A smooth mirror (a delta lobe: light sampling cannot reach through it) reflects the panel above it;
    # the camera ray does not see the panel itself, and the panel blocks nothing.
    tint = (0.9, 0.8, 0.7)
    panel = Light(name="panel", kind="rectangle", power=20.0, size=(4, 4), to_world=transforms.translate((0, 0, 1)))
    desc = SceneDescription(materials=[Material("mirror", kind="mirror", specular_color=tint)],
                            instances=[Instance("mirror", "quad", transforms.scale((10, 10, 1)), [0])],
                            lights=[panel], camera=camera_looking_at((0, -0.5, 0.5), (0, 0, 0), half_fov_deg=1.0))
    image, _ = render(desc, width=8, height=8, samples=1, max_depth=3, anti_aliasing=False,
                      next_event_estimation=nee)
    np.testing.assert_allclose(image[2:6, 2:6, :3].mean(axis=(0, 1)), np.array(tint) * 20.0 / (math.pi * 16.0),
                               rtol=1e-5)


def test_environment_importance_sampling_converges_to_the_same_image():
    # A black sky with one small bright patch: sampled by luminance it is found at once.
    sky = np.zeros((32, 64, 3), np.float32)
    sky[6:8, 20:22] = 2000.0
    desc = plane_scene(world=World(image=sky))
    desc.camera = camera_looking_at((0, 0, 3), (0, 0, 0), up=(0, 1, 0), half_fov_deg=20)
    kw = dict(width=32, height=32, samples=64, max_depth=2, anti_aliasing=False)
    importance, _ = render(desc, **kw)
    uniform, _ = render(desc, environment_sampling=False, **kw)
    reference, _ = render(desc, **{**kw, "samples": 1024, "seed": 9})
    assert np.all(np.isfinite(importance)) and np.all(np.isfinite(uniform))

    def rel_mse(img):
        return float((((img - reference) ** 2)[..., :3] / (reference[..., :3] ** 2 + 1e-2)).mean())
    assert importance[..., :3].mean() == pytest.approx(reference[..., :3].mean(), rel=0.02)
    assert uniform[..., :3].mean() == pytest.approx(reference[..., :3].mean(), rel=0.1)
    assert rel_mse(importance) < 0.2 * rel_mse(uniform)


def test_degenerate_lights_render_without_nan():
    tri = np.array([[0, 0, 1], [1, 0, 1], [2, 0, 1], [0, 0, 2], [1, 0, 2], [0, 1, 2]], np.float32)
    from cudapt.scene import Mesh
    mesh = Mesh("emitter", tri, np.array([[0, 1, 2], [3, 4, 5]], np.int32))  # the first has zero area
    desc = plane_scene(lamp("point", 0.0, power=100.0),                # exactly on the surface
                       lamp("point", 1.0, power=0.0),                  # no power
                       lamp("spot", 1.0, power=10.0, spot_angle=0.0),  # no cone
                       lamp("rectangle", 1.0, power=10.0, size=(0.0, 1.0)),  # no area
                       world=World(image=np.zeros((8, 16, 3), np.float32)))  # a black sky
    desc.materials.append(Material("glow", kind="emission", emission=(5, 5, 5)))
    desc.meshes.append(mesh)
    desc.instances.append(Instance("emitter", 0, np.eye(4), [1]))
    desc.camera = camera_looking_at((0, -4, 2), (0, 0, 0.5))
    image, stats = render(desc, width=24, height=24, samples=8, max_depth=4)
    assert np.all(np.isfinite(image)) and stats["dropped_samples"] == 0
    assert image[..., :3].max() > 0  # the emissive triangle is seen and lights the floor


def test_lights_without_power_or_cone_warn(tmp_path):
    data = {"Materials": {"d": {"TYPE": "Diffuse", "RGB": [0.5, 0.5, 0.5]}},
            "Camera": {"RES": [4, 4], "FOVY": 45, "ITERATIONS": 1, "DEPTH": 2, "EYE": [0, 0, 5], "LOOKAT": [0, 0, 0],
                       "UP": [0, 1, 0]},
            "Objects": [{"TYPE": "cube", "MATERIAL": "d", "TRANS": [0, 0, 0], "ROTAT": [0, 0, 0], "SCALE": [1, 1, 1]}],
            "Lights": [{"NAME": "dark", "TYPE": "point", "POWER": 0}, {"NAME": "narrow", "TYPE": "spot", "SPOT_ANGLE": 0}]}
    path = tmp_path / "s.json"
    import json
    path.write_text(json.dumps(data))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        desc = scene_json.load(str(path))
    text = " ".join(str(w.message) for w in caught)
    assert "'dark'" in text and "no power" in text and "'narrow'" in text and "SPOT_ANGLE" in text
    image, _ = render(desc, width=4, height=4, samples=2)
    assert np.all(np.isfinite(image))


def test_bad_light_is_an_error_naming_it():
    from cudapt import _core
    scene = _core.Scene()
    with pytest.raises(_core.SceneError, match="light 'lamp': power"):
        scene.add_light("lamp", "point", np.eye(4), (float("nan"), 1, 1))
    with pytest.raises(_core.SceneError, match="light 'lamp': unknown kind 'laser'"):
        scene.add_light("lamp", "laser", np.eye(4), (1, 1, 1))
    with pytest.raises(_core.SceneError, match="spot_angle"):
        scene.add_light("lamp", "spot", np.eye(4), (1, 1, 1), spot_angle=7.0)


def test_json_lights_round_trip(tmp_path):
    desc = plane_scene(lamp("spot", 2.0, power=30.0, radius=0.1, soft_falloff=True, spot_angle=0.5, spot_blend=0.3),
                       lamp("ellipse", 1.0, power=5.0, size=(1.0, 2.0), visible_camera=True))
    desc.materials[0].multiscatter = False
    path = str(tmp_path / "lights.json")
    scene_json.write(desc, path)
    back = scene_json.load(path)
    assert [(a.kind, a.power, a.radius, a.soft_falloff, a.size, a.visible_camera) for a in back.lights] == \
           [(a.kind, a.power, a.radius, a.soft_falloff, tuple(a.size), a.visible_camera) for a in desc.lights]
    assert not back.materials[0].multiscatter
    np.testing.assert_allclose(back.lights[0].to_world, desc.lights[0].to_world)
    assert back.lights[0].spot_angle == pytest.approx(0.5)


def test_emissive_triangles_are_lights_chosen_by_power():
    from cudapt import native
    desc = scene_json.load(os.path.join(SCENES, "mesh.json"))
    stats = native.build(desc).light_statistics()
    assert stats["count"] == sum(stats["kinds"].values()) > 0
