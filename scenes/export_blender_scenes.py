"""Writes the JSON scenes that come from Blender, exported by cudapt's own Blender exporter, so that the
JSON-only tests (the GPU's CPU-vs-CUDA agreement among them) render what Blender users make:
  default_cube.json (+ default_cube_assets/): Blender's startup scene — the grey Principled cube at
    roughness 0.5, the 1000 W point light of radius 0.1 with soft falloff, the grey world;
  nodes.json (+ nodes_assets/): blender_scenes.shader_nodes(), node-graph materials compiled into shader
    programs;
  subsurface.json (+ subsurface_assets/): blender_scenes.subsurface(), wax, skin and marble balls that
    scatter under the surface.
Needs bpy (pip install bpy==5.0.1): python scenes/export_blender_scenes.py. The files it writes are
committed; rerunning reproduces them."""
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def main():
    import cudapt
    import blender_scenes
    cudapt.register()
    for name, build in (("default_cube", blender_scenes.default_cube), ("nodes", blender_scenes.shader_nodes),
                        ("subsurface", blender_scenes.subsurface)):
        build()
        bpy.context.scene.cudapt.samples = 64
        bpy.ops.export_scene.cudapt(filepath=os.path.join(HERE, f"{name}.json"))
    cudapt.unregister()


if __name__ == "__main__":
    main()
