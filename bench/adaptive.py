"""Adaptive sampling's trade: time to reach a given relMSE against a converged reference, with every pixel
sampled alike (a sample ladder) and with adaptive sampling (a threshold ladder under a high sample cap),
per scene, on one device. The time to a target error is read off each ladder's error-time curve (log-log
interpolation); below 1 in the last column, adaptive sampling gets there sooner.

  python3 bench/adaptive.py [--device cpu|cuda] [--res N] [--targets 0.01,0.003] [--scenes A,B]
"""
from __future__ import annotations

import argparse

import numpy as np

from errors import rel_mse
from tradeoff import SCENES, reference, render


def time_to(points, target):
    """Seconds at which the (seconds, relMSE) curve reaches target, interpolated in log-log; nan outside it."""
    pts = sorted(points)
    for (t0, e0), (t1, e1) in zip(pts, pts[1:]):
        if (e0 - target) * (e1 - target) <= 0 and e0 != e1:
            f = (np.log(target) - np.log(e0)) / (np.log(e1) - np.log(e0))
            return float(np.exp(np.log(t0) + f * (np.log(t1) - np.log(t0))))
    return float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu", choices=("cpu", "cuda"))
    ap.add_argument("--res", type=int, default=64)
    ap.add_argument("--cap", type=int, default=2048, help="adaptive renders' sample cap")
    ap.add_argument("--targets", default="0.01,0.003")
    ap.add_argument("--scenes", help="comma-separated scene files (default: the trade table's four)")
    args = ap.parse_args()
    scenes = args.scenes.split(",") if args.scenes else SCENES
    targets = [float(t) for t in args.targets.split(",")]
    ladder = (32, 64, 128, 256, 512, 1024)
    thresholds = (0.2, 0.1, 0.05, 0.02, 0.01)
    rows = ["| scene | target relMSE | uniform s | adaptive s | adaptive / uniform |", "| --- | --- | --- | --- | --- |"]
    detail = ["| scene | render | seconds | relMSE | mean / reference's |", "| --- | --- | --- | --- | --- |"]
    for scene in scenes:
        ref = reference(scene, args.device, args.res, 8192)
        uniform, adaptive = [], []
        for spp in ladder:
            image, seconds, _ = render(scene, args.device, repeats=2, width=args.res, height=args.res, samples=spp)
            uniform.append((seconds, rel_mse(image, ref)))
            detail.append(f"| {scene} | {spp} spp | {seconds:.3f} | {uniform[-1][1]:.5f} | {image.mean() / ref.mean():.4f} |")
        for threshold in thresholds:
            image, seconds, spp = render(scene, args.device, repeats=2, width=args.res, height=args.res,
                                         samples=args.cap, adaptive_sampling=True, adaptive_threshold=threshold)
            adaptive.append((seconds, rel_mse(image, ref)))
            detail.append(f"| {scene} | adaptive {threshold} (cap {args.cap}, {spp:.0f} spp taken) | {seconds:.3f} | {adaptive[-1][1]:.5f} | "
                          f"{image.mean() / ref.mean():.4f} |")
        for target in targets:
            tu, ta = time_to(uniform, target), time_to(adaptive, target)
            rows.append(f"| {scene} | {target} | {tu:.3f} | {ta:.3f} | {ta / tu:.2f} |")
        print("\n".join(detail[-len(ladder) - len(thresholds):]), flush=True)
    print(f"\n{args.device}, {args.res}x{args.res}, reference 8192 spp, best of 2\n")
    print("\n".join(detail))
    print()
    print("\n".join(rows))


if __name__ == "__main__":
    main()
