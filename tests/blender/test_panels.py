"""cudapt's Properties panels: each polls with the engine set (and not with another), draws into a recording
layout that checks every property it names exists, and together they show what the renderer reads."""
from types import SimpleNamespace

import bpy
import pytest

import blender_scenes
from cudapt.blender import properties
from cudapt.blender.ui import REPLACED, base, classes, render_panels


class RecordingLayout:
    """A stand-in for bpy's UILayout: notes each (data, property) drawn and fails on a property the data
    does not have; sub-layouts share the log."""

    def __init__(self, log):
        self.log = log
        self.active = self.enabled = True

    def prop(self, data, name, **_):
        assert name in data.bl_rna.properties, f"{type(data).__name__} has no property '{name}'"
        self.log.append((data, name))

    def template_list(self, _list_type, _id, data, name, active_data, active_name, **_):
        self.prop(data, name)
        self.prop(active_data, active_name)

    def template_ID(self, data, name, **_):
        self.prop(data, name)

    def template_node_view(self, tree, node, socket):
        assert socket.node == node and node.id_data == tree
        self.log.append((socket, "node_view"))

    def template_preview(self, data, **_):
        self.log.append((data, "preview"))

    def operator(self, idname, **_):
        assert hasattr(bpy.ops, idname.split(".")[0]), idname
        return SimpleNamespace()

    def _sub(self, *_, **__):
        return RecordingLayout(self.log)

    row = column = split = box = grid_flow = column_flow = _sub

    def label(self, **_):
        pass

    def separator(self, **_):
        pass

    def menu(self, *_, **__):
        pass


def shown(panel_cls, context) -> list:
    """The (data, property) pairs panel_cls draws (header and body) in context."""
    log = []
    layout = RecordingLayout(log)
    fake = SimpleNamespace(layout=layout, bl_space_type="PROPERTIES")
    if hasattr(panel_cls, "draw_header"):
        panel_cls.draw_header(fake, context)
    panel_cls.draw(fake, context)
    return log


def names(log, data=None) -> set:
    return {name for d, name in log if data is None or d == data}


@pytest.fixture
def scene():
    scene = blender_scenes.lamp_room(soft_falloff=True)
    scene.render.engine = "CUDAPT"
    return scene


def context_for(scene, obj=None, engine="CUDAPT"):
    obj = obj or next(o for o in scene.objects if o.type == "MESH")
    data = obj.data
    return SimpleNamespace(engine=engine, scene=scene, view_layer=scene.view_layers[0], world=scene.world,
                           object=obj, active_object=obj, material=obj.active_material,
                           material_slot=obj.material_slots[0] if obj.material_slots else None, space_data=None,
                           light=data if obj.type == "LIGHT" else None, camera=data if obj.type == "CAMERA" else None)


def panels(context_name):
    return [c for c in classes if c.bl_context == context_name]


def test_every_panel_polls_only_with_cudapt(scene):
    for obj in scene.objects:
        for c in classes:
            ours, other = context_for(scene, obj), context_for(scene, obj, engine="CYCLES")
            assert not c.poll(other), c.__name__
            if c.poll(ours):
                shown(c, ours)  # draws without error for this object
    meshes = context_for(scene)
    assert {c.__name__ for c in panels("material") if c.poll(meshes)} >= {
        "CUDAPT_PT_context_material", "CUDAPT_MATERIAL_PT_surface", "CUDAPT_MATERIAL_PT_settings"}


def test_blender_panels_cudapt_draws_itself_are_not_shown_twice():
    assert "CUDAPT" in bpy.types.DATA_PT_lens.COMPAT_ENGINES  # engine-neutral panels stay
    for name in REPLACED:
        assert "CUDAPT" not in getattr(bpy.types, name).COMPAT_ENGINES, name


def test_render_panels_show_every_setting(scene, monkeypatch):
    """Every scene.cudapt property is on a render panel; the CUDA schedule's only where CUDA renders."""
    fake_core = SimpleNamespace(cuda_compiled=lambda: True, cuda_devices=lambda: [{"index": 0, "name": "Test GPU"}],
                                embree_compiled=lambda: True)
    context = context_for(scene)
    schedule = render_panels.CUDAPT_RENDER_PT_sampling_tradeoffs_cuda
    scene.cudapt.device = "CPU"
    assert not schedule.poll(context)
    monkeypatch.setattr(base, "_core", fake_core)
    monkeypatch.setattr(render_panels, "_core", fake_core)
    assert not schedule.poll(context)
    scene.cudapt.device = "CUDA"
    assert schedule.poll(context)
    log = []
    for adaptive in (False, True):  # Min Samples is shown with adaptive sampling on, as in Cycles
        scene.cudapt.adaptive_sampling = adaptive
        log += [entry for c in panels("render") for entry in shown(c, context)]
    every = set(properties.CudaptSceneSettings.bl_rna.properties.keys()) - {"rna_type", "name"}
    assert every - names(log, scene.cudapt) == set()
    assert "film_transparent" in names(log, scene.render)


def test_bounce_and_exposure_fields_show_what_renders(scene):
    scene.cycles.max_bounces, scene.cycles.diffuse_bounces, scene.cycles.film_exposure = 2, 1, 2.0
    assert (scene.cudapt.max_bounces, scene.cudapt.diffuse_bounces, scene.cudapt.exposure) == (2, 1, 2.0)
    values = properties.settings_values(scene)
    assert (values["max_depth"], values["max_diffuse_bounces"], values["exposure"]) == (4, 1, 2.0)
    scene.cudapt.diffuse_bounces = 3  # set here: no longer follows Cycles
    scene.cycles.diffuse_bounces = 0
    assert scene.cudapt.diffuse_bounces == 3 and properties.settings_values(scene)["max_diffuse_bounces"] == 3


def test_adaptive_sampling_follows_cycles_and_stays_off_in_the_viewport(scene):
    scene.cycles.use_adaptive_sampling, scene.cycles.adaptive_threshold = True, 0.05
    scene.cycles.adaptive_min_samples = 24
    assert (scene.cudapt.adaptive_sampling, scene.cudapt.adaptive_min_samples) == (True, 24)
    assert scene.cudapt.adaptive_threshold == pytest.approx(0.05)
    values = properties.settings_values(scene)
    assert values["adaptive_sampling"] and values["adaptive_min_samples"] == 24
    assert not properties.settings_values(scene, preview=True)["adaptive_sampling"]
    scene.cycles.use_adaptive_sampling = False
    assert not properties.settings_values(scene)["adaptive_sampling"]


# What export/lights.py reads, per lamp type (and area shape).
LIGHT_READS = {"POINT": {"color", "energy", "shadow_soft_size", "use_soft_falloff", "use_shadow", "use_temperature",
                         "temperature"},
               "SPOT": {"color", "energy", "shadow_soft_size", "use_soft_falloff", "use_shadow", "spot_size",
                        "spot_blend"},
               "SUN": {"color", "energy", "angle", "use_shadow"},
               "AREA": {"color", "energy", "shape", "size", "size_y", "normalize", "use_shadow"}}


@pytest.mark.parametrize("kind", sorted(LIGHT_READS))
def test_light_panels_show_what_the_exporter_reads(scene, kind):
    lamp = bpy.data.lights.new("lamp", kind)
    if kind == "AREA":
        lamp.shape = "RECTANGLE"
    obj = bpy.data.objects.new("lamp", lamp)
    scene.collection.objects.link(obj)
    context = context_for(scene, obj)
    log = [entry for c in panels("data") if c.poll(context) for entry in shown(c, context)]
    assert LIGHT_READS[kind] <= names(log, lamp)
    assert "visible_camera" in names([e for c in panels("object") if c.poll(context) for e in shown(c, context)], obj)


def test_camera_object_and_view_layer_panels(scene):
    context = context_for(scene, scene.camera)
    log = [entry for c in panels("data") if c.poll(context) for entry in shown(c, context)]
    assert {"use_dof", "focus_object", "focus_distance", "aperture_fstop"} <= names(log, scene.camera.data.dof)
    mesh = context_for(scene)
    log = [entry for c in panels("object") if c.poll(mesh) for entry in shown(c, mesh)]
    assert {"hide_render", "visible_camera", "visible_diffuse", "visible_glossy", "visible_transmission",
            "visible_shadow"} <= names(log, mesh.object)
    log = [entry for c in panels("view_layer") for entry in shown(c, mesh)]
    assert {"use_pass_combined", "use_pass_z", "use_pass_normal"} <= names(log, mesh.view_layer)
    assert {"denoising_store_passes", "pass_debug_sample_count"} <= names(log)  # every pass frame.PASSES renders


def test_material_and_world_panels_draw_the_node_tree_cudapt_renders(scene):
    context = context_for(scene)
    mat = context.material
    log = [entry for c in panels("material") if c.poll(context) for entry in shown(c, context)]
    assert {"material_slots", "active_material_index", "active_material", "pass_index"} <= names(log)
    surfaces = [s for s, name in log if name == "node_view" and s.name == "Surface"]
    assert surfaces and surfaces[0].node.id_data == mat.node_tree
    # Two outputs: the one targeting Cycles is drawn, as it is the one rendered.
    eevee = mat.node_tree.nodes.new("ShaderNodeOutputMaterial")
    eevee.target, eevee.is_active_output = "EEVEE", True
    log = [entry for c in panels("material") if c.poll(context) for entry in shown(c, context)]
    assert all(s.node != eevee for s, name in log if name == "node_view")
    log = [entry for c in panels("world") if c.poll(context) for entry in shown(c, context)]
    assert any(name == "node_view" and s.node.type == "OUTPUT_WORLD" for s, name in log)
