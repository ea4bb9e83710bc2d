"""Denoising a finished render with Intel Open Image Denoise through the pyoidn package (its wheel bundles
libOpenImageDenoise), guided by the Denoising Albedo and Normal passes the core records, as Cycles'
render denoiser does: the prefilter modes and qualities are Cycles' (settings.h's denoise_prefilter and
denoise_quality). Where pyoidn cannot be imported the image stays as rendered and a warning says why."""
import numpy as np

from .warnings import warn

ALBEDO, NORMAL = "Denoising Albedo", "Denoising Normal"


def _pyoidn():
    """The pyoidn module, or None (with a warning naming why) where it cannot be loaded."""
    try:
        import pyoidn
        return pyoidn
    except Exception as e:  # ImportError, or the bundled library failing to load (OSError)
        warn(f"denoise: Intel Open Image Denoise is not available ({e}); the image is left undenoised "
             "(pip install pyoidn)")
        return None


def denoise(rgba: np.ndarray, passes: dict, prefilter: str = "accurate", quality: str = "high",
            guides: str = "rgb_albedo_normal") -> np.ndarray | None:
    """The denoised copy of rgba (alpha kept), or None where pyoidn is unavailable. passes: the render's
    passes by Cycles' name, holding the albedo and normal guides; guides: which of them guide it (Cycles'
    Denoising Input Passes: rgb, rgb_albedo, rgb_albedo_normal)."""
    oidn = _pyoidn()
    if oidn is None:
        return None
    color = np.ascontiguousarray(np.nan_to_num(rgba[..., :3], nan=0.0, posinf=0.0, neginf=0.0), np.float32)
    albedo = normal = None
    if guides != "rgb":
        albedo = np.ascontiguousarray(np.clip(passes[ALBEDO], 0.0, 1.0), np.float32)
    if guides == "rgb_albedo_normal":
        normal = np.ascontiguousarray(np.clip(passes[NORMAL], -1.0, 1.0), np.float32)
    if prefilter == "accurate":  # each guide denoised first, on its own (OIDN's prefiltering)
        albedo = oidn.denoise(albedo, quality=quality) if albedo is not None else None
        normal = oidn.denoise(normal, quality=quality) if normal is not None else None
    out = oidn.denoise(np.maximum(color, 0.0), albedo, normal, hdr=True,
                       clean_aux=prefilter != "fast" and albedo is not None, quality=quality)
    result = rgba.copy()
    result[..., :3] = out
    return result


def finish(rgba: np.ndarray, passes: dict, settings) -> tuple[np.ndarray, dict]:
    """What a finished render delivers when settings.denoise is on: the denoised image, and the passes
    with the render as it came out under Cycles' name "Noisy Image". Unchanged when off or unavailable."""
    if not settings.denoise:
        return rgba, passes
    denoised = denoise(rgba, passes, settings.denoise_prefilter, settings.denoise_quality)
    if denoised is None:
        return rgba, passes
    return denoised, dict(passes, **{"Noisy Image": rgba})
