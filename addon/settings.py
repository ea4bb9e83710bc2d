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
    """RenderSettings from defaults, then `values`, then keyword overrides; an unknown name or a value of
    the wrong kind or out of range is a SceneError naming the setting."""
    rs = RenderSettings()
    merged = dict(values or {})
    merged.update({k: v for k, v in overrides.items() if v is not None})  # None: keep what values say
    for name, value in merged.items():
        if name not in SETTINGS_BY_NAME:
            raise _core.SceneError(f"settings: unknown setting '{name}'")
        setattr(rs, name, checked_value(SETTINGS_BY_NAME[name], value))
    rs.validate()
    if rs.max_depth == 0:
        from .warnings import warn
        warn("settings: max_depth 0 traces no path segment: the image is black")
    return rs


def checked_value(setting: Setting, value):
    """value as the setting takes it: the kind it declares (integral floats count as integers), integers
    inside the range the core declares (RenderSettings' fields are 32-bit); else a SceneError."""
    def bad(expected: str):
        return _core.SceneError(f"settings: {setting.name} must be {expected}, got {value!r}")
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if setting.kind is bool:
        if not isinstance(value, bool):
            raise bad("true or false")
        return value
    if setting.kind is int:
        if not number or value != value or value in (float("inf"), float("-inf")) or int(value) != value:
            raise bad("a whole number")
        if value < setting.minimum:
            raise bad(f"at least {setting.minimum}")
        if value > setting.maximum:
            raise bad(f"at most {setting.maximum}")
        return int(value)
    if setting.kind is float:
        if not number:
            raise bad("a number")
        return float(value)
    if not isinstance(value, str):
        raise bad("a name" if setting.kind is str else "one of " + ", ".join(f"'{c}'" for c in setting.kind))
    return value


def settings_dict(rs: RenderSettings) -> dict:
    return {s.name: getattr(rs, s.name) for s in SETTINGS}
