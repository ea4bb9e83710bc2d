// Fresnel reflectance of a smooth dielectric boundary: the exact equations and Schlick's fit.
#pragma once
#include "math.h"
#include "settings.h"

namespace cudapt {

// eta = n_transmitted / n_incident; cos_i > 0 is the cosine on the incident side.
// Returns 1 under total internal reflection.
CUDAPT_HD inline float fresnel_dielectric_exact(float cos_i, float eta) {
  float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return 1.0f;
  float cos_t = glm::sqrt(1.0f - sin2_t);
  float r_parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  float r_perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (r_parallel * r_parallel + r_perpendicular * r_perpendicular);
}

// Schlick's approximation. Leaving the denser medium it must use the transmitted angle's cosine
// (otherwise it misses total internal reflection and is badly wrong near the critical angle).
CUDAPT_HD inline float fresnel_dielectric_schlick(float cos_i, float eta) {
  float r0 = (1.0f - eta) / (1.0f + eta);
  r0 *= r0;
  float cos_theta = cos_i;
  if (eta < 1.0f) {
    float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
    if (sin2_t >= 1.0f) return 1.0f;
    cos_theta = glm::sqrt(1.0f - sin2_t);
  }
  float m = 1.0f - cos_theta;
  float m2 = m * m;
  return r0 + (1.0f - r0) * m2 * m2 * m;
}

CUDAPT_HD inline float fresnel_dielectric(float cos_i, float eta, FresnelModel model) {
  return model == FresnelModel::kSchlick ? fresnel_dielectric_schlick(cos_i, eta)
                                         : fresnel_dielectric_exact(cos_i, eta);
}

}  // namespace cudapt
