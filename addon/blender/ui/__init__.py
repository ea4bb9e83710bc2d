"""cudapt's Properties panels, laid out and named as Cycles' (intern/cycles/blender/addon/ui.py), and
Blender's engine-neutral panels (those listing BLENDER_RENDER) shown beside them, as Cycles does; the
few of those whose body other engines draw (the lamp's, the object's visibility) are ours instead."""
import bpy

from . import data_panels, render_panels, shading_panels

classes = render_panels.classes + shading_panels.classes + data_panels.classes

# Blender panels cudapt draws itself: their bodies are drawn for EEVEE or Workbench only.
REPLACED = {"DATA_PT_light", "DATA_PT_spot", "DATA_PT_preview", "OBJECT_PT_visibility"}


def compatible_panels():
    """Blender's standard panels (lens, output, format, ...) that serve any engine listing BLENDER_RENDER.
    Copies of a panel (the node editor's) share its set of engines, so the replaced ones are told apart by
    their sets."""
    replaced = [getattr(bpy.types, name).COMPAT_ENGINES for name in REPLACED]
    for name in dir(bpy.types):
        panel = getattr(bpy.types, name)
        engines = getattr(panel, "COMPAT_ENGINES", None)
        if isinstance(engines, set) and "BLENDER_RENDER" in engines and not any(engines is r for r in replaced):
            yield panel


def register():
    for c in classes:
        bpy.utils.register_class(c)
    for panel in compatible_panels():
        panel.COMPAT_ENGINES.add("CUDAPT")


def unregister():
    for panel in compatible_panels():
        panel.COMPAT_ENGINES.discard("CUDAPT")
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
