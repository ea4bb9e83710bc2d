"""Light selection cost: the Cornell walls lit by a ceiling panel split into N emissive triangles of the
same total power, N = 10 ... 10,000 (one light each, chosen by power through the alias table). The
image must not change with N (same light, differently cut) and the time per sample only a little.

  python3 bench/many_lights.py [--device cpu|cuda]
"""
import argparse
import os
import time

import numpy as np

from cudapt import native, scene_json
from cudapt.scene import Instance, Material, Mesh

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def panel(n_triangles: int) -> Mesh:
    """A 3 x 3 square just under the lamp room's ceiling (z = 9.99 once the file is Z up), facing down,
    cut into about n triangles."""
    k = max(1, int(round(np.sqrt(n_triangles / 2))))
    xs = np.linspace(-1.5, 1.5, k + 1)
    grid = np.array([(x, z) for z in xs for x in xs])
    positions = np.column_stack([grid[:, 0], grid[:, 1], np.full(len(grid), 9.99)]).astype(np.float32)  # Z up
    faces = []
    for j in range(k):
        for i in range(k):
            a = j * (k + 1) + i
            faces += [(a, a + k + 1, a + 1), (a + 1, a + k + 1, a + k + 2)]  # facing down
    return Mesh(f"panel{n_triangles}", positions, np.array(faces, np.int32))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu", choices=("cpu", "cuda"))
    args = ap.parse_args()
    rows = []
    for n in (10, 100, 1000, 10000):
        desc = scene_json.load(os.path.join(ROOT, "scenes", "lamp_room.json"))
        desc.lights = []
        mesh = panel(n)
        desc.materials.append(Material("glow", kind="emission", emission=(8.0, 8.0, 8.0)))
        desc.meshes.append(mesh)
        desc.instances.append(Instance("panel", len(desc.meshes) - 1, np.eye(4), [len(desc.materials) - 1]))
        scene = native.build(desc)
        lights = scene.light_statistics()["kinds"]["triangle"]
        rs = native.settings_for(desc, width=128, height=128, samples=64, device=args.device, progressive=False)
        native.render(scene, rs)  # warm-up
        best, image = float("inf"), None
        for _ in range(3):
            t0 = time.perf_counter()
            image, stats = native.render(scene, rs)
            best = min(best, time.perf_counter() - t0)
        rows.append((n, lights, best, 128 * 128 * 64 / best / 1e6, float(image[..., :3].mean())))
    print(f"| triangles asked | emissive triangles | seconds (best of 3) | Msamples/s | mean | device {args.device} |")
    print("| --- | --- | --- | --- | --- | --- |")
    for n, lights, t, rate, mean in rows:
        print(f"| {n} | {lights} | {t:.3f} | {rate:.2f} | {mean:.4f} | |")


if __name__ == "__main__":
    main()
