"""Image Texture nodes onto cudapt's textures: each image is read once (through foreach_get, flipped to
row 0 at the top, decoded from sRGB when that is its colour space) and shared by every Image Texture that
samples it with the same extension mode."""
from __future__ import annotations

import numpy as np

from ...image_io import srgb_to_linear
from ...scene import Texture

WRAPS = {"REPEAT": "repeat", "EXTEND": "extend", "CLIP": "clip", "MIRROR": "mirror"}


class TextureCache:
    def __init__(self, textures: list):
        self.textures = textures  # the SceneDescription's list, appended to
        self.index: dict = {}

    def load(self, node, warn, where: str) -> int | None:
        """The texture index for an Image Texture node, or None (with a warning) when it has no image."""
        image = node.image
        if image is None:
            warn(f"{where}: Image Texture '{node.name}' has no image; it gives black")
            return None
        wrap = WRAPS.get(getattr(node, "extension", "REPEAT"), "repeat")  # an Environment Texture has none
        key = (image.name, wrap)
        if key in self.index:
            return self.index[key]
        width, height = image.size
        if width == 0 or height == 0:
            warn(f"{where}: image '{image.name}' could not be loaded; the Image Texture gives black")
            return None
        pixels = np.empty(width * height * 4, np.float32)
        image.pixels.foreach_get(pixels)
        rgba = pixels.reshape(height, width, 4)[::-1]  # Blender's row 0 is the bottom
        rgba = np.nan_to_num(rgba, nan=0.0, posinf=0.0, neginf=0.0)
        srgb = image.colorspace_settings.name in ("sRGB", "sRGB EOTF")
        if srgb and not image.is_float:
            rgba = np.concatenate([srgb_to_linear(rgba[..., :3]), rgba[..., 3:]], axis=-1)
        self.index[key] = len(self.textures)
        self.textures.append(Texture(name=image.name, image=np.ascontiguousarray(rgba, np.float32), wrap=wrap))
        return self.index[key]
