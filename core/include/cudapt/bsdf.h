// Sampling the scattered direction of every material kind. One routine for both backends: the CPU's
// per-path loop and the CUDA shading kernel both call scatter().
#pragma once
#include "features.h"
#include "fresnel.h"
#include "material.h"
#include "sampling.h"
#include "settings.h"

namespace cudapt {

struct BsdfSample {
  vec3 direction;
  vec3 weight;  // f * |cos| / pdf
  float pdf;    // solid angle; for a delta lobe the lobe's discrete probability
  bool valid;
  bool transmitted;  // crossed the surface: spawn on the far side
  bool delta;        // a specular lobe: light sampling cannot produce this direction
};

// Whether every lobe of m is a delta (no light sampling at its vertices).
CUDAPT_HD inline bool is_delta(const Material& m) {
  return m.kind == MaterialKind::kMirror || m.kind == MaterialKind::kDielectric;
}

// f * |cos(wi, n)| and the pdf scatter() would give wi, for the non-delta lobes of m (delta lobes
// contribute nothing to a given direction). wi and the normals as in scatter().
CUDAPT_HD inline vec3 eval_bsdf(const Material& m, vec3 wi, vec3 n, vec3 ng, float& pdf) {
  pdf = 0.0f;
  if (m.kind != MaterialKind::kDiffuse) return vec3(0.0f);
  float cos_i = glm::dot(wi, n);
  if (!(cos_i > 0.0f) || !(glm::dot(wi, ng) > 0.0f)) return vec3(0.0f);
  pdf = cosine_hemisphere_pdf(cos_i);
  return m.base_color * (cos_i * kInvPi);
}

CUDAPT_HD inline vec3 reflect_about(vec3 wo, vec3 n) { return 2.0f * glm::dot(wo, n) * n - wo; }

// wo points away from the surface (towards the previous vertex); n is the shading normal and ng the
// geometric normal, both already flipped to wo's side. u holds three uniform numbers. Without
// kFeatureSpecular in F only the diffuse lobe is compiled.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline BsdfSample scatter(const Material& m, vec3 wo, vec3 n, vec3 ng, bool front_face,
                                    vec3 u, const RenderSettings& settings) {
  BsdfSample s;
  s.valid = false;
  s.transmitted = false;
  s.delta = m.kind != MaterialKind::kDiffuse;
  s.pdf = 0.0f;
  s.weight = vec3(0.0f);
  switch (m.kind) {
    case MaterialKind::kDiffuse: {
      vec3 local = sample_cosine_hemisphere(vec2(u.y, u.z));
      s.direction = Frame::from_normal(n).to_world(local);
      s.weight = m.base_color;
      s.pdf = cosine_hemisphere_pdf(local.z);
      // A shading normal can send the sample below the true surface: that would leak light.
      s.valid = glm::dot(s.direction, ng) > 0.0f;
      return s;
    }
    case MaterialKind::kMirror: {
      if constexpr (!(F & kFeatureSpecular)) return s;
      s.direction = reflect_about(wo, n);
      s.weight = m.specular_color;
      s.valid = glm::dot(s.direction, ng) > 0.0f;
      return s;
    }
    case MaterialKind::kDielectric: {
      if constexpr (!(F & kFeatureSpecular)) return s;
      float eta = front_face ? m.ior : 1.0f / m.ior;  // n_transmitted / n_incident
      float cos_i = glm::min(glm::dot(wo, n), 1.0f);
      float reflectance = fresnel_dielectric(cos_i, eta, settings.fresnel);
      if (u.x < reflectance) {
        s.direction = reflect_about(wo, n);
        s.weight = m.specular_color;
        s.valid = glm::dot(s.direction, ng) > 0.0f;
        return s;
      }
      float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
      float cos_t = glm::sqrt(glm::max(0.0f, 1.0f - sin2_t));
      s.direction = glm::normalize(-wo / eta + (cos_i / eta - cos_t) * n);
      s.weight = m.base_color;
      s.transmitted = true;
      s.valid = glm::dot(s.direction, ng) < 0.0f;
      return s;
    }
    case MaterialKind::kEmission:
      return s;
  }
  return s;
}

}  // namespace cudapt
