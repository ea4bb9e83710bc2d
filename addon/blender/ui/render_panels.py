"""Render Properties and View Layer Properties, laid out as Cycles' are: Sampling (with the Speed /
Accuracy switches), Light Paths, Film, Performance; the view layer's Passes."""
import bpy

from ... import _core
from .base import CudaptPanel, draw_props, renders_on_cuda, setting_panel, split_layout, toggled_panel

# The speed/accuracy switches every backend honours, in groups (the CUDA schedule's have their own panel).
SAMPLING_SWITCHES = ("sampler", "seed", "anti_aliasing", "depth_of_field")
LIGHT_SWITCHES = ("next_event_estimation", "light_tree", "environment_sampling")
ROULETTE_SWITCHES = ("rr_start_depth", "rr_survival")
MATERIAL_SWITCHES = ("fresnel", "multiscatter_ggx")


class CUDAPT_RENDER_PT_sampling(CudaptPanel, bpy.types.Panel):
    bl_label = "Sampling"

    def draw(self, context):
        pass


CUDAPT_RENDER_PT_sampling_viewport = setting_panel("CUDAPT_RENDER_PT_sampling_viewport", "Viewport",
                                                   "CUDAPT_RENDER_PT_sampling", "viewport_samples", "Samples")
CUDAPT_RENDER_PT_sampling_viewport_denoise = toggled_panel(
    "CUDAPT_RENDER_PT_sampling_viewport_denoise", "Denoise", "CUDAPT_RENDER_PT_sampling_viewport", "viewport_denoise",
    ("viewport_denoise_input", "viewport_denoise_prefilter", "viewport_denoise_quality", "viewport_denoise_start_sample"),
    "Cycles' Viewport > Denoise: the checkbox in the header; the guiding passes, prefilter, quality and start "
    "sample below (each follows Cycles' value until set here).")


class CUDAPT_RENDER_PT_sampling_render(CudaptPanel, bpy.types.Panel):
    """Cycles' Render: Noise Threshold (adaptive sampling's checkbox and threshold), the samples (Max and
    Min with adaptive sampling), the Time Limit (each follows Cycles' value until set here), and beyond
    Cycles the Target Error."""
    bl_label = "Render"
    bl_parent_id = "CUDAPT_RENDER_PT_sampling"

    def draw(self, context):
        props = context.scene.cudapt
        layout = split_layout(self)
        row = layout.column(align=True, heading="Noise Threshold").row(align=True)
        row.prop(props, "adaptive_sampling", text="")
        threshold = row.row()
        threshold.active = props.adaptive_sampling
        threshold.prop(props, "adaptive_threshold", text="")
        column = layout.column(align=True)
        if props.adaptive_sampling:
            column.prop(props, "samples", text="Max Samples")
            column.prop(props, "adaptive_min_samples", text="Min Samples")
        else:
            column.prop(props, "samples")
        column.prop(props, "time_limit")
        column.prop(props, "target_error")


CUDAPT_RENDER_PT_sampling_render_denoise = toggled_panel(
    "CUDAPT_RENDER_PT_sampling_render_denoise", "Denoise", "CUDAPT_RENDER_PT_sampling_render", "denoise",
    ("denoise_prefilter", "denoise_quality"),
    "Cycles' Render > Denoise: the checkbox in the header, the prefilter and quality below (each follows "
    "Cycles' value until set here).")


class CUDAPT_RENDER_PT_sampling_tradeoffs(CudaptPanel, bpy.types.Panel):
    bl_label = "Speed / Accuracy"
    bl_parent_id = "CUDAPT_RENDER_PT_sampling"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        props = context.scene.cudapt
        layout = split_layout(self)
        draw_props(layout.column(), props, SAMPLING_SWITCHES)
        draw_props(layout.column(heading="Lights"), props, LIGHT_SWITCHES)
        col = layout.column()
        col.prop(props, "russian_roulette")
        sub = col.column(align=True)
        sub.active = props.russian_roulette
        draw_props(sub, props, ROULETTE_SWITCHES)
        draw_props(layout.column(heading="Materials"), props, MATERIAL_SWITCHES)


class CUDAPT_RENDER_PT_sampling_tradeoffs_cuda(CudaptPanel, bpy.types.Panel):
    """The wavefront schedule's switches: shown only where a render runs on a CUDA device."""
    bl_label = "CUDA Schedule"
    bl_parent_id = "CUDAPT_RENDER_PT_sampling_tradeoffs"

    @classmethod
    def poll(cls, context):
        return CudaptPanel.poll(context) and renders_on_cuda(context.scene)

    def draw(self, context):
        props = context.scene.cudapt
        layout = split_layout(self)
        col = layout.column()
        col.prop(props, "stream_compaction")
        sub = col.column()
        sub.active = props.stream_compaction
        draw_props(sub, props, ("compaction_threshold", "path_refill"))
        col = layout.column()
        col.prop(props, "sort_by_material")
        sub = col.column()
        sub.active = props.sort_by_material
        sub.prop(props, "sort_window")
        draw_props(layout.column(), props, ("material_queues", "kernel_specialization"))


class CUDAPT_RENDER_PT_light_paths(CudaptPanel, bpy.types.Panel):
    bl_label = "Light Paths"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        pass


class CUDAPT_RENDER_PT_light_paths_max_bounces(CudaptPanel, bpy.types.Panel):
    """The bounces as Cycles counts them; each shows Cycles' value until set here (what renders)."""
    bl_label = "Max Bounces"
    bl_parent_id = "CUDAPT_RENDER_PT_light_paths"

    def draw(self, context):
        props = context.scene.cudapt
        layout = split_layout(self)
        layout.column(align=True).prop(props, "max_bounces")
        draw_props(layout.column(align=True), props, ("diffuse_bounces", "glossy_bounces", "transmission_bounces"))
        layout.column(align=True).prop(props, "transparent_bounces")


class CUDAPT_RENDER_PT_light_paths_clamping(CudaptPanel, bpy.types.Panel):
    """Cycles' Direct and Indirect Light (each shows Cycles' value until set here), and the whole sample."""
    bl_label = "Clamping"
    bl_parent_id = "CUDAPT_RENDER_PT_light_paths"

    def draw(self, context):
        props = context.scene.cudapt
        column = split_layout(self).column(align=True)
        column.prop(props, "clamp_direct")
        column.prop(props, "clamp_indirect")
        column.prop(props, "sample_clamp", text="All Light")


class CUDAPT_RENDER_PT_light_paths_caustics(CudaptPanel, bpy.types.Panel):
    """Cycles' Caustics: Filter Glossy, Reflective and Refractive (each shows Cycles' value until set here)."""
    bl_label = "Caustics"
    bl_parent_id = "CUDAPT_RENDER_PT_light_paths"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        layout = split_layout(self)
        layout.prop(context.scene.cudapt, "filter_glossy")
        column = layout.column(heading="Caustics", align=True)
        column.prop(context.scene.cudapt, "caustics_reflective", text="Reflective")
        column.prop(context.scene.cudapt, "caustics_refractive", text="Refractive")


class CUDAPT_RENDER_PT_film(CudaptPanel, bpy.types.Panel):
    bl_label = "Film"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        split_layout(self).prop(context.scene.cudapt, "exposure")


class CUDAPT_RENDER_PT_film_transparency(CudaptPanel, bpy.types.Panel):
    bl_label = "Transparent"
    bl_parent_id = "CUDAPT_RENDER_PT_film"

    def draw_header(self, context):
        self.layout.prop(context.scene.render, "film_transparent", text="")

    def draw(self, context):
        layout = split_layout(self)
        layout.active = context.scene.render.film_transparent
        layout.label(text="The world lights the scene but is not seen behind it")


class CUDAPT_RENDER_PT_performance(CudaptPanel, bpy.types.Panel):
    bl_label = "Performance"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        props = context.scene.cudapt
        layout = split_layout(self)
        layout.prop(props, "device")
        if props.device == "CPU":
            return
        devices = _core.cuda_devices() if _core.cuda_compiled() else []
        if not devices:
            layout.label(text="No CUDA device: the CPU renders", icon="INFO")
            return
        if props.device == "CUDA":
            layout.prop(props, "cuda_devices")
        col = layout.column(align=True)
        for d in devices:
            col.label(text=f"cuda:{d['index']}: {d['name']}")


CUDAPT_RENDER_PT_performance_threads = setting_panel("CUDAPT_RENDER_PT_performance_threads", "Threads",
                                                     "CUDAPT_RENDER_PT_performance", "threads")


class CUDAPT_RENDER_PT_performance_acceleration_structure(CudaptPanel, bpy.types.Panel):
    """Cycles' Performance > Acceleration Structure: here the CPU's mesh BVHs."""
    bl_label = "Acceleration Structure"
    bl_parent_id = "CUDAPT_RENDER_PT_performance"

    def draw(self, context):
        layout = split_layout(self)
        row = layout.row()
        row.active = _core.embree_compiled()
        row.prop(context.scene.cudapt, "embree")
        if not _core.embree_compiled():
            layout.label(text="This build has no Embree: the CPU traces the shared BVH", icon="INFO")


class CUDAPT_RENDER_PT_performance_final_render(CudaptPanel, bpy.types.Panel):
    bl_label = "Final Render"
    bl_parent_id = "CUDAPT_RENDER_PT_performance"

    def draw(self, context):
        props = context.scene.cudapt
        layout = split_layout(self)
        layout.prop(props, "progressive")
        sub = layout.column()
        sub.active = not props.progressive
        sub.prop(props, "tile_size")


class CUDAPT_RENDER_PT_passes(CudaptPanel, bpy.types.Panel):
    bl_label = "Passes"
    bl_context = "view_layer"

    def draw(self, context):
        pass


class CUDAPT_RENDER_PT_passes_data(CudaptPanel, bpy.types.Panel):
    """The passes cudapt renders beside Combined (engine.PASSES)."""
    bl_label = "Data"
    bl_context = "view_layer"
    bl_parent_id = "CUDAPT_RENDER_PT_passes"

    def draw(self, context):
        view_layer = context.view_layer
        col = split_layout(self).column(heading="Include", align=True)
        draw_props(col, view_layer, ("use_pass_combined", "use_pass_z", "use_pass_normal"))
        cycles = getattr(view_layer, "cycles", None)
        if cycles is not None:  # Denoising Data is Cycles' view-layer setting: there only with Cycles' add-on
            col.prop(cycles, "denoising_store_passes", text="Denoising Data")
            # Cycles' debug pass of adaptive sampling; cudapt writes its Noise pass with it
            col.prop(cycles, "pass_debug_sample_count", text="Sample Count and Noise")


classes = (CUDAPT_RENDER_PT_sampling, CUDAPT_RENDER_PT_sampling_viewport, CUDAPT_RENDER_PT_sampling_viewport_denoise,
           CUDAPT_RENDER_PT_sampling_render,
           CUDAPT_RENDER_PT_sampling_render_denoise,
           CUDAPT_RENDER_PT_sampling_tradeoffs, CUDAPT_RENDER_PT_sampling_tradeoffs_cuda, CUDAPT_RENDER_PT_light_paths,
           CUDAPT_RENDER_PT_light_paths_max_bounces, CUDAPT_RENDER_PT_light_paths_clamping,
           CUDAPT_RENDER_PT_light_paths_caustics, CUDAPT_RENDER_PT_film,
           CUDAPT_RENDER_PT_film_transparency, CUDAPT_RENDER_PT_performance, CUDAPT_RENDER_PT_performance_threads,
           CUDAPT_RENDER_PT_performance_acceleration_structure,
           CUDAPT_RENDER_PT_performance_final_render, CUDAPT_RENDER_PT_passes, CUDAPT_RENDER_PT_passes_data)
