"""Image Texture nodes onto cudapt's textures: each image is read once (through foreach_get, flipped to
row 0 at the top, decoded from sRGB when it holds colour in that space) and shared by every material
slot that samples it the same way. The coordinates each node samples at are kept per material
(coordinates.py) for the meshes' UVs."""
from __future__ import annotations

import numpy as np

from ...image_io import srgb_to_linear
from ...scene import Texture
from . import coordinates

WRAPS = {"REPEAT": "repeat", "EXTEND": "extend", "CLIP": "clip", "MIRROR": "mirror"}


class TextureCache:
    def __init__(self, textures: list):
        self.textures = textures  # the SceneDescription's list, appended to
        self.index: dict = {}
        self._coordinates: list = []  # (node name, Coordinates) of the material being converted

    def __call__(self, node, colour: bool, warn, where: str) -> int | None:
        """The texture index for an Image Texture node feeding a colour (or data) input, or None."""
        index = self._load(node, colour, warn, where)
        if index is not None:
            self._coordinates.append((node.name, coordinates.of_image_texture(node, warn, where)))
        return index

    def take_coordinates(self, warn, where: str) -> coordinates.Coordinates:
        """The coordinates of the textures read since the last call (those of the first when they differ)."""
        seen, self._coordinates = self._coordinates, []
        if not seen:
            return coordinates.Coordinates()
        first_name, first = seen[0]
        others = sorted({name for name, c in seen if c != first})
        if others:
            warn(f"{where}: Image Textures {', '.join(repr(n) for n in others)} use other coordinates than "
                 f"'{first_name}'; all are sampled at those of '{first_name}'")
        return first

    def _load(self, node, colour: bool, warn, where: str) -> int | None:
        image = node.image
        if image is None:
            warn(f"{where}: Image Texture '{node.name}' has no image; its input's default value is used")
            return None
        wrap = WRAPS.get(node.extension, "repeat")
        key = (image.name, wrap, colour)
        if key in self.index:
            return self.index[key]
        width, height = image.size
        if width == 0 or height == 0:
            warn(f"{where}: image '{image.name}' could not be loaded; its input's default value is used")
            return None
        pixels = np.empty(width * height * 4, np.float32)
        image.pixels.foreach_get(pixels)
        rgba = pixels.reshape(height, width, 4)[::-1]  # Blender's row 0 is the bottom
        rgba = np.nan_to_num(rgba, nan=0.0, posinf=0.0, neginf=0.0)
        srgb = image.colorspace_settings.name in ("sRGB", "sRGB EOTF")
        if colour and srgb and not image.is_float:
            rgba = np.concatenate([srgb_to_linear(rgba[..., :3]), rgba[..., 3:]], axis=-1)
        self.index[key] = len(self.textures)
        self.textures.append(Texture(name=image.name, image=np.ascontiguousarray(rgba, np.float32), wrap=wrap))
        return self.index[key]
