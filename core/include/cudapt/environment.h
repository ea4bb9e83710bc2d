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

// The direction (map space) of map coordinates: the inverse of environment_uv.
CUDAPT_HD inline vec3 environment_map_direction(vec2 uv, float& sin_theta) {
  float theta = kPi * (1.0f - uv.y);
  float phi = kPi * (1.0f - 2.0f * uv.x);
  sin_theta = glm::sin(theta);
  return vec3(sin_theta * glm::cos(phi), sin_theta * glm::sin(phi), glm::cos(theta));
}

// The largest i < n with cdf[i] <= u, for a cdf of n + 1 entries from 0 to exactly 1 and u in [0, 1):
// the interval found always has a non-zero width.
CUDAPT_HD inline uint32_t find_interval(const float* cdf, uint32_t n, float u) {
  uint32_t lo = 0, hi = n;
  while (hi - lo > 1) {
    uint32_t mid = (lo + hi) / 2;
    if (cdf[mid] <= u) lo = mid;
    else hi = mid;
  }
  return lo;
}

// Importance sampling of the map: a piecewise-constant 2D distribution over its texels, proportional to
// luminance x sin(theta) (built on the host, core/src/environment_distribution.cpp). Returns the world
// direction and its solid-angle pdf (0: no sample).
CUDAPT_HD inline vec3 sample_environment_map(const EnvironmentView& env, vec2 u, float& pdf) {
  uint32_t w = env.width, h = env.height;
  uint32_t y = find_interval(env.marginal_cdf, h, u.x);
  float row_width = env.marginal_cdf[y + 1] - env.marginal_cdf[y];
  const float* row = env.conditional_cdf + size_t(y) * (w + 1);
  uint32_t x = find_interval(row, w, u.y);
  float column_width = row[x + 1] - row[x];
  float dy = (u.x - env.marginal_cdf[y]) / row_width;
  float dx = (u.y - row[x]) / column_width;
  vec2 uv((float(x) + glm::min(dx, 0.99999994f)) / float(w), 1.0f - (float(y) + glm::min(dy, 0.99999994f)) / float(h));
  float sin_theta;
  vec3 d = environment_map_direction(uv, sin_theta);
  // pdf over (u, v) is row_width * column_width * w * h; dA(u, v) = dw / (2 pi^2 sin(theta)).
  pdf = sin_theta > 0.0f ? row_width * column_width * float(w) * float(h) / (2.0f * kPi * kPi * sin_theta) : 0.0f;
  return glm::normalize(env.world_to_map.transpose_vector(d));
}

CUDAPT_HD inline float environment_map_pdf(const EnvironmentView& env, vec3 world_direction) {
  vec3 d = glm::normalize(env.world_to_map.vector(world_direction));
  vec2 uv = environment_uv(d);
  uint32_t w = env.width, h = env.height;
  uint32_t x = glm::min(uint32_t(glm::max(uv.x, 0.0f) * float(w)), w - 1);
  uint32_t y = glm::min(uint32_t(glm::max(1.0f - uv.y, 0.0f) * float(h)), h - 1);
  const float* row = env.conditional_cdf + size_t(y) * (w + 1);
  float p_uv = (env.marginal_cdf[y + 1] - env.marginal_cdf[y]) * (row[x + 1] - row[x]) * float(w) * float(h);
  float sin_theta = glm::sqrt(glm::max(0.0f, 1.0f - d.z * d.z));
  return sin_theta > 0.0f ? p_uv / (2.0f * kPi * kPi * sin_theta) : 0.0f;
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
