"""Cycles' per-object ray visibility (Object > Visibility > Ray Visibility) onto cudapt's: camera and
shadow rays apart, and the rays surfaces scatter (diffuse, glossy, transmission) as one kind."""
from __future__ import annotations

SCATTERED_RAYS = ("diffuse", "glossy", "transmission")


def hidden_scattered_rays(obj) -> list[str]:
    """The scattered ray kinds the object (a mesh or a lamp) is hidden from."""
    return [ray for ray in SCATTERED_RAYS if not getattr(obj, f"visible_{ray}", True)]


def warn_light_linking(obj, warn) -> None:
    """Light and shadow linking (Object > Shading > Light Linking) are not modelled: said once per object."""
    linking = getattr(obj, "light_linking", None)
    if linking is not None and (linking.receiver_collection is not None or linking.blocker_collection is not None):
        warn(f"object '{obj.name}': light and shadow linking are not modelled; its light reaches every object "
             "and every object casts its shadow")


def instance_visibility(obj, warn) -> dict:
    """The Instance's ray visibility. An object hidden from some scattered rays but not all stays visible
    to all, with a warning. Holdout and shadow catcher are not modelled: said too."""
    hidden = hidden_scattered_rays(obj)
    if 0 < len(hidden) < len(SCATTERED_RAYS):
        warn(f"object '{obj.name}': only diffuse, glossy and transmission visibility off together are modelled "
             f"({', '.join(hidden)} off); those rays still see it")
    warn_light_linking(obj, warn)
    for attribute, what in (("is_holdout", "holdout"), ("is_shadow_catcher", "shadow catcher")):
        if getattr(obj, attribute, False):
            warn(f"object '{obj.name}': {what} is not modelled; rendered as an ordinary object")
    return dict(visible_camera=bool(getattr(obj, "visible_camera", True)),
                visible_shadow=bool(getattr(obj, "visible_shadow", True)),
                visible_indirect=len(hidden) < len(SCATTERED_RAYS))
