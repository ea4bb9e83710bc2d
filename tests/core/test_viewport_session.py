"""The viewport session headless: coarse-to-fine refinement and restarts on change."""
import os
import time

import pytest


from cudapt import scene_json
from cudapt.viewport import DIVIDERS, ViewportSession
from tests.conftest import SCENES


def run_until_done(session, limit_s=60):
    deadline = time.time() + limit_s
    shown = []
    while not session.done and time.time() < deadline:
        if session.update(0.05):
            shown.append(session.divider_shown)
    if session.update(0.0):
        shown.append(session.divider_shown)
    return shown


def test_refines_from_coarse_to_fine_then_stops():
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    session = ViewportSession(desc, {"samples": 4, "device": "cpu"}, 64, 48)
    shown = run_until_done(session)
    assert shown[0] == DIVIDERS[0] and shown[-1] == 1  # a coarse picture first, the full one last
    assert session.samples_shown == 4
    assert session.image.shape == (48, 64, 4) and session.image[..., :3].mean() > 0
    session.close()


def test_camera_and_material_changes_restart_without_rebuilding_meshes():
    desc = scene_json.load(os.path.join(SCENES, "mesh.json"))
    session = ViewportSession(desc, {"samples": 2, "device": "cpu"}, 32, 32)
    run_until_done(session)
    before = session.scene.bvh_statistics()
    restarts = session.restarts
    cam = desc.camera
    cam.to_world = cam.to_world.copy()
    cam.to_world[:3, 3] += (0.5, 0, 0)
    session.set_camera(cam)
    desc.materials[-1].base_color = (0.9, 0.1, 0.1)
    session.apply(materials=desc.materials)
    run_until_done(session)
    after = session.scene.bvh_statistics()
    assert session.restarts == restarts + 2
    assert after["mesh_bvh_builds"] == before["mesh_bvh_builds"]  # meshes untouched
    assert after["host_bvh_builds"] == before["host_bvh_builds"]
    assert after["top_level_builds"] > before["top_level_builds"]  # the camera moved the render origin
    session.resize(40, 20)
    run_until_done(session)
    assert session.image.shape == (20, 40, 4)
    session.close()


def _denoising_session(desc, guides, start=4, samples=8):
    values = {"samples": samples, "device": "cpu", "viewport_denoise": True, "viewport_denoise_input": guides,
              "viewport_denoise_start_sample": start}
    session = ViewportSession(desc, values, 64, 48)
    deadline = time.time() + 60
    shown = []  # (samples, denoised) of each full-resolution picture
    while not session.done and time.time() < deadline:
        if session.update(0.05) and session.divider_shown == 1:
            shown.append((session.samples_shown, session.denoised_shown))
    if session.update(0.0) and session.divider_shown == 1:
        shown.append((session.samples_shown, session.denoised_shown))
    return session, shown


def test_viewport_denoising_starts_at_its_start_sample_and_lowers_the_error():
    """Cycles' viewport denoising: pictures before Start Sample as rendered, from it on denoised on a worker
    thread (guided by the passes of the same update where asked), with far less error against a converged
    render than the raw preview and the same brightness."""
    import numpy as np
    from tests.conftest import render
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    reference, _ = render(desc, width=64, height=48, samples=1024)
    raw = ViewportSession(desc, {"samples": 8, "device": "cpu"}, 64, 48)
    run_until_done(raw)
    error = lambda image: float(np.mean((image[..., :3] - reference[..., :3]) ** 2 / (reference[..., :3] ** 2 + 1e-2)))
    for guides in ("rgb", "rgb_albedo", "rgb_albedo_normal"):
        session, shown = _denoising_session(desc, guides)
        # Raw pictures until the first denoised one arrives (the denoiser works beside the render), never a
        # denoised one before Start Sample, and once denoised, denoised from then on, the last of 8 samples.
        first = next(i for i, (_, denoised) in enumerate(shown) if denoised)
        assert all(spp >= 4 and denoised for spp, denoised in shown[first:]), (guides, shown)
        assert shown[-1] == (8, True)
        assert bool(session.renderer.passes()) == (guides != "rgb")  # guides recorded only where they are used
        assert error(session.image) < 0.2 * error(raw.image), guides  # measured: 0.04-0.05
        assert session.image[..., :3].mean() == pytest.approx(raw.image[..., :3].mean(), rel=0.05)
        session.close()
    raw.close()


def _assert_preview_undenoised_with_warning(guides, match):
    """The denoising session shows, with a warning matching `match`, the very pictures of a plain session."""
    import numpy as np
    from cudapt.warnings import SceneWarning
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    with pytest.warns(SceneWarning, match=match):
        session, shown = _denoising_session(desc, guides, start=1, samples=2)
    assert shown and not any(denoised for _, denoised in shown)
    raw = ViewportSession(desc, {"samples": 2, "device": "cpu"}, 64, 48)
    run_until_done(raw)
    assert np.array_equal(session.image, raw.image)
    session.close()
    raw.close()


def test_viewport_denoising_without_the_denoiser_shows_the_render(monkeypatch):
    """Where Intel Open Image Denoise cannot be loaded the preview is the render as it is, with a warning."""
    from cudapt import denoise
    monkeypatch.setattr(denoise, "_pyoidn", lambda: (denoise.warn("denoise: Intel Open Image Denoise is not "
                                                                  "available (test); the image is left undenoised"), None)[1])
    _assert_preview_undenoised_with_warning("rgb_albedo", "not available")


def test_viewport_denoising_never_holds_up_the_caller():
    """The denoiser works on its own thread: no update() call lasts a fraction of what one denoise takes."""
    import numpy as np
    from cudapt import denoise
    pytest.importorskip("pyoidn", reason="pyoidn (Intel Open Image Denoise) is not installed: pip install pyoidn")
    desc = scene_json.load(os.path.join(SCENES, "cornell.json"))
    width, height = 480, 360
    image = np.random.default_rng(0).uniform(0, 1, (height, width, 4)).astype(np.float32)
    denoise.denoise(image, {}, "fast", "balanced", "rgb")
    t0 = time.perf_counter()
    denoise.denoise(image, {}, "fast", "balanced", "rgb")
    one_denoise = time.perf_counter() - t0
    session = ViewportSession(desc, {"samples": 8, "device": "cpu", "viewport_denoise": True,
                                     "viewport_denoise_input": "rgb"}, width, height)
    longest, deadline = 0.0, time.time() + 120
    while not session.done and time.time() < deadline:
        t0 = time.perf_counter()
        session.update(0.0)
        longest = max(longest, time.perf_counter() - t0)
        time.sleep(0.01)
    assert session.done and session.denoised_shown
    assert longest < one_denoise / 3, (longest, one_denoise)
    session.close()


def test_a_failing_denoiser_leaves_the_preview_as_rendered(monkeypatch):
    """An error inside Open Image Denoise (on the worker thread) is a warning, not a broken viewport."""
    from cudapt import denoise

    def broken(*args, **kwargs):
        raise RuntimeError("device lost")
    monkeypatch.setattr(denoise, "denoise", broken)
    _assert_preview_undenoised_with_warning("rgb", "device lost")
