// The world seen by rays that escape: a constant colour or an equirectangular map, looked up with
// Cycles' convention and filtered bilinearly here (on the GPU the texture object only fetches texels
// with point filtering: hardware filtering has 9-bit weights and would disagree with the CPU).
#pragma once
#include "features.h"
#include "math.h"
#include "scene_view.h"

namespace cudapt {

CUDAPT_HD inline vec3 environment_texel(const EnvironmentView& env, int x, int y) {
#if defined(__CUDA_ARCH__)
  if (env.texture != 0) {
    // Normalised coordinates (the texture wraps in u): the centre of texel (x, y).
    float4 t = tex2D<float4>(cudaTextureObject_t(env.texture), (float(x) + 0.5f) / float(env.width),
                             (float(y) + 0.5f) / float(env.height));
    return vec3(t.x, t.y, t.z);
  }
#endif
  vec4 t = env.pixels[size_t(y) * env.width + size_t(x)];
  return vec3(t.x, t.y, t.z);
}

// Map coordinates of a direction: u = 0.5 - atan2(y, x) / 2pi, v = 1 - acos(z) / pi (v = 1 is up).
CUDAPT_HD inline vec2 environment_uv(vec3 d) {
  float u = 0.5f - glm::atan(d.y, d.x) * (0.5f * kInvPi);
  float v = 1.0f - glm::acos(glm::clamp(d.z, -1.0f, 1.0f)) * kInvPi;
  return vec2(u, v);
}

// Bilinear filtering: wrapping around in u (longitude), clamped in v.
CUDAPT_HD inline vec3 environment_bilinear(const EnvironmentView& env, vec2 uv) {
  int w = int(env.width), h = int(env.height);
  float fx = uv.x * float(w) - 0.5f;
  float fy = (1.0f - uv.y) * float(h) - 0.5f;  // row 0 at the top
  float x0f = glm::floor(fx), y0f = glm::floor(fy);
  float tx = fx - x0f, ty = fy - y0f;
  int x0 = int(x0f) % w;
  if (x0 < 0) x0 += w;
  int x1 = x0 + 1 == w ? 0 : x0 + 1;
  int y0 = glm::clamp(int(y0f), 0, h - 1);
  int y1 = glm::clamp(int(y0f) + 1, 0, h - 1);
  vec3 top = (1.0f - tx) * environment_texel(env, x0, y0) + tx * environment_texel(env, x1, y0);
  vec3 bottom = (1.0f - tx) * environment_texel(env, x0, y1) + tx * environment_texel(env, x1, y1);
  return (1.0f - ty) * top + ty * bottom;
}

template <uint32_t F = kFeatureAll>
CUDAPT_HD inline vec3 environment_radiance(const SceneView& scene, vec3 direction) {
  const EnvironmentView& env = scene.environment;
  if constexpr (!(F & kFeatureEnvironmentMap)) return env.color;
  if (!scene.has_environment_map) return env.color;
  vec3 d = glm::normalize(env.world_to_map.vector(direction));
  return env.strength * environment_bilinear(env, environment_uv(d));
}

}  // namespace cudapt
