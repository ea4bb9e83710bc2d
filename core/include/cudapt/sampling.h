// Warping uniform samples onto disks and hemispheres.
#pragma once
#include "math.h"

namespace cudapt {

// Uniform point on the unit disk, area preserving (concentric map, Shirley & Chiu 1997).
CUDAPT_HD inline vec2 sample_uniform_disk(vec2 u) {
  vec2 o = 2.0f * u - vec2(1.0f);
  if (o.x == 0.0f && o.y == 0.0f) return vec2(0.0f);
  float r, theta;
  if (glm::abs(o.x) > glm::abs(o.y)) {
    r = o.x;
    theta = (kPi / 4.0f) * (o.y / o.x);
  } else {
    r = o.y;
    theta = (kPi / 2.0f) - (kPi / 4.0f) * (o.x / o.y);
  }
  return r * vec2(glm::cos(theta), glm::sin(theta));
}

// Cosine-weighted direction about +z (Malley's method); pdf = cos(theta) / pi.
CUDAPT_HD inline vec3 sample_cosine_hemisphere(vec2 u) {
  vec2 d = sample_uniform_disk(u);
  float z = glm::sqrt(glm::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
  return vec3(d.x, d.y, z);
}

}  // namespace cudapt
