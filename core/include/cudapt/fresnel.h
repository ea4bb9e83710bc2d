// Fresnel reflectance: a smooth dielectric boundary's (the exact equations, per polarisation too, and
// Schlick's fit) and Schlick's conductor with Blender's F82 term.
#pragma once
#include "math.h"
#include "settings.h"

namespace cudapt {

// A boundary's reflectances for s- and p-polarised light and the signs of their amplitudes (a phase of 0
// or pi), from cos_i on the incident side and eta = n_far / n_near; cos_t: the transmitted cosine
// (0 under total internal reflection, where both reflectances are 1).
struct PolarizedReflection {
  vec2 reflectance;  // (s, p)
  vec2 phase_sign;   // +1 or -1
  float cos_t;
  bool total;
};
CUDAPT_HD inline PolarizedReflection polarized_dielectric(float cos_i, float eta) {
  PolarizedReflection r;
  float cos_t2 = 1.0f - (1.0f - cos_i * cos_i) / (eta * eta);
  r.total = cos_t2 <= 0.0f;
  if (r.total) {
    r.reflectance = r.phase_sign = vec2(1.0f);
    r.cos_t = 0.0f;
    return r;
  }
  r.cos_t = glm::sqrt(cos_t2);
  float rs = (cos_i - eta * r.cos_t) / (cos_i + eta * r.cos_t);
  float rp = (eta * cos_i - r.cos_t) / (eta * cos_i + r.cos_t);
  r.reflectance = vec2(rs * rs, rp * rp);
  r.phase_sign = vec2(rs >= 0.0f ? 1.0f : -1.0f, rp >= 0.0f ? 1.0f : -1.0f);
  return r;
}

// The unpolarised reflectance, eta = n_transmitted / n_incident; cos_i > 0 is the cosine on the incident
// side. Returns 1 under total internal reflection.
CUDAPT_HD inline float fresnel_dielectric_exact(float cos_i, float eta) {
  PolarizedReflection r = polarized_dielectric(cos_i, eta);
  return r.total ? 1.0f : 0.5f * (r.reflectance.x + r.reflectance.y);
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

// Schlick's conductor Fresnel f0 + (1 - f0)(1 - cos)^5; T: float, or vec3 per channel.
template <typename T>
CUDAPT_HD inline T schlick_conductor(T f0, float cos_theta) {
  float m = glm::clamp(1.0f - cos_theta, 0.0f, 1.0f);
  float m5 = m * m * m * m * m;
  return f0 + (T(1.0f) - f0) * m5;
}

// Blender's F82 metal (Kutz et al.): Schlick's less b cos (1 - cos)^6, in [0, 1].
template <typename T>
CUDAPT_HD inline T f82_fresnel(T f0, T b, float cos_theta) {
  float c = glm::clamp(cos_theta, 0.0f, 1.0f), s = 1.0f - c, s6 = s * s * s * s * s * s;
  return glm::clamp(schlick_conductor(f0, c) - b * (c * s6), T(0.0f), T(1.0f));
}

// The F82 term's b that makes the reflectance f82 at cos = 1/7 (about 82 degrees).
CUDAPT_HD inline float f82_b(float f0, float f82) {
  const float f = 6.0f / 7.0f, f5 = f * f * f * f * f;
  return (7.0f / (f5 * f)) * (f0 + (1.0f - f0) * f5 - f82);
}

}  // namespace cudapt
