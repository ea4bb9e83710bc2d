"""bench/tradeoff.py --quick: the harness runs and writes its table, plots and strips (not timings)."""
import json
import os
import subprocess
import sys

import numpy as np

from tests.conftest import ROOT


def test_tradeoff_quick_writes_table_plots_and_strips(tmp_path):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "tradeoff.py"), "--quick", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    rows = json.load(open(tmp_path / "tradeoff_cpu.json"))
    scenes = {row["scene"] for row in rows}
    switches = {row["switch"] for row in rows}
    assert scenes == {"cornell.json", "lamp_room.json", "glass.json", "environment.json"}
    assert {"default", "no NEE", "uniform world", "no roulette", "schlick fresnel", "no anti-aliasing", "denoise",
            "adaptive", "target error"} <= switches
    for row in rows:
        assert row["seconds"] > 0 and np.isfinite(row["rmse"]) and np.isfinite(row["relmse"]) and row["relmse"] >= 0
    table = open(tmp_path / "tradeoff_cpu.md").read()
    # The equal-time summary (header, separator, a line per scene and non-default switch), then every render.
    summary_lines = 2 + len(scenes) * (len(switches) - 1)
    assert table.count("\n| ") == summary_lines + len(rows) + 2
    for scene in ("cornell", "lamp_room", "glass", "environment"):
        assert (tmp_path / f"tradeoff_cpu_{scene}.png").stat().st_size > 1000
        assert (tmp_path / f"strip_cpu_{scene}.png").stat().st_size > 100
    # More samples, less error: the harness measures what it says. FLIP, not relMSE: at 16x16 against a
    # 64-spp reference one caustic firefly (a sun seen through glass) decides relMSE.
    for scene in scenes:
        flip = {row["spp"]: row["flip"] for row in rows if row["scene"] == scene and row["switch"] == "default"}
        assert flip[4] < flip[1], (scene, flip)
