"""cudapt: a physically based path tracer for Blender, with a CPU and a CUDA backend.

`import cudapt` works without Blender; the add-on's Blender parts live in `cudapt.blender`.
"""
from ._core import DeviceError, Error, RenderSettings, SceneError
from .scene import Camera, Instance, Material, Mesh, SceneDescription, World
from .warnings import SceneWarning

__version__ = "0.4.8"


def register():
    """Registers the Blender render engine, its settings and panels (needs bpy)."""
    from . import blender
    blender.register()


def unregister():
    from . import blender
    blender.unregister()

__all__ = [
    "Camera", "DeviceError", "Error", "Instance", "Material", "Mesh", "RenderSettings", "SceneDescription",
    "SceneError", "SceneWarning", "World", "register", "unregister",
]
