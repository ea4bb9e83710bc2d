"""The light tree: the same image as choosing lights by power alone (so its choice and its MIS pdf agree),
with less noise where many lamps each light their own neighbourhood, and no light lost that can reach a
point (spots, one-sided areas and emissive triangles facing away are where a too-tight bound would)."""
import math

import numpy as np
import pytest

from cudapt import transforms
from cudapt.scene import Instance, Light, Material, Mesh, SceneDescription, World
from tests.conftest import camera_looking_at, render


def many_lamps_scene(radius: float = 0.05) -> SceneDescription:
    """A 16 m floor seen from above, lit by 64 small point lamps (of the given radius) in a grid half a
    metre over it, four spots and four one-sided area lamps (two of them facing up, away from the floor),
    a ring of emissive triangles (one-sided, half of them facing up), a ball whose sides face every lamp,
    and a sun."""
    lights = [Light(name=f"p{i}", kind="point", power=20.0 + 10.0 * (i % 3), radius=radius,
                    to_world=transforms.translate((-7 + 2 * (i % 8), -7 + 2 * (i // 8), 0.5))) for i in range(64)]
    for k in range(4):
        x, y = (-4.0 if k % 2 else 4.0), (-4.0 if k // 2 else 4.0)
        lights.append(Light(name=f"spot{k}", kind="spot", power=150.0, radius=0.1, spot_angle=math.radians(40),
                            spot_blend=0.3, to_world=transforms.translate((x, y, 3.0)) @ transforms.rotate_x(20)))
        lights.append(Light(name=f"area{k}", kind="rectangle", power=60.0, size=(0.6, 0.3),
                            to_world=transforms.translate((y, x, 1.5)) @ transforms.rotate_x(180 if k < 2 else 30)))
    lights.append(Light(name="sun", kind="sun", power=0.3, sun_angle=math.radians(3),
                        to_world=transforms.rotate_x(40)))
    # Twelve triangles around a ring, alternately facing down to the floor and up, away from it.
    corners = []
    for k in range(12):
        a, b = 2 * math.pi * k / 12, 2 * math.pi * (k + 0.7) / 12
        tri = [(3 * math.cos(a), 3 * math.sin(a), 1.0), (3 * math.cos(b), 3 * math.sin(b), 1.0),
               (2.5 * math.cos(a), 2.5 * math.sin(a), 1.0)]
        corners.extend(tri if k % 2 else tri[::-1])
    ring = Mesh("ring", np.array(corners, np.float32), np.arange(36, dtype=np.int32).reshape(12, 3))
    return SceneDescription(
        materials=[Material("floor", base_color=(0.6, 0.6, 0.6)),
                   Material("glow", kind="emission", emission=(6.0, 5.0, 4.0), one_sided=True),
                   Material("ball", base_color=(0.8, 0.5, 0.3))],
        meshes=[ring],
        instances=[Instance("floor", "quad", transforms.scale((16, 16, 1)), [0]),
                   Instance("ring", 0, np.eye(4), [1]),
                   Instance("ball", "sphere", transforms.translate((0, 0, 0.8)) @ transforms.scale((1.6, 1.6, 1.6)), [2])],
        lights=lights,
        camera=camera_looking_at((0, -2, 14), (0, 0, 0), up=(0, 1, 0), half_fov_deg=32),
        world=World(color=(0.02, 0.02, 0.03)))


def renders(light_tree: bool, samples: int, seeds=(1, 2)):
    desc = many_lamps_scene()
    return [render(desc, width=48, height=48, samples=samples, max_depth=4, seed=seed, light_tree=light_tree)[0][..., :3]
            for seed in seeds]


def test_light_tree_renders_the_image_of_power_sampling_with_less_noise():
    tree, power = renders(True, 64), renders(False, 64)
    assert all(np.all(np.isfinite(image)) for image in tree + power)
    reference = np.mean(tree + power, axis=0)

    def rel_mse(pair):
        return float(np.mean(0.5 * (pair[0] - pair[1]) ** 2 / (reference ** 2 + 0.01)))

    # Each image's mean over its 48 x 48 x 3 values has a relative spread of about sqrt(relMSE / 6912).
    tree_mean, power_mean = np.mean(tree), np.mean(power)
    spread = math.sqrt((rel_mse(tree) + rel_mse(power)) / tree[0].size)
    assert abs(tree_mean / power_mean - 1) < 4 * spread + 0.005, (tree_mean, power_mean, spread)
    # Measured 0.015 against 0.175: nearby lamps are chosen, the far ones rarely.
    assert rel_mse(tree) < 0.5 * rel_mse(power), (rel_mse(tree), rel_mse(power))


def test_light_tree_agrees_with_bsdf_sampling_alone():
    """Light sampling through the tree against paths that find emitters by BSDF sampling alone (every lamp
    here has a size, so they can): the tree's pdf in the MIS weights of lamps, triangles and the sun that
    BSDF rays hit must be the pdf it chose them with."""
    desc = many_lamps_scene(radius=0.3)
    on, _ = render(desc, width=32, height=32, samples=256, max_depth=4, seed=5, light_tree=True)
    off, _ = render(desc, width=32, height=32, samples=1024, max_depth=4, seed=6, next_event_estimation=False)
    assert np.all(np.isfinite(on))
    assert np.mean(on[..., :3]) == pytest.approx(np.mean(off[..., :3]), rel=0.02)


@pytest.mark.parametrize("pane", [Material("rough glass", kind="dielectric", roughness=0.8, ior=1.5),
                                  Material("principled transmission", kind="principled", roughness=0.8,
                                           transmission=1.0, base_color=(0.9, 0.9, 0.9))])
def test_lamps_behind_a_transmitting_surface_still_light_it(pane):
    """The tree weighs a reflecting receiver by its normal (lamps below its horizon give it nothing); a
    surface that transmits takes light from behind, so there it must weigh none: the pane lit by lamps
    behind it renders as with power sampling. The lamps are points, which only light sampling finds."""
    lights = [Light(name=f"p{i}", kind="point", power=30.0, radius=0.0,
                    to_world=transforms.translate((-1.5 + i % 4, -1.5 + i // 4, -1.5))) for i in range(16)]
    lights.append(Light(name="front", kind="point", power=2.0, radius=0.05, to_world=transforms.translate((3, 0, 2))))
    desc = SceneDescription(materials=[pane], instances=[Instance("pane", "quad", transforms.scale((4, 4, 1)), [0])],
                            lights=lights, camera=camera_looking_at((0, 0, 3), (0, 0, 0), up=(0, 1, 0), half_fov_deg=30),
                            world=World(color=(0.0, 0.0, 0.0)))
    tree, _ = render(desc, width=32, height=32, samples=512, max_depth=3, seed=1, light_tree=True)
    power, _ = render(desc, width=32, height=32, samples=512, max_depth=3, seed=2, light_tree=False)
    assert np.mean(tree[..., :3]) > 0.05
    assert np.mean(tree[..., :3]) == pytest.approx(np.mean(power[..., :3]), rel=0.03)
