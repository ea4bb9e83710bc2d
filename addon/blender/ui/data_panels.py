"""Light, Camera and Object Properties: every lamp, lens and visibility setting the exporter reads
(export/lights.py, export/camera.py, export/visibility.py), per type."""
import bpy

from .base import CudaptPanel, draw_props, panel_for, preview_panel, split_layout


LightPanel = panel_for("light", "data")
CUDAPT_LIGHT_PT_preview = preview_panel("CUDAPT_LIGHT_PT_preview", LightPanel, "light")


class CUDAPT_LIGHT_PT_light(LightPanel, bpy.types.Panel):
    bl_label = "Light"

    def draw(self, context):
        light = context.light
        self.layout.row().prop(light, "type", expand=True)
        layout = split_layout(self)
        if hasattr(light, "use_temperature"):  # Blender 4.5+: a blackbody colour the Color tints
            row = layout.row(heading="Temperature")
            row.prop(light, "use_temperature", text="")
            sub = row.row()
            sub.active = light.use_temperature
            sub.prop(light, "temperature", text="")
        layout.prop(light, "color", text="Tint" if getattr(light, "use_temperature", False) else "Color")
        col = layout.column()
        col.prop(light, "energy")
        if hasattr(light, "exposure"):  # Blender 4.5+
            col.prop(light, "exposure")
        if light.type == "AREA" and hasattr(light, "normalize"):
            col.prop(light, "normalize")
        col = layout.column()
        if light.type in {"POINT", "SPOT"}:
            col.prop(light, "shadow_soft_size", text="Radius")
            col.prop(light, "use_soft_falloff")
        elif light.type == "SUN":
            col.prop(light, "angle")
        elif light.type == "AREA":
            col.prop(light, "shape")
            sub = col.column(align=True)
            if light.shape in {"SQUARE", "DISK"}:
                sub.prop(light, "size")
            else:
                sub.prop(light, "size", text="Size X")
                sub.prop(light, "size_y", text="Y")


class CUDAPT_LIGHT_PT_beam_shape(LightPanel, bpy.types.Panel):
    bl_label = "Beam Shape"
    bl_parent_id = "CUDAPT_LIGHT_PT_light"

    @classmethod
    def poll(cls, context):
        return super().poll(context) and context.light.type == "SPOT"

    def draw(self, context):
        light = context.light
        col = split_layout(self).column()
        col.prop(light, "spot_size", text="Angle")
        col.prop(light, "spot_blend", text="Blend", slider=True)
        col.prop(light, "show_cone")


class CUDAPT_LIGHT_PT_settings(LightPanel, bpy.types.Panel):
    bl_label = "Settings"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        split_layout(self).prop(context.light, "use_shadow", text="Cast Shadow")


class CUDAPT_CAMERA_PT_dof(panel_for("camera", "data"), bpy.types.Panel):
    bl_label = "Depth of Field"

    def draw_header(self, context):
        self.layout.prop(context.camera.dof, "use_dof", text="")

    def draw(self, context):
        dof = context.camera.dof
        layout = split_layout(self)
        layout.active = dof.use_dof
        col = layout.column()
        col.prop(dof, "focus_object", text="Focus on Object")
        sub = col.row()
        sub.active = dof.focus_object is None
        sub.prop(dof, "focus_distance", text="Focus Distance")
        layout.prop(dof, "aperture_fstop")


class CUDAPT_OBJECT_PT_visibility(panel_for("object", "object"), bpy.types.Panel):
    bl_label = "Visibility"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        ob = context.object
        layout = split_layout(self)
        layout.prop(ob, "hide_select", text="Selectable", invert_checkbox=True, toggle=False)
        col = layout.column(heading="Show In")
        col.prop(ob, "hide_viewport", text="Viewports", invert_checkbox=True, toggle=False)
        col.prop(ob, "hide_render", text="Renders", invert_checkbox=True, toggle=False)


class CUDAPT_OBJECT_PT_visibility_ray_visibility(CudaptPanel, bpy.types.Panel):
    """The rays cudapt tells apart: camera, shadow, and those surfaces scatter (diffuse, glossy and
    transmission, honoured together)."""
    bl_label = "Ray Visibility"
    bl_parent_id = "CUDAPT_OBJECT_PT_visibility"
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        ob = context.object
        return ob is not None and ob.type in {"MESH", "CURVE", "SURFACE", "META", "FONT", "LIGHT"} and \
            CudaptPanel.poll(context)

    def draw(self, context):
        ob = context.object
        col = split_layout(self).column()
        col.prop(ob, "visible_camera", text="Camera")
        if ob.type == "LIGHT":
            return  # a lamp's other ray flags are not modelled (the export says so)
        draw_props(col, ob, ("visible_diffuse", "visible_glossy", "visible_transmission"))
        col.prop(ob, "visible_shadow", text="Shadow")


classes = (CUDAPT_LIGHT_PT_preview, CUDAPT_LIGHT_PT_light, CUDAPT_LIGHT_PT_beam_shape, CUDAPT_LIGHT_PT_settings,
           CUDAPT_CAMERA_PT_dof, CUDAPT_OBJECT_PT_visibility, CUDAPT_OBJECT_PT_visibility_ray_visibility)
