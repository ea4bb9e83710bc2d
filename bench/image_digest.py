"""Digests of CUDA renders, to show a change leaves images bit for bit as they were: each scene file under
several schedules (the switches that change the wavefront's order of work, not the image), one line per
render. Run under two builds and diff the output (bench/side_by_side.sh --identical does).

  python3 bench/image_digest.py [--res 96] [--spp 8] [--device cuda|cpu] [--set NAME=VALUE]... SCENE.json ...

--set: settings every render takes (on/off, numbers), e.g. light_tree=off to compare trees that differ in
the light tree only.
"""
import argparse
import hashlib
import os

import numpy as np

from cudapt import native, scene_json

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Schedules: each renders the same image (wavefront_kernels.cuh adds a pixel's samples in sample order).
SCHEDULES = {
    "default": {},
    "no compaction": {"stream_compaction": False},
    "sort by material": {"sort_by_material": True},
    "material queues": {"material_queues": True},
    "path refill": {"path_refill": True},
    "generic kernels": {"kernel_specialization": False},
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--res", type=int, default=96)
    ap.add_argument("--spp", type=int, default=8)
    ap.add_argument("--device", default="cuda", choices=("cuda", "cpu"))
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="repeat for more")
    args = ap.parse_args()
    fixed = {}
    for item in args.set:
        name, value = item.split("=", 1)
        fixed[name] = {"on": True, "off": False}.get(value, None)
        if fixed[name] is None:
            fixed[name] = float(value) if "." in value else int(value)
    for name in args.scenes:
        desc = scene_json.load(os.path.join(ROOT, "scenes", name))
        scene = native.build(desc)
        for label, switches in SCHEDULES.items():
            settings = native.settings_for(desc, device=args.device, width=args.res, height=args.res, samples=args.spp,
                                           **{**fixed, **switches})
            image, _ = native.render(scene, settings)
            digest = hashlib.sha256(np.ascontiguousarray(image, dtype=np.float32).tobytes()).hexdigest()[:16]
            print(f"{name} | {label} | {digest} | mean {float(np.mean(image[..., :3])):.6f}", flush=True)


if __name__ == "__main__":
    main()
