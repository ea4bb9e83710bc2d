"""Every bad input gives a clear SceneError (or a warning where something sensible can render)."""
import json
import os

import numpy as np
import pytest

import cudapt
from cudapt import _core, native, scene_json
from cudapt.settings import make_settings
from tests.conftest import SCENES

TRI = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
IDX = np.array([[0, 1, 2]], np.int32)


def new_scene():
    s = _core.Scene()
    s.add_material("m", "diffuse")
    return s


def test_error_classes():
    assert issubclass(cudapt.SceneError, cudapt.Error) and issubclass(cudapt.SceneError, ValueError)
    assert issubclass(cudapt.DeviceError, cudapt.Error) and issubclass(cudapt.DeviceError, RuntimeError)


@pytest.mark.parametrize("positions, indices, match", [
    (TRI.astype(np.float64), IDX, "positions: dtype must be float32, got float64"),
    (TRI[:, :2].copy(), IDX, r"positions: shape must be \(N, 3\), got \(3, 2\)"),
    (TRI, IDX.astype(np.int64), "indices: dtype must be int32"),
    (TRI, np.array([[0, 1, 5]], np.int32), "triangle 0 refers to vertex 5 but the mesh has 3 vertices"),
    (TRI, np.array([[0, -1, 2]], np.int32), "refers to vertex -1"),
    (TRI, np.zeros((0, 3), np.int32), "has no triangles"),
])
def test_mesh_arrays(positions, indices, match):
    with pytest.raises(cudapt.SceneError, match=match) as e:
        new_scene().add_mesh("bunny", positions, indices)
    assert "mesh 'bunny'" in str(e.value)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_vertex_is_an_error_at_the_bindings(bad):
    p = TRI.copy()
    p[2, 1] = bad
    with pytest.raises(cudapt.SceneError, match="mesh 'bunny': vertex 2 is not finite"):
        new_scene().add_mesh("bunny", p, IDX)


def test_normals_and_material_ids_shapes():
    with pytest.raises(cudapt.SceneError, match=r"normals: shape must be \(1, 3, 3\)"):
        new_scene().add_mesh("n", TRI, IDX, normals=np.zeros((2, 3, 3), np.float32))
    with pytest.raises(cudapt.SceneError, match="material id -2"):
        new_scene().add_mesh("n", TRI, IDX, material_ids=np.array([-2], np.int32))


def test_instance_errors():
    s = new_scene()
    s.add_mesh("t", TRI, IDX, material_ids=np.array([1], np.int32))
    with pytest.raises(cudapt.SceneError, match="uses 2 material slots but 1 materials were given"):
        s.add_instance("i", "mesh", np.eye(4), [0], mesh=0)
    with pytest.raises(cudapt.SceneError, match="material index 7 out of range"):
        s.add_instance("i", "sphere", np.eye(4), [7])
    m = np.eye(4)
    m[1, 3] = np.nan
    with pytest.raises(cudapt.SceneError, match=r"instance 'i': transform element \[1\]\[3\] is not finite"):
        s.add_instance("i", "sphere", m, [0])
    with pytest.raises(cudapt.SceneError, match="singular"):
        s.add_instance("i", "sphere", np.diag([1.0, 0.0, 1.0, 1.0]), [0])
    with pytest.raises(cudapt.SceneError, match="overflows|out of float range"):  # found by tests/core/test_fuzz.py
        s.add_instance("i", "box", np.diag([10.0, 10.0, -1e308, 1.0]), [0])
    with pytest.raises(cudapt.SceneError, match="out of float range"):
        s.add_instance("i", "box", np.diag([1e-39, 1.0, 1.0, 1.0]), [0])
    with pytest.raises(cudapt.SceneError, match="unknown shape 'torus'"):
        s.add_instance("i", "torus", np.eye(4), [0])


@pytest.mark.parametrize("kw, match", [
    ({"ior": 0.0}, "ior must be a finite number > 0, got 0"),
    ({"ior": -1.5}, "ior must be"),
    ({"base_color": (1, -1, 0)}, "base_color must be finite and >= 0"),
    ({"emission": (np.nan, 0, 0)}, "emission must be finite"),
])
def test_material_errors(kw, match):
    with pytest.raises(cudapt.SceneError, match="material 'glass': " + match):
        _core.Scene().add_material("glass", "dielectric", **kw)


@pytest.mark.parametrize("kw, match", [
    ({"width": 0}, "width must be at least 1, got 0"),
    ({"width": 4294967297}, "width must be at most 65536"),
    ({"samples": 2.5}, "samples must be a whole number, got 2.5"),
    ({"max_depth": 1e20}, "max_depth must be at most"),
    ({"progressive": "no"}, "progressive must be true or false, got 'no'"),
    ({"sample_clamp": "big"}, "sample_clamp must be a number"),
    ({"sampler": 3}, "sampler must be one of 'independent'"),
    ({"samples": 0}, "samples must be at least 1, got 0"),
    ({"tile_size": 0}, "tile_size"),
    ({"rr_survival": 0.0}, "rr_survival"),
    ({"width": 65536, "height": 65536}, "exceeds the limit"),
    ({"fresnel": "fast"}, "fresnel must be 'exact' or 'schlick'"),
    ({"device": "tpu"}, "device must be"),
    ({"bogus": 1}, "unknown setting 'bogus'"),
    ({"samples": -3}, "samples must be at least 1, got -3"),
])
def test_settings_errors(kw, match):
    with pytest.raises(cudapt.SceneError, match=match):
        make_settings(**kw)


def write(tmp_path, data, name="scene.json"):
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else json.dumps(data))
    return str(p)


def minimal(**extra):
    data = {"Materials": {"white": {"TYPE": "Diffuse", "RGB": [0.8, 0.8, 0.8]}},
            "Camera": {"RES": [8, 8], "FOVY": 30, "ITERATIONS": 1, "DEPTH": 2, "EYE": [0, 0, 5],
                       "LOOKAT": [0, 0, 0], "UP": [0, 1, 0]},
            "Objects": [{"TYPE": "sphere", "MATERIAL": "white", "TRANS": [0, 0, 0], "ROTAT": [0, 0, 0],
                         "SCALE": [1, 1, 1]}]}
    for k, v in extra.items():
        data[k] = v
    return data


def test_malformed_json(tmp_path):
    with pytest.raises(cudapt.SceneError, match="not valid JSON: .* line 1"):
        scene_json.load(write(tmp_path, '{"Materials": {'))
    with pytest.raises(cudapt.SceneError, match="scene file not found"):
        scene_json.load(str(tmp_path / "absent.json"))
    with pytest.raises(cudapt.SceneError, match="'Camera' is missing"):
        scene_json.load(write(tmp_path, {"Materials": {"a": {"TYPE": "Diffuse"}}}))


def test_json_object_errors(tmp_path):
    d = minimal()
    d["Objects"][0]["SCALE"] = [-1, 1, 1]
    with pytest.raises(cudapt.SceneError, match=r"object 0 \('object0'\): a sphere's SCALE .* must be positive"):
        scene_json.load(write(tmp_path, d))
    d = minimal()
    d["Materials"]["white"] = {"TYPE": "Refractive", "IOR": 0}
    with pytest.raises(cudapt.SceneError, match="material 'white': IOR must be > 0"):
        scene_json.load(write(tmp_path, d))
    d = minimal()
    d["Objects"][0]["MATERIAL"] = "nope"
    with pytest.raises(cudapt.SceneError, match="material 'nope' is not defined"):
        scene_json.load(write(tmp_path, d))
    d = minimal()
    d["Objects"].append({"TYPE": "mesh", "FILE": "missing.obj", "MATERIAL": "white"})
    with pytest.raises(cudapt.SceneError, match="file 'missing.obj' not found"):
        scene_json.load(write(tmp_path, d))
    d = minimal()
    d["Objects"][0]["TRANS"] = [0, "x", 0]
    with pytest.raises(cudapt.SceneError, match="TRANS: expected a list of 3 numbers"):
        scene_json.load(write(tmp_path, d))


def test_unknown_keys_warn_once_each(tmp_path):
    d = minimal(Extra=1)
    d["Objects"].append(dict(d["Objects"][0], GLOW=1))
    d["Objects"].append(dict(d["Objects"][0], GLOW=2))
    with pytest.warns(cudapt.SceneWarning) as record:
        scene_json.load(write(tmp_path, d))
    messages = [str(w.message) for w in record]
    assert sum("'Extra'" in m for m in messages) == 1
    assert sum("'GLOW'" in m for m in messages) == 1


def test_unsupported_types_warn_and_render(tmp_path):
    d = minimal()
    d["Materials"]["odd"] = {"TYPE": "Velvet", "RGB": [1, 0, 0]}
    d["Objects"].append({"TYPE": "gltf", "PATH": "x.gltf"})
    with pytest.warns(cudapt.SceneWarning, match="unsupported TYPE 'Velvet', rendered as Diffuse"):
        desc = scene_json.load(write(tmp_path, d))
    assert len(desc.instances) == 1


def test_non_finite_json_number(tmp_path):
    d = minimal()
    text = json.dumps(d).replace('"TRANS": [0, 0, 0]', '"TRANS": [0, NaN, 0]')
    with pytest.raises(cudapt.SceneError, match="TRANS: numbers must be finite"):
        scene_json.load(write(tmp_path, text))


def _edited(change):
    d = minimal(Lights=[{"TYPE": "point", "POSITION": [0, 0, 3], "POWER": 10}])
    change(d)
    return d


@pytest.mark.parametrize("change, match", [
    (lambda d: d["Materials"]["white"].update(ONESIDED="false"), "ONESIDED: expected true or false, got 'false'"),
    (lambda d: d["Materials"]["white"].update(MULTISCATTER="no"), "MULTISCATTER: expected true or false"),
    (lambda d: d["Lights"][0].update(SOFT_FALLOFF="false"), "SOFT_FALLOFF: expected true or false"),
    (lambda d: d["Lights"][0].update(VISIBLE_CAMERA="false"), "VISIBLE_CAMERA: expected true or false"),
    (lambda d: d["Objects"][0].update(TRANS="123"), "TRANS: expected a list of 3 numbers, got '123'"),
    (lambda d: d["Objects"][0].update(TRANS=[True, 0, 0]), "TRANS: expected a list of 3 numbers"),
    (lambda d: d["Objects"][0].update(TRANSFORM="abc"), "TRANSFORM must be a 4x4 matrix"),
    (lambda d: d["Objects"][0].update(TRANSFORM=[[1, 0, 0, 0], [0, 1, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
     "TRANSFORM must be a 4x4 matrix"),
    (lambda d: d["Lights"][0].update(TRANSFORM=[[1e400] * 4] * 4), "TRANSFORM must be finite"),
    (lambda d: d["Camera"].update(ITERATIONS=2.7), "ITERATIONS: expected a whole number, got 2.7"),
    (lambda d: d["Camera"].update(DEPTH="3"), "DEPTH: expected a number, got '3'"),
    (lambda d: d["Camera"].update(FOVY=10 ** 400), "FOVY: must be finite"),
    (lambda d: d.update(cudapt=5), "'cudapt' must be an object"),
    (lambda d: d.update(cudapt={"settings": [1, 2]}), "'settings' an object"),
    (lambda d: d.update(cudapt={"up": "Z", "camera": {"to_world": "x"}}), "cudapt.camera: expected an object with"),
], ids=["onesided", "multiscatter", "soft_falloff", "visible_camera", "trans_string", "trans_bool", "transform_string",
        "transform_ragged", "transform_inf", "iterations_fraction", "depth_string", "fovy_huge", "marker_number",
        "settings_list", "exact_camera"])
def test_json_values_of_the_wrong_kind_are_errors_naming_them(tmp_path, change, match):
    """Nothing is read as what it is not: a string "false" is not true, "123" is not three numbers, 2.7
    iterations are not 2; each is one SceneError naming the key (never a traceback from numpy or pybind)."""
    with pytest.raises(cudapt.SceneError, match=match):
        scene_json.load(write(tmp_path, _edited(change)))


@pytest.mark.parametrize("settings, match", [
    ({"samples": 4294967296}, "samples must be at most"), ({"width": 10 ** 20}, "width must be at most 65536"),
    ({"progressive": "no"}, "progressive must be true or false"), ({"threads": 100000}, "threads must be at most 4096"),
])
def test_json_settings_out_of_range_are_errors(tmp_path, settings, match):
    """Refused as the file loads, naming it."""
    path = write(tmp_path, minimal(cudapt={"settings": settings}))
    with pytest.raises(cudapt.SceneError, match=match) as e:
        scene_json.load(path)
    assert str(e.value).startswith(path)


def test_depth_zero_says_the_image_is_black():
    with pytest.warns(cudapt.SceneWarning, match="max_depth 0 traces no path segment"):
        make_settings(max_depth=0)


@pytest.mark.parametrize("index", ["4294967299", "100000000000000000000", "-4294967297"])
def test_obj_face_index_past_int_is_an_error_not_a_wrapped_vertex(tmp_path, index):
    """tinyobjloader keeps indices in an int: 2^32 + 3 would wrap to vertex 3 and render. Refused instead."""
    from cudapt.mesh_io import load_obj
    path = tmp_path / "m.obj"
    path.write_text(f"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 {index}\n")
    with pytest.raises(cudapt.SceneError, match=f"line 6: face index {index.lstrip('-')} is out of range"):
        load_obj(str(path))


@pytest.mark.parametrize("content, match", [
    ("[" * 100000 + "]" * 100000, "nested too deep"),
    (bytes(range(256)) * 4, "not a JSON scene|not valid JSON"),
    ('{"Materials": {"a": {"TYPE": "Diffuse", "RGB": [1' + "0" * 5000 + ', 0, 0]}}}', "not valid JSON"),
    ('{"Materials": {"a": {"TYPE": "Diffuse", "RGB": [1' + "0" * 400 + ', 0, 0]}}, "Camera": {}}',
     "must be finite"),
], ids=["deep", "random_bytes", "huge_integer", "big_integer"])
def test_hostile_scene_files_are_one_error(tmp_path, content, match):
    path = tmp_path / "scene.json"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    with pytest.raises(cudapt.SceneError, match=match):
        scene_json.load(str(path))


def test_a_folder_given_as_the_scene_is_an_error(tmp_path):
    with pytest.raises(cudapt.SceneError, match="is a folder"):
        scene_json.load(str(tmp_path))


@pytest.mark.parametrize("camera, match", [({"DEPTH": 0}, "DEPTH must be at least 1"),
                                           ({"ITERATIONS": 0}, "ITERATIONS must be from 1 to 16777216"),
                                           ({"EYE": [1e308, 0, 0], "LOOKAT": [-1e308, 0, 0]}, "too far apart")])
def test_camera_values_that_render_nothing_are_errors(tmp_path, camera, match):
    d = minimal()
    d["Camera"].update(camera)
    with pytest.raises(cudapt.SceneError, match=match):
        scene_json.load(write(tmp_path, d))


def test_poll_with_a_huge_timeout_waits_for_the_render():
    r = _core.Renderer()
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    r.start(native.build(desc), native.settings_for(desc, device="cpu", width=8, height=8, samples=1))
    assert len(r.poll(1e300)) > 0  # waits for the first update (a timeout overflowing the clock returned at once)
    r.wait()


def test_colours_of_the_wrong_kind_at_the_bindings_are_scene_errors():
    scene = _core.Scene()
    for value in (None, "abc", [1, 2]):
        with pytest.raises(cudapt.SceneError, match="material 'm': base_color: expected 3 numbers"):
            scene.add_material("m", "diffuse", base_color=value)
    with pytest.raises(cudapt.SceneError, match="light 'l': power: expected 3 numbers, got 'abc'"):
        scene.add_light("l", "point", np.eye(4), power="abc")
