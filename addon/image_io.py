"""Image files: linear EXR through OpenEXR, Radiance .hdr through imagecodecs, 8-bit images through
Pillow (decoded from sRGB to linear). Writes go to a temporary file that is renamed into place, so an
interrupted write never leaves a half-written image."""
from __future__ import annotations

import os
import re
import tempfile

import numpy as np

from ._core import SceneError
from .warnings import warn


def srgb_to_linear(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c: np.ndarray) -> np.ndarray:
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1.0 / 2.4) - 0.055)


def read_image(path: str, colour: bool = True) -> np.ndarray:
    """float32 (H, W, 3) linear RGB, row 0 at the top. 8-bit images are decoded from sRGB unless they
    hold data (colour=False: roughness or metallic maps), whose values are used as stored."""
    if not os.path.isfile(path):
        raise SceneError(f"image {path}: file not found")
    ext = os.path.splitext(path)[1].lower()
    try:
        if ext == ".exr":
            import OpenEXR
            channels = OpenEXR.File(path).channels()
            if "RGBA" in channels:
                rgb = channels["RGBA"].pixels[..., :3]
            elif "RGB" in channels:
                rgb = channels["RGB"].pixels
            elif all(c in channels for c in "RGB"):
                rgb = np.stack([channels[c].pixels for c in "RGB"], axis=-1)
            elif "Y" in channels:
                rgb = np.repeat(channels["Y"].pixels[..., None], 3, axis=-1)
            else:
                raise SceneError(f"image {path}: no RGB channels (has {sorted(channels)})")
            return np.ascontiguousarray(rgb, dtype=np.float32)
        if ext == ".hdr":
            import imagecodecs
            with open(path, "rb") as f:
                return np.ascontiguousarray(imagecodecs.rgbe_decode(f.read()), dtype=np.float32)
        from PIL import Image
        with Image.open(path) as im:
            rgb = np.asarray(im.convert("RGB"), dtype=np.float32) / 255.0
        return (srgb_to_linear(rgb) if colour else rgb).astype(np.float32)
    except SceneError:
        raise
    except Exception as e:  # the libraries raise many types; the message names the file either way
        raise SceneError(f"image {path}: cannot read: {e}") from e


def _remove_orphans(folder: str) -> None:
    """Temporary files left by writers that were killed mid-write (their process is gone): removed."""
    for name in os.listdir(folder):
        m = re.match(r"\.cudapt-(\d+)-", name)
        if not m or int(m.group(1)) == os.getpid():
            continue
        try:
            os.kill(int(m.group(1)), 0)
        except ProcessLookupError:
            try:
                os.remove(os.path.join(folder, name))
            except OSError:
                pass
        except OSError:
            pass  # alive, but another user's


def _replace_atomically(path: str, write) -> None:
    """Writes into a temporary file beside path (named after this process), then renames it over path,
    so no half-written file ever has the final name."""
    folder = os.path.dirname(os.path.abspath(path))
    _remove_orphans(folder)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".cudapt-{os.getpid()}-", suffix=os.path.splitext(path)[1])
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes the file private; give it the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


# Blender's channel names of the render passes beside Combined.
PASS_CHANNELS = {"Depth": "Z", "Normal": "XYZ", "Denoising Albedo": "RGB", "Denoising Normal": "XYZ",
                 "Noisy Image": "RGBA", "Debug Sample Count": "X", "Noise": "X"}


def write_exr(path: str, rgba: np.ndarray, passes: dict | None = None) -> None:
    """Combined as the file's R, G, B, A; each render pass (name -> (h, w, c) array) as an OpenEXR
    layer of Blender's channel names, e.g. Depth.Z and Normal.X/Y/Z."""
    import OpenEXR
    channels = {"RGBA": np.ascontiguousarray(rgba, dtype=np.float32)}
    for name, values in (passes or {}).items():
        for c, channel in enumerate(PASS_CHANNELS[name]):
            channels[f"{name}.{channel}"] = np.ascontiguousarray(values[..., c], dtype=np.float32)
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    _replace_atomically(path, lambda p: OpenEXR.File(header, channels).write(p))


def to_srgb8(rgba: np.ndarray) -> np.ndarray:
    return (linear_to_srgb(rgba[..., :3]) * 255.0 + 0.5).astype(np.uint8)


def write_png(path: str, rgba: np.ndarray) -> None:
    """An sRGB 8-bit preview of linear radiance (clipped to [0, 1]); with alpha where a transparent film
    left some (PNG's alpha is straight: the premultiplied colour is divided by it)."""
    from PIL import Image
    alpha = rgba[..., 3]
    if np.all(alpha >= 1.0):
        image = Image.fromarray(to_srgb8(rgba), "RGB")
    else:
        straight = rgba[..., :3] / np.where(alpha > 0.0, alpha, 1.0)[..., None]
        a8 = (np.clip(alpha, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
        image = Image.fromarray(np.concatenate([to_srgb8(straight), a8[..., None]], axis=-1), "RGBA")
    _replace_atomically(path, lambda p: image.save(p, format="PNG"))


def write_image(path: str, rgba: np.ndarray, passes: dict | None = None, png_writer=None) -> None:
    """The image (and, for .exr, the render passes) to path; a .png cannot hold passes: a warning.
    png_writer(path, rgba): how a .png is written (default write_png, sRGB)."""
    ext = os.path.splitext(path)[1].lower()
    if passes and ext != ".exr":
        warn(f"output {path}: only an .exr output holds the render passes; they are not written")
    if ext == ".exr":
        write_exr(path, rgba, passes)
    elif ext == ".png":
        (png_writer or write_png)(path, rgba)
    else:
        raise SceneError(f"output {path}: unsupported extension '{ext}' (use .exr or .png)")
