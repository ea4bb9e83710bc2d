"""Scripts that build the .blend test scenes with bpy (run inside Blender or with the bpy module).
Each function resets to an empty file and builds one scene; save() writes it as a .blend."""
import math

import bpy


def _reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 64, 48, 100
    return scene


def _material(name, shader="BSDF_PRINCIPLED", inputs=None):
    """A material whose output is one shader node; inputs maps socket names to values."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    out = next(n for n in nodes if n.type == "OUTPUT_MATERIAL")
    for n in list(nodes):
        if n.name != out.name:
            nodes.remove(n)
    node = nodes.new({"BSDF_PRINCIPLED": "ShaderNodeBsdfPrincipled", "BSDF_DIFFUSE": "ShaderNodeBsdfDiffuse",
                      "BSDF_GLASS": "ShaderNodeBsdfGlass", "BSDF_GLOSSY": "ShaderNodeBsdfGlossy",
                      "EMISSION": "ShaderNodeEmission", "BSDF_TOON": "ShaderNodeBsdfToon",
                      "BSDF_SHEEN": "ShaderNodeBsdfSheen",
                      "SUBSURFACE_SCATTERING": "ShaderNodeSubsurfaceScattering"}[shader])
    for k, v in (inputs or {}).items():
        node.inputs[k].default_value = v
    mat.node_tree.links.new(node.outputs[0], out.inputs["Surface"])
    return mat


def _world(scene, color=(0.5, 0.5, 0.5), strength=1.0, image_path=None, rotation_z=0.0):
    world = bpy.data.worlds.new("World")
    scene.world = world
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    bg = next(n for n in nodes if n.type == "BACKGROUND")
    bg.inputs["Color"].default_value = (*color, 1.0)
    bg.inputs["Strength"].default_value = strength
    if image_path:
        tex = nodes.new("ShaderNodeTexEnvironment")
        tex.image = bpy.data.images.load(image_path, check_existing=True)
        mapping = nodes.new("ShaderNodeMapping")
        coords = nodes.new("ShaderNodeTexCoord")
        mapping.inputs["Rotation"].default_value = (0.0, 0.0, rotation_z)
        links.new(coords.outputs["Generated"], mapping.inputs["Vector"])
        links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
        links.new(tex.outputs["Color"], bg.inputs["Color"])
    return world


def _camera(scene, location, target=(0, 0, 0), lens=50.0):
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(cam)
    cam.location = location
    direction = [t - l for t, l in zip(target, location)]
    import mathutils
    cam.rotation_euler = mathutils.Vector(direction).to_track_quat("-Z", "Y").to_euler()
    cam.data.lens = lens
    scene.camera = cam
    return cam


def _add(primitive, name, material=None, **kwargs):
    getattr(bpy.ops.mesh, f"primitive_{primitive}_add")(**kwargs)
    obj = bpy.context.active_object
    obj.name = name
    if material is not None:
        obj.data.materials.append(material)
    return obj


def world_lit():
    """A diffuse sphere on a plane under a uniform grey world: brightness checks against Cycles."""
    scene = _reset()
    _world(scene, color=(0.6, 0.6, 0.6), strength=1.0)
    _add("uv_sphere", "Ball", _material("clay", "BSDF_DIFFUSE", {"Color": (0.8, 0.4, 0.2, 1)}),
         segments=48, ring_count=24, radius=1.0, location=(0, 0, 1))
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.7, 0.7, 0.7, 1)}), size=10)
    _camera(scene, (0, -7, 3), (0, 0, 0.8))
    return scene


def emitter_glass_mirror():
    """An emissive panel lighting a glass sphere and a mirror block in a black world."""
    scene = _reset()
    _world(scene, color=(0.0, 0.0, 0.0))
    panel = _add("plane", "Panel", _material("light", "EMISSION", {"Color": (1, 0.9, 0.8, 1), "Strength": 8.0}),
                 size=2, location=(0, 0, 4))
    panel.rotation_euler = (math.pi, 0, 0)
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.8, 0.8, 0.8, 1)}), size=12)
    _add("uv_sphere", "Glass", _material("glass", "BSDF_GLASS", {"IOR": 1.5, "Roughness": 0.0}), radius=0.8,
         location=(-1, 0, 0.8))
    _add("cube", "Mirror", _material("mirror", "BSDF_GLOSSY", {"Roughness": 0.0}), size=1.2, location=(1.2, 0.5, 0.6))
    _camera(scene, (0, -6, 2.5), (0, 0, 0.7))
    return scene


def instances_and_modifiers():
    """Linked duplicates of one mesh (shared, not copied) and a subdivided, bevelled object."""
    scene = _reset()
    _world(scene, color=(0.4, 0.45, 0.5))
    base = _add("ico_sphere", "Base", _material("white", inputs={"Base Color": (0.8, 0.8, 0.8, 1)}), subdivisions=2,
                radius=0.4, location=(-2, 0, 0.4))
    for k in range(1, 5):
        dup = base.copy()  # shares base.data
        dup.location = (-2 + k, 0, 0.4)
        scene.collection.objects.link(dup)
    cube = _add("cube", "Smooth", _material("blue", inputs={"Base Color": (0.2, 0.3, 0.8, 1)}), size=1.0, location=(0, 2, 0.5))
    cube.modifiers.new("bevel", "BEVEL").width = 0.1
    cube.modifiers.new("subsurf", "SUBSURF").levels = 2
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.6, 0.6, 0.6, 1)}), size=10)
    _camera(scene, (0, -7, 3), (0, 0.5, 0.5))
    return scene


def hdri_lit(image_path):
    """A sphere and a mirror ball lit by an environment texture with a Mapping rotation."""
    scene = _reset()
    _world(scene, image_path=image_path, strength=1.0, rotation_z=0.5)
    _add("uv_sphere", "Ball", _material("clay", "BSDF_DIFFUSE", {"Color": (0.8, 0.8, 0.8, 1)}), radius=0.8, location=(-1, 0, 0.8))
    _add("uv_sphere", "Chrome", _material("chrome", "BSDF_GLOSSY", {"Roughness": 0.0}), radius=0.8, location=(1, 0, 0.8))
    _camera(scene, (0, -6, 1.5), (0, 0, 0.8))
    return scene


def _lamp(scene, kind, name, location, rotation=(0.0, 0.0, 0.0), **settings):
    light = bpy.data.lights.new(name, kind)
    for k, v in settings.items():
        setattr(light, k, v)
    obj = bpy.data.objects.new(name, light)
    obj.location, obj.rotation_euler = location, rotation
    scene.collection.objects.link(obj)
    return obj


def lamp_room(soft_falloff=True):
    """A room lit only by lamps: a point light near a wall (where soft falloff matters), a spot, a
    rectangular area light in the ceiling and a sun through the open front. Diffuse surfaces only."""
    scene = _reset()
    _world(scene, color=(0.0, 0.0, 0.0))
    walls = _material("walls", "BSDF_DIFFUSE", {"Color": (0.75, 0.72, 0.7, 1)})
    bpy.ops.mesh.primitive_cube_add(size=6, location=(0, 0, 3))
    room = bpy.context.active_object
    room.name = "Room"
    room.data.materials.append(walls)
    import bmesh
    bm = bmesh.new()
    bm.from_mesh(room.data)
    bmesh.ops.delete(bm, geom=[f for f in bm.faces if f.normal.y < -0.5], context="FACES")  # open to the camera
    bm.to_mesh(room.data)
    bm.free()
    _add("uv_sphere", "Ball", _material("clay", "BSDF_DIFFUSE", {"Color": (0.8, 0.3, 0.2, 1)}), radius=0.8,
         location=(0.8, 0.5, 0.8))
    _lamp(scene, "POINT", "Bulb", (-2.2, 1.5, 1.2), energy=300.0, shadow_soft_size=0.4, use_soft_falloff=soft_falloff)
    _lamp(scene, "SPOT", "Spot", (2.0, -1.0, 5.0), rotation=(0.5, 0.3, 0.0), energy=500.0, spot_size=0.9,
          spot_blend=0.3, shadow_soft_size=0.1, use_soft_falloff=soft_falloff)
    _lamp(scene, "AREA", "Panel", (0.0, 1.0, 5.9), shape="RECTANGLE", size=1.5, size_y=0.6, energy=200.0)
    _lamp(scene, "SUN", "Sun", (0, -5, 5), rotation=(-1.1, 0.0, 0.3), energy=2.0, angle=0.1)
    _camera(scene, (0, -9, 3), (0, 0, 2.5), lens=30.0)
    return scene


def default_cube():
    """Blender's startup scene: the grey Principled cube (roughness 0.5), a 1000 W point light of
    radius 0.1 with soft falloff, the grey world."""
    bpy.ops.wm.read_factory_settings(use_empty=False)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 64, 36, 100
    return scene


def rough_metal_and_glass(distribution="MULTI_GGX"):
    """A rough gold-coloured metal sphere (Principled) and a rough glass sphere on a diffuse floor, under an
    area light and a dim world; distribution: the microfacet model both use (Blender's default
    Multiscatter GGX, or GGX)."""
    scene = _reset()
    _world(scene, color=(0.05, 0.06, 0.08))
    _add("uv_sphere", "Metal", _material("metal", inputs={"Base Color": (0.9, 0.6, 0.3, 1), "Metallic": 1.0,
                                                          "Roughness": 0.4}),
         segments=48, ring_count=24, radius=0.8, location=(-1, 0, 0.8))
    _add("uv_sphere", "Glass", _material("glass", "BSDF_GLASS", {"IOR": 1.5, "Roughness": 0.3}),
         segments=48, ring_count=24, radius=0.8, location=(1, 0, 0.8))
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.6, 0.6, 0.6, 1)}), size=12)
    for obj in bpy.data.objects:
        if obj.type == "MESH" and obj.name != "Floor":
            for p in obj.data.polygons:
                p.use_smooth = True
    _lamp(scene, "AREA", "Panel", (0.0, -1.5, 4.0), rotation=(0.35, 0.0, 0.0), shape="SQUARE", size=2.0, energy=400.0)
    _camera(scene, (0, -6, 2.2), (0, 0, 0.7))
    for name in ("metal", "glass"):
        next(n for n in bpy.data.materials[name].node_tree.nodes if n.type.startswith("BSDF")).distribution = distribution
    return scene


def lamp_lit_plane(shader="BSDF_PRINCIPLED", inputs=None):
    """A plane seen at 45 degrees under a point lamp (1000 W, radius 0.1, soft falloff) and a dim world,
    one material: the Principled layering and the glossy lobes' energy show in its brightness."""
    scene = _reset()
    _world(scene, color=(0.05, 0.05, 0.05))
    _add("plane", "Plane", _material("surface", shader, inputs), size=4)
    _lamp(scene, "POINT", "Bulb", (0.5, -0.5, 3.0), energy=1000.0, shadow_soft_size=0.1, use_soft_falloff=True)
    _camera(scene, (0, -4, 4), (0, 0, 0))
    return scene


def principled_box(roughness=0.5):
    """A closed box of Principled walls (base 0.8, IOR 1.45) around a ball, lit by one point lamp inside
    and a dim world outside: every light path is many Principled bounces long."""
    scene = _reset()
    _world(scene, color=(0.05, 0.05, 0.05))
    walls = _material("walls", "BSDF_PRINCIPLED", {"Base Color": (0.8, 0.8, 0.8, 1), "Roughness": roughness, "IOR": 1.45})
    room = _add("cube", "Room", walls, size=6, location=(0, 0, 3))
    room.data.flip_normals()
    _add("uv_sphere", "Ball", _material("ball", "BSDF_PRINCIPLED", {"Base Color": (0.8, 0.3, 0.2, 1),
                                                                     "Roughness": roughness, "IOR": 1.45}),
         radius=0.8, location=(0.8, 0.5, 0.8))
    _lamp(scene, "POINT", "Bulb", (-1, -1, 4.5), energy=1000.0, shadow_soft_size=0.1, use_soft_falloff=True)
    _camera(scene, (0, -2.8, 3), (0, 0, 2), lens=20.0)
    return scene


def _link(tree, a, b):
    tree.links.new(a, b)


def _mix_shaders(tree, first, second, fac=None):
    """A Mix Shader of two shader nodes into the material's output; fac: a socket, or None to set it."""
    mix = tree.nodes.new("ShaderNodeMixShader")
    if fac is not None:
        _link(tree, fac, mix.inputs["Fac"])
    _link(tree, first.outputs[0], mix.inputs[1])
    _link(tree, second.outputs[0], mix.inputs[2])
    return mix


def _bare_material(name):
    """A node material with only its Material Output."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    for n in list(mat.node_tree.nodes):
        if n.type != "OUTPUT_MATERIAL":
            mat.node_tree.nodes.remove(n)
    return mat, mat.node_tree


def layered_material():
    """A Mix Shader of blue Diffuse and rough Glossy by a Layer Weight, plus an orange Emission through an
    Add Shader."""
    mat, t = _bare_material("layered")
    diffuse, glossy, weight, emission, add = (t.nodes.new(n) for n in (
        "ShaderNodeBsdfDiffuse", "ShaderNodeBsdfGlossy", "ShaderNodeLayerWeight", "ShaderNodeEmission",
        "ShaderNodeAddShader"))
    diffuse.inputs["Color"].default_value = (0.1, 0.3, 0.8, 1)
    glossy.inputs["Roughness"].default_value = 0.25
    weight.inputs["Blend"].default_value = 0.4
    emission.inputs["Color"].default_value, emission.inputs["Strength"].default_value = (1.0, 0.4, 0.1, 1), 0.3
    mix = _mix_shaders(t, diffuse, glossy, weight.outputs["Fresnel"])
    _link(t, mix.outputs[0], add.inputs[0])
    _link(t, emission.outputs[0], add.inputs[1])
    _link(t, add.outputs[0], t.nodes["Material Output"].inputs["Surface"])
    return mat


def leaf_shadows(alpha="checker", layers=1):
    """Leaf cards over a white floor under a point lamp and a dim world: Principled leaves whose Alpha is a
    Checker Texture (cut-out squares) or a constant, `layers` of them stacked 0.15 apart; their shadows
    on the floor are the light that passes them, for camera, scattered and shadow rays alike."""
    scene = _reset()
    _world(scene, color=(0.05, 0.05, 0.05))
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.8, 0.8, 0.8, 1)}), size=6)
    mat, tree = _bare_material("leaf")
    leaf = tree.nodes.new("ShaderNodeBsdfPrincipled")
    leaf.inputs["Base Color"].default_value = (0.2, 0.6, 0.1, 1)
    if alpha == "checker":
        checker = tree.nodes.new("ShaderNodeTexChecker")
        checker.inputs["Scale"].default_value = 4.0
        checker.inputs["Color1"].default_value, checker.inputs["Color2"].default_value = (1, 1, 1, 1), (0, 0, 0, 1)
        _link(tree, checker.outputs["Fac"], leaf.inputs["Alpha"])
    else:
        leaf.inputs["Alpha"].default_value = alpha
    _link(tree, leaf.outputs[0], tree.nodes["Material Output"].inputs["Surface"])
    for k in range(layers):
        _add("plane", f"Leaf{k}", mat, size=1.6, location=(0.2 * k, 0.1 * k, 1.0 + 0.15 * k))
    _lamp(scene, "POINT", "Bulb", (0.3, 0.2, 3.5), energy=800.0, shadow_soft_size=0.1, use_soft_falloff=True)
    _camera(scene, (0, -4.5, 4), (0, 0, 0.4))
    return scene


def glass_ball_caustics():
    """A glass ball and a rough metal ball on a white floor under a small point lamp and a dim world:
    the caustic under the glass and the lamp's highlight in the metal are where clamping bites."""
    scene = _reset()
    _world(scene, color=(0.02, 0.02, 0.02))
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.8, 0.8, 0.8, 1)}), size=8)
    _add("uv_sphere", "Glass", _material("glass", "BSDF_GLASS", {"Roughness": 0.0, "IOR": 1.5}), radius=0.6,
         location=(-0.7, 0, 0.6))
    _add("uv_sphere", "Metal", _material("metal", "BSDF_PRINCIPLED", {"Metallic": 1.0, "Roughness": 0.15}),
         radius=0.5, location=(0.8, 0.3, 0.5))
    _lamp(scene, "POINT", "Bulb", (-0.4, -0.6, 2.5), energy=500.0, shadow_soft_size=0.05, use_soft_falloff=True)
    _camera(scene, (0, -4.5, 3), (0, 0, 0.4))
    return scene


def shader_nodes():
    """Node-graph materials of the kinds downloaded scenes use, lit by a lamp and the world: a checker
    floor mixing Diffuse and a Glossy whose roughness follows the checker through Math; a ball mixing Diffuse and rough Glossy by
    Layer Weight plus an Emission through Add Shader; an alpha-masked Principled card (Gradient through a
    Color Ramp); a cube whose base colour and normal come from one small image through a Mapping node,
    with Hue/Saturation; a translucent leaf mixed with glass."""
    scene = world_lit()
    lamp = bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT"))
    lamp.data.energy, lamp.location = 400.0, (2.0, -2.0, 4.0)
    scene.collection.objects.link(lamp)

    # (Diffuse and Glossy rather than a Principled base: cudapt's Principled layering is 2% darker than
    # Cycles' on its own, issue 17's to fix, and would hide what the nodes do.)
    floor, t = _bare_material("checker floor")
    checker, rough, diffuse, glossy = (t.nodes.new(n) for n in (
        "ShaderNodeTexChecker", "ShaderNodeMath", "ShaderNodeBsdfDiffuse", "ShaderNodeBsdfGlossy"))
    checker.inputs["Scale"].default_value = 8.0
    checker.inputs["Color1"].default_value, checker.inputs["Color2"].default_value = (0.8, 0.7, 0.6, 1), (0.1, 0.1, 0.15, 1)
    rough.operation = "MULTIPLY_ADD"
    rough.inputs[1].default_value, rough.inputs[2].default_value = 0.6, 0.2
    _link(t, checker.outputs["Color"], diffuse.inputs["Color"])
    _link(t, checker.outputs["Fac"], rough.inputs[0])
    _link(t, rough.outputs[0], glossy.inputs["Roughness"])
    mix = _mix_shaders(t, diffuse, glossy)
    mix.inputs["Fac"].default_value = 0.15
    _link(t, mix.outputs[0], t.nodes["Material Output"].inputs["Surface"])
    bpy.data.objects["Floor"].data.materials[0] = floor

    ball = layered_material()
    bpy.data.objects["Ball"].data.materials[0] = ball

    card = bpy.data.materials.new("alpha card")
    card.use_nodes = True
    t = card.node_tree
    coords, gradient, ramp = (t.nodes.new(n) for n in ("ShaderNodeTexCoord", "ShaderNodeTexGradient",
                                                        "ShaderNodeValToRGB"))
    ramp.color_ramp.elements[0].position, ramp.color_ramp.elements[1].position = 0.3, 0.7
    _link(t, coords.outputs["Generated"], gradient.inputs[0])
    _link(t, gradient.outputs["Fac"], ramp.inputs["Fac"])
    _link(t, ramp.outputs["Color"], t.nodes["Principled BSDF"].inputs["Base Color"])
    _link(t, ramp.outputs["Alpha"], t.nodes["Principled BSDF"].inputs["Alpha"])
    ramp.color_ramp.elements[0].color = (0.9, 0.2, 0.1, 0.0)
    ramp.color_ramp.elements[1].color = (0.2, 0.9, 0.3, 1.0)
    _add("plane", "Card", card, size=1.5, location=(-2.2, 0.5, 1.0), rotation=(math.pi / 2, 0, 0.3))

    boxed = bpy.data.materials.new("image box")
    boxed.use_nodes = True
    t = boxed.node_tree
    image = bpy.data.images.new("pattern", 4, 4, float_buffer=True)
    image.pixels.foreach_set([(0.2 + 0.6 * ((i * 7 + c * 3) % 5) / 4) if c < 3 else 1.0
                              for i in range(16) for c in range(4)])
    tex, mapping, coords, hue, normal = (t.nodes.new(n) for n in (
        "ShaderNodeTexImage", "ShaderNodeMapping", "ShaderNodeTexCoord", "ShaderNodeHueSaturation",
        "ShaderNodeNormalMap"))
    tex.image, tex.interpolation = image, "Closest"
    mapping.inputs["Scale"].default_value = (2.0, 2.0, 1.0)
    hue.inputs["Hue"].default_value = 0.6
    normal.inputs["Strength"].default_value = 0.5
    _link(t, coords.outputs["UV"], mapping.inputs["Vector"])
    _link(t, mapping.outputs["Vector"], tex.inputs["Vector"])
    _link(t, tex.outputs["Color"], hue.inputs["Color"])
    _link(t, hue.outputs["Color"], t.nodes["Principled BSDF"].inputs["Base Color"])
    _link(t, tex.outputs["Color"], normal.inputs["Color"])
    _link(t, normal.outputs["Normal"], t.nodes["Principled BSDF"].inputs["Normal"])
    t.nodes["Principled BSDF"].inputs["Metallic"].default_value = 0.5
    _add("cube", "Box", boxed, size=1.0, location=(2.0, 0.8, 0.5), rotation=(0, 0, 0.5))

    leaf, t = _bare_material("leaf")
    translucent, glass = (t.nodes.new(n) for n in ("ShaderNodeBsdfTranslucent", "ShaderNodeBsdfGlass"))
    translucent.inputs["Color"].default_value = (0.3, 0.8, 0.2, 1)
    glass.inputs["Roughness"].default_value = 0.2
    mix = _mix_shaders(t, translucent, glass)
    mix.inputs["Fac"].default_value = 0.3
    _link(t, mix.outputs[0], t.nodes["Material Output"].inputs["Surface"])
    _add("uv_sphere", "Leaf", leaf, radius=0.5, location=(0.3, -1.8, 0.5), segments=24, ring_count=12)
    return scene


def cornell_box():
    """A Cornell box in Blender: white, red and green diffuse walls, a tall and a short block, an area lamp
    under the ceiling and a black world; every pixel is lit by bounces between the walls."""
    scene = _reset()
    _world(scene, color=(0.0, 0.0, 0.0))
    white = _material("white", "BSDF_DIFFUSE", {"Color": (0.73, 0.73, 0.73, 1)})
    walls = [("Floor", (0, 0, 0), (0, 0, 0), white), ("Ceiling", (0, 0, 2), (math.pi, 0, 0), white),
             ("Back", (0, 1, 1), (math.pi / 2, 0, 0), white),
             ("Left", (-1, 0, 1), (0, math.pi / 2, 0), _material("red", "BSDF_DIFFUSE", {"Color": (0.63, 0.065, 0.05, 1)})),
             ("Right", (1, 0, 1), (0, -math.pi / 2, 0), _material("green", "BSDF_DIFFUSE", {"Color": (0.14, 0.45, 0.09, 1)}))]
    for name, location, rotation, material in walls:
        _add("plane", name, material, size=2, location=location).rotation_euler = rotation
    tall = _add("cube", "Tall", white, size=1, location=(-0.35, 0.3, 0.6))
    tall.scale, tall.rotation_euler = (0.6, 0.6, 1.2), (0, 0, 0.3)
    short = _add("cube", "Short", white, size=0.6, location=(0.35, -0.3, 0.3))
    short.rotation_euler = (0, 0, -0.3)
    _lamp(scene, "AREA", "Lamp", (0, 0, 1.98), shape="SQUARE", size=0.5, energy=60.0)
    _camera(scene, (0, -3.9, 1), (0, 0, 1), lens=38.0)
    return scene


def subsurface():
    """Subsurface scattering as artists use it, under a point lamp and a dim world on a grey floor: a wax
    ball (the Subsurface Scattering node, Random Walk, radius large enough that the lamp's light shows
    through), a skin-like ball (Principled, Random Walk (Skin), Blender's default radius scaled up)
    and, between them, a marble-like ball mixing some subsurface into a glossy Principled base."""
    scene = _reset()
    _world(scene, color=(0.03, 0.03, 0.04))
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.4, 0.4, 0.4, 1)}), size=12)
    wax = _material("wax", "SUBSURFACE_SCATTERING", {"Color": (0.9, 0.75, 0.45, 1), "Scale": 0.3})
    skin = _material("skin", "BSDF_PRINCIPLED")
    node = skin.node_tree.nodes["Principled BSDF"]
    node.subsurface_method = "RANDOM_WALK_SKIN"
    for name, value in {"Base Color": (0.8, 0.5, 0.4, 1), "Roughness": 0.45, "Subsurface Weight": 1.0,
                        "Subsurface Scale": 0.2, "Subsurface IOR": 1.4}.items():
        node.inputs[name].default_value = value
    marble = _material("marble", "BSDF_PRINCIPLED", {"Base Color": (0.85, 0.85, 0.82, 1), "Roughness": 0.15,
                                                     "Subsurface Weight": 0.5, "Subsurface Scale": 0.1,
                                                     "Subsurface Anisotropy": 0.4})
    for name, material, x in (("Wax", wax, -1.3), ("Marble", marble, 0.0), ("Skin", skin, 1.3)):
        _add("uv_sphere", name, material, radius=0.55, segments=32, ring_count=16, location=(x, 0, 0.55))
        bpy.ops.object.shade_smooth()
    _lamp(scene, "POINT", "Lamp", (0.5, 2.5, 3.0), energy=800.0, shadow_soft_size=0.2)
    _camera(scene, (0, -5.5, 2.0), (0, 0, 0.5))
    return scene


def depth_of_field():
    """A row of diffuse and glossy balls receding from a thin-lens camera focused on the middle one
    (f/1.4), under a grey world and a sun: the near and far balls are blurred discs."""
    scene = _reset()
    _world(scene, color=(0.5, 0.55, 0.6))
    _add("plane", "Floor", _material("floor", "BSDF_DIFFUSE", {"Color": (0.6, 0.6, 0.6, 1)}), size=30)
    for k in range(5):
        shader, inputs = (("BSDF_DIFFUSE", {"Color": (0.8, 0.3 + 0.1 * k, 0.2, 1)}) if k % 2 == 0 else
                          ("BSDF_PRINCIPLED", {"Base Color": (0.9, 0.9, 0.9, 1), "Metallic": 1.0, "Roughness": 0.2}))
        _add("uv_sphere", f"Ball{k}", _material(f"ball{k}", shader, inputs), radius=0.5, location=(0.7 * k - 1.4, 2.0 * k - 2.0, 0.5))
    _lamp(scene, "SUN", "Sun", (0, 0, 5), rotation=(0.6, 0.2, 0.8), energy=3.0, angle=0.05)
    cam = _camera(scene, (0, -7, 1.2), (0, 0, 0.5))
    cam.data.dof.use_dof, cam.data.dof.aperture_fstop = True, 1.4
    cam.data.dof.focus_distance = 7.0
    return scene


def million_triangles():
    """A 1M-triangle rippled grid (a subdivided grid under a Wave modifier) under a world and a sun, seen at a
    low angle: traversal-bound."""
    scene = _reset()
    _world(scene, color=(0.4, 0.45, 0.5))
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=708, y_subdivisions=708, size=4)  # 707^2 * 2 = 1.0M triangles
    grid = bpy.context.active_object
    grid.name = "Grid"
    grid.data.materials.append(_material("ground", "BSDF_DIFFUSE", {"Color": (0.7, 0.6, 0.5, 1)}))
    wave = grid.modifiers.new("wave", "WAVE")
    wave.height, wave.width, wave.narrowness = 0.15, 0.4, 1.0
    _lamp(scene, "SUN", "Sun", (0, 0, 5), rotation=(0.9, 0.0, 0.6), energy=3.0, angle=0.05)
    _camera(scene, (0, -3.5, 1.2), (0, 0, 0))
    return scene


def save(path):
    bpy.ops.wm.save_as_mainfile(filepath=path)
