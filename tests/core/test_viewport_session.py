"""The viewport session headless: coarse-to-fine refinement and restarts on change."""
import os
import time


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
    assert after["top_level_builds"] > before["top_level_builds"]  # the camera moved the render origin
    session.resize(40, 20)
    run_until_done(session)
    assert session.image.shape == (20, 40, 4)
    session.close()
