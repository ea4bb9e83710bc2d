"""SceneDescription: the one intermediate between the producers (the JSON loader, the Blender exporter)
and the consumer (cudapt.native.build). Plain dataclasses and numpy arrays; SI metres, radians, Z up."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .shader_program import ShaderProgram


@dataclass
class Mesh:
    """A triangle mesh in object space. normals/uvs are per corner; material_ids index the instance's
    material slots."""
    name: str
    positions: np.ndarray                 # float32 (V, 3)
    indices: np.ndarray                   # int32 (T, 3)
    normals: np.ndarray | None = None     # float32 (T, 3, 3)
    uvs: np.ndarray | None = None         # float32 (T, 3, 2)
    material_ids: np.ndarray | None = None  # int32 (T,)
    # Blender's texture space (Generated coordinates) as float32 (2, 3): lowest corner, extent; None: the
    # bounding box (Blender's automatic texture space).
    texspace: np.ndarray | None = None
    # Per-corner attributes shader programs read by name (UV maps, colour attributes, ...): float32 (T, 3, 4).
    attributes: dict = field(default_factory=dict)


@dataclass
class Material:
    name: str
    kind: str = "diffuse"                 # diffuse | mirror | dielectric | principled | emission
    base_color: tuple = (0.8, 0.8, 0.8)   # diffuse albedo; transmission tint of a dielectric
    specular_color: tuple = (1.0, 1.0, 1.0)  # mirror tint; reflection tint of a dielectric; Principled's Specular Tint
    metallic: float = 0.0
    roughness: float = 0.0
    ior: float = 1.5
    transmission: float = 0.0
    emission: tuple = (0.0, 0.0, 0.0)     # radiance, W / (sr m^2)
    one_sided: bool = False               # emit only on the front side
    multiscatter: bool = True             # rough lobes compensate multiple scattering (Blender's Multiscatter GGX)
    textures: dict = field(default_factory=dict)  # slot (base_color | roughness | metallic | normal) -> texture
    normal_strength: float = 1.0          # of the normal map (Blender's Normal Map node)
    # A node tree as a shader program (shader_program.py): when set, its closures shade the surface and
    # the fields above only give the constant emission light sampling knows (the program may add more).
    program: ShaderProgram | None = None


@dataclass
class Texture:
    """An image a material samples at the mesh's UVs: linear RGB(A) float32 (H, W, 3 or 4), row 0 at the
    top (colour images are decoded from sRGB on load, data images are not)."""
    name: str
    image: np.ndarray
    wrap: str = "repeat"                  # repeat | extend | clip | mirror (Blender's extension modes)


@dataclass
class Instance:
    """A placed shape: a mesh (by index into SceneDescription.meshes) or a unit primitive ('sphere' of
    diameter 1, 'box' [-0.5, 0.5]^3, 'quad' [-0.5, 0.5]^2 facing +z)."""
    name: str
    shape: int | str
    to_world: np.ndarray                  # float64 (4, 4)
    materials: list = field(default_factory=list)  # material indices, one per slot
    # Which rays see it (Blender's ray visibility); the others pass through. Indirect: the rays surfaces
    # scatter (diffuse, glossy, transmission); an emitter they do not see lights nothing.
    visible_camera: bool = True
    visible_shadow: bool = True
    visible_indirect: bool = True
    # What Blender's Object Info node reads: the object's colour (RGBA), random number in [0, 1], pass index.
    color: tuple = (1.0, 1.0, 1.0, 1.0)
    random: float = 0.0
    pass_index: int = 0


@dataclass
class Light:
    """A lamp in Cycles' units. It shines down the -Z axis of to_world (spot, sun, area); an area
    light's X and Y axes, with their scale, span its shape."""
    name: str
    kind: str                             # point | spot | sun | rectangle | ellipse
    to_world: np.ndarray = field(default_factory=lambda: np.eye(4))
    color: tuple = (1.0, 1.0, 1.0)
    power: float = 10.0                   # watts; a sun: irradiance, W/m^2
    radius: float = 0.0                   # point, spot
    soft_falloff: bool = False            # Blender's default True: darkens the near field
    spot_angle: float = 0.7853981633974483  # full cone angle, radians
    spot_blend: float = 0.15
    sun_angle: float = 0.0                # angular diameter, radians
    size: tuple = (1.0, 1.0)              # area: edge lengths (rectangle) or diameters (ellipse)
    visible_camera: bool = False          # camera rays see it (Blender 5.0's default: not)
    cast_shadow: bool = True              # false: nothing blocks its light (Blender's Cast Shadow)


@dataclass
class Camera:
    """Looks down -Z of its own frame; window = (l, r, b, t) of the image at distance 1, or on the
    camera's plane in scene units when orthographic (rays parallel to -Z)."""
    to_world: np.ndarray = field(default_factory=lambda: np.eye(4))
    window: tuple = (-1.0, 1.0, -1.0, 1.0)
    lens_radius: float = 0.0
    focus_distance: float = 1.0
    clip: tuple = (0.0, 0.0)              # near, far (far 0: unlimited)
    orthographic: bool = False


@dataclass
class World:
    color: tuple = (0.0, 0.0, 0.0)
    strength: float = 1.0
    image: np.ndarray | None = None       # float32 (H, W, 3), row 0 at the top
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))  # map -> world
    # The Background's node tree as a shader program, baked by the core into a map of bake_size (width,
    # height) texels; when set, color, strength and image are not used.
    program: ShaderProgram | None = None
    bake_size: tuple = (1024, 512)


@dataclass
class SceneDescription:
    meshes: list = field(default_factory=list)
    instances: list = field(default_factory=list)
    materials: list = field(default_factory=list)
    textures: list = field(default_factory=list)
    lights: list = field(default_factory=list)
    camera: Camera = field(default_factory=Camera)
    world: World = field(default_factory=World)
    # Render settings the scene file carries (samples, max_depth, width, height, output).
    settings: dict = field(default_factory=dict)
    source: str | None = None
    # Every file the scene was read from (the scene file, meshes, images): what an output must not replace.
    inputs: list = field(default_factory=list)
