// Blender's Translucent BSDF: Lambertian transmission, cosine-distributed on the far side of the
// shading normal. Work happens in the shading frame, where the normal is +z on wo's side.
#pragma once
#include "bsdf.h"
#include "sampling.h"

namespace cudapt {

// f |cos| for a local wi, and the pdf of translucent_sample giving it.
CUDAPT_HD inline float translucent_eval(vec3 wi_local, float& pdf) {
  pdf = wi_local.z < 0.0f ? -wi_local.z * kInvPi : 0.0f;
  return pdf;
}

CUDAPT_HD inline BsdfSample translucent_sample(const Frame& frame, vec3 ng, vec2 u) {
  BsdfSample s;
  vec3 wi = sample_cosine_hemisphere(u);
  wi.z = -wi.z;
  s.direction = frame.to_world(wi);
  s.pdf = -wi.z * kInvPi;
  s.weight = vec3(1.0f);
  s.transmitted = true;
  s.delta = false;
  s.diffuse = true;
  s.transparent = false;
  s.valid = s.pdf > 0.0f && glm::dot(s.direction, ng) < 0.0f;
  return s;
}

}  // namespace cudapt
