"""scene.cudapt: every render setting, saved in the .blend, under the names of the README's table."""
import bpy

from ..settings import SETTINGS_BY_NAME


# Bounce limits follow Cycles' (scene.cycles.<name>) until the user sets ours: (ours, Cycles', default).
FOLLOWS_CYCLES = (("max_bounces", "max_bounces", 12), ("diffuse_bounces", "diffuse_bounces", 4),
                  ("glossy_bounces", "glossy_bounces", 4), ("transmission_bounces", "transmission_bounces", 12))


def _bounce_property(name, label, default, what):
    def mark_set(self, _context):
        self[name + "_set"] = True
    return bpy.props.IntProperty(name=label, default=default, min=0, max=1024, update=mark_set,
                                 description=f"{what} as Cycles counts them; follows Cycles' setting until set here")


class CudaptSceneSettings(bpy.types.PropertyGroup):
    device: bpy.props.EnumProperty(
        name="Device", items=[("AUTO", "Auto", "CUDA when a device exists, else the CPU"),
                              ("CPU", "CPU", "Every core of this machine"),
                              ("CUDA", "CUDA", "Every NVIDIA GPU together, or those listed below")],
        default="AUTO", description="Which backend renders")
    cuda_devices: bpy.props.StringProperty(
        name="CUDA Devices", default="",
        description="Device numbers to render on together, such as 0,2 (empty: every visible GPU)")
    samples: bpy.props.IntProperty(name="Samples", default=64, min=1, soft_max=4096,
                                   description="Samples per pixel for final renders: more is less noise, linearly slower")
    viewport_samples: bpy.props.IntProperty(name="Viewport Samples", default=32, min=1, soft_max=1024,
                                            description="Samples per pixel of the viewport preview")
    max_bounces: _bounce_property("max_bounces", "Max Bounces", 12,
                                  "Bounces (max depth = bounces + 2; fewer is faster and darker)")
    diffuse_bounces: _bounce_property("diffuse_bounces", "Diffuse", 4, "Diffuse bounces")
    glossy_bounces: _bounce_property("glossy_bounces", "Glossy", 4, "Mirror and glass reflections")
    transmission_bounces: _bounce_property("transmission_bounces", "Transmission", 12, "Refractions")
    next_event_estimation: bpy.props.BoolProperty(name="Light Sampling", default=True,
                                                  description=SETTINGS_BY_NAME["next_event_estimation"].help)
    environment_sampling: bpy.props.BoolProperty(name="World Importance Sampling", default=True,
                                                 description=SETTINGS_BY_NAME["environment_sampling"].help)
    seed: bpy.props.IntProperty(name="Seed", default=0, min=0, description=SETTINGS_BY_NAME["seed"].help)
    progressive: bpy.props.BoolProperty(name="Progressive", default=True,
                                        description=SETTINGS_BY_NAME["progressive"].help)
    tile_size: bpy.props.IntProperty(name="Tile Size", default=64, min=8, max=4096,
                                     description=SETTINGS_BY_NAME["tile_size"].help)
    anti_aliasing: bpy.props.BoolProperty(name="Anti-Aliasing", default=True,
                                          description=SETTINGS_BY_NAME["anti_aliasing"].help)
    depth_of_field: bpy.props.BoolProperty(name="Depth of Field", default=True,
                                           description=SETTINGS_BY_NAME["depth_of_field"].help)
    russian_roulette: bpy.props.BoolProperty(name="Russian Roulette", default=True,
                                             description=SETTINGS_BY_NAME["russian_roulette"].help)
    rr_start_depth: bpy.props.IntProperty(name="Roulette Start", default=5, min=0,
                                          description=SETTINGS_BY_NAME["rr_start_depth"].help)
    rr_survival: bpy.props.FloatProperty(name="Roulette Survival", default=0.95, min=0.01, max=1.0,
                                         description=SETTINGS_BY_NAME["rr_survival"].help)
    sampler: bpy.props.EnumProperty(name="Sampler", items=[("independent", "Independent", "Hashed random numbers"),
                                                           ("sobol", "Sobol-Burley", "Owen-scrambled Sobol points: "
                                                            "less noise at low sample counts"),
                                                           ("cis565", "CIS 565 LCG", "The seed's LCG seeded by utilhash"),
                                                           ("cis565_fasthash", "CIS 565 LCG, packed hash",
                                                            "The seed's LCG seeded by a hash of index + (iter << 16) + "
                                                            "(depth << 8)")],
                                    default="independent")
    fresnel: bpy.props.EnumProperty(name="Fresnel", items=[("exact", "Exact", "The dielectric Fresnel equations"),
                                                           ("schlick", "Schlick", "Schlick's approximation: a "
                                                            "little faster, up to 0.04 off near grazing angles")],
                                    default="exact")
    sample_clamp: bpy.props.FloatProperty(name="Sample Clamp", default=0.0, min=0.0,
                                          description=SETTINGS_BY_NAME["sample_clamp"].help)
    stream_compaction: bpy.props.BoolProperty(name="Stream Compaction", default=True,
                                              description=SETTINGS_BY_NAME["stream_compaction"].help)
    compaction_threshold: bpy.props.FloatProperty(name="Compaction Threshold", default=1.0, min=0.0, max=1.0,
                                                  description=SETTINGS_BY_NAME["compaction_threshold"].help)
    sort_by_material: bpy.props.BoolProperty(name="Sort by Material", default=False,
                                             description=SETTINGS_BY_NAME["sort_by_material"].help)
    sort_window: bpy.props.IntProperty(name="Sort Window", default=0, min=0,
                                       description=SETTINGS_BY_NAME["sort_window"].help)
    material_queues: bpy.props.BoolProperty(name="Material Queues", default=False,
                                            description=SETTINGS_BY_NAME["material_queues"].help)
    path_refill: bpy.props.BoolProperty(name="Path Refill", default=False,
                                        description=SETTINGS_BY_NAME["path_refill"].help)
    kernel_specialization: bpy.props.BoolProperty(name="Kernel Specialisation", default=True,
                                                  description=SETTINGS_BY_NAME["kernel_specialization"].help)
    threads: bpy.props.IntProperty(name="Threads", default=0, min=0, description=SETTINGS_BY_NAME["threads"].help)


def settings_values(scene, preview: bool = False) -> dict:
    """The RenderSettings values (snake_case names) from scene.cudapt."""
    props = scene.cudapt
    names = ("seed", "progressive", "tile_size", "anti_aliasing", "depth_of_field", "russian_roulette",
             "rr_start_depth", "rr_survival", "sampler", "fresnel", "sample_clamp", "next_event_estimation",
             "environment_sampling", "stream_compaction", "compaction_threshold",
             "sort_by_material", "sort_window", "material_queues", "path_refill",
             "kernel_specialization", "threads")
    values = {n: getattr(props, n) for n in names}
    values["samples"] = props.viewport_samples if preview else props.samples
    values["max_depth"] = bounce_limit(scene, "max_bounces") + 2
    for kind in ("diffuse", "glossy", "transmission"):
        values[f"max_{kind}_bounces"] = bounce_limit(scene, f"{kind}_bounces")
    # Render > Film > Transparent, as Cycles takes it; the viewport draws the world behind the objects.
    values["film_transparent"] = bool(scene.render.film_transparent) and not preview
    values["device"] = props.device.lower()
    if props.device == "CUDA" and props.cuda_devices.strip():
        values["device"] = "cuda:" + props.cuda_devices.replace(" ", "")
    return values


def bounce_limit(scene, name: str) -> int:
    """scene.cudapt.<name>, or Cycles' until the user has set ours."""
    props = scene.cudapt
    cycles = getattr(scene, "cycles", None)
    cycles_name = next(c for n, c, _ in FOLLOWS_CYCLES if n == name)
    if not props.get(name + "_set", False) and cycles is not None and hasattr(cycles, cycles_name):
        return int(getattr(cycles, cycles_name))
    return getattr(props, name)


def register():
    bpy.utils.register_class(CudaptSceneSettings)
    bpy.types.Scene.cudapt = bpy.props.PointerProperty(type=CudaptSceneSettings)


def unregister():
    del bpy.types.Scene.cudapt
    bpy.utils.unregister_class(CudaptSceneSettings)
