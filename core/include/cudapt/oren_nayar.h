// Fujii's improved Oren-Nayar model with the energy-preserving multiple-scattering term of OpenPBR, as
// Cycles 4.x renders rough diffuse surfaces (bsdf_oren_nayar.h there; written here from the model): the
// Diffuse BSDF's lobe (lobe_oren_nayar.h) and the Principled base with Diffuse Roughness (bsdf.h).
#pragma once
#include "math.h"

namespace cudapt {

// Below this roughness the lobe is Lambert's (and the multiple-scattering term is 0 / 0).
constexpr float kOrenNayarMinRoughness = 1e-5f;

// The single-scattering albedo's angular part: E(mu) = a pi + b G(mu).
CUDAPT_HD inline float oren_nayar_g(float cos_theta) {
  constexpr float kTwoThirds = 2.0f / 3.0f;
  if (cos_theta < 1e-6f) return (0.5f * kPi - kTwoThirds) - cos_theta;  // its expansion at grazing angles
  float sin_theta = glm::sqrt(glm::max(1.0f - cos_theta * cos_theta, 0.0f));
  float theta = glm::acos(glm::clamp(cos_theta, -1.0f, 1.0f));
  return sin_theta * (theta - kTwoThirds - sin_theta * cos_theta) +
         kTwoThirds * (sin_theta / cos_theta) * (1.0f - sin_theta * sin_theta * sin_theta);
}

// f |cos| for local wo, wi (colour's share: the closure weight carries the colour itself; color enters the
// multiple-scattering term), and the cosine pdf.
CUDAPT_HD inline vec3 oren_nayar_eval(vec3 color, float roughness, vec3 wo, vec3 wi, float& pdf) {
  float nl = glm::max(wi.z, 0.0f), nv = glm::max(wo.z, 0.0f);
  pdf = nl * kInvPi;
  if (!(nl > 0.0f)) return vec3(0.0f);
  float sigma = glm::clamp(roughness, 0.0f, 1.0f);
  if (sigma < kOrenNayarMinRoughness) return vec3(nl * kInvPi);
  float a = 1.0f / (kPi + sigma * (0.5f * kPi - 2.0f / 3.0f)), b = sigma * a;
  float t = glm::dot(wi, wo) - nl * nv;
  if (t > 0.0f) t /= glm::max(nl, nv) + 1e-30f;
  vec3 albedo = glm::clamp(color, vec3(0.0f), vec3(1.0f));
  float e_avg = a * kPi + ((2.0f * kPi - 5.6f) / 3.0f) * b;
  vec3 e_ms = kInvPi * albedo * albedo * (e_avg / (1.0f - e_avg)) / (vec3(1.0f) - albedo * (1.0f - e_avg));
  float e_l = a * kPi + b * oren_nayar_g(nl), e_v = a * kPi + b * oren_nayar_g(nv);
  return nl * (vec3(a + b * t) + e_ms * ((1.0f - e_l) * (1.0f - e_v)));
}

}  // namespace cudapt
