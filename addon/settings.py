"""The one table of render settings: each has one snake_case name, used by RenderSettings, by the
Blender properties (scene.cudapt) and as a JSON key (in a scene file's "cudapt" section), and a
--kebab-case flag on the CLI. The README's table is generated from this list (and a test checks it)."""
from __future__ import annotations

from dataclasses import dataclass

from . import _core
from ._core import RenderSettings


@dataclass(frozen=True)
class Setting:
    name: str
    kind: type | tuple  # bool, int, float, str (the device) or a tuple of the allowed strings
    help: str
    label: str
    default: object
    minimum: float | None = None  # numbers only
    maximum: float | None = None
    choices: tuple = ()  # enums and the device: (name, label, help) each

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")


def _setting(entry: dict) -> Setting:
    choices = tuple(tuple(c) for c in entry.get("choices", ()))
    kind = {"int": int, "float": float, "bool": bool, "device": str}.get(entry["kind"])
    return Setting(entry["name"], kind if kind else tuple(c[0] for c in choices), entry["help"], entry["label"],
                   entry["default"], entry.get("min"), entry.get("max"), choices)


# Declared once in the core (settings.h: CUDAPT_RENDER_SETTINGS), read here through the bindings.
SETTINGS = [_setting(entry) for entry in _core.render_settings_table()]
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
