"""The bad-input suite: over a hundred kinds of broken scene file and command line, each run through the
command line (in this process) against a scene folder of its own. Every one must exit with status 2 and
one `error:` line that names the scene file (or, for an option, the option) and the bad value; nothing
may be written (no output, no preview, no temporary file) and every input must be left as it was."""
import copy
import hashlib
import json
import os
import re
import shutil
import stat

import pytest

from cudapt import cli
from tests.conftest import SCENES

BASE = {
    "Materials": {"white": {"TYPE": "Diffuse", "RGB": [0.8, 0.8, 0.8]},
                  "light": {"TYPE": "Emitting", "RGB": [1, 1, 1], "EMITTANCE": 5},
                  "glass": {"TYPE": "Refractive", "RGB": [1, 1, 1], "IOR": 1.5}},
    "Camera": {"RES": [8, 6], "FOVY": 45, "ITERATIONS": 1, "DEPTH": 3, "FILE": "out",
               "EYE": [0, 1, 4], "LOOKAT": [0, 1, 0], "UP": [0, 1, 0]},
    "Objects": [{"TYPE": "cube", "MATERIAL": "white", "TRANS": [0, 0, 0], "ROTAT": [0, 0, 0], "SCALE": [4, 0.1, 4]},
                {"TYPE": "sphere", "MATERIAL": "glass", "TRANS": [0, 1, 0], "ROTAT": [0, 0, 0], "SCALE": [1, 1, 1]},
                {"TYPE": "mesh", "FILE": "ball.obj", "MATERIAL": "light", "TRANS": [0, 3, 0], "ROTAT": [0, 0, 0],
                 "SCALE": [0.3, 0.3, 0.3]}],
    "EnvMap": {"TEXTURE": "sky.exr", "STRENGTH": 1.0},
}


def _set(path, value):
    """A change to BASE: the value at path (keys and list indices), or deleted for value DELETE."""
    def change(scene):
        node = scene
        for key in path[:-1]:
            node = node[key]
        if value is DELETE:
            del node[path[-1]]
        else:
            node[path[-1]] = value
        return scene
    return change


DELETE = object()
CAM, MAT, OBJ, ENV = ("Camera",), ("Materials", "white"), ("Objects", 0), ("EnvMap",)

# (id, change to BASE or the file's whole text, what the error line must say)
SCENE_CASES = [
    ("res_text", _set(CAM + ("RES",), "abc"), "RES"),
    ("res_zero", _set(CAM + ("RES",), [0, 6]), "RES"),
    ("res_negative", _set(CAM + ("RES",), [-8, 6]), "RES"),
    ("res_huge", _set(CAM + ("RES",), [1e20, 6]), "RES"),
    ("res_fraction", _set(CAM + ("RES",), [8.5, 6]), "RES"),
    ("res_one_number", _set(CAM + ("RES",), [8]), "RES"),
    ("res_three", _set(CAM + ("RES",), [8, 6, 2]), "RES"),
    ("res_null", _set(CAM + ("RES",), None), "RES"),
    ("res_bool", _set(CAM + ("RES",), True), "RES"),
    ("res_past_pixel_limit", _set(CAM + ("RES",), [65536, 65536]), "resolution|RES"),
    ("fovy_text", _set(CAM + ("FOVY",), "wide"), "FOVY"),
    ("fovy_zero", _set(CAM + ("FOVY",), 0), "FOVY"),
    ("fovy_negative", _set(CAM + ("FOVY",), -10), "FOVY"),
    ("fovy_180", _set(CAM + ("FOVY",), 180), "FOVY"),
    ("fovy_nan", _set(CAM + ("FOVY",), float("nan")), "FOVY"),
    ("fovy_inf", _set(CAM + ("FOVY",), float("inf")), "FOVY"),
    ("iterations_zero", _set(CAM + ("ITERATIONS",), 0), "ITERATIONS"),
    ("iterations_negative", _set(CAM + ("ITERATIONS",), -1), "ITERATIONS"),
    ("iterations_fraction", _set(CAM + ("ITERATIONS",), 2.7), "ITERATIONS"),
    ("iterations_text", _set(CAM + ("ITERATIONS",), "10"), "ITERATIONS"),
    ("iterations_huge", _set(CAM + ("ITERATIONS",), 1e20), "ITERATIONS"),
    ("iterations_bool", _set(CAM + ("ITERATIONS",), True), "ITERATIONS"),
    ("depth_zero", _set(CAM + ("DEPTH",), 0), "DEPTH"),
    ("depth_negative", _set(CAM + ("DEPTH",), -2), "DEPTH"),
    ("depth_fraction", _set(CAM + ("DEPTH",), 2.5), "DEPTH"),
    ("depth_text", _set(CAM + ("DEPTH",), "4"), "DEPTH"),
    ("depth_huge", _set(CAM + ("DEPTH",), 1e20), "DEPTH"),
    ("eye_text", _set(CAM + ("EYE",), "123"), "EYE"),
    ("eye_two", _set(CAM + ("EYE",), [0, 1]), "EYE"),
    ("eye_nan", _set(CAM + ("EYE",), [float("nan"), 1, 4]), "EYE"),
    ("eye_overflow", _set(CAM + ("EYE",), [1e308, 1e308, 4]), "EYE"),
    ("eye_words", _set(CAM + ("EYE",), ["a", "b", "c"]), "EYE"),
    ("lookat_at_eye", _set(CAM + ("LOOKAT",), [0, 1, 4]), "LOOKAT|EYE"),
    ("lookat_null", _set(CAM + ("LOOKAT",), None), "LOOKAT"),
    ("up_zero", _set(CAM + ("UP",), [0, 0, 0]), "UP"),
    ("up_parallel", _set(CAM + ("UP",), [0, 0, 1]), "UP"),
    ("file_number", _set(CAM + ("FILE",), 5), "FILE"),
    ("camera_list", _set(CAM, [1, 2]), "Camera"),
    ("camera_missing", _set(CAM, DELETE), "Camera"),
    ("lens_negative", _set(CAM + ("LENSRADIUS",), -1), "lens radius"),
    ("focal_text", _set(CAM + ("FOCALDISTANCE",), "far"), "focus distance"),
    ("rgb_text", _set(MAT + ("RGB",), "red"), "RGB"),
    ("rgb_two", _set(MAT + ("RGB",), [1, 0]), "RGB"),
    ("rgb_negative", _set(MAT + ("RGB",), [-1, 0, 0]), "RGB|colours"),
    ("rgb_nan", _set(MAT + ("RGB",), [float("nan"), 0, 0]), "RGB"),
    ("rgb_number_string", _set(MAT + ("RGB",), "123"), "RGB"),
    ("ior_zero", _set(("Materials", "glass", "IOR"), 0), "IOR"),
    ("ior_negative", _set(("Materials", "glass", "IOR"), -1.5), "IOR"),
    ("ior_text", _set(("Materials", "glass", "IOR"), "1.5"), "IOR"),
    ("emittance_negative", _set(("Materials", "light", "EMITTANCE"), -5), "EMITTANCE|emission"),
    ("emittance_text", _set(("Materials", "light", "EMITTANCE"), "bright"), "EMITTANCE"),
    ("onesided_string", _set(MAT + ("ONESIDED",), "false"), "ONESIDED"),
    ("onesided_number", _set(MAT + ("ONESIDED",), 1), "ONESIDED"),
    ("multiscatter_string", _set(MAT + ("MULTISCATTER",), "no"), "MULTISCATTER"),
    ("roughness_text", _set(MAT + ("ROUGHNESS",), "smooth"), "ROUGHNESS"),
    ("metallic_list", _set(MAT + ("METALLIC",), [1]), "METALLIC"),
    ("texture_number", _set(MAT + ("TEXTURE",), 7), "TEXTURE"),
    ("texture_empty_name", _set(MAT + ("TEXTURE",), ""), "TEXTURE"),
    ("texture_wrap_bogus", _set(MAT + ("TEXTURE_WRAP",), "spiral"), "TEXTURE_WRAP"),
    ("normal_strength_text", _set(MAT + ("NORMAL_STRENGTH",), "x"), "NORMAL_STRENGTH"),
    ("material_string", _set(MAT, "white"), "white"),
    ("materials_list", _set(("Materials",), [1, 2]), "Materials"),
    ("program_garbage", _set(MAT + ("PROGRAM",), "rm -rf"), "PROGRAM"),
    ("program_bad_op", _set(MAT + ("PROGRAM",), [{"op": "explode", "inputs": [], "outputs": []}]), "explode|PROGRAM"),
    ("object_unknown_material", _set(OBJ + ("MATERIAL",), "chrome"), "chrome"),
    ("object_material_number", _set(OBJ + ("MATERIAL",), 3), "MATERIAL"),
    ("object_type_number", _set(OBJ + ("TYPE",), 5), "TYPE"),
    ("trans_string_digits", _set(OBJ + ("TRANS",), "123"), "TRANS"),
    ("trans_two", _set(OBJ + ("TRANS",), [1, 2]), "TRANS"),
    ("trans_nan", _set(OBJ + ("TRANS",), [float("nan"), 0, 0]), "TRANS"),
    ("trans_inf", _set(OBJ + ("TRANS",), [float("inf"), 0, 0]), "TRANS"),
    ("rotat_text", _set(OBJ + ("ROTAT",), "x"), "ROTAT"),
    ("scale_words", _set(OBJ + ("SCALE",), ["a", 1, 1]), "SCALE"),
    ("scale_nan", _set(OBJ + ("SCALE",), [1, float("nan"), 1]), "SCALE"),
    ("transform_text", _set(OBJ + ("TRANSFORM",), "abc"), "TRANSFORM"),
    ("transform_ragged", _set(OBJ + ("TRANSFORM",), [[1, 0, 0], [0, 1], [0, 0, 1, 0], [0, 0, 0, 1]]), "TRANSFORM"),
    ("visible_camera_string", _set(OBJ + ("VISIBLE_CAMERA",), "no"), "VISIBLE_CAMERA"),
    ("object_string", _set(OBJ, "cube"), "object|Objects"),
    ("objects_object", _set(("Objects",), {"a": 1}), "Objects"),
    ("mesh_missing", _set(("Objects", 2, "FILE"), "missing.obj"), "missing.obj"),
    ("mesh_not_obj", _set(("Objects", 2, "FILE"), "notes.txt"), "notes.txt"),
    ("mesh_bad_index", _set(("Objects", 2, "FILE"), "bad_index.obj"), "bad_index.obj"),
    ("mesh_nan_vertex", _set(("Objects", 2, "FILE"), "nan_vertex.obj"), "nan_vertex.obj"),
    ("mesh_file_number", _set(("Objects", 2, "FILE"), 12), "FILE"),
    ("mesh_without_file", _set(("Objects", 2, "FILE"), DELETE), "FILE|mesh"),
    ("envmap_missing", _set(ENV + ("TEXTURE",), "gone.exr"), "gone.exr"),
    ("envmap_not_an_image", _set(ENV + ("TEXTURE",), "notes.txt"), "notes.txt"),
    ("envmap_strength_negative", _set(ENV + ("STRENGTH",), -1), "STRENGTH|strength"),
    ("envmap_strength_text", _set(ENV + ("STRENGTH",), "x"), "STRENGTH"),
    ("envmap_list", _set(ENV, [1]), "environment map"),
    ("light_type_bogus", _set(("Lights",), [{"TYPE": "laser", "POWER": 10}]), "laser|TYPE"),
    ("light_power_text", _set(("Lights",), [{"TYPE": "point", "POWER": "abc"}]), "POWER"),
    ("light_power_negative", _set(("Lights",), [{"TYPE": "point", "POWER": -10}]), "POWER"),
    ("light_color_nan", _set(("Lights",), [{"TYPE": "point", "COLOR": [float("nan"), 1, 1]}]), "COLOR"),
    ("light_soft_falloff_string", _set(("Lights",), [{"TYPE": "point", "SOFT_FALLOFF": "false"}]), "SOFT_FALLOFF"),
    ("light_visible_string", _set(("Lights",), [{"TYPE": "point", "VISIBLE_CAMERA": "false"}]), "VISIBLE_CAMERA"),
    ("light_radius_negative", _set(("Lights",), [{"TYPE": "point", "RADIUS": -1}]), "RADIUS"),
    ("light_not_object", _set(("Lights",), ["point"]), "light|Lights"),
    ("cudapt_number", _set(("cudapt",), 5), "cudapt"),
    ("settings_list", _set(("cudapt",), {"settings": [1]}), "settings"),
    ("setting_unknown_value", _set(("cudapt",), {"settings": {"sampler": "bogus"}}), "sampler"),
    ("setting_negative_samples", _set(("cudapt",), {"settings": {"samples": -1}}), "samples"),
    ("setting_huge_samples", _set(("cudapt",), {"settings": {"samples": 2 ** 40}}), "samples"),
    ("setting_threads_text", _set(("cudapt",), {"settings": {"threads": "many"}}), "threads"),
    ("setting_bool_string", _set(("cudapt",), {"settings": {"russian_roulette": "yes"}}), "russian_roulette"),
    ("setting_threshold_range", _set(("cudapt",), {"settings": {"adaptive_threshold": 2}}), "adaptive_threshold"),
    ("setting_time_limit_nan", _set(("cudapt",), {"settings": {"time_limit": float("nan")}}), "time_limit"),
    ("camera_string_in_cudapt", _set(("cudapt",), {"version": 1, "camera": "front"}), "camera"),
    ("world_string", _set(("cudapt",), {"version": 1, "world": {"color": "blue"}}), "world"),
    ("top_level_list", "[1, 2, 3]", "object|scene"),
    ("top_level_number", "42", "object|scene"),
    ("empty_file", "", "JSON|empty"),
    ("truncated", json.dumps(BASE)[:200], "JSON"),
    ("nested_deep", "[" * 100000 + "]" * 100000, "nested too deep"),
    ("random_bytes", bytes(range(256)) * 8, "JSON"),
    ("integer_of_400_digits", json.dumps(BASE).replace('"FOVY": 45', '"FOVY": 1' + "0" * 400), "FOVY|finite"),
    ("utf16", json.dumps(BASE).encode("utf-16"), "JSON|UTF"),
]

# (id, command-line arguments after the scene, what the error must say): options that are wrong for
# any scene.
OPTION_CASES = [
    ("spp_zero", ["--spp", "0"], "samples"),
    ("spp_negative", ["--spp", "-3"], "spp|samples"),
    ("spp_past_uint", ["--spp", "4294967296"], "spp|samples"),
    ("spp_text", ["--spp", "many"], "spp"),
    ("resolution_zero", ["--resolution", "0x0"], "resolution"),
    ("resolution_past_uint", ["--resolution", "4294967297x1"], "resolution"),
    ("resolution_words", ["--resolution", "axb"], "resolution"),
    ("resolution_one_number", ["--resolution", "10"], "resolution"),
    ("depth_zero", ["--depth", "0"], "depth"),
    ("seed_text", ["--seed", "lucky"], "seed"),
    ("threads_negative", ["--threads", "-1"], "threads"),
    ("device_bogus", ["--device", "tpu"], "device"),
    ("device_index_text", ["--device", "cuda:x"], "device|cuda"),
    ("frames_on_json", ["--frames", "1-2"], "frames"),
    ("time_limit_negative", ["--time-limit", "-1"], "time.limit"),
    ("time_limit_nan", ["--time-limit", "nan"], "time.limit"),
    ("target_error_negative", ["--target-error", "-0.1"], "target.error"),
    ("threshold_past_one", ["--adaptive-threshold", "2"], "adaptive.threshold"),
    ("exposure_inf", ["--exposure", "inf"], "exposure"),
    ("bool_word", ["--russian-roulette", "maybe"], "russian.roulette"),
    ("sampler_bogus", ["--sampler", "quantum"], "sampler"),
    ("unknown_option", ["--bogus-option", "1"], "bogus"),
]


def _hashes(folder):
    return {name: hashlib.sha256(open(os.path.join(folder, name), "rb").read()).hexdigest()
            for name in sorted(os.listdir(folder))}


@pytest.fixture
def scene_folder(tmp_path):
    folder = tmp_path / "scene"
    folder.mkdir()
    shutil.copy(os.path.join(SCENES, "sky.exr"), folder / "sky.exr")
    shutil.copy(os.path.join(SCENES, "meshes", "icosphere.obj"), folder / "ball.obj")
    (folder / "notes.txt").write_text("not an image, not a mesh\n")
    (folder / "bad_index.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n")
    (folder / "nan_vertex.obj").write_text("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
    (folder / "scene.json").write_text(json.dumps(BASE))
    return folder


def _run_refused(capsys, folder, tmp_path, argv, must_name):
    """Runs the command line; checks exit 2, one error line naming what must be named, nothing written."""
    out = tmp_path / "out"
    out.mkdir()
    before = _hashes(folder)
    try:
        code = cli.main(argv[:2] + ["-o", str(out / "image.exr"), "--device", "cpu", "--quiet"] + argv[2:])
    except SystemExit as e:  # argparse refuses an option's value itself
        code = e.code
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if line.startswith("error:") or ": error:" in line]
    assert code == 2, err
    assert len(errors) == 1, err
    return errors[0], out, before


@pytest.mark.parametrize("case, change, must_say", SCENE_CASES, ids=[c[0] for c in SCENE_CASES])
def test_a_broken_scene_is_one_error_naming_the_file_and_writes_nothing(capsys, scene_folder, tmp_path, case,
                                                                          change, must_say):
    scene = scene_folder / "scene.json"
    if callable(change):
        scene.write_text(json.dumps(change(copy.deepcopy(BASE)), allow_nan=True))
    else:
        (scene.write_bytes if isinstance(change, bytes) else scene.write_text)(change)
    line, out, before = _run_refused(capsys, scene_folder, tmp_path, ["render", str(scene)], must_say)
    names_a_file = "." in must_say  # a file the scene refers to: named itself
    assert (must_say if names_a_file else "scene.json") in line, line
    assert re.search(must_say, line, re.IGNORECASE), line
    assert os.listdir(out) == [] and _hashes(scene_folder) == before, "something was written"


@pytest.mark.parametrize("case, args, must_say", OPTION_CASES, ids=[c[0] for c in OPTION_CASES])
def test_a_bad_option_is_one_error_naming_it_and_writes_nothing(capsys, scene_folder, tmp_path, case, args, must_say):
    line, out, before = _run_refused(capsys, scene_folder, tmp_path, ["render", str(scene_folder / "scene.json")] + args,
                                     must_say)
    assert re.search(must_say, line, re.IGNORECASE), line
    assert os.listdir(out) == [] and _hashes(scene_folder) == before, "something was written"


def test_output_onto_an_input_or_into_a_bad_place_is_refused(capsys, scene_folder, tmp_path):
    scene = str(scene_folder / "scene.json")
    read_only = tmp_path / "read_only"
    read_only.mkdir()
    read_only.chmod(stat.S_IRUSR | stat.S_IXUSR)
    (tmp_path / "folder.exr").mkdir()
    cases = [(str(scene_folder / "sky.exr"), "sky.exr"), (scene, "scene.json"), (str(tmp_path / "folder.exr"), "folder"),
             ("/proc/cudapt.exr", "cannot write|proc"), (str(read_only / "x.exr"), "cannot write")]
    if os.geteuid() == 0:
        cases.pop()  # root writes into a read-only folder anyway
    for output, must_say in cases:
        before = _hashes(scene_folder)
        code = cli.main(["render", scene, "-o", output, "--device", "cpu", "--quiet"])
        err = capsys.readouterr().err
        assert code == 2 and must_say.split("|")[0] in err or must_say.split("|")[-1] in err, (output, err)
        assert _hashes(scene_folder) == before


@pytest.mark.parametrize("key, value, must_say", [
    ("TEXTURE", "nowhere.png", "nowhere.png"), ("TEXTURE", "notes.txt", "notes.txt"),
    ("NORMAL_TEXTURE", "gone.exr", "gone.exr")])
def test_a_missing_or_unreadable_texture_warns_and_renders_without_it(capsys, scene_folder, tmp_path, key, value,
                                                                      must_say):
    """Something sensible can be rendered: one warning naming the file and the material, exit 0."""
    scene = copy.deepcopy(BASE)
    scene["Materials"]["white"][key] = value
    (scene_folder / "scene.json").write_text(json.dumps(scene))
    before = _hashes(scene_folder)
    out = tmp_path / "o.exr"
    code = cli.main(["render", str(scene_folder / "scene.json"), "-o", str(out), "--device", "cpu", "--quiet"])
    err = capsys.readouterr().err
    warnings = [line for line in err.splitlines() if line.startswith("warning:")]
    assert code == 0 and out.exists() and len(warnings) == 1, err
    assert must_say in warnings[0] and "material 'white'" in warnings[0]
    assert _hashes(scene_folder) == before


@pytest.mark.parametrize("content, args, must_say", [
    (b"just some text, not Blender's\n", [], "blend"),
    (b"BLENDER-v500RENDH" + bytes(40), [], "blend"),          # a truncated .blend
    (None, ["--frames", "99999999999999999999"], "--frames"),
    (None, ["--frames", "3-1"], "--frames"),
    (None, ["--frames", "a-b"], "--frames"),
], ids=["text_file", "truncated", "frame_past_blender", "frames_backwards", "frames_words"])
def test_a_bad_blend_file_or_frame_range_is_one_error(capsys, tmp_path, content, args, must_say):
    pytest.importorskip("bpy", reason="Blender's bpy module is not installed (pip install bpy==5.0.1)")
    folder = tmp_path / "in"
    folder.mkdir()
    scene = folder / "scene.blend"
    if content is None:
        import bpy
        bpy.ops.wm.read_factory_settings(use_empty=False)
        bpy.ops.wm.save_as_mainfile(filepath=str(scene))
    else:
        scene.write_bytes(content)
    before = _hashes(folder)
    out = tmp_path / "out"
    out.mkdir()
    code = cli.main(["render", str(scene), "-o", str(out / "f.exr"), "--device", "cpu", "--quiet"] + args)
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if line.startswith("error:")]
    assert code == 2 and len(errors) == 1 and must_say in errors[0], err
    assert os.listdir(out) == [] and _hashes(folder) == before
