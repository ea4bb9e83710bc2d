"""File > Export > cudapt scene (.json): the SceneDescription with its meshes and maps beside it, for
`python -m cudapt render` on a machine without Blender."""
import bpy
from bpy_extras.io_utils import ExportHelper

from .. import scene_json
from .frame import prepare_frame

# Settings of the machine that renders, not of the picture: the exported scene leaves them to its renderer.
MACHINE_SETTINGS = ("device", "threads")


class CUDAPT_OT_export_scene(bpy.types.Operator, ExportHelper):
    bl_idname = "export_scene.cudapt"
    bl_label = "Export cudapt scene"
    bl_description = "Write the scene as a cudapt JSON file (meshes as OBJ, environment as EXR, beside it)"
    filename_ext = ".json"
    filter_glob: bpy.props.StringProperty(default="*.json", options={"HIDDEN"})

    def execute(self, context):
        frame = prepare_frame(context.evaluated_depsgraph_get())
        for message in frame.warnings:
            self.report({"WARNING"}, message)
        desc = frame.description
        # Every setting that makes the picture (bounces per kind, film, clamps, sampler, ...), so that the
        # file renders what F12 renders.
        desc.settings = {name: value for name, value in frame.values.items() if name not in MACHINE_SETTINGS}
        scene_json.write(desc, self.filepath)
        return {"FINISHED"}


def menu_export(self, context):
    self.layout.operator(CUDAPT_OT_export_scene.bl_idname, text="cudapt scene (.json)")


def register():
    bpy.utils.register_class(CUDAPT_OT_export_scene)
    bpy.types.TOPBAR_MT_file_export.append(menu_export)


def unregister():
    bpy.types.TOPBAR_MT_file_export.remove(menu_export)
    bpy.utils.unregister_class(CUDAPT_OT_export_scene)
