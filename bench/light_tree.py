"""The light tree against choosing lights by power alone, at equal time: the lamp room (a point, a spot,
an area lamp and a sun) and a hall of 1,024 small lamps over a floor with pillars.

  python3 bench/light_tree.py [--device cpu|cuda] [--res 128] [--spp 64]

Each row renders twice (seeds 1, 2); half the mean squared difference is one render's error, taken
relative (relMSE = mean(var / (r^2 + 0.01)), r the mean of all renders of the scene). Equal-time error
ratio = (relMSE x seconds) of the tree over that of power sampling (below 1: the tree wins).
"""
import argparse
import os
import time

import numpy as np

from cudapt import native, scene_json, transforms
from cudapt.scene import Camera, Instance, Light, Material, SceneDescription, World
from errors import seed_pair_rel_mse

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def lamp_hall(n_side: int = 32) -> SceneDescription:
    """n_side^2 point lamps of 2 cm radius, 0.4 m over a 32 m floor, a pillar between every four, seen
    from above at an angle."""
    lights = [Light(name=f"lamp{i}_{j}", kind="point", power=5.0 + 5.0 * ((i * 7 + j * 3) % 4), radius=0.02,
                    to_world=transforms.translate((-16 + (i + 0.5) * 32 / n_side, -16 + (j + 0.5) * 32 / n_side, 0.4)))
              for i in range(n_side) for j in range(n_side)]
    instances = [Instance("floor", "quad", transforms.scale((32, 32, 1)), [0])]
    for i in range(0, n_side, 2):
        for j in range(0, n_side, 2):
            x, y = -16 + (i + 1) * 32 / n_side, -16 + (j + 1) * 32 / n_side
            instances.append(Instance(f"pillar{i}_{j}", "box", transforms.translate((x, y, 0.5)) @
                                      transforms.scale((0.2, 0.2, 1.0)), [1]))
    return SceneDescription(
        materials=[Material("floor", base_color=(0.6, 0.6, 0.6)), Material("pillar", base_color=(0.7, 0.5, 0.4))],
        instances=instances, lights=lights, world=World(color=(0.0, 0.0, 0.0)),
        camera=Camera(to_world=transforms.look_at((0, -20, 12), (0, -2, 0), (0, 0, 1)), window=(-0.6, 0.6, -0.6, 0.6)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu", choices=("cpu", "cuda"))
    ap.add_argument("--res", type=int, default=128)
    ap.add_argument("--spp", type=int, default=64)
    args = ap.parse_args()
    scenes = {"lamp_room": scene_json.load(os.path.join(ROOT, "scenes", "lamp_room.json")), "lamp_hall": lamp_hall()}
    rows = []
    for name, desc in scenes.items():
        scene = native.build(desc)
        runs = {}
        for tree in (True, False):
            images, seconds = [], []
            for seed in (1, 2):
                settings = native.settings_for(desc, width=args.res, height=args.res, samples=args.spp, seed=seed,
                                               light_tree=tree, device=args.device, adaptive_sampling=False)
                t0 = time.perf_counter()
                image, _ = native.render(scene, settings)
                seconds.append(time.perf_counter() - t0)
                images.append(image[..., :3].astype(np.float64))
            runs[tree] = images, float(np.mean(seconds))
        reference = np.mean([image for images, _ in runs.values() for image in images], axis=0)
        for tree, (images, seconds) in runs.items():
            rows.append((name, tree, seconds, seed_pair_rel_mse(*images, reference), float(np.mean(images))))
    print(f"\n{args.device}, {args.res}x{args.res}, {args.spp} spp, 2 renders each\n")
    print("| scene | light tree | s | relMSE | mean | equal-time error, tree / power |")
    print("|---|---|---|---|---|---|")
    for k in range(0, len(rows), 2):
        (name, _, t_on, e_on, m_on), (_, _, t_off, e_off, m_off) = rows[k], rows[k + 1]
        print(f"| {name} | on | {t_on:.2f} | {e_on:.4g} | {m_on:.4f} | {t_on * e_on / (t_off * e_off):.2f} |")
        print(f"| {name} | off | {t_off:.2f} | {e_off:.4g} | {m_off:.4f} | |")


if __name__ == "__main__":
    main()
