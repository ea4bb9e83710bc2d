"""Material and World Properties: the material slots, previews, and the Surface drawn from the node tree
the renderer compiles (the output targeting Cycles, as export/shader_nodes.output_node picks it)."""
import bpy

from ..export.shader_nodes import output_node
from .base import CudaptPanel, panel_for, preview_panel, split_layout


def panel_node_draw(layout, id_data, output_type, input_name) -> bool:
    """The node view of id_data's output input_name (a socket of the output cudapt renders); False where
    there is no node tree to show, so the caller draws the plain colour instead."""
    tree = id_data.node_tree if id_data.use_nodes else None
    if tree is None:
        return False
    node = output_node(tree, output_type)
    if node is None:
        layout.label(text="No output node for Cycles or All")
        return True
    socket = node.inputs.get(input_name)
    if socket is None:
        layout.label(text="Incompatible output node")
    else:
        layout.template_node_view(tree, node, socket)
    return True


class MaterialPanel(panel_for("material", "material")):
    @classmethod
    def poll(cls, context):
        return super().poll(context) and not context.material.grease_pencil


class CUDAPT_PT_context_material(CudaptPanel, bpy.types.Panel):
    """The object's material slots and the active slot's material, as in every engine's Material tab."""
    bl_label = ""
    bl_context = "material"
    bl_options = {"HIDE_HEADER"}

    @classmethod
    def poll(cls, context):
        ob = context.active_object
        if ob is not None and ob.type == "GREASEPENCIL":
            return False
        return (context.material or context.object) and CudaptPanel.poll(context)

    def draw(self, context):
        layout = self.layout
        ob, slot = context.object, context.material_slot
        if ob:
            sortable = len(ob.material_slots) > 1
            row = layout.row()
            row.template_list("MATERIAL_UL_matslots", "", ob, "material_slots", ob, "active_material_index",
                              rows=4 if sortable else 3)
            col = row.column(align=True)
            col.operator("object.material_slot_add", icon="ADD", text="")
            col.operator("object.material_slot_remove", icon="REMOVE", text="")
            col.separator()
            col.menu("MATERIAL_MT_context_menu", icon="DOWNARROW_HLT", text="")
            if sortable:
                col.separator()
                col.operator("object.material_slot_move", icon="TRIA_UP", text="").direction = "UP"
                col.operator("object.material_slot_move", icon="TRIA_DOWN", text="").direction = "DOWN"
            if ob.mode == "EDIT":
                row = layout.row(align=True)
                row.operator("object.material_slot_assign", text="Assign")
                row.operator("object.material_slot_select", text="Select")
                row.operator("object.material_slot_deselect", text="Deselect")
            row = layout.row()
            row.template_ID(ob, "active_material", new="material.new")
            if slot:
                row.prop(slot, "link", text="", icon="MESH_DATA" if slot.link == "DATA" else "OBJECT_DATA",
                         icon_only=True)
        elif context.material:
            layout.template_ID(context.space_data, "pin_id")


CUDAPT_MATERIAL_PT_preview = preview_panel("CUDAPT_MATERIAL_PT_preview", MaterialPanel, "material")


def surface_panel(name: str, base, attribute: str, output_type: str, plain_colour: str):
    """The Surface panel of context.<attribute>: its node tree's output as cudapt renders it, or the plain
    colour it renders without nodes."""
    def draw(self, context):
        layout = split_layout(self)
        data = getattr(context, attribute)
        if not panel_node_draw(layout, data, output_type, "Surface"):
            layout.prop(data, plain_colour)
    return type(name, (base, bpy.types.Panel), {"bl_label": "Surface", "draw": draw})


CUDAPT_MATERIAL_PT_surface = surface_panel("CUDAPT_MATERIAL_PT_surface", MaterialPanel, "material", "OUTPUT_MATERIAL",
                                           "diffuse_color")


def ignored_socket_panel(name: str, socket: str, note: str):
    """Volume and Displacement: shown so a Cycles material can still be edited; cudapt ignores them (the
    export warns) and says so."""
    def draw(self, context):
        layout = split_layout(self)
        layout.label(text=note, icon="INFO")
        panel_node_draw(layout, context.material, "OUTPUT_MATERIAL", socket)
    return type(name, (MaterialPanel, bpy.types.Panel), {"bl_label": socket, "bl_options": {"DEFAULT_CLOSED"},
                                                          "draw": draw})


CUDAPT_MATERIAL_PT_volume = ignored_socket_panel("CUDAPT_MATERIAL_PT_volume", "Volume", "cudapt does not render volumes")
CUDAPT_MATERIAL_PT_displacement = ignored_socket_panel("CUDAPT_MATERIAL_PT_displacement", "Displacement",
                                                       "cudapt does not displace surfaces")


class CUDAPT_MATERIAL_PT_settings(MaterialPanel, bpy.types.Panel):
    bl_label = "Settings"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        split_layout(self).prop(context.material, "pass_index")  # Object Info's Material Index


WorldPanel = panel_for("world", "world")
CUDAPT_WORLD_PT_preview = preview_panel("CUDAPT_WORLD_PT_preview", WorldPanel, "world")


CUDAPT_WORLD_PT_surface = surface_panel("CUDAPT_WORLD_PT_surface", WorldPanel, "world", "OUTPUT_WORLD", "color")


classes = (CUDAPT_PT_context_material, CUDAPT_MATERIAL_PT_preview, CUDAPT_MATERIAL_PT_surface,
           CUDAPT_MATERIAL_PT_volume, CUDAPT_MATERIAL_PT_displacement, CUDAPT_MATERIAL_PT_settings,
           CUDAPT_WORLD_PT_preview, CUDAPT_WORLD_PT_surface)
