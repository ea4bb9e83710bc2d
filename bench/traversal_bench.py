"""Traversal micro-benchmark (Aila & Laine's method): pre-generated rays timed alone, no shading, no
build, Mrays/s for primary, ambient-occlusion (any hit, length 0.1) and diffuse rays at 1920x1080 from a
pinhole camera, on a 2M-triangle heightfield and a 1M-triangle soup; Mitsuba 3 (cuda_ad_rgb: OptiX)
timed on the same rays in the same run. Run through `bash bench/gpu.sh traversal` on the GPU machine."""
import math
import os
import statistics
import sys
import time

import numpy as np

from cudapt import _core

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshes import heightfield, soup  # noqa: E402

WIDTH, HEIGHT = 1920, 1080
CASES = {"heightfield": (heightfield, (0.0, 0.7, -1.5)), "soup": (soup, (0.0, 0.3, -2.1))}


def primary_rays(eye, fov_deg=45.0):
    """Pinhole camera at eye looking at the origin, +y up, vertical field of view fov_deg."""
    eye = np.asarray(eye, np.float64)
    forward = -eye / np.linalg.norm(eye)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    t = math.tan(math.radians(fov_deg) / 2)
    x = ((np.arange(WIDTH) + 0.5) / WIDTH * 2 - 1) * t * WIDTH / HEIGHT
    y = (1 - (np.arange(HEIGHT) + 0.5) / HEIGHT * 2) * t
    xx, yy = np.meshgrid(x, y)
    d = forward + xx[..., None] * right + yy[..., None] * up
    d = (d / np.linalg.norm(d, axis=-1, keepdims=True)).reshape(-1, 3).astype(np.float32)
    return np.tile(eye, (len(d), 1)), d


def secondary_rays(origins, dirs, t, prim, positions, indices):
    """From each primary hit: cosine-distributed directions about the normal facing the camera."""
    hit = np.isfinite(t) & (t < 1e30)
    p = origins[hit] + t[hit, None] * dirs[hit]
    tri = positions[indices[prim[hit]]].astype(np.float64)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    n = np.where((np.sum(n * dirs[hit], axis=1) > 0)[:, None], -n, n)
    rng = np.random.default_rng(2)
    u1, u2 = rng.random(len(n)), rng.random(len(n))
    r, phi = np.sqrt(u1), 2 * np.pi * u2
    a = np.where(np.abs(n[:, :1]) > 0.9, [[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
    s = np.cross(n, a)
    s /= np.linalg.norm(s, axis=1, keepdims=True)
    b = np.cross(n, s)
    d = (r * np.cos(phi))[:, None] * s + (r * np.sin(phi))[:, None] * b + np.sqrt(1 - u1)[:, None] * n
    return p + 1e-4 * n, d.astype(np.float32)


def mitsuba_scene(positions, indices):
    import mitsuba as mi
    mesh = mi.Mesh("mesh", len(positions), len(indices))
    params = mi.traverse(mesh)
    params["vertex_positions"] = mi.Float(positions.ravel())
    params["faces"] = mi.UInt32(indices.astype(np.uint32).ravel())
    params.update()
    return mi.load_dict({"type": "scene", "mesh": mesh})


def mitsuba_rays(origins, dirs, tmax):
    import mitsuba as mi
    ray = mi.Ray3f(mi.Point3f(*[mi.Float(c.astype(np.float32)) for c in origins.T]),
                   mi.Vector3f(*[mi.Float(c) for c in dirs.T]))
    ray.maxt = mi.Float(tmax.astype(np.float32))
    return ray


def time_mitsuba(fn, repeats=7):
    import drjit as dr
    dr.eval(fn())
    dr.sync_thread()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        dr.eval(fn())
        dr.sync_thread()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    import mitsuba as mi
    mi.set_variant("cuda_ad_rgb")
    print("device:", _core.cuda_devices()[0]["name"])
    rows = []
    for name, (make, eye) in CASES.items():
        positions, indices = make()
        scene = _core.Scene()
        scene.add_material("m", "diffuse")
        scene.add_mesh(name, positions, indices)
        scene.add_instance(name, "mesh", np.eye(4), [0], mesh=0)
        cam = np.eye(4)
        cam[:3, 3] = eye
        scene.set_camera(cam, [-1, 1, -1, 1])
        mscene = mitsuba_scene(positions, indices)
        o, d = primary_rays(eye)
        inf = np.full(len(o), np.inf, np.float32)
        pi = mscene.ray_intersect_preliminary(mitsuba_rays(o, d, inf))
        t_mi = np.array(pi.t, dtype=np.float64)
        prim = np.array(pi.prim_index, dtype=np.int64)
        ao_o, ao_d = secondary_rays(o, d, t_mi, prim, positions, indices)
        kinds = {"primary": (o, d, inf, False), "ao": (ao_o, ao_d, np.full(len(ao_o), 0.1, np.float32), True),
                 "diffuse": (ao_o, ao_d, np.full(len(ao_o), np.inf, np.float32), False)}
        for kind, (ro, rd, rt, any_hit) in kinds.items():
            seconds, hits, t = _core.cuda_trace_rays(scene, ro, rd, rt, any_hit=any_hit, repeats=10)
            mray = mitsuba_rays(ro, rd, rt)
            fn = (lambda: mscene.ray_test(mray)) if any_hit else (lambda: mscene.ray_intersect_preliminary(mray).t)
            mi_seconds = time_mitsuba(fn)
            mi_hits = int(np.array(mscene.ray_test(mray)).sum()) if any_hit else int(np.isfinite(np.array(fn())).sum())
            n = len(ro)
            rows.append((name, kind, n, n / seconds / 1e6, n / mi_seconds / 1e6, mi_seconds / seconds, hits, mi_hits))
    print("\n| mesh | rays | count | cudapt Mrays/s | Mitsuba/OptiX Mrays/s | ratio | hits cudapt | hits Mitsuba |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]:.0f} | {r[4]:.0f} | {r[5]:.2f} | {r[6]} | {r[7]} |")


if __name__ == "__main__":
    main()
