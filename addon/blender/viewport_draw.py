"""Drawing the viewport preview with the gpu module (no bgl, which Blender 5 removed): the float image
becomes a half-float texture drawn over the region through the display-space shader."""
from __future__ import annotations

import numpy as np

HALF_MAX = 65504.0


def image_texture(image: np.ndarray):
    """A GPUTexture of an RGBA float image whose row 0 is the top."""
    import gpu
    h, w = image.shape[:2]
    pixels = np.ascontiguousarray(np.clip(image[::-1], 0.0, HALF_MAX), dtype=np.float32)  # GL rows bottom-up
    buffer = gpu.types.Buffer("FLOAT", w * h * 4, pixels.ravel())
    return gpu.types.GPUTexture((w, h), format="RGBA16F", data=buffer)


def draw_image(image: np.ndarray, bind=None, unbind=None) -> None:
    """Draws image over (0, 0)-(w, h) of the current framebuffer; bind/unbind wrap the draw (the engine
    passes its bind_display_space_shader so Blender's view transform applies)."""
    from gpu_extras.presets import draw_texture_2d
    texture = image_texture(image)
    h, w = image.shape[:2]
    if bind:
        bind()
    draw_texture_2d(texture, (0, 0), w, h)
    if unbind:
        unbind()
