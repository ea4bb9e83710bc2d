"""What the scripts that measure Blender's Cycles share (make_wavelength.py, make_sheen_albedo.py,
make_sheen_ltc.py): an empty Cycles scene whose pixels are each sampled at their centre, an orthographic
camera looking down -z, a sheen sphere, and a render read back as an array."""
import os

import bpy


def cycles_scene(width: int, height: int, samples: int):
    """An empty scene rendered by Cycles on the CPU: no denoising, no adaptive sampling, the Standard view,
    a point-sized pixel filter, a float EXR output."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device, scene.cycles.samples, scene.cycles.filter_width = "CPU", samples, 0.01
    scene.cycles.use_denoising = scene.cycles.use_adaptive_sampling = False
    scene.view_settings.view_transform = "Standard"
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = width, height, 100
    scene.render.image_settings.file_format, scene.render.image_settings.color_depth = "OPEN_EXR", "32"
    return scene


def ortho_camera(scene, scale: float, height: float) -> None:
    """An orthographic camera at (0, 0, height) looking down -z, scale units across."""
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    cam.data.type, cam.data.ortho_scale = "ORTHO", scale
    cam.location = (0.0, 0.0, height)
    scene.collection.objects.link(cam)
    scene.camera = cam


def world(scene, strength: float) -> None:
    """A uniform white world of the given strength (0: black)."""
    w = bpy.data.worlds.new("uniform")
    w.use_nodes = True
    w.node_tree.nodes["Background"].inputs["Color"].default_value = (1, 1, 1, 1)
    w.node_tree.nodes["Background"].inputs["Strength"].default_value = strength
    scene.world = w


def sheen_sphere(roughness: float) -> None:
    """A smooth unit sphere at the origin whose material is a white Microfiber Sheen BSDF."""
    bpy.ops.mesh.primitive_uv_sphere_add(radius=1.0, segments=256, ring_count=128)
    bpy.ops.object.shade_smooth()
    mat = bpy.data.materials.new("sheen")
    mat.use_nodes = True
    tree = mat.node_tree
    tree.nodes.clear()
    sheen, output = tree.nodes.new("ShaderNodeBsdfSheen"), tree.nodes.new("ShaderNodeOutputMaterial")
    sheen.distribution = "MICROFIBER"
    sheen.inputs["Color"].default_value = (1, 1, 1, 1)
    sheen.inputs["Roughness"].default_value = roughness
    tree.links.new(sheen.outputs[0], output.inputs["Surface"])
    bpy.context.active_object.data.materials.append(mat)


def render(scene, path: str):
    """The scene rendered into path (an EXR) and read back: (height, width, 3) linear RGB, row 0 at the top."""
    from cudapt.image_io import read_image
    scene.render.filepath = os.path.abspath(path)
    bpy.ops.render.render(write_still=True)
    return read_image(scene.render.filepath)[..., :3]
