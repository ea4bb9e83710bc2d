"""bench/production.py's smoke run: the forest generator and both variants render (not timings), and the
unique variant is the same picture as the instanced one."""
import os
import subprocess
import sys

import numpy as np

from tests.conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
from production_scene import forest, triangles, unique  # noqa: E402


def test_forest_scales_by_instancing_and_bakes_to_the_same_triangles():
    scene = forest(scale=0.05)
    stored, placed = triangles(scene)
    assert placed > 2 * stored  # most triangles are placements of a few meshes
    assert len(scene.materials) > 300 and len(scene.textures) == 300 and len(scene.lights) >= 1
    baked = unique(scene, max_triangles=10**9)
    assert triangles(baked) == (placed, placed)
    # A baked placement is its mesh moved by the instance's transform.
    tree = next(i for i in scene.instances if i.name == "tree0")
    mesh = scene.meshes[tree.shape]
    moved = mesh.positions @ np.asarray(tree.to_world)[:3, :3].T + np.asarray(tree.to_world)[:3, 3]
    baked_tree = next(m for m in baked.meshes if m.name == mesh.name)
    assert np.allclose(baked_tree.positions[:len(mesh.positions)], moved, atol=1e-4)


def test_production_bench_smoke_run_renders_both_variants_alike():
    r = subprocess.run([sys.executable, os.path.join(ROOT, "bench", "production.py"), "--device", "cpu", "--scale", "0.01",
                        "--unique", "1500000", "--res", "64x36", "--spp", "4"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    rows = [line for line in r.stdout.splitlines() if line.startswith("| instanced") or line.startswith("| unique")]
    assert len(rows) == 2 and "NOT FINITE" not in r.stdout
    means = [float(row.split("|")[-2]) for row in rows]
    assert abs(means[0] / means[1] - 1) < 0.05, means
