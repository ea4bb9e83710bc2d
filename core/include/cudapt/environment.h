// The world seen by rays that escape: a constant colour or an equirectangular map, looked up with
// Cycles' convention through the shared bilinear texture code (texture.h), wrapping in longitude.
#pragma once
#include "features.h"
#include "math.h"
#include "scene_view.h"

namespace cudapt {

// Map coordinates of a direction: u = 0.5 - atan2(y, x) / 2pi, v = 1 - acos(z) / pi (v = 1 is up).
CUDAPT_HD inline vec2 environment_uv(vec3 d) {
  float u = 0.5f - glm::atan(d.y, d.x) * (0.5f * kInvPi);
  float v = 1.0f - glm::acos(glm::clamp(d.z, -1.0f, 1.0f)) * kInvPi;
  return vec2(u, v);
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
  uint32_t w = env.image.width, h = env.image.height;
  uint32_t y = find_interval(env.marginal_cdf, h, u.x);
  float row_width = env.marginal_cdf[y + 1] - env.marginal_cdf[y];
  const float* row = env.conditional_cdf + size_t(y) * (w + 1);
  uint32_t x = find_interval(row, w, u.y);
  float column_width = row[x + 1] - row[x];
  float dy = (u.x - env.marginal_cdf[y]) / row_width;
  float dx = (u.y - row[x]) / column_width;
  vec2 uv((float(x) + glm::min(dx, kOneMinusEpsilon)) / float(w), 1.0f - (float(y) + glm::min(dy, kOneMinusEpsilon)) / float(h));
  float sin_theta;
  vec3 d = environment_map_direction(uv, sin_theta);
  // pdf over (u, v) is row_width * column_width * w * h; dA(u, v) = dw / (2 pi^2 sin(theta)).
  pdf = sin_theta > 0.0f ? row_width * column_width * float(w) * float(h) / (2.0f * kPi * kPi * sin_theta) : 0.0f;
  return glm::normalize(env.world_to_map.transpose_vector(d));
}

CUDAPT_HD inline float environment_map_pdf(const EnvironmentView& env, vec3 world_direction) {
  vec3 d = glm::normalize(env.world_to_map.vector(world_direction));
  vec2 uv = environment_uv(d);
  uint32_t w = env.image.width, h = env.image.height;
  uint32_t x = uint32_t(clamp_or_low(uv.x * float(w), 0.0f, float(w - 1)));
  uint32_t y = uint32_t(clamp_or_low((1.0f - uv.y) * float(h), 0.0f, float(h - 1)));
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
  return env.strength * vec3(sample_texture(env.image, environment_uv(d)));
}

}  // namespace cudapt
