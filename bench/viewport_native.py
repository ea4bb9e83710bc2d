"""The native half of viewport latency, for a machine without bpy (the GPU machine): the viewport
session's change -> first pass on screen (the coarse stage: 1/4 resolution, 1 spp) for a ~144k-triangle
scene made with numpy, as bench/viewport_latency.py measures it through Blender on the CPU machine.

  python3 bench/viewport_native.py --device cuda
"""
import argparse
import statistics
import time

import numpy as np

from cudapt.scene import Camera, Instance, Material, Mesh, SceneDescription, World
from cudapt.viewport import ViewportSession


def uv_sphere(rings: int = 190, segments: int = 380):
    """A unit sphere of 2 * rings * segments triangles (poles included as thin ones)."""
    theta, phi = np.meshgrid(np.linspace(0, np.pi, rings + 1), np.linspace(0, 2 * np.pi, segments + 1), indexing="ij")
    positions = np.stack([np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)], -1)
    i = np.arange((rings + 1) * (segments + 1)).reshape(rings + 1, segments + 1)[:-1, :-1].ravel()
    s = segments + 1
    indices = np.concatenate([np.stack([i, i + s, i + 1], 1), np.stack([i + 1, i + s, i + s + 1], 1)])
    return positions.reshape(-1, 3).astype(np.float32), indices.astype(np.int32)


def scene() -> SceneDescription:
    positions, indices = uv_sphere()
    floor = np.array([[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]], np.float32)
    ball_at = np.eye(4)
    ball_at[2, 3] = 1.0
    camera = np.array([[1, 0, 0, 0], [0, 0, -1, -6], [0, 1, 0, 1.2], [0, 0, 0, 1]], np.float64)  # looks along +y
    return SceneDescription(
        meshes=[Mesh("ball", positions, indices), Mesh("floor", floor, np.array([[0, 1, 2], [0, 2, 3]], np.int32))],
        instances=[Instance("Ball", 0, ball_at, [0]), Instance("Floor", 1, np.eye(4), [1])],
        materials=[Material("clay", base_color=(0.8, 0.5, 0.3)), Material("floor")],
        camera=Camera(to_world=camera, window=(-0.32, 0.32, -0.18, 0.18)),
        world=World(color=(0.8, 0.85, 1.0)))


def first_pass(session: ViewportSession, start: float) -> float:
    while not session.update(0.001):
        pass
    return time.perf_counter() - start


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cuda")
    args = ap.parse_args()
    desc = scene()
    width, height = 960, 540
    t0 = time.perf_counter()
    session = ViewportSession(desc, {"samples": 16, "device": args.device}, width, height)
    opened = first_pass(session, t0)
    tris = sum(len(m.indices) for m in desc.meshes)
    print(f"{args.device}, {tris} triangles, {width}x{height}: scene build + upload + first pass {1e3 * opened:.0f} ms "
          f"(picture mean {session.image[..., :3].mean():.3f})")
    results = {"move an object": [], "edit a material": [], "turn the view": []}
    for trial in range(5):
        moved = [i.to_world.copy() for i in desc.instances]
        moved[0][0, 3] += 0.1 * (trial + 1)
        t0 = time.perf_counter()
        session.apply(transforms=moved)
        results["move an object"].append(first_pass(session, t0))
        desc.materials[0].base_color = (0.1 * trial, 0.5, 0.5)
        t0 = time.perf_counter()
        session.apply(materials=desc.materials)
        results["edit a material"].append(first_pass(session, t0))
        cam = desc.camera
        cam.to_world = cam.to_world.copy()
        cam.to_world[0, 3] += 0.05
        t0 = time.perf_counter()
        session.set_camera(cam)
        results["turn the view"].append(first_pass(session, t0))
    for what, times in results.items():
        print(f"{what}: change -> first pass median {1e3 * statistics.median(times):.0f} ms "
              f"(max {1e3 * max(times):.0f} ms)")
    session.close()


if __name__ == "__main__":
    main()
