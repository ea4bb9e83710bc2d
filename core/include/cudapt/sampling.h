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

CUDAPT_HD inline float cosine_hemisphere_pdf(float cos_theta) { return glm::max(cos_theta, 0.0f) * kInvPi; }

// Uniform direction on the unit sphere; pdf = 1 / (4 pi).
CUDAPT_HD inline vec3 sample_uniform_sphere(vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = glm::sqrt(glm::max(0.0f, 1.0f - z * z));
  float phi = 2.0f * kPi * u.y;
  return vec3(r * glm::cos(phi), r * glm::sin(phi), z);
}

// Uniform direction in the cone about +z whose half angle has 1 - cos = one_minus_cos_max (given
// directly: for tiny cones 1 - cos loses every digit); pdf = 1 / (2 pi one_minus_cos_max).
CUDAPT_HD inline vec3 sample_uniform_cone(vec2 u, float one_minus_cos_max) {
  float one_minus_cos = u.x * one_minus_cos_max;
  float cos_theta = 1.0f - one_minus_cos;
  float sin_theta = glm::sqrt(glm::max(0.0f, one_minus_cos * (2.0f - one_minus_cos)));
  float phi = 2.0f * kPi * u.y;
  return vec3(sin_theta * glm::cos(phi), sin_theta * glm::sin(phi), cos_theta);
}

// 1 - cos of the half angle a sphere of squared radius r2 subtends from squared distance d2 > r2.
CUDAPT_HD inline float cone_one_minus_cos(float r2, float d2) {
  float sin2 = r2 / d2;
  // 1 - sqrt(1 - x) without cancellation for small x.
  return sin2 < 1e-3f ? 0.5f * sin2 + 0.125f * sin2 * sin2 : 1.0f - glm::sqrt(glm::max(0.0f, 1.0f - sin2));
}

// Barycentrics (b1, b2) uniform over a triangle.
CUDAPT_HD inline vec2 sample_uniform_triangle(vec2 u) {
  float s = glm::sqrt(u.x);
  return vec2(u.y * s, 1.0f - s);
}

// Veach's power heuristic (beta = 2) for one sample from each of two strategies.
CUDAPT_HD inline float power_heuristic(float pdf_a, float pdf_b) {
  if (!(pdf_a > 0.0f)) return 0.0f;
  float r = pdf_b / pdf_a;  // as a ratio: squaring large pdfs would overflow
  return 1.0f / (1.0f + r * r);
}

}  // namespace cudapt
