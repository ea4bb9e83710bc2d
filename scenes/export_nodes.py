"""Writes nodes.json (and nodes_assets/): blender_scenes.shader_nodes(), node-graph materials compiled
into shader programs by cudapt's own Blender exporter, so that the JSON-only tests (the GPU's
CPU-vs-CUDA agreement among them) render programs too. Needs bpy (pip install bpy==5.0.1):
python scenes/export_nodes.py. The files it writes are committed; rerunning reproduces them."""
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def main():
    import cudapt
    import blender_scenes
    cudapt.register()
    blender_scenes.shader_nodes()
    scene = bpy.context.scene
    scene.cudapt.samples = 64
    bpy.ops.export_scene.cudapt(filepath=os.path.join(HERE, "nodes.json"))
    cudapt.unregister()


if __name__ == "__main__":
    main()
