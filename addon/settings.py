"""The one table of render settings: each has one snake_case name, used by RenderSettings, by the
Blender properties (scene.cudapt) and as a JSON key (in a scene file's "cudapt" section), and a
--kebab-case flag on the CLI. The README's table is generated from this list (and a test checks it)."""
from __future__ import annotations

from dataclasses import dataclass

from ._core import RenderSettings


@dataclass(frozen=True)
class Setting:
    name: str
    kind: type | tuple  # bool, int, float or a tuple of the allowed strings
    help: str

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")


SETTINGS = [
    Setting("samples", int, "samples per pixel"),
    Setting("max_depth", int, "path segments traced: 1 = emitters seen directly (= Cycles' max bounces + 2)"),
    Setting("max_diffuse_bounces", int, "diffuse bounces as Cycles counts them (Blender: scene.cycles' value)"),
    Setting("max_glossy_bounces", int, "mirror and glass reflections as Cycles counts them"),
    Setting("max_transmission_bounces", int, "refractions as Cycles counts them"),
    Setting("sampler", ("independent", "sobol", "cis565", "cis565_fasthash"), "random numbers: independent "
            "hashes, Owen-scrambled Sobol points (Cycles' Sobol-Burley; less noise at low sample counts), or the "
            "CIS 565 seed's LCG seeded by utilhash or by a hash of a packed sum (kept to be measured)"),
    Setting("seed", int, "seed of the hashed random numbers"),
    Setting("width", int, "image width in pixels"),
    Setting("height", int, "image height in pixels"),
    Setting("anti_aliasing", bool, "jitter samples inside the pixel (off: through its centre; aliased edges)"),
    Setting("depth_of_field", bool, "use the camera's lens (off: pinhole, everything sharp)"),
    Setting("russian_roulette", bool, "end low-throughput paths at random, unbiased (off: trace to max depth)"),
    Setting("rr_start_depth", int, "segments before roulette starts"),
    Setting("rr_survival", float, "survival probability cap: p = min(rr_survival, max throughput)"),
    Setting("fresnel", ("exact", "schlick"), "dielectric Fresnel: exact equations or Schlick's approximation"),
    Setting("multiscatter_ggx", bool, "rough metal and glass keep the energy single-scattering GGX loses, as Cycles' "
            "Multiscatter GGX (off: single scattering, darker)"),
    Setting("next_event_estimation", bool, "sample a light at every non-specular bounce, weighted by MIS "
            "(off: light only when a path hits an emitter; lamps then go dark)"),
    Setting("environment_sampling", bool, "sample the world map in proportion to its brightness (off: uniformly)"),
    Setting("sample_clamp", float, "largest value a sample may add (fewer fireflies, biased darker); 0: off"),
    Setting("stream_compaction", bool, "CUDA: remove finished paths between bounces"),
    Setting("compaction_threshold", float, "CUDA: compact when fewer than this fraction of paths trace (1: every bounce)"),
    Setting("sort_by_material", bool, "CUDA: sort paths by material before shading"),
    Setting("sort_window", int, "CUDA: sort within windows of this many paths (Cycles: 65536; 0: whole batch)"),
    Setting("material_queues", bool, "CUDA: shade paths on diffuse surfaces apart from the others, each queue with "
            "its own kernel (pbrt-v4's per-material queues; pays on scenes mixing many kinds of material)"),
    Setting("path_refill", bool, "CUDA: a finished path's slot starts the next camera path at once, so the card "
            "stays full (with stream compaction only; pays on open scenes where paths escape early)"),
    Setting("kernel_specialization", bool, "CUDA: kernels compiled for the scene's features only (off: generic)"),
    Setting("progressive", bool, "deliver whole-frame passes (off: finished tiles)"),
    Setting("render_passes", bool, "also render Depth, Normal and the Denoising Albedo / Normal passes "
            "(Blender's compositor Denoise node takes them)"),
    Setting("film_transparent", bool, "Blender's Film > Transparent: the world is left out behind the objects "
            "and alpha is the share of camera rays that hit something (the world still lights the scene)"),
    Setting("tile_size", int, "tile edge in pixels"),
    Setting("threads", int, "CPU worker threads (0: every core)"),
    Setting("device", str, "backend: auto (CUDA when a device exists, else the CPU), cpu, cuda (every visible "
            "device together) or cuda:0,2 (those devices)"),
]
SETTINGS_BY_NAME = {s.name: s for s in SETTINGS}


def make_settings(values: dict | None = None, **overrides) -> RenderSettings:
    """RenderSettings from defaults, then `values`, then keyword overrides; unknown names are an error."""
    rs = RenderSettings()
    merged = dict(values or {})
    merged.update({k: v for k, v in overrides.items() if v is not None})  # None: keep what values say
    for name, value in merged.items():
        if name not in SETTINGS_BY_NAME:
            from ._core import SceneError
            raise SceneError(f"settings: unknown setting '{name}'")
        setting = SETTINGS_BY_NAME[name]
        if setting.kind in (int,) and (isinstance(value, bool) or int(value) != value or value < 0):
            from ._core import SceneError
            raise SceneError(f"settings: {name} must be a non-negative integer, got {value!r}")
        setattr(rs, name, value)
    rs.validate()
    return rs


def settings_dict(rs: RenderSettings) -> dict:
    return {s.name: getattr(rs, s.name) for s in SETTINGS}
