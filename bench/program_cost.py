"""What a shader program costs: one scene (a floor and three balls under a lamp and the world) rendered
with the floor as a plain material (the baked constants), as a checker program (3 instructions) and as
a 30-node procedural program (a chain of Math, Vector Math, Mix and Map Range over Generated
coordinates), and the balls as plain or as a Mix Shader of Diffuse and Glossy. Prints seconds, Msamples/s
and each variant's time over the plain scene's, measured side by side in one run.

  python3 bench/program_cost.py --device cpu [--res 256 --spp 16]
  python3 bench/program_cost.py --device cuda --res 1024 --spp 64      # on the GPU machine
"""
import argparse

import numpy as np

from cudapt import native, transforms
from cudapt.scene import Instance, Light, Material, SceneDescription, World
from cudapt.shader_build import ProgramBuilder, constant
from variants import time_interleaved

ONE = constant(1.0, "float")


def checker_program():
    b = ProgramBuilder()
    generated = b.emit("tex_coord", [], ["vector"] * 7)[0]
    color, _ = b.emit("checker", [generated, constant((0.8, 0.8, 0.8), "color"), constant((0.1, 0.1, 0.1), "color"),
                                  constant(8.0, "float")], ["color", "float"])
    b.closure("diffuse", ONE, [color, None])
    return b.finish()


def procedural_program(nodes=30, seed=3):
    """nodes instructions between the coordinates and the closure, each reading the previous result."""
    rng = np.random.default_rng(seed)
    b = ProgramBuilder()
    value = b.emit("tex_coord", [], ["vector"] * 7)[0]
    math_modes = ["ADD", "MULTIPLY", "SINE", "FRACT", "MAXIMUM", "POWER", "SMOOTH_MIN"]
    for k in range(nodes):
        kind = k % 4
        c = constant(tuple(rng.uniform(0.2, 1.5, 3)), "vector")
        if kind == 0:
            value = b.emit("vector_math", [value, c, None, None], ["vector", "float"],
                           str(rng.choice(["ADD", "MULTIPLY", "SINE", "FRACTION"])))[0]
        elif kind == 1:
            value = b.emit("math", [value, c, c], ["float"], str(rng.choice(math_modes)))[0]
        elif kind == 2:
            value = b.emit("mix_color", [constant(0.5, "float"), value, c], ["color"],
                           str(rng.choice(["MIX", "MULTIPLY", "SCREEN", "OVERLAY"])))[0]
        else:
            value = b.emit("map_range", [value, constant(0.0, "float"), constant(1.5, "float"),
                                         constant(0.1, "float"), constant(0.9, "float"), None], ["float"], "LINEAR")[0]
    b.closure("diffuse", ONE, [value, None])
    return b.finish()


def mix_program():
    b = ProgramBuilder()
    b.closure("diffuse", constant(0.6, "float"), [constant((0.2, 0.4, 0.8), "color"), None])
    b.closure("glossy", constant(0.4, "float"), [constant((1, 1, 1), "color"), constant(0.3, "float"), None,
                                                 constant(0.0, "float"), constant(0.0, "float"), None], ("multiscatter",))
    return b.finish()


def scene(floor: Material, balls: Material) -> SceneDescription:
    desc = SceneDescription(materials=[floor, balls])
    desc.instances = [Instance("floor", "quad", transforms.scale((6.0, 6.0, 1.0)), [0])]
    desc.instances += [Instance(f"ball{k}", "sphere", transforms.translate((k - 1.0, 0.0, 0.5)), [1]) for k in range(3)]
    desc.lights = [Light("lamp", "point", transforms.translate((1.0, -2.0, 3.0)), power=300.0, radius=0.2)]
    desc.world = World(color=(0.3, 0.35, 0.4))
    desc.camera.to_world = transforms.look_at((0.0, -4.0, 2.5), (0.0, 0.0, 0.3), (0, 0, 1))
    t = np.tan(np.radians(25))
    desc.camera.window = (-t, t, -t, t)
    return desc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--res", type=int, default=256)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    plain_floor = Material("floor", base_color=(0.45, 0.45, 0.45))
    plain_balls = Material("balls", kind="principled", base_color=(0.2, 0.4, 0.8), roughness=0.3)
    variants = {
        "plain (baked constants)": (plain_floor, plain_balls),
        "checker floor program (3 instr)": (Material("floor", program=checker_program()), plain_balls),
        "30-node floor program": (Material("floor", program=procedural_program()), plain_balls),
        "mix-shader balls program": (plain_floor, Material("balls", program=mix_program())),
    }
    scenes = {name: native.build(scene(*m)) for name, m in variants.items()}
    best, _, device = time_interleaved(scenes, args.repeat, device=args.device, width=args.res, height=args.res,
                                       samples=args.spp, max_depth=8, seed=1)
    instructions = {name: sum(len(m.program.instructions) for m in mats if m.program) for name, mats in
                    variants.items()}
    print(f"device {device}, {args.res}^2, {args.spp} spp, depth 8, best of {args.repeat}")
    print("| variant | instructions | seconds | Msamples/s | time / plain |")
    print("| --- | --- | --- | --- | --- |")
    base = best["plain (baked constants)"]
    for name in variants:
        msps = args.res * args.res * args.spp / best[name] / 1e6
        print(f"| {name} | {instructions[name]} | {best[name]:.3f} | {msps:.2f} | {best[name] / base:.3f} |")


if __name__ == "__main__":
    main()
