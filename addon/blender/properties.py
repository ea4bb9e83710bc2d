"""scene.cudapt: every render setting, saved in the .blend, under the names of the README's table. The
properties are made from the core's one table of settings (cudapt.settings); what Blender holds elsewhere
(resolution, Film > Transparent, the view layer's passes) is read from there, and the settings Cycles also
has follow Cycles' value until set here, showing the value that will render."""
import bpy

from ..settings import SETTINGS, SETTINGS_BY_NAME

# Table settings Blender takes from its own data (render size, Film > Transparent, the view layer's
# passes) or spells its own way below (samples per use, bounces as Cycles counts them, the device).
NOT_PROPERTIES = {"width", "height", "samples", "max_depth", "max_diffuse_bounces", "max_glossy_bounces",
                  "max_transmission_bounces", "max_transparent_bounces", "render_passes", "film_transparent", "device"}
SCENE_SETTINGS = [s.name for s in SETTINGS if s.name not in NOT_PROPERTIES]

# Ours that follow Cycles' scene.cycles.<name> until set here: (ours, Cycles', the table's setting or None).
FOLLOWS_CYCLES = (("max_bounces", "max_bounces", None), ("diffuse_bounces", "diffuse_bounces", "max_diffuse_bounces"),
                  ("glossy_bounces", "glossy_bounces", "max_glossy_bounces"),
                  ("transmission_bounces", "transmission_bounces", "max_transmission_bounces"),
                  ("transparent_bounces", "transparent_max_bounces", "max_transparent_bounces"),
                  ("exposure", "film_exposure", "exposure"), ("clamp_direct", "sample_clamp_direct", "clamp_direct"),
                  ("clamp_indirect", "sample_clamp_indirect", "clamp_indirect"), ("denoise", "use_denoising", "denoise"),
                  ("denoise_prefilter", "denoising_prefilter", "denoise_prefilter"),
                  ("denoise_quality", "denoising_quality", "denoise_quality"), ("time_limit", "time_limit", "time_limit"),
                  ("viewport_denoise", "use_preview_denoising", "viewport_denoise"),
                  ("viewport_denoise_input", "preview_denoising_input_passes", "viewport_denoise_input"),
                  ("viewport_denoise_prefilter", "preview_denoising_prefilter", "viewport_denoise_prefilter"),
                  ("viewport_denoise_quality", "preview_denoising_quality", "viewport_denoise_quality"),
                  ("viewport_denoise_start_sample", "preview_denoising_start_sample", "viewport_denoise_start_sample"),
                  ("adaptive_sampling", "use_adaptive_sampling", "adaptive_sampling"),
                  ("adaptive_threshold", "adaptive_threshold", "adaptive_threshold"),
                  ("adaptive_min_samples", "adaptive_min_samples", "adaptive_min_samples"),
                  ("filter_glossy", "blur_glossy", "filter_glossy"),
                  ("caustics_reflective", "caustics_reflective", "caustics_reflective"),
                  ("caustics_refractive", "caustics_refractive", "caustics_refractive"),
                  ("light_tree", "use_light_tree", "light_tree"))
FOLLOWS = {ours: cycles for ours, cycles, _ in FOLLOWS_CYCLES}
BLENDER_DEFAULTS = {"max_bounces": 12, "diffuse_bounces": 4, "glossy_bounces": 4, "transmission_bounces": 12,
                    "transparent_bounces": 8}


def _following(key: str, make, default, items=None, **kwargs):
    """A property that shows (and renders) Cycles' value until the user sets it here. items: an enum's
    (identifier, label, help) choices, whose getter Blender asks for an index (Cycles' identifiers are
    ours in capitals)."""
    def get(self):
        if key in self:  # set here (also in files saved before properties followed this way)
            return self[key]
        cycles = getattr(self.id_data, "cycles", None)
        value = getattr(cycles, FOLLOWS[key], default) if cycles is not None else default
        if items is None:
            return value
        names = [item[0] for item in items]
        return names.index(value.lower()) if value.lower() in names else names.index(default)

    def set(self, value):
        self[key] = value
    if items is not None:
        kwargs["items"] = items
    return make(default=default, get=get, set=set, **kwargs)


def _property(setting, name=None, label=None, default=None):
    """The bpy property of a table setting (name/label/default: Blender's own where they differ)."""
    name = name or setting.name
    label = label or setting.label
    default = setting.default if default is None else default
    description = setting.help[0].upper() + setting.help[1:]
    if setting.kind is bool:
        if name in FOLLOWS:
            return _following(name, bpy.props.BoolProperty, default, name=label,
                              description=description + "; follows Cycles' setting until set here")
        return bpy.props.BoolProperty(name=label, default=default, description=description)
    if isinstance(setting.kind, tuple):
        items = list(setting.choices)
        if name in FOLLOWS:
            return _following(name, bpy.props.EnumProperty, default, items=items, name=label,
                              description=description + "; follows Cycles' setting until set here")
        return bpy.props.EnumProperty(name=label, items=items, default=default, description=description)
    make = bpy.props.IntProperty if setting.kind is int else bpy.props.FloatProperty
    limits = dict(min=setting.minimum, max=min(setting.maximum, 2**31 - 1) if setting.kind is int else setting.maximum)
    if setting.kind is float:
        default = float(f"{default:.7g}")  # the table's float32 default, as written there
    if name in FOLLOWS:
        return _following(name, make, default, name=label, description=description + "; follows Cycles' "
                          "setting until set here", **limits)
    return make(name=label, default=default, description=description, **limits)


def _annotations() -> dict:
    device = SETTINGS_BY_NAME["device"]
    props = {
        "device": bpy.props.EnumProperty(name="Device", items=[(n.upper(), label, text) for n, label, text in device.choices],
                                         default="AUTO", description="Which backend renders"),
        "cuda_devices": bpy.props.StringProperty(
            name="CUDA Devices", default="",
            description="Device numbers to render on together, such as 0,2 (empty: every visible GPU)"),
        "samples": _property(SETTINGS_BY_NAME["samples"]),
        "viewport_samples": bpy.props.IntProperty(name="Viewport Samples", default=32, min=1, soft_max=1024,
                                                  description="Samples per pixel of the viewport preview"),
        "max_bounces": _following("max_bounces", bpy.props.IntProperty, BLENDER_DEFAULTS["max_bounces"], name="Total",
                                  min=0, max=1024, description="Bounces as Cycles counts them (max depth = bounces "
                                  "+ 2; fewer is faster and darker); follows Cycles' setting until set here"),
    }
    for ours, _, table_name in FOLLOWS_CYCLES:
        if table_name and ours not in SCENE_SETTINGS:
            props[ours] = _property(SETTINGS_BY_NAME[table_name], ours, default=BLENDER_DEFAULTS[ours])
    for name in SCENE_SETTINGS:
        props[name] = _property(SETTINGS_BY_NAME[name])
    return props


CudaptSceneSettings = type("CudaptSceneSettings", (bpy.types.PropertyGroup,), {"__annotations__": _annotations()})


def settings_values(scene, preview: bool = False) -> dict:
    """The RenderSettings values (snake_case names) from scene.cudapt and Blender's own settings."""
    props = scene.cudapt
    values = {n: getattr(props, n) for n in SCENE_SETTINGS}
    values["samples"] = props.viewport_samples if preview else props.samples
    values["max_depth"] = props.max_bounces + 2
    for kind in ("diffuse", "glossy", "transmission", "transparent"):
        values[f"max_{kind}_bounces"] = getattr(props, f"{kind}_bounces")
    # The viewport's progressive preview samples every pixel (Cycles' own viewport switch is apart).
    values["adaptive_sampling"] = props.adaptive_sampling and not preview
    # Render > Film > Transparent, as Cycles takes it; the viewport draws the world behind the objects.
    values["film_transparent"] = bool(scene.render.film_transparent) and not preview
    values["device"] = props.device.lower()
    if props.device == "CUDA" and props.cuda_devices.strip():
        values["device"] = "cuda:" + props.cuda_devices.replace(" ", "")
    return values


def register():
    bpy.utils.register_class(CudaptSceneSettings)
    bpy.types.Scene.cudapt = bpy.props.PointerProperty(type=CudaptSceneSettings)


def unregister():
    del bpy.types.Scene.cudapt
    bpy.utils.unregister_class(CudaptSceneSettings)
