"""Shader programs in the SceneDescription: a material's node tree as a flat list of node instructions
(core/include/cudapt/shader/program.h is the instruction set), kept by name so that the JSON scene
format stays readable and independent of the numbering, and encoded into the core's words by encode().

An instruction's inputs are registers (int), constants (a tuple of 1 to 4 floats), None (the input's
default: the shading normal for a normal) or a Table (a baked Color Ramp or RGB Curves); its outputs are
registers or None (not written). Instructions run in order; closure instructions take their weight first."""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np


@dataclass(frozen=True)
class Table:
    """Evenly spaced entries over [0, 1] (RGBA), looked up by the ramp and curves instructions."""
    values: tuple  # of (r, g, b, a)


@dataclass
class Instruction:
    op: str
    inputs: list
    outputs: list
    mode: str = ""          # Blender's name of the op's mode (math operation, blend type, ...)
    flags: tuple = ()       # names from shader_tables()["flags"]
    texture: int = -1       # image: index into SceneDescription.textures
    attribute: str = ""     # attribute: the mesh attribute's name ("" for Blender's default colour attribute)
    variant: str = ""       # noise: the fractal type (VARIANT_TABLES)


@dataclass
class ShaderProgram:
    instructions: list = field(default_factory=list)


@lru_cache(maxsize=1)
def tables() -> dict:
    from . import _core
    return _core.shader_tables()


MODE_TABLES = {"math": "math", "vector_math": "vector_math", "mix_color": "blend", "map_range": "map_range",
               "map_range_vector": "map_range",
               "clamp": "clamp", "separate_color": "color", "combine_color": "color", "gradient": "gradient",
               "mapping": "mapping", "normal_map": "normal_map", "tangent": "tangent", "environment": "projection",
               "image_projection": "image_projection",
               "noise": "noise_dimensions", "white_noise": "noise_dimensions", "bump_point": "bump_point",
               "bump": "bump", "vector_rotate": "vector_rotate", "voronoi": "noise_dimensions",
               "vector_transform": "vector_transform", "wave": "wave_profile",
               "magic": "magic_depth", "principled": "subsurface", "subsurface": "subsurface"}
OPTIONAL_MODES = {"principled", "subsurface"}  # no mode: the table's first (Blender's default)
VARIANT_TABLES = {"noise": "noise_type", "vector_rotate": "rotate_direction", "voronoi": "voronoi",
                  "vector_transform": "transform_spaces", "wave": "wave"}  # a second mode, in the parameter word's upper half


# The instructions that sample one of the scene's textures (program.h: samples_texture).
TEXTURE_OPS = ("image", "image_box", "environment")


def constant4(value) -> tuple:
    """A constant as the core keeps it: 4 floats, a single float repeated in x, y and z."""
    v = tuple(float(x) for x in value)
    if len(v) == 1:
        return (v[0], v[0], v[0], 0.0)  # a float is kept in every component, as registers hold it
    return (v + (0.0, 0.0, 0.0, 0.0))[:4]


def attribute_names(programs) -> list[str]:
    """The mesh attributes some program reads, sorted: a name's position is its id in the core."""
    return sorted({ins.attribute for p in programs if p is not None for ins in p.instructions if ins.op == "attribute"})


def encode(program: ShaderProgram, attribute_ids: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(code uint32, constants float32 (K, 4)) for _core.Scene.add_material's `program`; attribute_ids maps
    attribute names to ids (attribute_names' order). Raises ValueError naming the instruction for an
    unknown op, mode or flag, or a wrong operand count."""
    t = tables()
    ops, flag_bits = t["ops"], t["flags"]
    constant_bit, none = t["constant"], t["none"]
    code: list[int] = []
    constants: list[tuple] = []
    index: dict = {}

    def constant(value) -> int:
        key = constant4(value)
        if key not in index:
            index[key] = len(constants)
            constants.append(key)
        return constant_bit | index[key]

    for k, ins in enumerate(program.instructions):
        where = f"instruction {k} ({ins.op})"
        if ins.op not in ops:
            raise ValueError(f"{where}: unknown op")
        op, n_in, n_out = ops[ins.op]
        if len(ins.inputs) != n_in or len(ins.outputs) != n_out:
            raise ValueError(f"{where}: needs {n_in} inputs and {n_out} outputs, got {len(ins.inputs)} and "
                             f"{len(ins.outputs)}")
        mode = 0
        if ins.op in MODE_TABLES:
            modes = t[MODE_TABLES[ins.op]]
            if ins.mode == "" and ins.op in OPTIONAL_MODES:
                modes = {"": 0}
            if ins.mode not in modes:
                raise ValueError(f"{where}: unknown mode {ins.mode!r}")
            mode = modes[ins.mode]
        flags = 0
        for name in ins.flags:
            if name not in flag_bits:
                raise ValueError(f"{where}: unknown flag {name!r}")
            flags |= flag_bits[name]
        table = max(ins.texture, 0)
        if ins.op in VARIANT_TABLES:
            variants = t[VARIANT_TABLES[ins.op]]
            if ins.variant not in variants:
                raise ValueError(f"{where}: unknown variant {ins.variant!r}")
            table = variants[ins.variant]
        if ins.op == "attribute":
            ids = attribute_ids or {}
            if ins.attribute not in ids:
                raise ValueError(f"{where}: attribute {ins.attribute!r} has no id")
            table = ids[ins.attribute]
        words = []
        for value in ins.inputs:
            if value is None:
                words.append(none)
            elif isinstance(value, Table):
                table = len(value.values)
                words.append(constant_bit | len(constants))
                constants.extend(constant4(v) for v in value.values)  # contiguous, never shared
            elif isinstance(value, (int, np.integer)) and not isinstance(value, bool):
                words.append(int(value))
            else:
                words.append(constant(value))
        words += [none if r is None else int(r) for r in ins.outputs]
        if table >= 1 << 16:
            raise ValueError(f"{where}: texture or table index {table} too large")
        code += [op | (n_in << 16) | (n_out << 24), mode | (flags << 8) | (table << 16)] + words
    code_array = np.array(code, dtype=np.uint32)
    constant_array = np.array(constants, dtype=np.float32).reshape(-1, 4)
    return code_array, constant_array


def to_json(program: ShaderProgram) -> list:
    """The program as JSON data: one object per instruction."""
    out = []
    for ins in program.instructions:
        d = {"op": ins.op, "in": [_input_json(v) for v in ins.inputs], "out": list(ins.outputs)}
        if ins.mode:
            d["mode"] = ins.mode
        if ins.flags:
            d["flags"] = list(ins.flags)
        if ins.texture >= 0:
            d["texture"] = ins.texture
        if ins.op == "attribute":
            d["attribute"] = ins.attribute
        if ins.variant:
            d["variant"] = ins.variant
        out.append(d)
    return out


def _input_json(value):
    if isinstance(value, Table):
        return {"table": [list(v) for v in value.values]}
    if value is None or isinstance(value, int):
        return value
    return list(value)


def from_json(data, where: str) -> ShaderProgram:
    """The inverse of to_json; raises ValueError naming `where` and the instruction for malformed data."""
    if not isinstance(data, list):
        raise ValueError(f"{where}: PROGRAM must be a list of instructions")
    program = ShaderProgram()
    for k, d in enumerate(data):
        at = f"{where}: PROGRAM instruction {k}"
        if not isinstance(d, dict) or not isinstance(d.get("op"), str):
            raise ValueError(f"{at}: must be an object with an 'op' string")
        inputs, outputs = d.get("in", []), d.get("out", [])
        if not isinstance(inputs, list) or not isinstance(outputs, list):
            raise ValueError(f"{at}: 'in' and 'out' must be lists")
        if any(r is not None and (not isinstance(r, int) or isinstance(r, bool)) for r in outputs):
            raise ValueError(f"{at}: outputs must be register numbers or null")
        flags = d.get("flags", [])
        if not isinstance(flags, list) or not all(isinstance(f, str) for f in flags):
            raise ValueError(f"{at}: 'flags' must be a list of names")
        texture = d.get("texture", -1)
        if not isinstance(texture, int) or isinstance(texture, bool):
            raise ValueError(f"{at}: 'texture' must be an integer")
        mode, attribute, variant = d.get("mode", ""), d.get("attribute", ""), d.get("variant", "")
        if not all(isinstance(x, str) for x in (mode, attribute, variant)):
            raise ValueError(f"{at}: 'mode', 'attribute' and 'variant' must be strings")
        inputs = [_input_from_json(v, at) for v in inputs]
        if d["op"] == "principled" and len(inputs) == 7:  # written by 0.4.0: untinted, a Lambertian base
            inputs[6:6] = [(1.0, 1.0, 1.0), (0.0,)]
        if (d["op"], len(inputs)) in (("principled", 9), ("glossy", 4)):  # written before 0.4.6: isotropic
            inputs += [(0.0,), (0.0,), None]
        if d["op"] == "principled" and len(inputs) == 12:  # written before 0.4.7: no thin film
            inputs += [(0.0,), (1.33,)]
        if d["op"] == "principled" and len(inputs) == 14:  # written before 0.4.8: no subsurface scattering
            inputs += [(0.0,), (1.0, 0.2, 0.1), (0.05,), (1.4,), (0.0,)]
        if d["op"] == "light_path" and len(outputs) == 11:  # written by 0.4: no Is Shadow Ray, Transparent Depth
            outputs += [None, None]
        program.instructions.append(Instruction(d["op"], inputs, list(outputs), mode, tuple(flags), texture, attribute,
                                                variant))
    return program


def _input_from_json(value, at):
    if value is None:
        return None
    if isinstance(value, bool):
        raise ValueError(f"{at}: an input cannot be a boolean")
    if isinstance(value, int):
        return value
    if isinstance(value, dict) and isinstance(value.get("table"), list) and value["table"]:
        return Table(tuple(_floats(v, at, 4) for v in value["table"]))
    if isinstance(value, list):
        return _floats(value, at, None)
    raise ValueError(f"{at}: an input must be a register, a list of numbers, a table or null")


def _floats(value, at, length):
    if not isinstance(value, list) or not 1 <= len(value) <= 4 or (length and len(value) != length) or \
            not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
        raise ValueError(f"{at}: a constant must be a list of 1 to 4 numbers")
    return tuple(float(x) for x in value)
