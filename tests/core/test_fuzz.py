"""Hostile input: random, truncated and mutated scene files and arrays. Each must load (and render) or
be refused with a SceneError; nothing may crash, hang or produce a non-finite image."""
import json
import os
import random

import numpy as np
import pytest

import cudapt
from cudapt import _core, native, scene_json
from cudapt.mesh_io import load_obj
from tests.conftest import SCENES

HOSTILE = [None, True, -1, 0, 1e308, -1e308, float("nan"), float("inf"), "x", "", [], {}, [1], [1, 2],
           [1, 2, 3, 4], ["a", "b", "c"], [float("nan")] * 3, [1e30] * 3, [-5, -5, -5], 2 ** 40]


def mutate(value, rng):
    """value with one random field replaced by something hostile."""
    if isinstance(value, dict) and value:
        key = rng.choice(sorted(value))
        out = dict(value)
        out[key] = mutate(value[key], rng) if rng.random() < 0.6 else rng.choice(HOSTILE)
        return out
    if isinstance(value, list) and value:
        i = rng.randrange(len(value))
        out = list(value)
        out[i] = mutate(value[i], rng) if rng.random() < 0.6 else rng.choice(HOSTILE)
        return out
    return rng.choice(HOSTILE)


def load_and_render(path):
    try:
        desc = scene_json.load(path)
        settings = native.settings_for(desc, width=8, height=8, samples=1, device="cpu", max_depth=4)
        image, _ = native.render(native.build(desc), settings)
    except cudapt.SceneError:
        return "refused"
    assert np.all(np.isfinite(image))
    return "rendered"


@pytest.mark.parametrize("name", ["cornell.json", "mesh.json", "environment.json", "dof.json"])
def test_mutated_scene_files(tmp_path, name):
    base = json.load(open(os.path.join(SCENES, name)))
    rng = random.Random(name)
    outcomes = set()
    for trial in range(60):
        data = mutate(base, rng)
        path = tmp_path / f"s{trial}.json"
        text = json.dumps(data, allow_nan=True)
        for ref in ("meshes/icosphere.obj", "sky.exr"):  # keep referenced files reachable from tmp_path
            text = text.replace(f'"{ref}"', json.dumps(os.path.join(SCENES, ref)))
        path.write_text(text)
        with _any_warnings():
            outcomes.add(load_and_render(str(path)))
    assert outcomes <= {"refused", "rendered"}


def test_truncated_scene_files(tmp_path):
    text = open(os.path.join(SCENES, "cornell.json")).read()
    for cut in range(0, len(text), max(1, len(text) // 40)):
        path = tmp_path / "t.json"
        path.write_text(text[:cut])
        with _any_warnings():
            assert load_and_render(str(path)) in {"refused", "rendered"}


def test_random_bytes_as_obj_and_json(tmp_path):
    rng = np.random.default_rng(5)
    for trial in range(20):
        blob = rng.integers(0, 256, int(rng.integers(1, 4000)), dtype=np.uint8).tobytes()
        if trial % 2:  # mostly OBJ-looking lines with garbage numbers
            blob = b"".join(rng.choice([b"v 1 2 3\n", b"f 1 2 3\n", b"f -9 0 99999\n", b"v nan 1e40 -\n",
                                        b"vn 0 0 1\n", b"f 1//1 2//9 3//1\n", blob[:20] + b"\n"], 50))
        p = tmp_path / f"r{trial}.obj"
        p.write_bytes(blob)
        try:
            with _any_warnings():
                mesh, _ = load_obj(str(p))
            assert np.all(np.isfinite(mesh.positions)) and mesh.indices.max() < len(mesh.positions)
        except cudapt.SceneError:
            pass


def test_hostile_arrays_at_the_bindings():
    rng = np.random.default_rng(9)
    scene = _core.Scene()
    scene.add_material("m", "diffuse")
    for trial in range(50):
        v = int(rng.integers(0, 50))
        t = int(rng.integers(0, 50))
        positions = rng.normal(0, 1e3, (v, 3)).astype(np.float32)
        if v and rng.random() < 0.3:
            positions[rng.integers(v)] = np.nan
        indices = rng.integers(-5, v + 5, (t, 3)).astype(np.int32)
        ids = rng.integers(-2, 4, t).astype(np.int32) if rng.random() < 0.5 else None
        try:
            mesh = scene.add_mesh(f"m{trial}", positions, indices, None, ids)
            slots = [0] * (int(ids.max()) + 1 if ids is not None else 1)
            scene.add_instance(f"i{trial}", "mesh", np.eye(4), slots, mesh=mesh)
        except cudapt.SceneError:
            pass
    scene.set_camera(np.eye(4), [-1, 1, -1, 1])
    image, _ = native.render(scene, native.make_settings(width=8, height=8, samples=1, device="cpu"))
    assert np.all(np.isfinite(image))
    for bad in ([[1, 2], [3, 4]], np.zeros((4, 4), np.float32), np.full((4, 4), np.inf)):
        with pytest.raises(cudapt.SceneError):
            scene.add_instance("bad", "sphere", bad, [0])


class _any_warnings:
    """Scene warnings are expected here; keep them out of the report."""

    def __enter__(self):
        import warnings
        self._ctx = warnings.catch_warnings()
        self._ctx.__enter__()
        warnings.simplefilter("ignore")

    def __exit__(self, *exc):
        return self._ctx.__exit__(*exc)
