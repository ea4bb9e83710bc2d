"""Blender lamps onto cudapt's lights, in Cycles' units: point and spot power in watts (intensity
P / (4 pi) W/sr), sun strength in W/m^2, area power in watts over its one-sided area. What Cycles does
that cudapt does not model yet is named once in a warning."""
from __future__ import annotations

import math

import numpy as np

from ...scene import Light
from .visibility import hidden_scattered_rays, warn_light_linking

AREA_SHAPES = {"SQUARE": "rectangle", "RECTANGLE": "rectangle", "DISK": "ellipse", "ELLIPSE": "ellipse"}


def convert(obj, matrix: np.ndarray, warn) -> Light | None:
    lamp = obj.data
    where = f"light '{obj.name}'"
    power = float(lamp.energy) * 2.0 ** float(getattr(lamp, "exposure", 0.0))  # exposure: Blender 4.5+
    color = tuple(float(c) for c in lamp.color)
    if getattr(lamp, "use_temperature", False):  # Blender 4.5+: the colour tints the blackbody's (Blender computes it)
        color = tuple(c * float(t) for c, t in zip(color, lamp.temperature_color))
    if not power > 0 or max(color) <= 0:
        warn(f"{where}: has no power; it gives no light")
        return None
    warn_light_linking(obj, warn)
    hidden = hidden_scattered_rays(obj)
    if hidden:
        warn(f"{where}: ray visibility other than the camera's is not modelled ({', '.join(hidden)} off); "
             "those rays still get its light")
    light = Light(name=obj.name, kind="point", to_world=matrix, color=color, power=power,
                  visible_camera=bool(getattr(obj, "visible_camera", False)),
                  cast_shadow=bool(getattr(lamp, "use_shadow", True)))
    if lamp.type in ("POINT", "SPOT"):
        light.radius = float(lamp.shadow_soft_size)
        light.soft_falloff = bool(getattr(lamp, "use_soft_falloff", False)) and light.radius > 0
        if lamp.type == "SPOT":
            light.kind = "spot"
            light.spot_angle, light.spot_blend = float(lamp.spot_size), float(lamp.spot_blend)
            if light.spot_angle <= 1e-6:
                warn(f"{where}: spot angle is 0; it gives no light")
                return None
    elif lamp.type == "SUN":
        light.kind, light.sun_angle = "sun", float(lamp.angle)
    elif lamp.type == "AREA":
        light.kind = AREA_SHAPES.get(lamp.shape, "rectangle")
        size_y = lamp.size_y if lamp.shape in ("RECTANGLE", "ELLIPSE") else lamp.size
        light.size = (float(lamp.size), float(size_y))
        if getattr(lamp, "normalize", True) is False:  # Blender 4.5+: power per unit area
            scale = np.linalg.norm(matrix[:3, 0]) * np.linalg.norm(matrix[:3, 1])
            area = light.size[0] * light.size[1] * scale * (math.pi / 4 if light.kind == "ellipse" else 1.0)
            light.power *= area
        if float(getattr(lamp, "spread", math.pi)) < math.pi - 1e-4:
            warn(f"{where}: area light spread below 180 degrees is not modelled; it spreads fully")
    else:
        warn(f"{where}: light type {lamp.type} is not supported; skipped")
        return None
    return light
