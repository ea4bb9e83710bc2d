// Blender's Diffuse BSDF with roughness as a closure: the Oren-Nayar model (oren_nayar.h), sampled
// cosine-distributed; work happens in the shading frame (+z on wo's side).
#pragma once
#include "bsdf.h"
#include "oren_nayar.h"
#include "sampling.h"

namespace cudapt {

CUDAPT_HD inline BsdfSample oren_nayar_sample(vec3 color, float roughness, const Frame& frame, vec3 wo_local, vec3 ng,
                                              vec2 u) {
  BsdfSample s;
  vec3 wi = sample_cosine_hemisphere(u);
  s.direction = frame.to_world(wi);
  float pdf;
  vec3 f = oren_nayar_eval(color, roughness, wo_local, wi, pdf);
  s.pdf = pdf;
  s.weight = pdf > 0.0f ? f / pdf : vec3(0.0f);
  s.transmitted = s.delta = s.transparent = false;
  s.diffuse = true;
  s.valid = pdf > 0.0f && glm::dot(s.direction, ng) > 0.0f;
  return s;
}

}  // namespace cudapt
