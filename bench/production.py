"""Issue 20 item 4: the production-sized scene (bench/production_scene.py) on one device, instanced and
made unique: scene build, BVH build and upload, device memory per stored triangle and per instance,
Msamples/s and the time to the first image; with --peer, Mitsuba 3 beside cudapt on the scene's peer
variant (the same geometry through Mitsuba's shapegroups and instances, PLY meshes), same card, same run.

  python3 bench/production.py [--device cuda] [--scale 1.0] [--unique 30000000] [--res 1280x720] [--spp 16] [--peer]

Prints a markdown table; on the GPU machine through bench/gpu.sh's `production` part. --scale 0.02 --res
96x54 --spp 2 --device cpu is the smoke run (tests/test_production_bench.py).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time

import numpy as np

from cudapt import _core, native
from production_scene import forest, triangles, unique


def measure(label, desc, device, width, height, spp):
    """One row: build, first image (1 spp: BVHs, top level, upload, first pass), the timed render."""
    stored, placed = triangles(desc)
    t0 = time.perf_counter()
    scene = native.build(desc)
    build = time.perf_counter() - t0
    t0 = time.perf_counter()
    _, first = native.render(scene, native.settings_for(desc, device=device, width=width, height=height, samples=1))
    first_image = time.perf_counter() - t0
    held = [0]

    def watch(stats):
        held[0] = max(held[0], int(_core.cuda_bytes_held()))
        return True
    image, stats = native.render(scene, native.settings_for(desc, device=device, width=width, height=height,
                                                            samples=spp), on_update=watch)
    meshes_instances = sum(1 for i in desc.instances if not isinstance(i.shape, str))
    return dict(label=label, stored=stored, placed=placed, instances=meshes_instances, build=build,
                prepare=first["seconds_prepare"], upload=first["seconds_upload"], first=first_image,
                seconds=stats["seconds_render"], rate=stats["samples_per_second"] / 1e6,
                held=held[0], mean=float(np.mean(image[..., :3])), finite=bool(np.all(np.isfinite(image))))


def write_ply(path, positions, indices):
    with open(path, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(positions)}\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 f"element face {len(indices)}\nproperty list uchar int vertex_indices\nend_header\n").encode())
        f.write(np.ascontiguousarray(positions, "<f4").tobytes())
        faces = np.empty(len(indices), dtype=[("n", "u1"), ("v", "<i4", 3)])
        faces["n"], faces["v"] = 3, indices
        f.write(faces.tobytes())


def mitsuba_dict(desc, folder, width, height, spp, depth):
    """The peer variant as a Mitsuba scene dict: a shapegroup per mesh part (one material each), an
    instance per placement, point lamps, the sun and the constant sky; the camera as cudapt's."""
    import mitsuba as mi
    scene = {"type": "scene", "integrator": {"type": "path", "max_depth": depth}}
    for m, mesh in enumerate(desc.meshes):
        ids = mesh.material_ids if mesh.material_ids is not None else np.zeros(len(mesh.indices), np.int32)
        users = [i for i in desc.instances if i.shape == m]
        if not users:
            continue
        group = {"type": "shapegroup"}
        for slot in np.unique(ids):
            used = np.unique(mesh.indices[ids == slot])
            remap = np.full(len(mesh.positions), -1, np.int32)
            remap[used] = np.arange(len(used))
            path = os.path.join(folder, f"{mesh.name}_{slot}.ply")
            write_ply(path, mesh.positions[used], remap[mesh.indices[ids == slot]])
            colour = desc.materials[users[0].materials[slot]].base_color
            group[f"part{slot}"] = {"type": "ply", "filename": path, "face_normals": True,
                                    "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(colour)}}}
        scene[f"group{m}"] = group
        for k, inst in enumerate(users):
            scene[f"inst{m}_{k}"] = {"type": "instance", "shape": {"type": "ref", "id": f"group{m}"},
                                     "to_world": mi.ScalarTransform4f(np.asarray(inst.to_world).tolist())}
    for k, light in enumerate(desc.lights):
        m = np.asarray(light.to_world)
        if light.kind == "point":
            scene[f"lamp{k}"] = {"type": "point", "position": m[:3, 3].tolist(),
                                 "intensity": {"type": "rgb", "value": [light.power / (4 * math.pi) * c for c in light.color]}}
        elif light.kind == "sun":
            scene[f"lamp{k}"] = {"type": "directional", "direction": (-m[:3, 2]).tolist(),
                                 "irradiance": {"type": "rgb", "value": [light.power * c for c in light.color]}}
    scene["sky"] = {"type": "constant", "radiance": {"type": "rgb", "value": list(desc.world.color)}}
    cam = np.asarray(desc.camera.to_world)
    l, r, b, t = desc.camera.window
    scene["camera"] = {"type": "perspective", "fov_axis": "x", "fov": math.degrees(2 * math.atan((r - l) / 2)),
                       "to_world": mi.ScalarTransform4f.look_at(origin=cam[:3, 3].tolist(),
                                                                target=(cam[:3, 3] - cam[:3, 2]).tolist(),
                                                                up=cam[:3, 1].tolist()),
                       "film": {"type": "hdrfilm", "width": width, "height": height},
                       "sampler": {"type": "independent", "sample_count": spp}}
    return scene


def mitsuba(desc, width, height, spp, depth, variant):
    """Mitsuba's seconds and mean brightness for the peer variant (a warm-up render first compiles)."""
    import drjit as dr
    import mitsuba as mi
    mi.set_variant(variant)
    with tempfile.TemporaryDirectory() as folder:
        t0 = time.perf_counter()
        scene = mi.load_dict(mitsuba_dict(desc, folder, width, height, spp, depth))
        load = time.perf_counter() - t0
        dr.eval(mi.render(scene, spp=spp))
        dr.sync_thread()
        t0 = time.perf_counter()
        image = mi.render(scene, spp=spp, seed=1)
        dr.eval(image)
        dr.sync_thread()
        seconds = time.perf_counter() - t0
    return load, seconds, float(np.mean(np.asarray(image)[..., :3]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cuda", choices=("cuda", "cpu"))
    ap.add_argument("--scale", type=float, default=1.0, help="placements and lamps relative to the full forest")
    ap.add_argument("--unique", type=int, default=30_000_000, help="triangle budget of the unique variant (0: none)")
    ap.add_argument("--res", default="1280x720")
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--peer", action="store_true", help="Mitsuba 3 (cuda_ad_rgb, or llvm_ad_rgb with --device cpu)")
    args = ap.parse_args()
    width, height = (int(v) for v in args.res.split("x"))
    rows = []
    t0 = time.perf_counter()
    scene = forest(args.scale)
    print(f"forest generated in {time.perf_counter() - t0:.1f} s", flush=True)
    rows.append(measure("instanced", scene, args.device, width, height, args.spp))
    if args.unique:
        rows.append(measure(f"unique (up to {args.unique / 1e6:.0f}M triangles)", unique(scene, args.unique),
                            args.device, width, height, args.spp))
    peer_line = ""
    if args.peer:
        peer = forest(args.scale, peer=True)
        rows.append(measure("peer variant", peer, args.device, width, height, args.spp))
        variant = "cuda_ad_rgb" if args.device == "cuda" else "llvm_ad_rgb"
        load, seconds, mean = mitsuba(peer, width, height, args.spp, 8, variant)
        rate = width * height * args.spp / seconds / 1e6
        peer_line = (f"\nMitsuba 3 {variant} on the peer variant: load {load:.2f} s, render {seconds:.3f} s, "
                     f"{rate:.1f} Msamples/s; cudapt / Mitsuba samples/s {rows[-1]['rate'] / rate:.2f}, "
                     f"brightness cudapt / Mitsuba {rows[-1]['mean'] / mean:.4f}")
    print(f"\n{args.device}, {width}x{height}, {args.spp} spp, scale {args.scale}\n")
    print("| scene | triangles stored | triangles placed | instances | build s | prepare s | upload s | "
          "first image s | render s | Msamples/s | device MB | bytes / stored triangle | mean |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        per_triangle = r["held"] / r["stored"] if r["held"] else float("nan")
        print(f"| {r['label']} | {r['stored']:,} | {r['placed']:,} | {r['instances']:,} | {r['build']:.2f} | "
              f"{r['prepare']:.2f} | {r['upload']:.2f} | {r['first']:.2f} | {r['seconds']:.3f} | {r['rate']:.1f} | "
              f"{r['held'] / 2**20:.0f} | {per_triangle:.0f} | {r['mean']:.4f}{'' if r['finite'] else ' (NOT FINITE)'} |")
    print(peer_line)


if __name__ == "__main__":
    sys.exit(main())
