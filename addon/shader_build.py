"""Building a shader program (shader_program.py) the way a compiler would: instructions over unlimited
virtual registers, constant nodes folded as they are emitted (by the core's own interpreter, through
_core.probes.eval_shader, so there is one implementation of every node), unused instructions dropped,
registers allocated, and a program of constants alone turned back into a plain material.

bpy-free: the Blender side (blender/export/shader_nodes.py) walks the node tree and calls emit()."""
from __future__ import annotations

from dataclasses import dataclass, replace

from .scene import Material
from .shader_program import Instruction, ShaderProgram, constant4, encode, tables

CLOSURES = {"principled", "coat", "sheen", "diffuse", "oren_nayar", "glossy", "glass", "transparent", "translucent",
            "subsurface", "emission"}
ROOTS = CLOSURES | {"bump_point"}  # kept whatever reads them: they act on what follows
# Instructions whose result depends on the shading point: never folded.
VARYING = {"image", "image_box", "environment", "tex_coord", "geometry", "tangent", "fresnel", "layer_weight",
           "normal_map", "light_path", "attribute", "bump", "bump_point", "vector_transform", "object_info"} | CLOSURES


class ProgramTooLarge(Exception):
    """More live values than the core's registers hold."""


@dataclass(frozen=True)
class Value:
    """A constant (value: 4 floats) or a virtual register (reg); kind: float | color | vector."""
    kind: str
    value: tuple | None = None
    reg: int | None = None

    @property
    def constant(self) -> bool:
        return self.value is not None


def constant(value, kind: str) -> Value:
    return Value(kind, constant4(value if hasattr(value, "__len__") else (value,)))


def _operand(v):
    if isinstance(v, Value):
        return v.value if v.constant else ("vreg", v.reg)
    return v  # None or a Table


def _is_vreg(v) -> bool:
    """Whether an operand of the builder's instructions is a virtual register (not a constant tuple)."""
    return isinstance(v, tuple) and bool(v) and v[0] == "vreg"


class ProgramBuilder:
    def __init__(self):
        self.instructions: list[Instruction] = []
        self._next = 0

    def emit(self, op: str, inputs: list, kinds: list[str], mode: str = "", flags: tuple = (),
             texture: int = -1, attribute: str = "", variant: str = "") -> list[Value]:
        """Appends op over inputs (Values, None for a default, or Tables); returns its outputs as
        Values of the given kinds, folded to constants when every input is one and op is pure."""
        foldable = op not in VARYING and all(not isinstance(v, Value) or v.constant for v in inputs)
        if foldable:
            return self._fold(op, inputs, kinds, mode, flags, variant)
        outs = []
        for kind in kinds:
            outs.append(Value(kind, reg=self._next))
            self._next += 1
        self.instructions.append(Instruction(op, [_operand(v) for v in inputs], [("vreg", o.reg) for o in outs],
                                             mode, tuple(flags), texture, attribute, variant))
        return outs

    def closure(self, op: str, weight: Value, inputs: list, flags: tuple = (), mode: str = "") -> None:
        if weight.constant and not weight.value[0] > 0.0:
            return  # a closure of no weight: dead branch
        self.emit(op, [weight] + inputs, [], mode=mode, flags=flags)

    def _fold(self, op, inputs, kinds, mode, flags, variant) -> list[Value]:
        from . import _core
        ins = Instruction(op, [v.value if isinstance(v, Value) else v for v in inputs], list(range(len(kinds))),
                          mode, tuple(flags), variant=variant)
        registers = _core.probes.eval_shader(encode(ShaderProgram([ins])))["registers"]
        return [Value(kind, tuple(float(x) for x in registers[k])) for k, kind in enumerate(kinds)]

    def finish(self) -> ShaderProgram:
        """The program with unused instructions dropped and real registers allocated."""
        live: set = set()
        kept = []
        for ins in reversed(self.instructions):
            if ins.op in ROOTS or any(o in live for o in ins.outputs):
                kept.append(ins)
                live.update(v for v in ins.inputs if _is_vreg(v))
        kept.reverse()
        last_use: dict = {}
        for k, ins in enumerate(kept):
            for v in ins.inputs:
                if _is_vreg(v):
                    last_use[v] = k
        limit = tables()["registers"]
        free = list(range(limit))
        assigned: dict = {}
        program = ShaderProgram()
        for k, ins in enumerate(kept):
            inputs = [assigned[v] if _is_vreg(v) else v for v in ins.inputs]
            for v in set(v for v in ins.inputs if _is_vreg(v)):
                if last_use[v] == k:
                    free.append(assigned[v])  # read before the outputs are written: reusable by them
            free.sort(reverse=True)
            outputs = []
            for o in ins.outputs:
                if o not in last_use:
                    outputs.append(None)
                    continue
                if not free:
                    raise ProgramTooLarge(f"needs more than {limit} registers")
                assigned[o] = free.pop()
                outputs.append(assigned[o])
            program.instructions.append(replace(ins, inputs=inputs, outputs=outputs))
        return program


def _all_constant(ins: Instruction) -> bool:
    return all(not isinstance(v, int) for v in ins.inputs)


def take_constant_emission(program: ShaderProgram) -> tuple:
    """Removes the emission instructions whose every input is a constant and returns their summed
    radiance: the part of the emission light sampling can know."""
    total = [0.0, 0.0, 0.0]
    rest = []
    for ins in program.instructions:
        if ins.op == "emission" and _all_constant(ins) and all(v is not None for v in ins.inputs):
            weight, color, strength = ins.inputs[0][0], ins.inputs[1], ins.inputs[2][0]
            for c in range(3):
                total[c] += max(weight, 0.0) * max(color[c], 0.0) * max(strength, 0.0)
        else:
            rest.append(ins)
    program.instructions = rest
    return tuple(total)


# The closures a plain material can stand for, and where their Normal input is (the weight is input 0);
# Principled's and Glossy's anisotropy, its rotation and the tangent follow it.
NORMAL_INPUT = {"principled": 8, "diffuse": 2, "glossy": 3, "glass": 4}


def plain_material(program: ShaderProgram, material: Material) -> bool:
    """When the program is one constant closure of weight 1 at the shading normal, writes it into
    material's fields (the fixed models of the core) and returns True: such a material needs no program."""
    if not program.instructions:
        material.kind = "emission" if any(c > 0 for c in material.emission) else "diffuse"
        if material.kind == "diffuse":
            material.base_color = (0.0, 0.0, 0.0)
        return True
    if len(program.instructions) != 1:
        return False
    ins = program.instructions[0]
    if not _all_constant(ins) or ins.op not in NORMAL_INPUT or ins.inputs[0][0] != 1.0:
        return False
    normal = NORMAL_INPUT[ins.op]
    if ins.inputs[normal] is not None or any(v is None for v in ins.inputs[1:normal]):
        return False  # a normal other than the shading normal needs the program
    anisotropy = ins.inputs[normal + 1] if len(ins.inputs) > normal + 1 else None
    if anisotropy is not None and anisotropy[0] != 0.0:
        return False  # anisotropic: the tangent comes with the program
    if ins.op == "principled" and (ins.inputs[12][0] > 0.1 or ins.inputs[14][0] > 1e-5):
        return False  # a thin film or subsurface scattering: only programs carry them
    args = ins.inputs[1:normal]
    material.multiscatter = "multiscatter" in ins.flags
    rgb = lambda v: tuple(max(float(x), 0.0) for x in v[:3])
    unit = lambda v: min(max(float(v[0]), 0.0), 1.0)
    if ins.op == "principled":
        if args[6][0] > 0.0:
            return False  # a rough (Oren-Nayar) base: only programs carry it
        material.kind = "principled"
        material.base_color, material.metallic, material.roughness = rgb(args[0]), unit(args[1]), unit(args[2])
        material.ior, material.transmission = max(float(args[3][0]), 1.0001), unit(args[4])
        material.specular_color = rgb(args[5])  # Specular Tint
    elif ins.op == "diffuse":
        material.kind, material.base_color = "diffuse", rgb(args[0])
    elif ins.op == "glossy":
        material.kind, material.roughness = "mirror", unit(args[1])
        material.base_color = material.specular_color = rgb(args[0])
    else:  # glass
        material.kind, material.base_color, material.specular_color = "dielectric", rgb(args[0]), (1.0, 1.0, 1.0)
        material.roughness, material.ior = unit(args[1]), max(float(args[2][0]), 1e-4)
    return True
