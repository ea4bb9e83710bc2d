"""The speed-accuracy trade: for each scene and each switch, render, time, and score against a converged
reference: RMSE, relMSE = mean((x - r)^2 / (r^2 + 0.01)), ꟻLIP (flip-evaluator, on the sRGB previews) and
efficiency = 1 / (relMSE x seconds). Writes bench/results/tradeoff_<device>.md, error-vs-time plots
(tradeoff_<device>_<scene>.png) and a crop strip (reference / fast / slow).

  python3 bench/tradeoff.py [--device cpu|cuda] [--res N] [--quick] [--out DIR] [--scenes A,B] [--switches default,denoise]

The denoise rows (the `denoise` setting: Open Image Denoise, its time included) are at 16 and 64 spp, the
default's raw rows run on to 256 and 1024 spp beside them; the target-error rows render until the estimated
relMSE is below 0.3, 0.1 and 0.03, their spp the mean samples a pixel took; adaptive sampling runs at
Cycles' default threshold with the ladder's counts as its most.

References are rendered on demand with a different seed (cached under build/references/, outside git,
with the settings and the cudapt version that made them). The GPU's default resolution is 512: at 128
a pass is too small to fill the card and launch latency would be all that is timed.
--quick (CI) uses tiny images and sample counts: it checks that the harness runs and writes its outputs;
its timings mean nothing.
"""
from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

import cudapt
from cudapt import native, scene_json
from cudapt.image_io import read_image, to_srgb8, write_exr
from errors import rel_mse

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = ["cornell.json", "lamp_room.json", "glass.json", "environment.json"]
# Each switch: a label and the settings it changes from the defaults.
SWITCHES = [
    ("default", {}),
    ("no NEE", {"next_event_estimation": False}),
    ("uniform world", {"environment_sampling": False}),
    ("independent sampler", {"sampler": "independent"}),
    ("CIS 565 LCG", {"sampler": "cis565"}),
    ("CIS 565 packed hash", {"sampler": "cis565_fasthash"}),
    ("depth 3", {"max_depth": 3}),
    ("no roulette", {"russian_roulette": False}),
    ("roulette from 2", {"rr_start_depth": 2}),
    ("schlick fresnel", {"fresnel": "schlick"}),
    ("no anti-aliasing", {"anti_aliasing": False}),
    ("adaptive", {"adaptive_sampling": True}),  # Cycles' default threshold 0.01, the ladder's count the most
]
# A target error instead of a sample count: each row renders until the estimated relMSE is below its
# target (at most TARGET_CAP samples); its spp column is the mean number of samples the pixels took.
TARGETS = (0.3, 0.1, 0.03)
TARGET_CAP = 4096
# What denoising buys (Intel Open Image Denoise, as the `denoise` setting runs it, its time included):
# denoised renders at these sample counts, next to the default's raw ones up to RAW_SPP.
DENOISE_SPP = (16, 64)
RAW_SPP = (256, 1024)
CUDA_SWITCHES = [
    ("no compaction", {"stream_compaction": False}),
    ("sort by material", {"sort_by_material": True}),
    ("generic kernels", {"kernel_specialization": False}),
]


def flip_error(image, reference):
    try:
        import flip_evaluator
    except ImportError:
        return float("nan")
    ref = to_srgb8(reference).astype(np.float32) / 255.0
    test = to_srgb8(image).astype(np.float32) / 255.0
    return float(flip_evaluator.evaluate(ref, test, "LDR")[1])


def render(name, device, repeats=1, **settings):
    """The image, the best wall time of `repeats` identical renders (this machine is shared) and the mean
    samples a pixel took."""
    desc = scene_json.load(os.path.join(ROOT, "scenes", name))
    scene = native.build(desc)
    rs = native.settings_for(desc, device=device, progressive=False, **settings)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        image, stats = native.render(scene, rs)
        best = min(best, time.perf_counter() - t0)
    return image[..., :3].astype(np.float64), best, stats["samples_done"] / (rs.width * rs.height)


def reference(name, device, res, spp):
    """A converged render, cached with the settings it was made with."""
    folder = os.path.join(ROOT, "build", "references")
    os.makedirs(folder, exist_ok=True)
    stem = os.path.join(folder, f"{os.path.splitext(name)[0]}_{res}_{spp}")
    meta = {"scene": name, "width": res, "height": res, "samples": spp, "seed": 987654321, "device": device,
            "cudapt": cudapt.__version__}
    if os.path.exists(stem + ".exr") and os.path.exists(stem + ".json") and json.load(open(stem + ".json")) == meta:
        return read_image(stem + ".exr").astype(np.float64)
    image, _, _ = render(name, device, width=res, height=res, samples=spp, seed=meta["seed"])
    rgba = np.concatenate([image, np.ones(image.shape[:2] + (1,))], axis=-1).astype(np.float32)
    write_exr(stem + ".exr", rgba)
    json.dump(meta, open(stem + ".json", "w"))
    return image


def equal_time_ratio(rows, label):
    """relMSE at equal time, switch over default: with relMSE proportional to 1 / time (Monte Carlo),
    that is the ratio of relMSE x seconds (inverse efficiency), each a geometric mean over the ladder.
    Below 1: the switch gives less error for the time."""
    def cost(name):
        values = [r["relmse"] * r["seconds"] for r in rows if r["switch"] == name]
        return float(np.exp(np.mean(np.log(values)))) if values and min(values) > 0 else float("nan")
    return cost(label) / cost("default")


def plot(rows, scene, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for label in dict.fromkeys(r["switch"] for r in rows):
        pts = sorted((r["seconds"], r["relmse"]) for r in rows if r["switch"] == label)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("seconds")
    ax.set_ylabel("relMSE")
    ax.set_title(scene)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def crop_strip(ref, fast, slow, path):
    from PIL import Image
    h, w = ref.shape[:2]
    crop = lambda a: to_srgb8(a[h // 4:h // 4 + h // 2, w // 4:w // 4 + w // 2])
    strip = np.concatenate([crop(ref), crop(fast), crop(slow)], axis=1)
    Image.fromarray(strip).resize((strip.shape[1] * 2, strip.shape[0] * 2), Image.NEAREST).save(path)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu", choices=("cpu", "cuda"))
    ap.add_argument("--res", type=int, help="image side (default 128 on the CPU, 512 on CUDA)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    ap.add_argument("--scenes", help="comma-separated scene files (default: all four)")
    ap.add_argument("--switches", help="comma-separated switch labels (default: every one; keep default first)")
    args = ap.parse_args(argv)
    res, ref_spp, ladder = (16, 64, (1, 4)) if args.quick else (128, 4096, (1, 4, 16, 64))
    if args.res:
        res = args.res
    elif args.device == "cuda" and not args.quick:
        res = 512
    switches = SWITCHES + [("denoise", {"denoise": True}), ("target error", {})] + \
        (CUDA_SWITCHES if args.device == "cuda" else [])
    if args.scenes:
        scenes = args.scenes.split(",")
    else:
        scenes = SCENES
    if args.switches:
        switches = [(label, s) for label, s in switches if label in args.switches.split(",")]
    # The switch's own sample counts: the denoiser at a few samples, the default raw up to many more.
    ladders = {"denoise": ladder if args.quick else DENOISE_SPP, "default": ladder + (() if args.quick else RAW_SPP),
               "target error": TARGETS[:len(ladder)]}
    target_cap = ref_spp if args.quick else TARGET_CAP
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for scene in scenes:
        ref = reference(scene, args.device, res, ref_spp)
        scene_rows = []
        images = {}
        for label, switch in switches:
            for step in ladders.get(label, ladder):
                # A ladder step is the sample count, or for the target-error rows the target (capped).
                settings = (dict(target_error=step, samples=target_cap) if label == "target error"
                            else dict(switch, samples=step))
                image, seconds, spp = render(scene, args.device, repeats=1 if args.quick else 3, width=res,
                                             height=res, **settings)
                e = rel_mse(image, ref)
                row = {"scene": scene, "switch": label, "spp": round(spp, 1), "seconds": seconds,
                       "rmse": float(np.sqrt(np.mean((image - ref) ** 2))), "relmse": e,
                       "flip": flip_error(image, ref), "efficiency": 1.0 / (e * seconds) if e > 0 else float("inf")}
                if label == "target error":
                    row["target"] = step
                scene_rows.append(row)
                images[(label, step)] = image
        rows += scene_rows
        stem = os.path.splitext(scene)[0]
        plot(scene_rows, scene, os.path.join(args.out, f"tradeoff_{args.device}_{stem}.png"))
        if ("default", ladder[0]) in images:
            crop_strip(ref, images[("default", ladder[0])], images[("default", ladder[-1])],
                       os.path.join(args.out, f"strip_{args.device}_{stem}.png"))
    summary = ["| scene | switch | equal-time relMSE / default's |", "| --- | --- | --- |"]
    for scene in scenes:
        for label, _ in switches[1:]:
            ratio = equal_time_ratio([r for r in rows if r["scene"] == scene], label)
            summary.append(f"| {scene} | {label} | {ratio:.2f} |")
    table = ["| scene | switch | spp | seconds | RMSE | relMSE | FLIP | efficiency |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    name = lambda r: f"{r['switch']} {r['target']:g}" if "target" in r else r["switch"]
    table += [f"| {r['scene']} | {name(r)} | {r['spp']} | {r['seconds']:.3f} | {r['rmse']:.4f} | {r['relmse']:.4f} | "
              f"{r['flip']:.4f} | {r['efficiency']:.1f} |" for r in rows]
    header = (f"# Speed-accuracy trade, device {args.device}{' (quick: structure only)' if args.quick else ''}\n\n"
              f"{res}x{res}, reference {ref_spp} spp (seed 987654321), tiles (no progressive passes), best of "
              f"{1 if args.quick else 3} timed renders, "
              "relMSE = mean((x - r)^2 / (r^2 + 0.01)), efficiency = 1 / (relMSE x seconds).\n\n")
    with open(os.path.join(args.out, f"tradeoff_{args.device}.md"), "w") as f:
        f.write(header + "Equal-time relMSE, switch / default (from relMSE x seconds over the sample ladder; "
                "below 1: the switch is worth it):\n\n" + "\n".join(summary) + "\n\nEvery render:\n\n" + "\n".join(table) + "\n")
    json.dump(rows, open(os.path.join(args.out, f"tradeoff_{args.device}.json"), "w"), indent=1)
    print("\n".join(table))
    return rows


if __name__ == "__main__":
    main()
