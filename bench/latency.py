"""Latencies of the CPU backend on scenes/cornell.json: render call -> first pass, and cancel -> stopped.

  python3 bench/latency.py
"""
import os
import statistics
import time

from cudapt import _core, native, scene_json

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    desc = scene_json.load(os.path.join(ROOT, "scenes", "cornell.json"))
    scene = native.build(desc)
    first, cancel = [], []
    for trial in range(10):
        r = _core.Renderer()
        t0 = time.perf_counter()
        r.start(scene, native.settings_for(desc, width=512, height=512, samples=100000, device="cpu", seed=trial))
        while not r.poll(0.001):
            pass
        first.append(time.perf_counter() - t0)
        time.sleep(0.2)
        t1 = time.perf_counter()
        r.cancel()
        r.wait()
        cancel.append(time.perf_counter() - t1)
    print(f"512x512 cornell.json, CPU, {os.cpu_count()} cores, 10 trials")
    print(f"start -> first pass (1 spp): median {1e3 * statistics.median(first):.1f} ms, max {1e3 * max(first):.1f} ms")
    print(f"cancel -> stopped: median {1e3 * statistics.median(cancel):.1f} ms, max {1e3 * max(cancel):.1f} ms")


if __name__ == "__main__":
    main()
