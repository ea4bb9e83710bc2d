"""Export time of a 1M-triangle scene through the Blender exporter (bpy module, this machine), and the
time to the first pixel of an F12 render with cudapt's CPU backend beside Cycles' (a 1-sample 8x8 render
of the same scene: sync or export, BVH build, render).

  python3 bench/blender_export.py
"""
import time

import bpy

import cudapt
from cudapt import native
from cudapt.blender import export


def main():
    cudapt.register()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=708, y_subdivisions=708, size=2)  # 707^2 * 2 = 1.0M triangles
    grid = bpy.context.active_object
    grid.modifiers.new("wave", "WAVE")
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.scene.camera = cam
    cam.location = (0, -3, 2)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for attempt in range(3):
        t0 = time.perf_counter()
        exported = export.export_scene(depsgraph, 640, 480)
        t1 = time.perf_counter()
        native.build(exported.description)
        t2 = time.perf_counter()
        tris = sum(len(m.indices) for m in exported.description.meshes)
        print(f"run {attempt}: {tris} triangles: export {t1 - t0:.3f} s, native build (BVH) {t2 - t1:.3f} s")
    scene = bpy.context.scene
    scene.render.resolution_x = scene.render.resolution_y = 8
    scene.cycles.samples = 1
    scene.cudapt.samples = 1
    scene.cudapt.device = "CPU"
    for attempt in range(2):  # alternated, each engine's first F12 of the scene
        for engine in ("CYCLES", "CUDAPT"):
            scene.render.engine = engine
            t0 = time.perf_counter()
            bpy.ops.render.render()
            print(f"run {attempt}: {engine} 1-spp 8x8 F12 (sync or export + BVH + render): {time.perf_counter() - t0:.3f} s")


if __name__ == "__main__":
    main()
