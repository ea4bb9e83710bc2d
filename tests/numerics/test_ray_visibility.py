"""Per-object ray visibility (Blender's Object > Visibility > Ray Visibility): an instance hidden from
camera, shadow or scattered rays is passed through by them and seen by the others."""
import numpy as np
import pytest

from cudapt import native, transforms
from cudapt.scene import Instance, Light, Material, SceneDescription, World
from tests.conftest import camera_looking_at, render


def room(sky=0.05, **blocker_visibility):
    """A white floor lit by a point lamp and a dim sky, seen from above; a black board hangs between the
    camera and the floor, under the lamp (it hides the floor's middle from the camera, pixels 7-17, and
    shadows it, pixels 4-20)."""
    materials = [Material("floor", base_color=(0.8, 0.8, 0.8)), Material("board", base_color=(0.0, 0.0, 0.0))]
    instances = [Instance("floor", "quad", transforms.scale((20, 20, 1)), [0])]
    instances.append(Instance("board", "quad", transforms.translate((0, 0, 1)), [1], **blocker_visibility))
    return SceneDescription(materials=materials, instances=instances,
                            lights=[Light("lamp", "point", transforms.translate((0, 0, 2)), power=60.0)],
                            camera=camera_looking_at((0, 0, 4), (0, 0, 0), up=(0, 1, 0), half_fov_deg=20),
                            world=World(color=(sky, sky, sky)))


def without_board(sky=0.05):
    desc = room(sky)
    del desc.instances[1]
    return desc


def image(desc):
    return render(desc, width=24, height=24, samples=8)[0]


def test_hidden_from_every_ray_is_as_if_absent():
    # No sky: its sampling weight follows the scene's extent, which the board changes.
    hidden = image(room(sky=0.0, visible_camera=False, visible_shadow=False, visible_indirect=False))
    assert np.array_equal(hidden, image(without_board(sky=0.0)))


def test_camera_rays_pass_through_but_the_shadow_stays():
    seen, unseen, bare = image(room()), image(room(visible_camera=False)), image(without_board())
    middle = np.s_[10:14, 10:14, :3]
    assert seen[middle].max() == 0.0  # the black board in front
    # Through it: the floor under it, in the board's shadow (the sky only) and far darker than bare floor.
    assert 0.0 < unseen[middle].mean() < 0.2 * bare[middle].mean()


def test_shadow_rays_pass_through_but_the_camera_sees_it():
    lit = image(room(visible_shadow=False))
    middle, ring = np.s_[10:14, 10:14, :3], np.s_[4:6, 8:16, :3]  # the board; the floor beside it
    assert lit[middle].max() == 0.0
    # No shadow around it: the floor just outside the board is lit as the bare floor is.
    np.testing.assert_allclose(lit[ring].mean(), image(without_board())[ring].mean(), rtol=0.05)
    assert image(room())[ring].mean() < 0.8 * lit[ring].mean()


def test_emitter_hidden_from_scattered_rays_lights_nothing():
    desc = without_board()
    desc.lights = []
    desc.world = World()
    desc.materials.append(Material("glow", kind="emission", emission=(5.0, 5.0, 5.0)))
    desc.instances.append(Instance("panel", "quad", transforms.translate((0.5, 0, 1)) @ transforms.scale((0.5, 0.5, 1)),
                                   [2], visible_indirect=False))
    scene = native.build(desc)
    assert scene.light_statistics()["count"] == 0  # light sampling leaves it out too
    img = image(desc)
    assert img[..., :3].max() > 4.0  # the camera sees the panel glow (pixel columns 15-20)
    floor = np.s_[:, :12, :3]
    assert np.all(img[floor] == 0.0)  # and it lights nothing
    desc.instances[-1].visible_indirect = True
    assert image(desc)[floor].min() > 0.005  # lit once scattered rays see it


def test_bad_visibility_in_a_scene_file_is_an_error(tmp_path):
    import json

    import cudapt
    from cudapt import scene_json
    from tests.conftest import SCENES
    data = json.load(open(f"{SCENES}/cornell.json"))
    data["Objects"][0]["VISIBLE_CAMERA"] = "no"
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(cudapt.SceneError, match="VISIBLE_CAMERA: expected true or false"):
        scene_json.load(str(path))
    data["Objects"][0]["VISIBLE_CAMERA"] = False
    path.write_text(json.dumps(data))
    desc = scene_json.load(str(path))
    assert not desc.instances[0].visible_camera and desc.instances[1].visible_camera
    scene_json.write(desc, str(tmp_path / "again.json"))
    assert not scene_json.load(str(tmp_path / "again.json")).instances[0].visible_camera


def test_lamp_without_shadows_shines_through_everything():
    """Blender's Cast Shadow off: the floor under the board gets the lamp's full irradiance."""
    import math

    from tests.numerics.test_lights import ALBEDO, centre_radiance, lamp, plane_scene
    power, d = 100.0, 2.0
    for cast_shadow, expected in ((True, 0.0), (False, ALBEDO / math.pi * power / (4 * math.pi * d * d))):
        desc = plane_scene(lamp("point", d, power=power, cast_shadow=cast_shadow))
        desc.materials.append(Material("board", base_color=(0.5, 0.5, 0.5)))
        board = transforms.translate((0, 0, 1)) @ transforms.scale((0.5, 0.5, 1))
        desc.instances.append(Instance("board", "quad", board, [1], visible_camera=False))
        assert centre_radiance(desc) == pytest.approx(expected, rel=1e-3, abs=1e-9)
