import os
import sys

import pytest

bpy = pytest.importorskip("bpy", reason="Blender's bpy module is not installed (pip install bpy==5.0.1, Python 3.11)")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scenes"))


@pytest.fixture(scope="session", autouse=True)
def registered():
    import cudapt
    cudapt.register()
    yield
    cudapt.unregister()


def render_to_array(tmp_path, scene, engine="CUDAPT", name="out"):
    """Renders the scene with bpy.ops.render.render into a float EXR and reads it back (row 0 at the top)."""
    from cudapt.image_io import read_image
    scene.render.engine = engine
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    path = str(tmp_path / f"{name}.exr")
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    return read_image(path)
