"""Render Properties panels for cudapt's settings."""
import bpy

from .. import _core


class CUDAPT_PT_render(bpy.types.Panel):
    bl_label = "cudapt"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"CUDAPT"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        props = context.scene.cudapt
        layout.prop(props, "device")
        devices = _core.cuda_devices()
        if props.device != "CPU":
            if devices:
                if props.device == "CUDA":
                    layout.prop(props, "cuda_devices")
                for d in devices:
                    layout.label(text=f"cuda:{d['index']}: {d['name']}")
            else:
                layout.label(text="No CUDA device: the CPU renders")
        col = layout.column(align=True)
        col.prop(props, "samples")
        col.prop(props, "viewport_samples")
        col = layout.column(align=True)
        for name in ("max_bounces", "diffuse_bounces", "glossy_bounces", "transmission_bounces"):
            col.prop(props, name)
        layout.prop(props, "seed")
        layout.prop(props, "progressive")
        if not props.progressive:
            layout.prop(props, "tile_size")


class CUDAPT_PT_tradeoffs(bpy.types.Panel):
    bl_label = "Speed / Accuracy"
    bl_parent_id = "CUDAPT_PT_render"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    bl_options = {"DEFAULT_CLOSED"}
    COMPAT_ENGINES = {"CUDAPT"}

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        props = context.scene.cudapt
        for name in ("sampler", "next_event_estimation", "environment_sampling", "anti_aliasing", "depth_of_field",
                     "russian_roulette", "rr_start_depth", "rr_survival", "fresnel", "sample_clamp", "stream_compaction",
                     "compaction_threshold", "sort_by_material", "sort_window", "material_queues", "path_refill", "kernel_specialization", "threads"):
            layout.prop(props, name)


classes = (CUDAPT_PT_render, CUDAPT_PT_tradeoffs)


def register():
    for c in classes:
        bpy.utils.register_class(c)


def unregister():
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
