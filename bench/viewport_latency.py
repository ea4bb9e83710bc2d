"""Viewport latency on this machine's CPU backend: a change in Blender (an object moved, a material
edited, the view turned) to the first pass on screen, for a ~100k-triangle scene.

  python3 bench/viewport_latency.py
"""
import statistics
import sys
import time

import bpy

import cudapt

sys.path.insert(0, __import__("os").path.join(__import__("os").path.dirname(__file__), "..", "scenes"))
import blender_scenes  # noqa: E402
from cudapt.blender.viewport_sync import ViewportSync  # noqa: E402


def first_pass(view, start):
    while True:
        if view.update(0.001):
            return time.perf_counter() - start


def main():
    cudapt.register()
    scene = blender_scenes.world_lit()
    ball = bpy.data.objects["Ball"]
    ball.modifiers.new("subsurf", "SUBSURF").levels = 3  # 48x24 sphere -> ~74k triangles, plus the floor
    bpy.context.view_layer.update()
    scene.cudapt.device = "CPU"
    scene.cudapt.viewport_samples = 16
    width, height = 960, 540
    sync = ViewportSync(lambda *a: None)
    t0 = time.perf_counter()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    sync.update(depsgraph, width, height)
    view = sync.draw_state(width, height, sync.viewport.desc.camera)
    t_first = first_pass(view, t0)
    tris = sum(len(m.indices) for m in sync.viewport.desc.meshes)
    print(f"{tris} triangles, {width}x{height}: first export + build + first pass {1e3 * t_first:.0f} ms")
    results = {"move an object": [], "edit a material": [], "turn the view": []}
    synced = {what: [] for what in results}  # the export and the native update, before the render starts
    for trial in range(5):
        ball.location.x += 0.1
        bpy.context.view_layer.update()
        t0 = time.perf_counter()
        sync.update(depsgraph, width, height, kinds={"transform"})
        synced["move an object"].append(time.perf_counter() - t0)
        results["move an object"].append(first_pass(view, t0))
        mat = bpy.data.materials["clay"]
        mat.node_tree.nodes["Diffuse BSDF"].inputs["Color"].default_value = (0.1 * trial, 0.5, 0.5, 1)
        t0 = time.perf_counter()
        sync.update(depsgraph, width, height, kinds={"material"})
        synced["edit a material"].append(time.perf_counter() - t0)
        results["edit a material"].append(first_pass(view, t0))
        cam = sync.viewport.desc.camera
        cam.to_world = cam.to_world.copy()
        cam.to_world[0, 3] += 0.05
        t0 = time.perf_counter()
        sync.viewport.set_camera(cam)
        synced["turn the view"].append(time.perf_counter() - t0)
        results["turn the view"].append(first_pass(view, t0))
    for what, times in results.items():
        print(f"{what}: change -> first pass median {1e3 * statistics.median(times):.0f} ms "
              f"(max {1e3 * max(times):.0f} ms), of which export + native update "
              f"{1e3 * statistics.median(synced[what]):.0f} ms")
    sync.close()


if __name__ == "__main__":
    main()
