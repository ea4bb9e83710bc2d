"""What see-through surfaces cost: 10,000 leaf cards (one mesh of quads with their own UVs, scattered and
turned at random over a floor) under a sun and a sky, rendered with the cards opaque (a plain diffuse
program), alpha-masked (a checker over the card's UVs cuts half of each away: Principled-style Alpha as a
Transparent mix) and half-transparent everywhere. Shadow rays in the see-through variants go surface by
surface (shadow.h) instead of any-hit. Prints seconds, Msamples/s and time over the opaque variant, side
by side in one run.

  python3 bench/alpha_cards.py --device cpu [--res 160 --spp 8]
  python3 bench/alpha_cards.py --device cuda --res 1024 --spp 64      # on the GPU machine
"""
import argparse

import numpy as np

from cudapt import native, transforms
from cudapt.scene import Instance, Light, Material, Mesh, SceneDescription, World
from cudapt.shader_build import ProgramBuilder, constant
from variants import time_interleaved

LEAF = constant((0.2, 0.5, 0.1), "color")


def cards_mesh(count=10_000, size=0.35, seed=4):
    """count quads (two triangles each, UVs 0..1) turned at random in a 10 x 10 x 3 box over the floor."""
    rng = np.random.default_rng(seed)
    corners = np.array([[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]], np.float64) * size
    axes = rng.normal(size=(count, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = rng.uniform(0, np.pi, count)
    positions = []
    for axis, angle, centre in zip(axes, angles, rng.uniform((-5, -5, 0.3), (5, 5, 3.3), (count, 3))):
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        rotation = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
        positions.append(corners @ rotation.T + centre)
    positions = np.concatenate(positions).astype(np.float32)
    quad = np.array([[0, 1, 2], [0, 2, 3]], np.int32)
    indices = (quad[None] + 4 * np.arange(count, dtype=np.int32)[:, None, None]).reshape(-1, 3)
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float32)[quad]
    uvs = np.tile(uv[None], (count, 1, 1, 1)).reshape(-1, 3, 2)
    return Mesh("cards", positions, indices, uvs=uvs)


def card_program(alpha):
    """Diffuse leaf; alpha: None (opaque), a number, or "checker" (the card's UVs cut in squares)."""
    b = ProgramBuilder()
    if alpha is None:
        b.closure("diffuse", constant(1.0, "float"), [LEAF, None])
        return b.finish()
    if alpha == "checker":
        uv = b.emit("tex_coord", [], ["vector"] * 7)[2]
        _, opaque = b.emit("checker", [uv, constant((1, 1, 1), "color"), constant((0, 0, 0), "color"),
                                       constant(2.0, "float")], ["color", "float"])
    else:
        opaque = constant(float(alpha), "float")
    clear = b.emit("math", [constant(1.0, "float"), opaque, None], ["float"], "SUBTRACT")[0]
    b.closure("transparent", clear, [constant((1, 1, 1), "color")])
    b.closure("diffuse", opaque, [LEAF, None])
    return b.finish()


def scene(alpha) -> SceneDescription:
    desc = SceneDescription(meshes=[cards_mesh()],
                            materials=[Material("floor", base_color=(0.5, 0.45, 0.4)),
                                       Material("cards", program=card_program(alpha))])
    desc.instances = [Instance("floor", "quad", transforms.scale((12.0, 12.0, 1.0)), [0]),
                      Instance("cards", 0, np.eye(4), [1])]
    desc.lights = [Light("sun", "sun", transforms.look_at((0, 0, 0), (0.3, 0.2, -1.0), (0, 1, 0)), power=3.0,
                         sun_angle=0.02)]
    desc.world = World(color=(0.3, 0.4, 0.55))
    desc.camera.to_world = transforms.look_at((0.0, -7.5, 4.0), (0.0, 0.0, 1.0), (0, 0, 1))
    t = np.tan(np.radians(30))
    desc.camera.window = (-t, t, -t, t)
    return desc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--res", type=int, default=160)
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    variants = {"opaque cards": None, "alpha-masked cards (checker)": "checker", "half-transparent cards": 0.5}
    scenes = {name: native.build(scene(alpha)) for name, alpha in variants.items()}
    best, images, device = time_interleaved(scenes, args.repeat, device=args.device, width=args.res, height=args.res,
                                            samples=args.spp, max_depth=8, seed=1)
    means = {name: float(image[..., :3].mean()) for name, image in images.items()}
    print(f"device {device}, 10,000 cards (20,000 triangles), {args.res}^2, {args.spp} spp, depth 8, "
          f"best of {args.repeat}")
    print("| variant | seconds | Msamples/s | time / opaque | image mean |")
    print("| --- | --- | --- | --- | --- |")
    base = best["opaque cards"]
    for name in variants:
        msps = args.res * args.res * args.spp / best[name] / 1e6
        print(f"| {name} | {best[name]:.3f} | {msps:.2f} | {best[name] / base:.3f} | {means[name]:.4f} |")


if __name__ == "__main__":
    main()
