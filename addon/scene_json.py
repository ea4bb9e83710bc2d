"""Scene files in the seed's JSON format (the CIS 565 path tracer's): read into a SceneDescription and
written back. A file carrying {"cudapt": {"version": 1, "up": "Z"}} is cudapt's own, Z up, with the
extra keys below; any other file is a seed file, Y up, converted once on load: (x, y, z) -> (x, -z, y).

Keys beyond the seed's, accepted in any file: materials EMISSION (radiance RGB), ONESIDED (emit from the
front only), ROUGHNESS, METALLIC, TRANSMISSION; objects TYPE "quad" (unit square [-0.5, 0.5]^2 facing
+z), NAME, TRANSFORM (row-major 4x4, replaces TRANS/ROTAT/SCALE), MATERIALS (one per mesh slot),
VISIBLE_CAMERA / VISIBLE_SHADOW / VISIBLE_INDIRECT (ray visibility, default true); camera ORTHO_HEIGHT; a
top-level "Lights" list of lamps in Cycles' units: TYPE point | spot | sun | rectangle | ellipse, NAME,
COLOR, POWER (watts; a sun's irradiance in W/m^2), TRANSFORM (the lamp shines down its -Z) or POSITION
and DIRECTION, RADIUS, SOFT_FALLOFF, SPOT_ANGLE and ANGLE (degrees, full), SPOT_BLEND, SIZE [x, y],
VISIBLE_CAMERA, CAST_SHADOW; an object's COLOR (RGBA), RANDOM and PASS_INDEX (what the Object Info node
reads). A material's node tree as a shader program: PROGRAM (shader_program.to_json's
list of instructions) with PROGRAM_TEXTURES, the image files its image instructions index, and
PROGRAM_WRAPS, their extension modes; an object's TEXSPACE ([lowest corner, extent], Blender's texture
space of its mesh, for Generated coordinates).
"""
from __future__ import annotations

import json
import math
import os

import numpy as np

from . import transforms
from ._core import SceneError
from .image_io import read_image, write_exr
from .mesh_io import load_obj, write_obj
from .scene import Camera, Instance, Light, Material, SceneDescription, Texture, World
from .settings import SETTINGS_BY_NAME
from .shader_program import TEXTURE_OPS, attribute_names, encode, from_json as program_from_json, \
    to_json as program_to_json
from .warnings import warn

MATERIAL_TYPES = {
    "diffuse": "diffuse", "lambert": "diffuse",
    "specular": "mirror", "perfectspecular": "mirror", "purereflection": "mirror", "mirror": "mirror",
    "conductor": "mirror",
    "refractive": "dielectric", "refraction": "dielectric", "transparent": "dielectric",
    "transmissive": "dielectric", "glass": "dielectric", "dielectric": "dielectric",
    "puretransmission": "dielectric",
    "emitting": "emission", "emissive": "emission", "light": "emission",
    "principled": "principled", "pbr": "principled", "plastic": "principled",
}
SEED_TYPE_NAMES = {"diffuse": "Diffuse", "mirror": "Specular", "dielectric": "Refractive", "emission": "Emitting",
                   "principled": "Principled"}
OBJECT_TYPES = {"sphere": "sphere", "cube": "box", "box": "box", "quad": "quad", "rectangle": "quad",
                "mesh": "mesh", "obj_file": "mesh", "obj": "mesh"}
MATERIAL_KEYS = {"TYPE", "RGB", "SPECRGB", "IOR", "ETA", "EMITTANCE", "EMISSION", "ONESIDED", "MULTISCATTER",
                 "ROUGHNESS", "METALLIC", "TRANSMISSION", "SPECEX", "REFL", "REFR", "REFRIOR", "TEXTURE", "ROUGHNESS_TEXTURE",
                 "METALLIC_TEXTURE", "NORMAL_TEXTURE", "NORMAL_STRENGTH", "TEXTURE_WRAP", "PROGRAM",
                 "PROGRAM_TEXTURES", "PROGRAM_WRAPS"}
# Texture keys of a material: the slot each fills, and whether the image holds colour (sRGB-decoded).
TEXTURE_KEYS = {"TEXTURE": ("base_color", True), "ROUGHNESS_TEXTURE": ("roughness", False),
                "METALLIC_TEXTURE": ("metallic", False), "NORMAL_TEXTURE": ("normal", False)}
WRAPS = ("repeat", "extend", "clip", "mirror")
CAMERA_KEYS = {"RES", "FOVY", "ITERATIONS", "DEPTH", "FILE", "EYE", "LOOKAT", "UP", "LENSRADIUS", "APERTURE",
               "FOCALDISTANCE", "FOCALDIST", "FOCUS_DIS", "FOCUS_DISTANCE", "FOCALLENGTH", "DEFOCUS_ANGLE",
               "ORTHO_HEIGHT"}
# An object's ray visibility keys and the Instance fields they set (default true).
VISIBILITY_KEYS = {"VISIBLE_CAMERA": "visible_camera", "VISIBLE_SHADOW": "visible_shadow",
                   "VISIBLE_INDIRECT": "visible_indirect"}
OBJECT_KEYS = {"TYPE", "MATERIAL", "MATERIALS", "TRANS", "ROTAT", "SCALE", "FILE", "NAME", "name",
               "TRANSFORM", "TEXSPACE", "COLOR", "RANDOM", "PASS_INDEX"} | set(VISIBILITY_KEYS)
ENV_KEYS = {"TEXTURE", "FILE", "Path", "PATH", "STRENGTH", "ROTAT"}
LIGHT_KEYS = {"TYPE", "NAME", "COLOR", "POWER", "TRANSFORM", "POSITION", "DIRECTION", "RADIUS", "SOFT_FALLOFF",
              "SPOT_ANGLE", "SPOT_BLEND", "ANGLE", "SIZE", "VISIBLE_CAMERA", "CAST_SHADOW"}
LIGHT_TYPES = ("point", "spot", "sun", "rectangle", "ellipse")
TOP_KEYS = {"Materials", "Camera", "Objects", "Lights", "EnvMap", "EnvironmentMap", "cudapt"}


class _Reader:
    def __init__(self, path: str, strict_paths: bool = False):
        self.path = path
        self.strict_paths = strict_paths
        self.folder = os.path.dirname(os.path.abspath(path))
        self.warned: set = set()
        self.textures: list = []
        self.texture_index: dict = {}  # (file, wrap, colour) -> index into textures
        self.inputs: set = {os.path.abspath(path)}  # every file read

    def unknown_keys(self, where: str, data: dict, known: set) -> None:
        for key in data:
            if key not in known and (where, key) not in self.warned:
                self.warned.add((where, key))
                warn(f"{self.path}: {where}: unknown key '{key}' ignored")

    def _check_inside(self, what: str, name: str, file: str) -> None:
        """A scene from someone else should not read files outside its own folder without saying so."""
        resolved = os.path.realpath(file)
        if os.path.commonpath([resolved, os.path.realpath(self.folder)]) == os.path.realpath(self.folder):
            return
        message = f"{self.path}: {what}: '{name}' is outside the scene's folder ({resolved})"
        if self.strict_paths:
            raise SceneError(message + "; refused (--strict-paths)")
        warn(message)

    def resolve(self, what: str, name: str) -> str:
        """FILE paths are relative to the JSON's folder; failing that, the basename beside the JSON."""
        if not isinstance(name, str) or not name:
            raise SceneError(f"{self.path}: {what}: expected a file name, got {name!r}")
        candidate = name if os.path.isabs(name) else os.path.join(self.folder, name)
        if os.path.isfile(candidate):
            self._check_inside(what, name, candidate)
            self.inputs.add(os.path.abspath(candidate))
            return candidate
        beside = os.path.join(self.folder, os.path.basename(name))
        if os.path.isfile(beside):
            warn(f"{self.path}: {what}: '{name}' not found; using '{os.path.basename(name)}' beside the scene file")
            self.inputs.add(os.path.abspath(beside))
            return beside
        raise SceneError(f"{self.path}: {what}: file '{name}' not found (looked in {self.folder})")


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _vec(where: str, value, n: int = 3) -> tuple:
    if not isinstance(value, (list, tuple)) or not all(_is_number(x) for x in value):
        raise SceneError(f"{where}: expected a list of {n} numbers, got {value!r}")
    try:
        v = tuple(float(x) for x in value)
    except OverflowError:  # an integer too large for a float
        raise SceneError(f"{where}: numbers must be finite, got {value!r}") from None
    if len(v) != n:
        raise SceneError(f"{where}: expected {n} numbers, got {len(v)}")
    if not all(math.isfinite(x) for x in v):
        raise SceneError(f"{where}: numbers must be finite, got {value!r}")
    return v


def _number(where: str, value) -> float:
    if not _is_number(value):
        raise SceneError(f"{where}: expected a number, got {value!r}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise SceneError(f"{where}: must be finite, got {value!r}")
    return x


def _integer(where: str, value) -> int:
    x = _number(where, value)
    if x != int(x):
        raise SceneError(f"{where}: expected a whole number, got {value!r}")
    return int(x)


def _matrix(where: str, value) -> np.ndarray:
    """A 4x4 matrix of finite numbers, row-major as four lists of four."""
    if not (isinstance(value, list) and len(value) == 4 and all(isinstance(r, list) and len(r) == 4 and
                                                                all(_is_number(x) for x in r) for r in value)):
        raise SceneError(f"{where}: TRANSFORM must be a 4x4 matrix (four rows of four numbers)")
    m = np.array(value, dtype=np.float64)
    if not np.all(np.isfinite(m)):
        raise SceneError(f"{where}: TRANSFORM must be finite")
    return m


def _flag(where: str, value) -> bool:
    if not isinstance(value, bool):
        raise SceneError(f"{where}: expected true or false, got {value!r}")
    return value


def _type_name(where: str, data: dict, default: str) -> str:
    """data's TYPE (a name); where: the file and object, for the error."""
    value = data.get("TYPE", default)
    if not isinstance(value, str):
        raise SceneError(f"{where}: TYPE must be a name, got {value!r}")
    return value


def _texture(reader: _Reader, where: str, name: str, wrap: str, colour: bool) -> int:
    """The index of an image file's texture (read once per file, extension and colour decoding)."""
    file = reader.resolve(where, name)
    cache_key = (file, wrap, colour)
    if cache_key not in reader.texture_index:
        image = read_image(file, colour=colour)
        bad = ~np.isfinite(image)
        if bad.any():
            warn(f"{reader.path}: {where}: {int(bad.any(axis=-1).sum())} non-finite pixels rendered black")
            image = np.where(bad, 0.0, image).astype(np.float32)
        reader.texture_index[cache_key] = len(reader.textures)
        reader.textures.append(Texture(name=os.path.basename(file), image=image, wrap=wrap))
    return reader.texture_index[cache_key]


def _program(reader: _Reader, where: str, data: dict):
    try:
        program = program_from_json(data["PROGRAM"], where)
        encode(program, {n: k for k, n in enumerate(attribute_names([program]))})  # every op, mode and operand
    except ValueError as e:
        raise SceneError(f"{reader.path}: {where}: {e}" if where not in str(e) else f"{reader.path}: {e}") from None
    files, wraps = data.get("PROGRAM_TEXTURES", []), data.get("PROGRAM_WRAPS", [])
    if not isinstance(files, list) or not isinstance(wraps, list) or len(wraps) != len(files) or \
            not all(isinstance(f, str) for f in files) or not all(w in WRAPS for w in wraps):
        raise SceneError(f"{reader.path}: {where}: PROGRAM_TEXTURES must list files and PROGRAM_WRAPS as many "
                         f"of {', '.join(WRAPS)}")
    # The program's images are linear (colour images are decoded when the scene is written).
    indices = [_texture(reader, f"{where}: PROGRAM_TEXTURES", f, w, False) for f, w in zip(files, wraps)]
    for k, ins in enumerate(program.instructions):
        if ins.op in TEXTURE_OPS:
            if not 0 <= ins.texture < len(indices):
                raise SceneError(f"{reader.path}: {where}: PROGRAM instruction {k}: texture {ins.texture} is not "
                                 f"in PROGRAM_TEXTURES ({len(indices)} files)")
            ins.texture = indices[ins.texture]
    return program


def _material(reader: _Reader, name: str, data: dict) -> Material:
    where = f"material '{name}'"
    if not isinstance(data, dict):
        raise SceneError(f"{reader.path}: {where}: expected an object")
    reader.unknown_keys(where, data, MATERIAL_KEYS)
    type_name = _type_name(f"{reader.path}: {where}", data, "Diffuse")
    kind = MATERIAL_TYPES.get(type_name.lower())
    if kind is None:
        warn(f"{reader.path}: {where}: unsupported TYPE '{type_name}', rendered as Diffuse")
        kind = "diffuse"
    rgb = _vec(f"{where}: RGB", data.get("RGB", (0.8, 0.8, 0.8)))
    spec = _vec(f"{where}: SPECRGB", data["SPECRGB"]) if "SPECRGB" in data else None
    m = Material(name=name, kind=kind, base_color=rgb)
    if kind == "mirror":
        m.specular_color = spec or rgb
    elif spec is not None:
        m.specular_color = spec
    if "IOR" in data or "ETA" in data:
        m.ior = _number(f"{where}: IOR", data.get("IOR", data.get("ETA")))
        if m.ior <= 0:
            raise SceneError(f"{reader.path}: {where}: IOR must be > 0, got {m.ior}")
    if kind == "emission":
        m.emission = tuple(c * _number(f"{where}: EMITTANCE", data.get("EMITTANCE", 1.0)) for c in rgb)
    if "EMISSION" in data:
        m.emission = _vec(f"{where}: EMISSION", data["EMISSION"])
    if any(c < 0 for c in m.emission) or any(c < 0 for c in m.base_color):
        raise SceneError(f"{reader.path}: {where}: colours and emission must be >= 0")
    m.one_sided = _flag(f"{reader.path}: {where}: ONESIDED", data.get("ONESIDED", False))
    m.multiscatter = _flag(f"{reader.path}: {where}: MULTISCATTER", data.get("MULTISCATTER", True))
    m.roughness = _number(f"{where}: ROUGHNESS", data.get("ROUGHNESS", 0.0))
    m.metallic = _number(f"{where}: METALLIC", data.get("METALLIC", 0.0))
    m.transmission = _number(f"{where}: TRANSMISSION", data.get("TRANSMISSION", 0.0))
    wrap = str(data.get("TEXTURE_WRAP", "repeat")).lower()
    if wrap not in WRAPS:
        raise SceneError(f"{reader.path}: {where}: TEXTURE_WRAP must be one of {', '.join(WRAPS)}, got {wrap!r}")
    for key, (slot, colour) in TEXTURE_KEYS.items():
        if key not in data:
            continue
        if not isinstance(data[key], str) or not data[key]:  # a value of the wrong kind, not a missing image
            raise SceneError(f"{reader.path}: {where}: {key}: expected a file name, got {data[key]!r}")
        try:
            m.textures[slot] = _texture(reader, f"{where}: {key}", data[key], wrap, colour)
        except SceneError as e:
            warn(f"{e}; {where} is rendered without it")
    m.normal_strength = _number(f"{where}: NORMAL_STRENGTH", data.get("NORMAL_STRENGTH", 1.0))
    if "PROGRAM" in data:
        m.program = _program(reader, where, data)
    if not all(0.0 <= v <= 1.0 for v in (m.roughness, m.metallic, m.transmission)):
        raise SceneError(f"{reader.path}: {where}: ROUGHNESS, METALLIC and TRANSMISSION must be in [0, 1]")
    return m


def _light(reader: _Reader, i: int, data, to_z_up: np.ndarray) -> Light:
    if not isinstance(data, dict):
        raise SceneError(f"{reader.path}: light {i}: expected an object")
    name = str(data.get("NAME", f"light{i}"))
    where = f"{reader.path}: light {i} ('{name}')"
    reader.unknown_keys("light", data, LIGHT_KEYS)
    kind = _type_name(where, data, "point").lower()
    if kind not in LIGHT_TYPES:
        raise SceneError(f"{where}: TYPE must be one of {', '.join(LIGHT_TYPES)}, got {data.get('TYPE')!r}")
    if "TRANSFORM" in data:
        m = _matrix(where, data["TRANSFORM"])
    else:
        position = np.array(_vec(f"{where}: POSITION", data.get("POSITION", (0.0, 0.0, 0.0))))
        direction = np.array(_vec(f"{where}: DIRECTION", data.get("DIRECTION", (0.0, 0.0, -1.0))))
        if not np.linalg.norm(direction) > 0:
            raise SceneError(f"{where}: DIRECTION must not be zero")
        up = (0.0, 0.0, 1.0) if abs(direction[2]) < 0.999 * np.linalg.norm(direction) else (0.0, 1.0, 0.0)
        m = transforms.look_at(position, position + direction, up)
    light = Light(name=name, kind=kind, to_world=to_z_up @ m)
    light.color = _vec(f"{where}: COLOR", data.get("COLOR", (1.0, 1.0, 1.0)))
    light.power = _number(f"{where}: POWER", data.get("POWER", light.power))
    light.radius = _number(f"{where}: RADIUS", data.get("RADIUS", 0.0))
    if light.radius < 0:
        raise SceneError(f"{where}: RADIUS must be >= 0, got {light.radius}")
    light.soft_falloff = _flag(f"{where}: SOFT_FALLOFF", data.get("SOFT_FALLOFF", False))
    light.spot_angle = math.radians(_number(f"{where}: SPOT_ANGLE", data.get("SPOT_ANGLE", math.degrees(light.spot_angle))))
    light.spot_blend = _number(f"{where}: SPOT_BLEND", data.get("SPOT_BLEND", light.spot_blend))
    light.sun_angle = math.radians(_number(f"{where}: ANGLE", data.get("ANGLE", 0.0)))
    light.size = _vec(f"{where}: SIZE", data.get("SIZE", light.size), 2)
    light.visible_camera = _flag(f"{where}: VISIBLE_CAMERA", data.get("VISIBLE_CAMERA", False))
    light.cast_shadow = _flag(f"{where}: CAST_SHADOW", data.get("CAST_SHADOW", True))
    if light.power < 0 or min(light.color) < 0:
        raise SceneError(f"{where}: COLOR and POWER must be >= 0")
    if light.power == 0 or max(light.color) == 0:
        warn(f"{where}: has no power; it gives no light")
    if kind == "spot" and light.spot_angle <= 0:
        warn(f"{where}: SPOT_ANGLE is 0; it gives no light")
    return light


def _camera(reader: _Reader, data: dict, to_z_up: np.ndarray, marker: dict) -> tuple[Camera, dict]:
    reader.unknown_keys("Camera", data, CAMERA_KEYS)
    settings = {}
    if "RES" in data:
        res = _vec("Camera: RES", data["RES"], 2)
        most = int(SETTINGS_BY_NAME["width"].maximum)
        if any(r < 1 or r > most or r != int(r) for r in res):
            raise SceneError(f"{reader.path}: Camera: RES must be two whole numbers from 1 to {most}, got "
                             f"{data['RES']!r}")
        settings["width"], settings["height"] = int(res[0]), int(res[1])
    if "ITERATIONS" in data:
        settings["samples"] = _integer("Camera: ITERATIONS", data["ITERATIONS"])
        most = int(SETTINGS_BY_NAME["samples"].maximum)
        if not 1 <= settings["samples"] <= most:
            raise SceneError(f"{reader.path}: Camera: ITERATIONS must be from 1 to {most}, got {settings['samples']}")
    if "DEPTH" in data:
        settings["max_depth"] = _integer("Camera: DEPTH", data["DEPTH"])
        if settings["max_depth"] > SETTINGS_BY_NAME["max_depth"].maximum:
            raise SceneError(f"{reader.path}: Camera: DEPTH must be at most {int(SETTINGS_BY_NAME['max_depth'].maximum)}, "
                             f"got {settings['max_depth']}")
        if settings["max_depth"] < 1:
            raise SceneError(f"{reader.path}: Camera: DEPTH must be at least 1 (1 sees emitters only), got "
                             f"{settings['max_depth']}")
    if "FILE" in data:
        if not isinstance(data["FILE"], str) or not data["FILE"]:
            raise SceneError(f"{reader.path}: Camera: FILE must be an output name, got {data['FILE']!r}")
        settings["output"] = data["FILE"]
    exact = marker.get("camera")
    if exact:  # cudapt's own files keep the exact camera
        where = f"{reader.path}: cudapt.camera"
        if not isinstance(exact, dict) or not {"to_world", "window", "lens_radius", "focus_distance", "clip"} <= set(exact):
            raise SceneError(f"{where}: expected an object with to_world, window, lens_radius, focus_distance and clip")
        cam = Camera(to_world=_matrix(where, exact["to_world"]), window=_vec(f"{where}: window", exact["window"], 4),
                     lens_radius=_number(f"{where}: lens_radius", exact["lens_radius"]),
                     focus_distance=_number(f"{where}: focus_distance", exact["focus_distance"]),
                     clip=_vec(f"{where}: clip", exact["clip"], 2),
                     orthographic=_flag(f"{where}: orthographic", exact.get("orthographic", False)))
        return cam, settings
    try:
        eye = _vec("Camera: EYE", data.get("EYE", (0, 0, 0)))
        lookat = _vec("Camera: LOOKAT", data.get("LOOKAT", (0, 0, -1)))
        up = _vec("Camera: UP", data.get("UP", (0, 1, 0)))
        r = to_z_up[:3, :3]
        to_world = transforms.look_at(r @ eye, r @ lookat, r @ up)
    except ValueError as e:
        raise SceneError(f"{reader.path}: Camera: {e}") from None
    aspect = settings.get("width", 1) / settings.get("height", 1)
    if "ORTHO_HEIGHT" in data:  # cudapt's extension: an orthographic view this many units high
        height = _number("Camera: ORTHO_HEIGHT", data["ORTHO_HEIGHT"])
        if not 0 < height < math.inf:
            raise SceneError(f"{reader.path}: Camera: ORTHO_HEIGHT must be a positive number, got {height}")
        t = height / 2
        cam = Camera(to_world=to_world, window=(-t * aspect, t * aspect, -t, t), orthographic=True)
    else:
        fovy = _number("Camera: FOVY", data.get("FOVY", 45.0))
        if not 0 < fovy < 90:
            raise SceneError(f"{reader.path}: Camera: FOVY (half the vertical field of view) must be in (0, 90), got {fovy}")
        # The seed uses FOVY as the half-angle: the top edge of the image is FOVY degrees off the axis.
        t = math.tan(math.radians(fovy))
        cam = Camera(to_world=to_world, window=(-t * aspect, t * aspect, -t, t))
    radius = data.get("LENSRADIUS", data.get("APERTURE"))
    focus = next((data[k] for k in ("FOCALDISTANCE", "FOCALDIST", "FOCUS_DIS", "FOCUS_DISTANCE", "FOCALLENGTH")
                  if k in data), None)
    if focus is not None:
        cam.focus_distance = _number("Camera: focus distance", focus)
        if cam.focus_distance <= 0:
            raise SceneError(f"{reader.path}: Camera: focus distance must be > 0, got {cam.focus_distance}")
    if radius is None and "DEFOCUS_ANGLE" in data:  # Ray Tracing in One Weekend's spelling
        radius = cam.focus_distance * math.tan(math.radians(_number("Camera: DEFOCUS_ANGLE", data["DEFOCUS_ANGLE"])) / 2)
    if radius is not None:
        cam.lens_radius = _number("Camera: lens radius", radius)
        if cam.lens_radius < 0:
            raise SceneError(f"{reader.path}: Camera: lens radius must be >= 0, got {cam.lens_radius}")
    return cam, settings


def _object_transform(reader: _Reader, where: str, data: dict, shape: str, to_z_up: np.ndarray) -> np.ndarray:
    if "TRANSFORM" in data:
        return to_z_up @ _matrix(f"{reader.path}: {where}", data["TRANSFORM"])
    t = _vec(f"{where}: TRANS", data.get("TRANS", (0, 0, 0)))
    r = _vec(f"{where}: ROTAT", data.get("ROTAT", (0, 0, 0)))
    s = _vec(f"{where}: SCALE", data.get("SCALE", (1, 1, 1)))
    if shape == "sphere" and any(c <= 0 for c in s):
        raise SceneError(f"{reader.path}: {where}: a sphere's SCALE (its diameter) must be positive, got {list(s)}")
    if any(c == 0 for c in s):
        raise SceneError(f"{reader.path}: {where}: SCALE has a zero component {list(s)}: the object is flat")
    return to_z_up @ transforms.trs(t, r, s)


def load(path: str, strict_paths: bool = False) -> SceneDescription:
    """Reads a scene file; errors are SceneError naming the file and the object, warnings SceneWarning.
    A file the scene refers to outside its folder is a warning, or with strict_paths an error. The
    file's render settings (RES, ITERATIONS, DEPTH, cudapt.settings) are checked here too, so that
    every error of the file's own making names it."""
    from .settings import make_settings
    try:
        desc = _load(path, strict_paths)
        make_settings({k: v for k, v in desc.settings.items() if k in SETTINGS_BY_NAME})
    except SceneError as e:
        raise naming(path, e) from None
    return desc


def naming(path: str, error: SceneError) -> SceneError:
    """error as one that names the scene file at path (itself where it does already)."""
    return error if path in str(error) else SceneError(f"{path}: {error}")


def _load(path: str, strict_paths: bool) -> SceneDescription:
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except FileNotFoundError:
        raise SceneError(f"{path}: scene file not found") from None
    except IsADirectoryError:
        raise SceneError(f"{path}: is a folder, not a scene file") from None
    except OSError as e:
        raise SceneError(f"{path}: cannot read: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise SceneError(f"{path}: not valid JSON: {e.msg} at line {e.lineno}, column {e.colno}") from None
    except UnicodeDecodeError:
        raise SceneError(f"{path}: not a JSON scene (not UTF-8 text)") from None
    except RecursionError:
        raise SceneError(f"{path}: not a scene: arrays or objects nested too deep") from None
    except ValueError as e:  # a number of thousands of digits
        raise SceneError(f"{path}: not valid JSON: {e}") from None
    if not isinstance(data, dict):
        raise SceneError(f"{path}: expected a JSON object at the top level")
    reader = _Reader(path, strict_paths)
    reader.unknown_keys("top level", data, TOP_KEYS)
    marker = data.get("cudapt") or {}
    if not isinstance(marker, dict) or not isinstance(marker.get("settings", {}), dict):
        raise SceneError(f"{path}: 'cudapt' must be an object, its 'settings' an object of setting names to values")
    own = bool(marker) and marker.get("up") == "Z"
    to_z_up = np.eye(4) if own else transforms.Y_UP_TO_Z_UP
    desc = SceneDescription(source=os.path.abspath(path))

    materials = data.get("Materials")
    if not isinstance(materials, dict) or not materials:
        raise SceneError(f"{path}: 'Materials' must be an object with at least one material")
    index = {}
    for name, m in materials.items():
        index[name] = len(desc.materials)
        desc.materials.append(_material(reader, name, m))

    if not isinstance(data.get("Camera"), dict):
        raise SceneError(f"{path}: 'Camera' is missing or not an object")
    desc.camera, desc.settings = _camera(reader, data["Camera"], to_z_up, marker)
    desc.settings.update(marker.get("settings", {}))

    objects = data.get("Objects", [])
    if not isinstance(objects, list):
        raise SceneError(f"{path}: 'Objects' must be a list")
    mesh_cache: dict = {}
    for i, obj in enumerate(objects):
        if not isinstance(obj, dict):
            raise SceneError(f"{path}: object {i}: expected an object")
        name = str(obj.get("NAME", obj.get("name", f"object{i}")))
        where = f"object {i} ('{name}')"
        reader.unknown_keys("object", obj, OBJECT_KEYS)
        type_name = _type_name(f"{path}: {where}", obj, "")
        shape = OBJECT_TYPES.get(type_name.lower())
        if shape is None:
            warn(f"{path}: {where}: unsupported TYPE '{type_name}'; object skipped")
            continue
        names = obj.get("MATERIALS", [obj.get("MATERIAL")])
        if not isinstance(names, list) or not names:
            raise SceneError(f"{path}: {where}: MATERIALS must be a non-empty list")
        for n in names:
            if not isinstance(n, str) or n not in index:
                raise SceneError(f"{path}: {where}: material {n!r} is not defined in Materials")
        to_world = _object_transform(reader, where, obj, shape, to_z_up)
        if shape == "mesh":
            if "FILE" not in obj:
                raise SceneError(f"{path}: {where}: a mesh needs FILE")
            file = reader.resolve(where, obj["FILE"])
            if file not in mesh_cache:
                mesh, _ = load_obj(file, name=os.path.splitext(os.path.basename(file))[0])
                if len(names) == 1:
                    mesh.material_ids = None  # one material for the whole mesh
                elif mesh.material_ids is not None and mesh.material_ids.max() >= len(names):
                    raise SceneError(f"{path}: {where}: mesh uses {mesh.material_ids.max() + 1} materials "
                                     f"but MATERIALS lists {len(names)}")
                mesh_cache[file] = len(desc.meshes)
                desc.meshes.append(mesh)
            shape_ref = mesh_cache[file]
            if "TEXSPACE" in obj:
                space = obj["TEXSPACE"]
                if not isinstance(space, list) or len(space) != 2:
                    raise SceneError(f"{path}: {where}: TEXSPACE must be [lowest corner, extent]")
                desc.meshes[shape_ref].texspace = np.array(
                    [_vec(f"{path}: {where}: TEXSPACE", space[0]), _vec(f"{path}: {where}: TEXSPACE", space[1])],
                    np.float32)
        else:
            shape_ref = shape
        visibility = {field: _flag(f"{path}: {where}: {key}", obj[key]) for key, field in VISIBILITY_KEYS.items()
                      if key in obj}
        if "COLOR" in obj:  # Object Info's inputs
            visibility["color"] = _vec(f"{path}: {where}: COLOR", obj["COLOR"], 4)
        if "RANDOM" in obj:
            visibility["random"] = _number(f"{path}: {where}: RANDOM", obj["RANDOM"])
        if "PASS_INDEX" in obj:
            visibility["pass_index"] = int(_number(f"{path}: {where}: PASS_INDEX", obj["PASS_INDEX"]))
        desc.instances.append(Instance(name=name, shape=shape_ref, to_world=to_world,
                                       materials=[index[n] for n in names], **visibility))

    lights = data.get("Lights", [])
    if not isinstance(lights, list):
        raise SceneError(f"{path}: 'Lights' must be a list")
    desc.lights = [_light(reader, i, light, to_z_up) for i, light in enumerate(lights)]

    desc.textures = reader.textures

    env = data.get("EnvMap", data.get("EnvironmentMap"))
    world = marker.get("world", {})
    if not isinstance(world, dict):
        raise SceneError(f"{path}: cudapt.world: expected an object")
    desc.world = World(color=_vec(f"{path}: cudapt.world: color", world.get("color", [0.0, 0.0, 0.0])),
                       strength=_number(f"{path}: cudapt.world: strength", world.get("strength", 1.0)))
    if world.get("rotation") is not None:
        rotation = world["rotation"]
        if not (isinstance(rotation, list) and len(rotation) == 3 and
                all(isinstance(r, list) and len(r) == 3 and all(_is_number(x) for x in r) for r in rotation)):
            raise SceneError(f"{path}: cudapt.world: rotation must be a 3x3 matrix")
        desc.world.rotation = np.array(rotation, dtype=np.float64)
    if "PROGRAM" in world:
        desc.world.program = _program(reader, "world", world)
        size = world.get("BAKE_SIZE", [1024, 512])
        if not isinstance(size, list) or len(size) != 2 or not all(isinstance(v, int) and v > 0 for v in size):
            raise SceneError(f"{path}: world: BAKE_SIZE must be [width, height] in texels")
        desc.world.bake_size = tuple(size)
    if env is not None:
        if not isinstance(env, dict):
            raise SceneError(f"{path}: environment map: expected an object")
        reader.unknown_keys("environment map", env, ENV_KEYS)
        file = next((env[k] for k in ("TEXTURE", "FILE", "Path", "PATH") if k in env), None)
        if file is None:
            raise SceneError(f"{path}: environment map: needs TEXTURE (or FILE / Path)")
        desc.world.image = read_image(reader.resolve("environment map", str(file)))
        bad = ~np.isfinite(desc.world.image)
        if bad.any():
            warn(f"{path}: environment map: {int(bad.any(axis=-1).sum())} non-finite pixels rendered black")
            desc.world.image = np.where(bad, 0.0, desc.world.image).astype(np.float32)
        if "STRENGTH" in env:
            desc.world.strength = _number("environment map: STRENGTH", env["STRENGTH"])
        if "ROTAT" in env and not own:
            r = transforms.rotate_xyz(_vec("environment map: ROTAT", env["ROTAT"]))
            c = to_z_up
            desc.world.rotation = (c @ r @ c.T)[:3, :3]
    desc.inputs = sorted(reader.inputs)
    return desc


def write(desc: SceneDescription, path: str) -> None:
    """Writes desc as a cudapt scene file (Z up) with its meshes (OBJ) and environment map (EXR) in a
    folder beside it named after the file."""
    folder = os.path.dirname(os.path.abspath(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    assets = stem + "_assets"
    os.makedirs(os.path.join(folder, assets), exist_ok=True)
    names = [m.name for m in desc.materials]
    unique = {}
    for i, n in enumerate(names):  # JSON keys must be unique
        unique[i] = n if names.count(n) == 1 and n not in unique.values() else f"{n}.{i}"
    def texture_file(index):
        texture = desc.textures[index]
        file = f"{assets}/texture_{index}_{_safe(os.path.splitext(texture.name)[0])}.exr"
        img = np.asarray(texture.image, np.float32)
        rgba = img if img.shape[2] == 4 else np.concatenate([img, np.ones(img.shape[:2] + (1,), np.float32)], -1)
        write_exr(os.path.join(folder, file), rgba)
        return file

    def program_keys(program):
        """PROGRAM with its images as files: the image instructions index PROGRAM_TEXTURES."""
        used = sorted({ins.texture for ins in program.instructions if ins.op in TEXTURE_OPS})
        local = {t: k for k, t in enumerate(used)}
        instructions = program_to_json(program)
        for d in instructions:
            if d["op"] in TEXTURE_OPS:
                d["texture"] = local[d["texture"]]
        return {"PROGRAM": instructions, "PROGRAM_TEXTURES": [texture_file(t) for t in used],
                "PROGRAM_WRAPS": [desc.textures[t].wrap for t in used]}

    materials = {}
    for i, m in enumerate(desc.materials):
        materials[unique[i]] = {
            "TYPE": SEED_TYPE_NAMES[m.kind], "RGB": list(m.base_color), "SPECRGB": list(m.specular_color),
            "IOR": m.ior, "EMITTANCE": 1.0, "EMISSION": list(m.emission), "ONESIDED": m.one_sided,
            "MULTISCATTER": m.multiscatter, "ROUGHNESS": m.roughness, "METALLIC": m.metallic, "TRANSMISSION": m.transmission,
        }
        for key, (slot, _) in TEXTURE_KEYS.items():
            if slot in m.textures:
                materials[unique[i]][key] = texture_file(m.textures[slot])
                materials[unique[i]]["TEXTURE_WRAP"] = desc.textures[m.textures[slot]].wrap
        if m.program is not None:
            materials[unique[i]].update(program_keys(m.program))
        if "normal" in m.textures:
            materials[unique[i]]["NORMAL_STRENGTH"] = m.normal_strength
    s = desc.settings
    cam = desc.camera
    eye = cam.to_world[:3, 3]
    camera = {"EYE": eye.tolist(), "LOOKAT": (eye - cam.to_world[:3, 2]).tolist(), "UP": cam.to_world[:3, 1].tolist()}
    if cam.orthographic:
        camera["ORTHO_HEIGHT"] = cam.window[3] - cam.window[2]
    else:
        camera["FOVY"] = math.degrees(math.atan(cam.window[3]))
    # Only the settings the description has: a reader then gets exactly these back.
    if "width" in s and "height" in s:
        camera["RES"] = [int(s["width"]), int(s["height"])]
    for key, name, kind in (("ITERATIONS", "samples", int), ("DEPTH", "max_depth", int), ("FILE", "output", str)):
        if name in s:
            camera[key] = kind(s[name])
    objects = []
    mesh_files = {}
    for k, mesh in enumerate(desc.meshes):
        file = f"{assets}/{k}_{_safe(mesh.name)}.obj"
        slots = None
        if mesh.material_ids is not None:
            slots = [f"slot{j}" for j in range(int(mesh.material_ids.max()) + 1)]
        write_obj(mesh, os.path.join(folder, file), slots)
        mesh_files[k] = file
    for inst in desc.instances:
        o = {"NAME": inst.name, "TRANSFORM": np.asarray(inst.to_world).tolist(),
             "MATERIALS": [unique[i] for i in inst.materials]}
        if isinstance(inst.shape, str):
            o["TYPE"] = {"box": "cube"}.get(inst.shape, inst.shape)
        else:
            o["TYPE"] = "mesh"
            o["FILE"] = mesh_files[inst.shape]
            if desc.meshes[inst.shape].texspace is not None:
                o["TEXSPACE"] = np.asarray(desc.meshes[inst.shape].texspace, np.float64).tolist()
        o.update({key: False for key, field in VISIBILITY_KEYS.items() if not getattr(inst, field)})
        if tuple(inst.color) != (1.0, 1.0, 1.0, 1.0):
            o["COLOR"] = list(inst.color)
        if inst.random:
            o["RANDOM"] = inst.random
        if inst.pass_index:
            o["PASS_INDEX"] = inst.pass_index
        objects.append(o)
    marker = {
        "version": 1, "up": "Z",
        "camera": {"to_world": np.asarray(cam.to_world).tolist(), "window": list(cam.window),
                   "lens_radius": cam.lens_radius, "focus_distance": cam.focus_distance, "clip": list(cam.clip),
                   "orthographic": cam.orthographic},
        "world": {"color": list(desc.world.color), "strength": desc.world.strength,
                  "rotation": np.asarray(desc.world.rotation).tolist()},
        "settings": {k: v for k, v in s.items() if k not in ("width", "height", "samples", "max_depth", "output")},
    }
    if desc.world.program is not None:
        marker["world"].update(program_keys(desc.world.program), BAKE_SIZE=list(desc.world.bake_size))
    data = {"Materials": materials, "Camera": camera, "Objects": objects, "cudapt": marker}
    if desc.lights:
        data["Lights"] = [{"NAME": light.name, "TYPE": light.kind, "TRANSFORM": np.asarray(light.to_world).tolist(),
                           "COLOR": list(light.color), "POWER": light.power, "RADIUS": light.radius,
                           "SOFT_FALLOFF": light.soft_falloff, "SPOT_ANGLE": math.degrees(light.spot_angle),
                           "SPOT_BLEND": light.spot_blend, "ANGLE": math.degrees(light.sun_angle),
                           "SIZE": list(light.size), "VISIBLE_CAMERA": light.visible_camera,
                           "CAST_SHADOW": light.cast_shadow}
                          for light in desc.lights]
    if desc.world.image is not None and desc.world.program is None:
        file = f"{assets}/environment.exr"
        img = desc.world.image
        write_exr(os.path.join(folder, file), np.concatenate([img, np.ones(img.shape[:2] + (1,), np.float32)], axis=-1))
        data["EnvMap"] = {"TEXTURE": file, "STRENGTH": desc.world.strength}
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=1)
    os.replace(tmp, path)


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:60] or "mesh"
