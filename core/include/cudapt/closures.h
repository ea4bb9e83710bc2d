// A shading point's closure set, as a shader program yields it: weighted lobes (each one of the
// material models of bsdf.h at its own normal, or a transparent or translucent lobe) and emission.
// Scattering picks one closure in proportion to its weight times its albedo estimate; evaluating a
// direction (light sampling, MIS) sums every closure, and the pdf is the mixture's, so a sample
// is weighted by f_sum / pdf_sum as Cycles' multi-closure evaluation does.
#pragma once
#include "bsdf.h"
#include "lobe_oren_nayar.h"
#include "lobe_sheen.h"
#include "lobe_translucent.h"
#include "lobe_transparent.h"
#include "passes.h"

namespace cudapt {

enum class ClosureKind : uint32_t { kBsdf = 0, kTransparent = 1, kTranslucent = 2, kOrenNayar = 3, kSheen = 4 };
constexpr uint32_t kMaxClosures = 8;

struct Closure {
  Material material;  // kBsdf: the model, its colours included; kOrenNayar: base_color and roughness; kSheen: roughness
  vec3 weight;        // the Mix / Add Shader weight; times the colour for the other kinds
  vec3 normal;        // unit, on the incoming side
  vec3 tangent;       // kBsdf: what an anisotropic material stretches along (zero: isotropic)
  ClosureKind kind;
  float pick;         // probability of being chosen to scatter (prepare_closures)
  ShadingPoint sp;
};

struct ClosureSet {
  Closure closures[kMaxClosures];
  uint32_t count;
  vec3 emission;  // radiance
};

CUDAPT_HD inline void clear_closures(ClosureSet& set) {
  set.count = 0;
  set.emission = vec3(0.0f);
}

// Keeps the kMaxClosures heaviest closures when a program yields more.
CUDAPT_HD inline Closure* add_closure(ClosureSet& set, float weight) {
  Closure* slot = nullptr;
  if (set.count < kMaxClosures) {
    slot = &set.closures[set.count++];
  } else {
    uint32_t lightest = 0;
    for (uint32_t i = 1; i < kMaxClosures; ++i)
      if (average(set.closures[i].weight) < average(set.closures[lightest].weight)) lightest = i;
    if (average(set.closures[lightest].weight) < weight) slot = &set.closures[lightest];
  }
  if (slot) slot->tangent = vec3(0.0f);  // isotropic unless the closure sets one
  return slot;
}

CUDAPT_HD inline bool closure_is_delta(const Closure& c) {
  return c.kind == ClosureKind::kTransparent || (c.kind == ClosureKind::kBsdf && is_delta(c.material));
}

// The normal light selection may weigh by (LightReceiver): the closures' shading normal where they share
// one and only reflect; else zero. Call after prepare_closures.
CUDAPT_HD inline vec3 closures_light_normal(const ClosureSet& set) {
  if (set.count == 0) return vec3(0.0f);
  vec3 n = set.closures[0].sp.frame.n;
  for (uint32_t i = 0; i < set.count; ++i) {
    const Closure& c = set.closures[i];
    bool reflects = c.kind == ClosureKind::kTransparent ||  // a pass, no BSDF to light
                    (c.kind != ClosureKind::kTranslucent && only_reflects(c.material));
    if (!reflects || (c.kind != ClosureKind::kTransparent && c.sp.frame.n != n)) return vec3(0.0f);
  }
  return n;
}

CUDAPT_HD inline bool closures_all_delta(const ClosureSet& set) {
  for (uint32_t i = 0; i < set.count; ++i)
    if (!closure_is_delta(set.closures[i])) return false;
  return true;
}

// The probabilities of choosing each closure of a prepared set: its weight times its lobes' estimated
// albedo. A set that reflects nothing is emptied.
CUDAPT_HD inline void choose_closures(ClosureSet& set) {
  float total = 0.0f;
  for (uint32_t i = 0; i < set.count; ++i) {
    Closure& c = set.closures[i];
    float albedo = 1.0f;
    if (c.kind == ClosureKind::kBsdf) {
      albedo = c.sp.lobes.total;
      if (c.material.kind == MaterialKind::kMirror) albedo *= average(c.material.specular_color);
      if (c.material.kind == MaterialKind::kDielectric)
        albedo *= 0.5f * (average(c.material.specular_color) + average(c.material.base_color));
    } else if (c.kind == ClosureKind::kSheen) {
      albedo = sheen_albedo(c.sp.wo_local.z, c.material.roughness);
    }
    c.pick = glm::max(average(c.weight) * albedo, 0.0f);
    total += c.pick;
  }
  if (!(total > 0.0f)) {
    set.count = 0;
    return;
  }
  for (uint32_t i = 0; i < set.count; ++i) set.closures[i].pick /= total;
}

// Each closure's frame and lobes for wo, and the probabilities of choosing them.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline void prepare_closures(ClosureSet& set, vec3 wo, const RenderSettings& settings) {
  for (uint32_t i = 0; i < set.count; ++i) {
    Closure& c = set.closures[i];
    if (c.kind == ClosureKind::kBsdf) {
      c.sp = shading_point<F>(c.material, wo, c.normal, c.tangent, settings);
    } else {
      c.sp.frame = Frame::from_normal(c.normal);
      c.sp.wo_local = c.sp.frame.to_local(wo);
    }
  }
  choose_closures(set);
}

// Filter Glossy (blur_material) on every BSDF closure of a set before it is prepared.
CUDAPT_HD inline void blur_closures(ClosureSet& set, float roughness) {
  for (uint32_t i = 0; i < set.count; ++i)
    if (set.closures[i].kind == ClosureKind::kBsdf) blur_material(set.closures[i].material, roughness);
}

// Caustics (drop_caustic_lobes) on every BSDF closure of a prepared set, which is chosen from anew.
CUDAPT_HD inline void drop_caustic_closures(ClosureSet& set, bool reflective, bool refractive) {
  for (uint32_t i = 0; i < set.count; ++i)
    if (set.closures[i].kind == ClosureKind::kBsdf) drop_caustic_lobes(set.closures[i].sp.lobes, reflective, refractive);
  choose_closures(set);
}

// The sum of the closures' f |cos| towards wi (world) and the pdf with which sample_closures gives wi.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline vec3 eval_closures(const ClosureSet& set, vec3 wi, vec3 ng, bool front_face,
                                    const RenderSettings& settings, float& pdf) {
  vec3 f(0.0f);
  pdf = 0.0f;
  for (uint32_t i = 0; i < set.count; ++i) {
    const Closure& c = set.closures[i];
    float lobe_pdf = 0.0f;
    vec3 value(0.0f);
    if (c.kind == ClosureKind::kBsdf) {
      value = eval_bsdf<F>(c.material, c.sp, wi, ng, front_face, settings, lobe_pdf);
    } else if (c.kind == ClosureKind::kTranslucent && glm::dot(wi, ng) < 0.0f && c.sp.wo_local.z > 0.0f) {
      value = vec3(translucent_eval(c.sp.frame.to_local(wi), lobe_pdf));
    } else if (c.kind == ClosureKind::kOrenNayar && glm::dot(wi, ng) > 0.0f && c.sp.wo_local.z > 0.0f) {
      value = oren_nayar_eval(c.material.base_color, c.material.roughness, c.sp.wo_local, c.sp.frame.to_local(wi),
                              lobe_pdf);
    } else if (c.kind == ClosureKind::kSheen && glm::dot(wi, ng) > 0.0f && c.sp.wo_local.z > 0.0f) {
      value = vec3(sheen_eval(c.sp.wo_local, c.sp.frame.to_local(wi), c.material.roughness, lobe_pdf));
    }
    f += c.weight * value;
    pdf += c.pick * lobe_pdf;
  }
  return f;
}

template <uint32_t F = kFeatureAll>
CUDAPT_HD inline BsdfSample sample_closures(const ClosureSet& set, vec3 wo, vec3 ng, bool front_face, vec3 u,
                                            const RenderSettings& settings) {
  BsdfSample s;
  s.valid = false;
  s.transmitted = s.delta = s.diffuse = s.transparent = false;
  s.pdf = 0.0f;
  s.weight = vec3(0.0f);
  if (set.count == 0) return s;
  // Choose a closure with u.x and reuse what is left of it inside the chosen interval.
  uint32_t chosen = set.count - 1;
  float pick = u.x;
  for (uint32_t i = 0; i + 1 < set.count; ++i) {
    if (pick < set.closures[i].pick) {
      chosen = i;
      break;
    }
    pick -= set.closures[i].pick;
  }
  const Closure& c = set.closures[chosen];
  if (!(c.pick > 0.0f)) return s;
  u.x = glm::clamp(pick / c.pick, 0.0f, kOneMinusEpsilon);
  if (c.kind == ClosureKind::kTransparent) {
    s = transparent_sample(glm::normalize(wo));
  } else if (c.kind == ClosureKind::kTranslucent) {
    if (!(c.sp.wo_local.z > 0.0f)) return s;
    s = translucent_sample(c.sp.frame, ng, vec2(u.y, u.z));
  } else if (c.kind == ClosureKind::kOrenNayar) {
    if (!(c.sp.wo_local.z > 0.0f)) return s;
    s = oren_nayar_sample(c.material.base_color, c.material.roughness, c.sp.frame, c.sp.wo_local, ng, vec2(u.y, u.z));
  } else if (c.kind == ClosureKind::kSheen) {
    if (!(c.sp.wo_local.z > 0.0f)) return s;
    s = sheen_sample(c.sp.frame, c.sp.wo_local, ng, c.material.roughness, vec2(u.y, u.z));
  } else {
    s = scatter<F>(c.material, c.sp, ng, front_face, u, settings);
  }
  if (!s.valid) return s;
  s.closure = uint8_t(chosen);
  // Only this closure makes (or could make) the direction, or the light enters to walk: its share.
  if (s.delta || s.subsurface || set.count == 1) {
    s.weight *= c.weight / c.pick;
    s.pdf *= c.pick;
    return s;
  }
  float pdf;
  vec3 f = eval_closures<F>(set, s.direction, ng, front_face, settings, pdf);
  if (!(pdf > 0.0f)) {
    s.valid = false;
    return s;
  }
  s.weight = f / pdf;
  s.pdf = pdf;
  return s;
}

// How much light the set lets straight through: its Transparent closures' weights (what a shadow ray
// keeps of its light there).
CUDAPT_HD inline vec3 closures_transparency(const ClosureSet& set) {
  vec3 t(0.0f);
  for (uint32_t i = 0; i < set.count; ++i)
    if (set.closures[i].kind == ClosureKind::kTransparent) t += glm::max(set.closures[i].weight, vec3(0.0f));
  return t;
}

// What the set reflects at most (the denoising albedo).
CUDAPT_HD inline vec3 closures_albedo(const ClosureSet& set) {
  vec3 a(0.0f);
  for (uint32_t i = 0; i < set.count; ++i) {
    const Closure& c = set.closures[i];
    a += c.weight * (c.kind == ClosureKind::kBsdf    ? material_albedo(c.material)
                     : c.kind == ClosureKind::kSheen ? vec3(sheen_average_albedo(c.material.roughness))  // (before prepare)
                                                     : vec3(1.0f));
  }
  return a;
}

}  // namespace cudapt
