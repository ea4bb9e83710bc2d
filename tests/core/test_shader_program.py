"""Shader programs without Blender: encoding and the core's validation of hostile programs, the
interpreter through its probe, folding, closure mixtures in the furnace, and the JSON round trip."""
import json
import math

import numpy as np
import pytest

from cudapt import SceneError, _core, native, scene_json
from cudapt.scene import Material
from cudapt.shader_build import CLOSURES, ProgramBuilder, constant, plain_material, take_constant_emission
from cudapt.shader_program import (MODE_TABLES, TEXTURE_OPS, VARIANT_TABLES, Instruction, ShaderProgram, Table, encode,
                                   from_json, tables, to_json)
from tests.conftest import furnace_scene, render
from tests.numerics.test_furnace import centre

WHITE = (1.0, 1.0, 1.0)
# Principled's subsurface inputs (weight, radius, scale, IOR, anisotropy) at Blender's defaults: none.
NO_SUBSURFACE_INPUTS = [(0.0,), (1.0, 0.2, 0.1), (0.05,), (1.4,), (0.0,)]
NO_SUBSURFACE = [constant(v[0] if len(v) == 1 else v, "float" if len(v) == 1 else "vector") for v in NO_SUBSURFACE_INPUTS]


def program(*instructions):
    return ShaderProgram(list(instructions))


def evaluate(p, **globals_):
    return _core.probes.eval_shader(encode(p), **globals_)


def test_every_instruction_of_the_core_has_a_name_and_counts():
    ops = tables()["ops"]
    assert {"math", "mix_color", "image", "principled", "emission", "attribute"} <= set(ops)
    assert len({code for code, _, _ in ops.values()}) == len(ops)


def test_encode_refuses_what_the_core_does_not_know():
    with pytest.raises(ValueError, match="unknown op"):
        encode(program(Instruction("toon", [], [])))
    with pytest.raises(ValueError, match="needs 3 inputs"):
        encode(program(Instruction("math", [(1.0,)], [0], "ADD")))
    with pytest.raises(ValueError, match="unknown mode"):
        encode(program(Instruction("math", [(1.0,), (2.0,), None], [0], "NOPE")))
    with pytest.raises(ValueError, match="unknown flag"):
        encode(program(Instruction("math", [(1.0,), (2.0,), None], [0], "ADD", ("sticky",))))


def _material_with(code, constants, textures=0):
    scene = _core.Scene()
    for k in range(textures):
        scene.add_texture(f"t{k}", np.ones((2, 2, 4), np.float32), "repeat")
    return scene.add_material("hostile", "diffuse", program=(np.asarray(code, np.uint32),
                                                             np.asarray(constants, np.float32).reshape(-1, 4)))


@pytest.mark.parametrize("edit, message", [
    (lambda c, k: (c[:3], k), "truncated"),
    (lambda c, k: ([c[0] | 0x7fff] + c[1:], k), "unknown op"),
    (lambda c, k: ([(c[0] & 0xffff) | (2 << 16) | (1 << 24)] + c[1:4] + c[5:], k), "inputs"),
    (lambda c, k: (c[:2] + [40] + c[3:], k), "register 40"),
    (lambda c, k: (c[:2] + [0x80000000 | 9] + c[3:], k), "constant 9"),
    (lambda c, k: (c[:5] + [33], k), "output 0 names register 33"),
    (lambda c, k: (c[:2] + [7] + c[3:], k), "reads register 7 before any instruction writes it"),
    (lambda c, k: (c[:1] + [200] + c[2:], k), "mode 200"),
    (lambda c, k: (c, [[np.nan, 0, 0, 0]] + k[1:]), "not finite"),
])
def test_the_core_refuses_malformed_programs_by_name(edit, message):
    code, constants = encode(program(Instruction("math", [(1.0,), (2.0,), None], [0], "ADD")))
    code, constants = edit(list(int(w) for w in code), constants.tolist())
    with pytest.raises(SceneError, match=f"material 'hostile'.*{message}"):
        _material_with(code, constants)


def test_images_and_tables_must_be_in_range():
    image = program(Instruction("image", [None], [0, None], texture=3))
    with pytest.raises(SceneError, match="texture 3 out of range"):
        _material_with(*encode(image), textures=1)
    code, constants = encode(program(Instruction("ramp", [(0.5,), Table(((0, 0, 0, 1), (1, 1, 1, 1)))], [0, 1])))
    code[1] = (code[1] & 0xffff) | (5 << 16)  # claims five entries: past the constants
    with pytest.raises(SceneError, match="table of 5 entries"):
        _material_with(code, constants)


def test_random_words_never_crash_the_core():
    """Fuzz: random programs are refused with a SceneError or render a finite image."""
    rng = np.random.default_rng(7)
    ops = list(tables()["ops"].values())
    rendered = 0
    for trial in range(300):
        code, (op, n_in, n_out) = [], ops[rng.integers(len(ops))]
        written = []  # registers earlier instructions wrote: what a valid program may read

        def operand():
            if written and rng.random() < 0.6:
                return int(rng.choice(written))
            if rng.random() < 0.05:  # any register, written or not
                return int(rng.integers(0, 32))
            return int(rng.choice([0x80000000 | int(rng.integers(0, 2)), 0xffffffff], p=[0.75, 0.25]))
        for _ in range(rng.integers(1, 4)):
            param = int(rng.choice([0, rng.integers(0, 6)])) | (int(rng.integers(0, 128)) << 8)  # texture 0
            if rng.random() < 0.05:
                param = int(rng.integers(0, 1 << 32))
            code += [op | (n_in << 16) | (n_out << 24), param]
            code += [operand() for _ in range(n_in)]
            outs = [int(rng.choice([rng.integers(0, 32), 0xffffffff])) for _ in range(n_out)]
            code += outs
            written += [o for o in outs if o != 0xffffffff]
        if rng.random() < 0.1:  # now and then a word out of every range
            code[rng.integers(len(code))] = int(rng.integers(0, 1 << 32))
        if rng.random() < 0.2:
            code = code[:rng.integers(len(code) + 1)]
        constants = rng.normal(0, 5, (2, 4)).astype(np.float32)
        desc = furnace_scene(Material("m"))
        desc.textures.append(__import__("cudapt.scene", fromlist=["Texture"]).Texture("t", np.ones((2, 2, 4), np.float32)))
        try:
            scene = native.build(desc)
            scene.set_material(0, **native.material_args(desc.materials[0]) | {
                "program": (np.array(code, np.uint32), constants)})
        except SceneError:
            continue
        image, _ = native.render(scene, native.settings_for(desc, width=4, height=4, samples=2, device="cpu"))
        assert np.all(np.isfinite(image))
        rendered += 1
    assert rendered > 60


def test_interpreter_registers_and_unwritten_outputs():
    p = program(Instruction("math", [(2.0,), (3.0,), None], [4], "MULTIPLY"),
                Instruction("vector_math", [4, (1.0, 2.0, 3.0), None, None], [None, 7], "DOT_PRODUCT"),
                Instruction("separate_xyz", [(0.1, 0.2, 0.3)], [1, None, 2]))
    r = evaluate(p)["registers"]
    assert r[4, 0] == 6.0 and r[7, 0] == pytest.approx(36.0)
    assert r[1, 0] == pytest.approx(0.1) and r[2, 0] == pytest.approx(0.3)
    assert np.all(r[0] == 0.0)  # nothing else is written


def test_closures_take_their_weights_and_clamp_their_inputs():
    p = program(Instruction("diffuse", [(0.25,), (2.0, -1.0, 0.5), None], []),
                Instruction("glossy", [(0.75,), (0.5, 0.5, 0.5), (3.0,), None, (0.0,), (0.0,), None], [],
                            flags=("multiscatter",)),
                Instruction("emission", [(0.5,), (1.0, 2.0, 3.0), (4.0,)], []),
                Instruction("transparent", [(0.0,), WHITE], []))  # no weight: no closure
    out = evaluate(p)
    assert [c["model"] for c in out["closures"]] == ["diffuse", "mirror"]
    assert out["closures"][0]["weight"] == pytest.approx((0.25,) * 3)
    assert out["closures"][0]["base_color"] == pytest.approx((2.0, 0.0, 0.5))  # negative colours clamp to 0
    assert out["closures"][1]["specular_color"] == pytest.approx((0.5, 0.5, 0.5))
    assert out["closures"][1]["roughness"] == 1.0 and out["closures"][1]["multiscatter"]
    assert out["emission"] == pytest.approx((2.0, 4.0, 6.0))


def test_nan_closure_inputs_take_their_range_s_low_end_and_render_finite():
    """A program's NaN (here inf - inf) in a closure's colour, roughness, IOR and weights reads as the
    input range's low end, as Cycles' saturate; a NaN roughness used to index the energy tables with
    INT_MIN and crash the render. A huge tangent gives a finite frame; a closure without one has none."""
    nan_program = program(Instruction("math", [(1e30,), (1e30,), None], [0], "MULTIPLY"),
                          Instruction("math", [0, 0, None], [1], "SUBTRACT"),
                          Instruction("combine_xyz", [1, 1, 1], [2]),
                          Instruction("coat", [(1.0,), (1.0,), 1, 1, 2, None], [3]),
                          Instruction("sheen", [(1.0,), 1, 1, 2, None], [4]),
                          Instruction("principled", [(1.0,), 2, 1, 1, 1, 1, 2, 1, None, (0.9,), 1, (1e30, 1e30, 1e30), 1, 1,
                                                     (1.0,), 2, 1, 1, 1], []),
                          Instruction("subsurface", [(1.0,), 2, 1, 2, 1, 1, 1, None], []),
                          Instruction("glass", [(1.0,), 2, 1, 1, None], []),
                          Instruction("emission", [(1.0,), 2, 1], []))
    closures = evaluate(nan_program)["closures"]
    assert {c["model"] for c in closures} == {"principled", "dielectric", "diffuse"}
    for c in closures:
        values = list(c.values()) + list(c["subsurface"].values())
        numbers = [x for value in values if not isinstance(value, (str, dict)) for x in np.atleast_1d(value)]
        assert np.all(np.isfinite(numbers)), c
        assert c["roughness"] == 0.0 and c["base_color"] == (0.0, 0.0, 0.0)
    principled = [c for c in closures if c["model"] == "principled" and c["aspect"] != 1.0]
    assert len(principled) == 1 and np.linalg.norm(principled[0]["tangent"]) > 0.0
    assert all(c["tangent"] == (0.0, 0.0, 0.0) for c in closures if c["aspect"] == 1.0)
    walkers = [c["subsurface"] for c in closures if c["subsurface"]["weight"] > 0.0]
    assert len(walkers) == 2  # Principled's and the Subsurface Scattering node's: no radius, so no walk
    for ss in walkers:
        assert ss["radius"] == (0.0, 0.0, 0.0)
        assert ss["entry_ior"] == pytest.approx(1.01) and ss["anisotropy"] == 0.0
    image, _ = render(furnace_scene(Material("nan", program=nan_program)), width=16, height=16, samples=16,
                      max_depth=8)
    assert np.all(np.isfinite(image))


def test_a_bent_normal_is_lifted_so_its_mirror_direction_leaves_the_surface():
    """A glossy normal that mirrors the viewer below the surface is tilted just enough (as Cycles does);
    a diffuse one is kept."""
    incoming = np.array([0.0, -0.95, 0.312])
    incoming /= np.linalg.norm(incoming)
    bent = (0.0, 0.8, 0.6)  # leans away from the viewer: the mirror direction goes into the surface
    out = evaluate(program(Instruction("glossy", [(1.0,), WHITE, (0.2,), bent, (0.0,), (0.0,), None], []),
                           Instruction("diffuse", [(1.0,), WHITE, bent], [])), incoming=incoming.tolist())
    glossy, diffuse = (np.array(c["normal"]) for c in out["closures"])
    reflected = 2 * glossy.dot(incoming) * glossy - incoming
    assert 0.0 < reflected[2] < 0.02 and np.linalg.norm(glossy) == pytest.approx(1.0, abs=1e-5)
    np.testing.assert_allclose(diffuse, bent, atol=1e-6)


def test_constant_nodes_fold_through_the_interpreter():
    b = ProgramBuilder()
    (v,) = b.emit("math", [constant(2.0, "float"), constant(0.5, "float"), None], ["float"], "POWER")
    assert v.constant and v.value[0] == pytest.approx(2 ** 0.5)
    coords = b.emit("tex_coord", [], ["vector"] * 7)
    (varying,) = b.emit("math", [coords[0], v, None], ["float"], "ADD")
    assert not varying.constant  # depends on the shading point: kept
    b.closure("diffuse", constant(1.0, "float"), [varying, None])
    p = b.finish()
    assert [ins.op for ins in p.instructions] == ["tex_coord", "math", "diffuse"]
    assert p.instructions[0].outputs == [p.instructions[1].inputs[0]] + [None] * 6  # unused outputs dropped


def test_registers_are_reused_once_their_value_is_read():
    b = ProgramBuilder()
    value = b.emit("tex_coord", [], ["vector"] * 7)[0]
    for _ in range(100):  # a chain far longer than the registers
        value = b.emit("vector_math", [value, constant(0.5, "vector"), None, None], ["vector", "float"], "ADD")[0]
    b.closure("diffuse", constant(1.0, "float"), [value, None])
    p = b.finish()
    used = {r for ins in p.instructions for r in ins.outputs if r is not None}
    assert len(p.instructions) == 102 and len(used) <= 2


@pytest.mark.parametrize("film", [0.0, 300.0])
def test_a_constant_tree_is_a_plain_material_and_constant_emission_is_a_light(film):
    """A constant closure tree becomes the core's plain material, unless it has what only programs carry
    (here a thin film)."""
    b = ProgramBuilder()
    (color,) = b.emit("mix_color", [constant(0.5, "float"), constant((1, 0, 0), "color"),
                                    constant((0, 0, 1), "color")], ["color"], "MIX")
    b.closure("principled", constant(1.0, "float"), [color, constant(0.0, "float"), constant(0.3, "float"),
                                                      constant(1.45, "float"), constant(0.0, "float"),
                                                      constant((0.9, 0.8, 0.7), "color"), constant(0.0, "float"), None,
                                                      constant(0.0, "float"), constant(0.0, "float"), None,
                                                      constant(film, "float"), constant(1.33, "float"),
                                                      *NO_SUBSURFACE],
              ("multiscatter",))
    b.closure("emission", constant(1.0, "float"), [constant((1, 1, 1), "color"), constant(2.0, "float")])
    p = b.finish()
    m = Material("m")
    assert take_constant_emission(p) == (2.0, 2.0, 2.0)
    if film:
        assert not plain_material(p, m)
        return
    assert plain_material(p, m) and m.kind == "principled"
    assert m.base_color == pytest.approx((0.5, 0.0, 0.5)) and m.roughness == pytest.approx(0.3)
    assert m.specular_color == pytest.approx((0.9, 0.8, 0.7))  # Specular Tint


def _mix(weights_and_ops):
    return program(*[Instruction(op, [(w,)] + list(args), [], flags=flags) for w, op, args, flags in weights_and_ops])


def test_mixed_closures_render_as_their_weighted_sum():
    """0.3 red diffuse + 0.7 blue diffuse is a diffuse of the mixed colour (same mean in the furnace)."""
    mixed = Material("mixed", program=_mix([(0.3, "diffuse", [(1, 0, 0), None], ()),
                                            (0.7, "diffuse", [(0, 0, 1), None], ())]))
    image, stats = render(furnace_scene(mixed), width=24, height=24, samples=256, max_depth=8, russian_roulette=False)
    np.testing.assert_allclose(centre(image).mean(axis=(0, 1)), (0.3, 0.0, 0.7), atol=0.01)
    assert stats["dropped_samples"] == 0


@pytest.mark.parametrize("op, anisotropy, aspect", [("principled", 0.8, math.sqrt(1 - 0.9 * 0.8)),
                                                     ("principled", -0.5, 1.0), ("glossy", -0.5, 0.5),
                                                     ("glossy", 0.5, 2.0), ("glossy", 1.0, 100.0)])
def test_anisotropy_maps_as_cycles_and_turns_the_tangent(op, anisotropy, aspect):
    """Principled's Anisotropic: alpha / aspect along the tangent, aspect = sqrt(1 - 0.9 a) (negative
    clamped to isotropic); the Glossy BSDF's: 1 + a for a < 0, 1 / (1 - a) above (a to 0.99); the
    Rotation turns the tangent about the normal by a fraction of a turn."""
    rest = {"principled": [WHITE, (1.0,), (0.4,), (1.5,), (0.0,), WHITE, (0.0,), None],
            "glossy": [WHITE, (0.4,), None]}[op]
    film = [(0.0,), (1.33,)] + NO_SUBSURFACE_INPUTS if op == "principled" else []
    ins = Instruction(op, [(1.0,)] + rest + [(anisotropy,), (0.25,), (1.0, 0.0, 0.0)] + film, [])
    (closure,) = evaluate(program(ins))["closures"]
    assert closure["aspect"] == pytest.approx(aspect, rel=1e-5)
    expected = (0.0, 0.0, 0.0) if aspect == 1.0 else (0.0, 1.0, 0.0)  # isotropic: no tangent kept
    np.testing.assert_allclose(closure["tangent"], expected, atol=1e-6)


def test_programs_written_before_anisotropy_read_as_isotropic():
    """Scene files from 0.4.1-0.4.5 hold Principled closures of 9 inputs and Glossy ones of 4; they read as
    the same closures with anisotropy 0, rotation 0 and no tangent (and encode, as they rendered); and
    0.4.6's Principled of 12 inputs reads without a thin film, 0.4.7's of 14 without subsurface scattering."""
    old = [{"op": "glossy", "in": [[0.5], [1, 1, 1], [0.3], None], "out": []},
           {"op": "principled", "in": [[0.5], [0.8, 0.2, 0.1], [0.0], [0.4], [1.45], [0.0], [1, 1, 1], [0.0], None],
            "out": []},
           {"op": "principled", "in": [[0.5], [0.8, 0.2, 0.1], [0.0], [0.4], [1.45], [0.0], [1, 1, 1], [0.0], None,
                                       [0.3], [0.0], None], "out": []}]
    old.append({"op": "principled", "in": old[2]["in"] + [[0.0], [1.33]], "out": []})  # 0.4.7's: no subsurface
    p = from_json(old, "m")
    assert p.instructions[0].inputs[-3:] == [(0.0,), (0.0,), None]
    assert p.instructions[1].inputs[-10:] == [(0.0,), (0.0,), None, (0.0,), (1.33,)] + NO_SUBSURFACE_INPUTS
    assert p.instructions[2].inputs[-10:] == [(0.3,), (0.0,), None, (0.0,), (1.33,)] + NO_SUBSURFACE_INPUTS
    assert p.instructions[3].inputs == p.instructions[2].inputs
    closures = evaluate(p)["closures"]
    assert [c["aspect"] for c in closures[:2]] == [1.0, 1.0] and closures[2]["thin_film"] == (0.0, pytest.approx(1.33))
    assert all(c["subsurface"]["weight"] == 0.0 for c in closures)


def test_white_closure_mixtures_conserve_energy_in_the_furnace():
    """Diffuse, rough glossy and rough glass mixed: one-sample MIS over closures keeps the white furnace
    at 1 (a wrong mixture pdf would not)."""
    white = Material("white", program=_mix([(0.4, "diffuse", [WHITE, None], ()),
                                            (0.35, "glossy", [WHITE, (0.4,), None, (0.0,), (0.0,), None], ("multiscatter",)),
                                            (0.25, "glass", [WHITE, (0.3,), (1.5,), None], ("multiscatter",))]))
    image, _ = render(furnace_scene(white), width=24, height=24, samples=512, max_depth=64, russian_roulette=False)
    assert centre(image).mean() == pytest.approx(1.0, abs=0.03)


def test_a_fully_transparent_object_is_not_seen():
    clear = Material("clear", program=_mix([(1.0, "transparent", [WHITE], ())]))
    image, _ = render(furnace_scene(clear, radiance=0.7), width=16, height=16, samples=4, max_depth=8)
    np.testing.assert_allclose(image[..., :3], 0.7, rtol=1e-6)


def sky_program(texture):
    """A world: a gradient of the direction's height times an environment image."""
    return program(Instruction("tex_coord", [], [0] + [None] * 6),
                   Instruction("separate_xyz", [0], [None, None, 1]),
                   Instruction("environment", [0], [2], "EQUIRECTANGULAR", texture=texture),
                   Instruction("mix_color", [(0.5,), 2, (0.2, 0.4, 1.0)], [3], "MULTIPLY"),
                   Instruction("emission", [(1.0,), 3, 1], []))


def test_programs_round_trip_through_json(tmp_path):
    from cudapt.scene import Texture
    desc = scene_json.load("scenes/nodes.json")
    assert sum(m.program is not None for m in desc.materials) >= 4
    desc.textures.append(Texture("sky", np.random.default_rng(2).uniform(0, 2, (8, 16, 4)).astype(np.float32)))
    desc.world.program, desc.world.bake_size = sky_program(len(desc.textures) - 1), (64, 32)
    scene_json.write(desc, str(tmp_path / "again.json"))
    again = scene_json.load(str(tmp_path / "again.json"))
    for a, b in zip(desc.materials, again.materials):
        assert (a.program is None) == (b.program is None)
        if a.program is not None:  # the same program, its image indices renumbered by the reader
            assert [(i.op, i.inputs, i.outputs, i.mode) for i in a.program.instructions] == \
                [(i.op, i.inputs, i.outputs, i.mode) for i in b.program.instructions]
    for a, b in zip(desc.meshes, again.meshes):
        np.testing.assert_array_equal(a.texspace, b.texspace)
    assert [i.op for i in again.world.program.instructions] == [i.op for i in desc.world.program.instructions]
    assert again.world.bake_size == (64, 32)
    settings = dict(width=24, height=16, samples=2, device="cpu")
    first = native.render(native.build(desc), native.settings_for(desc, **settings))[0]
    second = native.render(native.build(again), native.settings_for(again, **settings))[0]
    np.testing.assert_array_equal(first, second)


def test_json_programs_are_checked_by_name(tmp_path):
    data = json.load(open("scenes/nodes.json"))
    name = next(k for k, v in data["Materials"].items() if "PROGRAM" in v)
    folder = tmp_path
    for key, value, message in [("PROGRAM", 5, "must be a list"), ("PROGRAM", [{"op": 3}], "'op' string"),
                                ("PROGRAM", [{"op": "math", "in": [True], "out": [0]}], "boolean"),
                                ("PROGRAM", [{"op": "math", "mode": "ADD", "in": [[1], [2], None], "out": [0]},
                                             {"op": "image", "in": [None], "out": [0, None], "texture": 4}],
                                 "texture 4 is not in PROGRAM_TEXTURES")]:
        bad = json.loads(json.dumps(data))
        bad["Materials"][name][key] = value
        bad["Materials"][name]["PROGRAM_TEXTURES"] = []
        bad["Materials"][name]["PROGRAM_WRAPS"] = []
        path = folder / "bad.json"
        path.write_text(json.dumps(bad))
        for asset in ("nodes_assets",):
            target = folder / asset
            if not target.exists():
                target.symlink_to(__import__("os").path.abspath(f"scenes/{asset}"))
        with pytest.raises(SceneError, match=message):
            scene_json.load(str(path))


def test_from_json_inverts_to_json():
    p = program(Instruction("ramp", [3, Table(((0, 0, 0, 1), (1, 0.5, 0.25, 1)))], [1, None], flags=("interpolate",)),
                Instruction("attribute", [], [2, None, None], attribute="Col"),
                Instruction("image", [None], [0, 5], texture=2, flags=("closest",)))
    assert from_json(json.loads(json.dumps(to_json(p))), "m") == p


def random_program(rng, texture=0, bounded=False) -> ShaderProgram:
    """A valid program that uses every instruction once, in random order, its inputs drawn from earlier
    results and random constants, ending in every closure with weights from those results: for the
    fuzz tests here (values up to overflow) and, bounded, the CPU-vs-CUDA agreement test (tests/gpu):
    there each result is squashed to v / (1 + |v|) and White Noise hashes whole numbers, so that the
    chain cannot amplify the last-bit differences of the backends' arithmetic (FMA, sinf) into
    different pictures."""
    t = tables()
    closures = ["principled", "diffuse", "oren_nayar", "glossy", "glass", "transparent", "translucent", "subsurface",
                "emission"]
    b = ProgramBuilder()
    values = list(b.emit("tex_coord", [], ["vector"] * 7)) + list(b.emit("geometry", [], ["vector"] * 5 + ["float"]))
    flag_names = list(t["flags"])
    ops = [op for op in t["ops"] if op not in closures + ["tex_coord", "geometry"]]
    total = None
    for op in rng.permutation(ops):
        _, n_in, n_out = t["ops"][op]
        inputs = []
        for k in range(n_in):
            if (op, k) in (("ramp", 1), ("curves", 3)):
                inputs.append(Table(tuple(tuple(rng.uniform(0, 1, 4)) for _ in range(int(rng.integers(2, 9))))))
            elif k == 0 or rng.random() < 0.7:  # the first from the shading point: nothing folds away
                recent = values[-12:]  # (recent results only: the live values fit the registers)
                inputs.append(recent[rng.integers(len(recent))])
            else:
                inputs.append(constant(tuple(rng.uniform(-2, 2, 3)), "vector"))
        mode = str(rng.choice(list(t[MODE_TABLES[op]]))) if op in MODE_TABLES else ""
        if op == "voronoi":
            mode = str(rng.choice(["1D", "2D", "3D"]))  # the dimensions it models
        variant = str(rng.choice(list(t[VARIANT_TABLES[op]]))) if op in VARIANT_TABLES else ""
        flags = tuple(str(f) for f in rng.choice(flag_names, size=int(rng.integers(0, 3)), replace=False))
        if bounded and op == "white_noise":
            inputs[0] = b.emit("vector_math", [inputs[0], None, None, None], ["vector", "float"], "FLOOR")[0]
        outs = b.emit(op, inputs, ["vector"] * n_out, mode, flags, texture=texture if op in TEXTURE_OPS else -1,
                      attribute="Col" if op == "attribute" else "", variant=variant)
        if not outs:  # bump_point moves the point the next instructions read
            continue
        if bounded:
            outs = [_squashed(b, out) for out in outs]
        # Every result reaches the closures through a running sum, so no instruction is dead.
        total = outs[0] if total is None else b.emit("vector_math", [total, outs[0], None, None],
                                                     ["vector", "float"], "ADD")[0]
        values += outs + [total]
    if bounded:  # colours in [0, 1) and weights summing below 1: paths cannot grow without bound either
        total = b.emit("vector_math", [_squashed(b, total), None, None, None], ["vector", "float"], "ABSOLUTE")[0]
    most = constant(0.12 if bounded else 0.4, "float")
    for op in closures:
        _, n_in, _ = t["ops"][op]
        (weight,) = b.emit("math", [total, constant(0.3, "float"), None], ["float"], "MULTIPLY")
        (weight,) = b.emit("clamp", [weight, constant(0.0, "float"), most], ["float"], "MINMAX")
        b.closure(op, weight, [total] + [values[-1 - int(rng.integers(12))] for _ in range(n_in - 2)],
                  ("multiscatter",))
    return b.finish()


def _squashed(b, v):
    """v / (1 + |v|): smooth, bounded, and never steeper than 1."""
    (magnitude,) = b.emit("vector_math", [v, None, None, None], ["vector", "float"], "ABSOLUTE")[:1]
    (denominator,) = b.emit("vector_math", [magnitude, constant((1.0, 1.0, 1.0), "vector"), None, None],
                            ["vector", "float"], "ADD")[:1]
    return b.emit("vector_math", [v, denominator, None, None], ["vector", "float"], "DIVIDE")[0]


def single_instruction_program(op, mode="", variant="", rng=None) -> ShaderProgram:
    """One instruction over a point of moderate size (the object position times 3) and constants in
    [0.2, 1.5], the sum of all its outputs shown as emission: for comparing each instruction alone on
    both backends (bench/instruction_agreement.py, tests/gpu), where a chain of them would amplify a
    last-bit difference."""
    rng = rng or np.random.default_rng(0)
    b = ProgramBuilder()
    coords = b.emit("tex_coord", [], ["vector"] * 7)
    (point,) = b.emit("vector_math", [coords[3], constant((3.0, 3.0, 3.0), "vector"), None, None],
                      ["vector", "float"], "MULTIPLY")[:1]
    _, n_in, n_out = tables()["ops"][op]
    inputs = []
    for k in range(n_in):
        if (op, k) in (("ramp", 1), ("curves", 3)):
            inputs.append(Table(tuple(tuple(rng.uniform(0, 1, 4)) for _ in range(4))))
        else:
            inputs.append(point if k == 0 else constant(tuple(rng.uniform(0.2, 1.5, 3)), "vector"))
    if op == "white_noise":  # it hashes the float's bits: given whole numbers, which both backends compute exactly
        inputs[0] = b.emit("vector_math", [point, None, None, None], ["vector", "float"], "FLOOR")[0]
    outs = b.emit(op, inputs, ["vector"] * n_out, mode, texture=0 if op in TEXTURE_OPS else -1,
                  attribute="Col" if op == "attribute" else "", variant=variant)
    if not outs:  # bump_point moves the point: what it does shows in the normal there
        outs = b.emit("geometry", [], ["vector"] * 5 + ["float"])[1:2]
    total = outs[0]
    for out in outs[1:]:
        total = b.emit("vector_math", [total, out, None, None], ["vector", "float"], "ADD")[0]
    (color,) = b.emit("vector_math", [total, None, None, None], ["vector", "float"], "ABSOLUTE")[:1]
    b.closure("emission", constant(1.0, "float"), [color, constant(1.0, "float")])
    return b.finish()


def instruction_variants():
    """Every (op, mode, variant) of the non-closure instructions, for single_instruction_program."""
    t = tables()
    for op in t["ops"]:
        if op in CLOSURES:
            continue
        modes = list(t[MODE_TABLES[op]]) if op in MODE_TABLES else [""]
        if op == "voronoi":
            modes = ["1D", "2D", "3D"]  # the dimensions it models
        variants = list(t[VARIANT_TABLES[op]]) if op in VARIANT_TABLES else [""]
        for mode in modes:
            for variant in variants:
                yield op, mode, variant


def program_scene(programs, seed=0):
    """Three spheres and a mesh sheet (with UVs and a colour attribute), one program each (a callable
    taking the scene's random generator), under a lamp and the world."""
    from cudapt import transforms
    from cudapt.scene import Instance, Light, Mesh, SceneDescription, Texture, World
    from tests.conftest import camera_looking_at
    rng = np.random.default_rng(seed)
    desc = SceneDescription(textures=[Texture("noise", rng.uniform(0, 1, (8, 8, 4)).astype(np.float32))])
    grid = np.array([[x, y, 0.0] for y in range(4) for x in range(4)], np.float32) * 0.5 - 0.75
    faces = np.array([[i, i + 1, i + 4] for i in range(11) if i % 4 != 3], np.int32)
    corners = rng.uniform(0, 1, (len(faces), 3, 4)).astype(np.float32)
    desc.meshes = [Mesh("sheet", grid, faces, uvs=rng.uniform(0, 1, (len(faces), 3, 2)).astype(np.float32),
                        attributes={"Col": corners})]
    for k in range(4):
        desc.materials.append(Material(f"program{k}", program=programs(rng)))
    for k in range(3):
        desc.instances.append(Instance(f"ball{k}", "sphere", transforms.translate((k - 1.0, 0.0, 0.5)), [k]))
    desc.instances.append(Instance("sheet", 0, transforms.translate((0.0, 0.6, 0.1)), [3]))
    desc.lights = [Light("lamp", "point", transforms.translate((1.0, -2.0, 3.0)), power=200.0, radius=0.2)]
    desc.world = World(color=(0.3, 0.35, 0.4))
    desc.camera = camera_looking_at((0.0, -3.5, 2.0), (0.0, 0.0, 0.3), half_fov_deg=25)
    return desc


def random_program_scene(seed, bounded=False):
    """Each object with its own random program."""
    return program_scene(lambda rng: random_program(rng, bounded=bounded), seed)


def single_instruction_scene(op, mode="", variant=""):
    """Every object with the one-instruction program of (op, mode, variant)."""
    return program_scene(lambda rng: single_instruction_program(op, mode, variant, rng))


def test_every_instruction_alone_renders_finite_and_unfolded():
    """The single-instruction programs that the GPU agreement test compares: each (op, mode, variant)
    keeps its instruction (nothing folds it away) and renders finite over the objects."""
    seen = set()
    for op, mode, variant in instruction_variants():
        desc = single_instruction_scene(op, mode, variant)
        image, _ = render(desc, width=32, height=32, samples=1, max_depth=1, film_transparent=True)
        assert np.all(np.isfinite(image)) and (image[..., 3] == 1.0).sum() > 64, (op, mode, variant)
        assert op in {ins.op for ins in desc.materials[0].program.instructions}, (op, mode, variant)  # not folded
        seen.add(op)
    assert seen == set(tables()["ops"]) - CLOSURES


@pytest.mark.parametrize("bounded", [False, True], ids=["unbounded", "bounded"])
@pytest.mark.parametrize("seed", range(3))
def test_random_programs_render_finite_and_deterministic(seed, bounded):
    """Both kinds the GPU compares (bounded there); the bounded seed 2 once crashed the CPU render."""
    desc = random_program_scene(seed, bounded)
    ops = {ins.op for m in desc.materials for ins in m.program.instructions}
    assert set(tables()["ops"]) - ops <= {"emission"}  # every instruction is used (constant emission folds)
    settings = dict(width=32, height=24, samples=8, seed=seed, device="cpu")
    first, stats = native.render(native.build(desc), native.settings_for(desc, threads=1, **settings))
    second, _ = native.render(native.build(desc), native.settings_for(desc, threads=2, **settings))
    assert np.all(np.isfinite(first)) and first[..., :3].min() >= 0.0 and first[..., :3].mean() > 0.0
    np.testing.assert_array_equal(first, second)


def test_a_world_program_is_baked_into_the_map_it_describes():
    """The baked world is the program's emission per direction: a uniform program bakes to its constant
    (and lights a furnace ball like World(color)), a height gradient to its rows."""
    ball = Material("grey", base_color=(0.5, 0.5, 0.5))
    desc = furnace_scene(ball)
    desc.world.program = program(Instruction("emission", [(1.0,), (0.6, 0.6, 0.6), (1.0,)], []))
    desc.world.bake_size = (16, 8)
    image, _ = render(desc, width=16, height=16, samples=256, max_depth=8)
    reference, _ = render(furnace_scene(ball, radiance=0.6), width=16, height=16, samples=256, max_depth=8)
    np.testing.assert_allclose(image[0, 0], reference[0, 0], rtol=1e-6)  # the world seen directly
    assert centre(image).mean() == pytest.approx(centre(reference).mean(), rel=0.02)  # sampled as a map
    scene = _core.Scene()
    up = program(Instruction("tex_coord", [], [0] + [None] * 6), Instruction("separate_xyz", [0], [None, None, 1]),
                 Instruction("math", [1, (0.5,), (0.5,)], [2], "MULTIPLY_ADD"),
                 Instruction("emission", [(1.0,), 2, (1.0,)], []))
    scene.set_world_program(encode(up), 8, 4)
    with pytest.raises(SceneError, match="world: bake size"):
        scene.set_world_program(encode(up), 0, 4)
