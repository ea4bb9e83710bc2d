"""What every cudapt panel shares: the Properties editor, shown only while cudapt is the render engine."""
import bpy

from ... import _core


class CudaptPanel:
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"CUDAPT"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES


def renders_on_cuda(scene) -> bool:
    """Whether a render of scene would run on a CUDA device (the CUDA-only switches apply)."""
    return scene.cudapt.device != "CPU" and _core.cuda_compiled() and bool(_core.cuda_devices())


def draw_props(layout, data, names, **kwargs):
    for name in names:
        layout.prop(data, name, **kwargs)


def split_layout(panel):
    """The panel's layout in Blender's label | value columns."""
    layout = panel.layout
    layout.use_property_split = True
    layout.use_property_decorate = False
    return layout


def panel_for(attribute: str, context: str):
    """A panel base for a Properties tab, shown while context.<attribute> (a light, a world, ...) exists."""
    class DataPanel(CudaptPanel):
        bl_context = context

        @classmethod
        def poll(cls, ctx):
            return getattr(ctx, attribute, None) is not None and CudaptPanel.poll(ctx)
    return DataPanel


def preview_panel(name: str, base, attribute: str):
    """The Preview panel (a thumbnail rendered by the engine) of context.<attribute>."""
    def draw(self, context):
        self.layout.template_preview(getattr(context, attribute))
    return type(name, (base, bpy.types.Panel), {"bl_label": "Preview", "bl_options": {"DEFAULT_CLOSED"}, "draw": draw})


def toggled_panel(name: str, label: str, parent: str, toggle: str, props: tuple, doc: str):
    """A closed subpanel with the scene.cudapt checkbox `toggle` in its header and the settings `props`
    below, greyed while it is off (Cycles' Denoise panels)."""
    def draw_header(self, ctx):
        self.layout.prop(ctx.scene.cudapt, toggle, text="")

    def draw(self, ctx):
        layout = split_layout(self)
        layout.active = getattr(ctx.scene.cudapt, toggle)
        draw_props(layout.column(), ctx.scene.cudapt, props)
    return type(name, (CudaptPanel, bpy.types.Panel),
                {"__doc__": doc, "bl_label": label, "bl_parent_id": parent, "bl_options": {"DEFAULT_CLOSED"},
                 "draw_header": draw_header, "draw": draw})


def setting_panel(name: str, label: str, parent: str, prop: str, text: str | None = None, context: str = "render"):
    """A subpanel holding one scene.cudapt setting."""
    def draw(self, ctx):
        split_layout(self).prop(ctx.scene.cudapt, prop, **({"text": text} if text else {}))
    return type(name, (CudaptPanel, bpy.types.Panel),
                {"bl_label": label, "bl_parent_id": parent, "bl_context": context, "draw": draw})
