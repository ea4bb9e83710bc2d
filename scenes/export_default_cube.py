"""Writes default_cube.json (and default_cube_assets/, the cube as OBJ): Blender's startup scene — the
grey Principled cube at roughness 0.5, the 1000 W point light of radius 0.1 with soft falloff, the grey
world — exported by cudapt's own Blender exporter, so that the JSON-only tests (the GPU's among them)
render the scene Blender users start from. Needs bpy (pip install bpy==5.0.1):
python scenes/export_default_cube.py. The files it writes are committed; rerunning reproduces them."""
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def main():
    import cudapt
    import blender_scenes
    cudapt.register()
    blender_scenes.default_cube()
    scene = bpy.context.scene
    scene.cudapt.samples = 64
    bpy.ops.export_scene.cudapt(filepath=os.path.join(HERE, "default_cube.json"))
    cudapt.unregister()


if __name__ == "__main__":
    main()
