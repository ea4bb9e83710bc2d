"""Each shader instruction alone (every mode and variant) on two backends, pixel by pixel (GPU machine):
  python3 bench/instruction_agreement.py [--devices cuda,cpu]
The programs are tests/core/test_shader_program.py's single_instruction_program: the instruction over a
point of moderate size, its outputs summed into emission, seen directly at one sample a pixel, so that a
pixel differs only where the instruction's arithmetic does. Prints the variants whose pixels are not
all equal (relative 1e-4), then how many variants were compared."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from cudapt import native  # noqa: E402
from tests.core.test_shader_program import instruction_variants, single_instruction_scene  # noqa: E402


def images(desc, devices):
    kw = dict(width=32, height=32, samples=1, max_depth=1, seed=1)
    return [native.render(native.build(desc), native.settings_for(desc, device=d, **kw))[0][..., :3].astype(np.float64)
            for d in devices]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--devices", default="cuda,cpu")
    devices = parser.parse_args().devices.split(",")
    print(f"| op | mode | variant | pixels equal | worst pixel {devices[0]} | {devices[1]} |")
    print("|---|---|---|---|---|---|")
    count = differing = 0
    for op, mode, variant in instruction_variants():
        a, b = images(single_instruction_scene(op, mode, variant), devices)
        close = np.isclose(a, b, rtol=1e-4, atol=1e-6).all(axis=-1)
        count += 1
        if close.all():
            continue
        differing += 1
        worst = np.unravel_index(np.argmax(np.abs(a - b).max(axis=-1)), close.shape)
        print(f"| {op} | {mode} | {variant} | {close.mean():.4f} | {np.round(a[worst], 5)} | {np.round(b[worst], 5)} |")
    print(f"\n{count} variants compared, {differing} with pixels that differ")


if __name__ == "__main__":
    main()
