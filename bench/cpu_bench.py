"""CPU benchmark: cudapt's CPU backend beside Mitsuba 3 (llvm_ad_rgb) on the same machine, in one run.

  bash bench/setup_peer.sh          # once: Mitsuba, Dr.Jit, LLVM 19 for Dr.Jit
  python3 bench/cpu_bench.py        # prints a markdown table; --skip-peer to time cudapt alone

Measures: samples/s on scenes/cornell.json and scenes/mitsuba_cornell.json (256x256, depth 8, 64 spp),
Mitsuba's samples/s on its own mi.cornell_box() with the same settings, the converged mean-brightness
ratio of the two Cornell renders (checks the scene is the same), the error at equal time against a
converged reference, and the BVH build time of 1M-triangle meshes.
"""
import argparse
import os
import platform
import subprocess
import sys
import time

import numpy as np

import cudapt
from cudapt import _core, native, scene_json
from cudapt.image_io import read_image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from errors import rel_mse  # noqa: E402
from meshes import heightfield, soup  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "scenes")
PEER = os.path.join(ROOT, "..", "shared", "tools", "mitsuba_cornell.py")
LLVM = os.path.join(ROOT, "bench", ".peer", "llvm", "usr", "lib", "x86_64-linux-gnu", "libLLVM.so.19.1")


def render(name, **settings):
    desc = scene_json.load(os.path.join(SCENES, name))
    scene = native.build(desc)
    rs = native.settings_for(desc, device="cpu", **settings)
    image, stats = native.render(scene, rs)
    return image[..., :3], stats


def mitsuba(res, spp, depth, exr):
    env = dict(os.environ, DRJIT_LIBLLVM_PATH=os.environ.get("DRJIT_LIBLLVM_PATH", LLVM))
    out = subprocess.run([sys.executable, PEER, "--variant", "llvm_ad_rgb", "--res", str(res), "--spp", str(spp),
                          "--depth", str(depth), "--exr", exr], capture_output=True, text=True, env=env, check=True)
    line = out.stdout.strip().splitlines()[-1]
    seconds = float(line.split(": ")[1].split(" s")[0])
    for _ in range(100):  # write_bitmap is asynchronous in the child; it has exited, but be safe
        if os.path.exists(exr):
            break
        time.sleep(0.05)
    return seconds, read_image(exr)


def bvh_build(kind):
    pos, idx = heightfield() if kind == "heightfield" else soup()
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    t0 = time.perf_counter()
    scene.add_mesh(kind, pos, idx)
    wall = time.perf_counter() - t0
    s = scene.bvh_statistics()["meshes"][0]
    return len(idx), s, wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-peer", action="store_true")
    ap.add_argument("--res", type=int, default=256)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--reference-spp", type=int, default=2048)
    args = ap.parse_args()
    rows = []
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, cudapt {cudapt.__version__}")

    for name in ("cornell.json", "mitsuba_cornell.json"):
        _, st = render(name, width=args.res, height=args.res, samples=args.spp, max_depth=8)
        rows.append((f"cudapt cpu {name}", args.spp, st["elapsed"], st["samples_per_second"] / 1e6,
                     st["segments_per_second"] / 1e6))

    if not args.skip_peer:
        tmp = os.path.join(ROOT, "bench", ".peer")
        os.makedirs(tmp, exist_ok=True)
        secs, _ = mitsuba(args.res, args.spp, 8, os.path.join(tmp, "mi_64.exr"))
        rows.append(("mitsuba llvm_ad_rgb cornell_box", args.spp, secs, args.res ** 2 * args.spp / secs / 1e6, float("nan")))

    print("\n| renderer / scene | spp | seconds | Msamples/s | Msegments/s |\n| --- | --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]:.2f} | {r[3]:.2f} | {r[4]:.2f} |")

    if not args.skip_peer:
        ours = rows[1][3]
        peer = rows[2][3]
        print(f"\nsamples/s ratio cudapt/mitsuba on the Mitsuba Cornell box: {ours / peer:.2f}")
        # Converged brightness and equal-time error at a smaller resolution (the reference costs most).
        res = 128
        ref, st_ref = render("mitsuba_cornell.json", width=res, height=res, samples=args.reference_spp, max_depth=8,
                             seed=12345)
        mi_secs, mi_ref = mitsuba(res, args.reference_spp, 8, os.path.join(tmp, "mi_ref.exr"))
        ratio = ref.mean() / mi_ref.mean()
        print(f"converged mean brightness cudapt/mitsuba ({args.reference_spp} spp, {res}x{res}): {ratio:.4f} "
              f"(per channel {np.round(ref.mean(axis=(0, 1)) / mi_ref.mean(axis=(0, 1)), 4).tolist()})")
        budget_spp = 64
        mi_secs, mi_img = mitsuba(res, budget_spp, 8, os.path.join(tmp, "mi_eq.exr"))
        # cudapt spp that fits the same time, from its measured rate.
        ours_rate = st_ref["samples_per_second"]
        spp_equal = max(1, int(mi_secs * ours_rate / res ** 2))
        img, st = render("mitsuba_cornell.json", width=res, height=res, samples=spp_equal, max_depth=8)
        # Each renderer's error against its own converged reference (their images differ by the filter).
        print(f"equal time ({mi_secs:.2f} s): mitsuba {budget_spp} spp relMSE {rel_mse(mi_img, mi_ref):.5f}; "
              f"cudapt {spp_equal} spp ({st['elapsed']:.2f} s) relMSE {rel_mse(img, ref):.5f}")

    print("\n| BVH build | triangles | seconds | nodes | max depth | SAH cost |\n| --- | --- | --- | --- | --- | --- |")
    for kind in ("soup", "heightfield"):
        n, s, wall = bvh_build(kind)
        print(f"| {kind} | {n} | {s['seconds']:.2f} (add_mesh {wall:.2f}) | {s['nodes']} | {s['max_depth']} | "
              f"{s['sah_cost']:.1f} |")


if __name__ == "__main__":
    main()
