// Images looked up by the shared code: material textures and the environment map. Bilinear filtering
// happens here for both backends; on the GPU the texture object only fetches texels (point filtering:
// hardware filtering has 9-bit weights and would disagree with the CPU).
#pragma once
#include "math.h"

namespace cudapt {

// Blender's Image Texture extension modes, per axis.
enum class TextureWrap : uint32_t { kRepeat = 0, kExtend = 1, kClip = 2, kMirror = 3 };

struct TextureView {
  const vec4* pixels;  // RGBA float, row 0 at the top (the CPU path and the device fallback)
  uint64_t texture;    // cudaTextureObject_t on the CUDA backend (point filtering), 0 elsewhere
  uint32_t width, height;
  TextureWrap wrap_x, wrap_y;
};

// The texel index for coordinate i on an axis of n texels; -1 when clipped.
CUDAPT_HD inline int wrap_texel(int i, int n, TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::kRepeat: {
      int r = i % n;
      return r < 0 ? r + n : r;
    }
    case TextureWrap::kExtend: return glm::clamp(i, 0, n - 1);
    case TextureWrap::kClip: return i < 0 || i >= n ? -1 : i;
    case TextureWrap::kMirror: {
      int period = 2 * n;
      int r = i % period;
      if (r < 0) r += period;
      return r < n ? r : period - 1 - r;
    }
  }
  return 0;
}

CUDAPT_HD inline vec4 texel(const TextureView& t, int x, int y) {
  if (x < 0 || y < 0) return vec4(0.0f);  // clipped
#if defined(__CUDA_ARCH__)
  if (t.texture != 0) {
    float4 v = tex2D<float4>(cudaTextureObject_t(t.texture), (float(x) + 0.5f) / float(t.width),
                             (float(y) + 0.5f) / float(t.height));
    return vec4(v.x, v.y, v.z, v.w);
  }
#endif
  return t.pixels[size_t(y) * t.width + size_t(x)];
}

// Bilinear lookup at image coordinates (u right, v up: v = 1 is the top row, as Blender's UVs).
CUDAPT_HD inline vec4 sample_texture(const TextureView& t, vec2 uv) {
  int w = int(t.width), h = int(t.height);
  float fx = uv.x * float(w) - 0.5f;
  float fy = (1.0f - uv.y) * float(h) - 0.5f;  // row 0 at the top
  // A shader program's NaN or infinite coordinate reads as 0: converting either to int is undefined (the
  // clamp below lets NaN through).
  if (!(glm::abs(fx) <= 3.0e38f)) fx = 0.0f;
  if (!(glm::abs(fy) <= 3.0e38f)) fy = 0.0f;
  float x0f = glm::floor(fx), y0f = glm::floor(fy);
  float tx = fx - x0f, ty = fy - y0f;
  // Clamp before converting: a far-away coordinate must not overflow int.
  int x0 = glm::clamp(to_int(x0f), -400000000, 400000000), y0 = glm::clamp(to_int(y0f), -400000000, 400000000);
  int xa = wrap_texel(x0, w, t.wrap_x), xb = wrap_texel(x0 + 1, w, t.wrap_x);
  int ya = wrap_texel(y0, h, t.wrap_y), yb = wrap_texel(y0 + 1, h, t.wrap_y);
  vec4 top = (1.0f - tx) * texel(t, xa, ya) + tx * texel(t, xb, ya);
  vec4 bottom = (1.0f - tx) * texel(t, xa, yb) + tx * texel(t, xb, yb);
  return (1.0f - ty) * top + ty * bottom;
}

}  // namespace cudapt
