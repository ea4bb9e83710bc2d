"""Scene files: the seed's format, cudapt's own, the round trip, the shared assets."""
import glob
import json
import os
import warnings

import numpy as np
import pytest

import cudapt
from cudapt import native, scene_json
from cudapt.mesh_io import load_obj
from tests.conftest import SCENES


def test_y_up_is_converted_to_z_up():
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    cam = desc.camera.to_world
    # Seed EYE (0, 5, 10.5) -> (0, -10.5, 5); looking along +y of Z-up space.
    np.testing.assert_allclose(cam[:3, 3], [0, -10.5, 5])
    np.testing.assert_allclose(-cam[:3, 2], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(cam[:3, 1], [0, 0, 1], atol=1e-12)
    light = desc.instances[0]
    np.testing.assert_allclose(light.to_world[:3, 3], [0, 0, 10])
    assert desc.settings == {"width": 800, "height": 800, "samples": 5000, "max_depth": 8, "output": "cornell"}


def test_every_committed_scene_loads_and_renders():
    for path in sorted(glob.glob(os.path.join(SCENES, "*.json"))):
        desc = scene_json.load(path)
        image, stats = native.render(native.build(desc), native.settings_for(desc, width=16, height=16, samples=2,
                                                                              device="cpu"))
        assert np.all(np.isfinite(image)) and image[..., :3].mean() > 0, path


def assert_same(a, b):
    assert len(a.meshes) == len(b.meshes) and len(a.instances) == len(b.instances)
    for x, y in zip(a.meshes, b.meshes):
        np.testing.assert_array_equal(x.positions, y.positions)
        np.testing.assert_array_equal(x.indices, y.indices)
        for f in ("normals", "uvs"):
            if getattr(x, f) is None:
                assert getattr(y, f) is None
            else:
                np.testing.assert_array_equal(getattr(x, f), getattr(y, f))
    for x, y in zip(a.instances, b.instances):
        assert x.shape == y.shape and x.materials == y.materials
        np.testing.assert_array_equal(x.to_world, y.to_world)
    for x, y in zip(a.materials, b.materials):
        assert (x.kind, tuple(x.base_color), tuple(x.specular_color), x.ior, tuple(x.emission), x.one_sided) == \
               (y.kind, tuple(y.base_color), tuple(y.specular_color), y.ior, tuple(y.emission), y.one_sided)
    np.testing.assert_array_equal(a.camera.to_world, b.camera.to_world)
    assert tuple(a.camera.window) == tuple(b.camera.window)
    assert (a.camera.lens_radius, a.camera.focus_distance) == (b.camera.lens_radius, b.camera.focus_distance)
    assert (tuple(a.camera.clip), a.camera.orthographic) == (tuple(b.camera.clip), b.camera.orthographic)
    assert a.settings == b.settings
    if a.world.image is None:
        assert b.world.image is None
    else:
        np.testing.assert_array_equal(a.world.image, b.world.image)
    np.testing.assert_array_equal(a.world.rotation, b.world.rotation)


def test_round_trip_is_the_identity(tmp_path):
    for name in sorted(os.listdir(SCENES)):
        if not name.endswith(".json"):
            continue
        a = scene_json.load(os.path.join(SCENES, name))
        out = str(tmp_path / name)
        scene_json.write(a, out)
        b = scene_json.load(out)
        assert_same(a, b)
        assert json.load(open(out))["cudapt"] == {**json.load(open(out))["cudapt"], "version": 1, "up": "Z"}


def test_orthographic_camera_from_ortho_height(tmp_path):
    desc = scene_json.load(os.path.join(SCENES, "ortho.json"))
    assert desc.camera.orthographic
    assert tuple(desc.camera.window) == pytest.approx((-5.25, 5.25, -5.25, 5.25))
    data = json.load(open(os.path.join(SCENES, "ortho.json")))
    data["Camera"]["ORTHO_HEIGHT"] = 0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(cudapt.SceneError, match="ORTHO_HEIGHT must be a positive number"):
        scene_json.load(str(bad))


def test_input_files_are_not_modified(tmp_path):
    src = os.path.join(SCENES, "cornell.json")
    before = open(src, "rb").read()
    scene_json.write(scene_json.load(src), str(tmp_path / "c.json"))
    assert open(src, "rb").read() == before


def test_cis565_scenes_load_and_render(assets):
    folder = os.path.join(assets, "scenes", "cis565")
    with pytest.warns(cudapt.SceneWarning, match="'../dragon.obj' not found; using 'dragon.obj' beside"):
        dragon = scene_json.load(os.path.join(folder, "cornell_dragon_mesh.json"))
    assert dragon.meshes[0].indices.shape == (26138, 3) and dragon.meshes[0].normals is not None
    sphere = scene_json.load(os.path.join(folder, "sphere.json"))
    for desc in (dragon, sphere):
        image, _ = native.render(native.build(desc), native.settings_for(desc, width=24, height=24, samples=2,
                                                                          device="cpu"))
        assert image[..., :3].mean() > 0.01


def test_every_shared_obj_loads_or_fails_clearly(assets):
    expected_error = {"issue-140-zero-face-idx.obj": "cannot read", "invalid-face-definition.obj": "no"}
    for path in sorted(glob.glob(os.path.join(assets, "meshes", "**", "*.obj"), recursive=True)):
        name = os.path.basename(path)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            if name in expected_error:
                with pytest.raises(cudapt.SceneError, match=expected_error[name]):
                    load_obj(path)
                continue
            mesh, _ = load_obj(path)
        assert mesh.indices.shape[1] == 3 and len(mesh.indices) > 0, name
        assert np.all(np.isfinite(mesh.positions)), name
        assert mesh.indices.max() < len(mesh.positions)
        if name == "test-nan.obj":
            assert any("dropped 2 triangles touching 4 non-finite vertices" in str(w.message) for w in caught)
        slots = [0] * (int(mesh.material_ids.max()) + 1)  # one material per .mtl slot
        native.build(cudapt.SceneDescription(meshes=[mesh], materials=[cudapt.Material("m")],
                                             instances=[cudapt.Instance("o", 0, np.eye(4), slots)]))


def test_environment_maps_load(assets, tmp_path):
    for env in ("constant.exr", "constant.hdr", "OrientationLatLong.exr", "venice_sunset_1k.hdr"):
        folder = tmp_path / env.replace(".", "_")
        folder.mkdir()
        data = json.load(open(os.path.join(SCENES, "environment.json")))
        data["EnvMap"]["TEXTURE"] = os.path.join(assets, "hdri", env)
        (folder / "s.json").write_text(json.dumps(data))
        desc = scene_json.load(str(folder / "s.json"))
        assert desc.world.image.ndim == 3 and desc.world.image.shape[2] == 3
        if env.startswith("constant"):
            np.testing.assert_allclose(desc.world.image, 1.0)
