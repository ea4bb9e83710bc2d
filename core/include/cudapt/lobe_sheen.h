// Blender's Sheen BSDF (Microfiber) and the Principled BSDF's sheen layer, as Cycles draws them: Zeltner et
// al.'s linearly transformed cosine, its inverse transform [[a, 0, b], [0, a, 0], [0, 0, 1]] in the frame of
// the normal and the view's tangential direction, weighted by the directional albedo E(mu_o). Both
// tables are measured from Cycles' own renders, not copied: E from a white furnace (sheen_albedo.h), a and
// b fitted to a sphere under a sun (sheen_ltc.h). Sampled exactly (an LTC is a transformed cosine).
#pragma once
#include "bsdf.h"
#include "sampling.h"
#include "sheen_albedo.h"
#include "sheen_ltc.h"

namespace cudapt {

// The cells of the sheen tables (the albedo's and the transform's share their axes): rows by roughness,
// columns by mu_o at (i + 0.5) / size.
CUDAPT_HD inline TableCell sheen_roughness_cell(float roughness) {
  return table_cell(glm::clamp(roughness, 0.0f, 1.0f) * (kSheenAlbedoSize - 1), kSheenAlbedoSize);
}
CUDAPT_HD inline TableCell sheen_mu_cell(float mu) {
  return table_cell(glm::clamp(mu, 0.0f, 1.0f) * kSheenAlbedoSize - 0.5f, kSheenAlbedoSize);
}

CUDAPT_HD inline float sheen_albedo(float mu, float roughness) {
  return bilinear(sheen_roughness_cell(roughness), sheen_mu_cell(mu), [](int j, int i) { return sheen_albedo_entry(j, i); });
}

// 2 int E(mu) mu dmu: what the lobe reflects of uniform light (the denoising albedo).
CUDAPT_HD inline float sheen_average_albedo(float roughness) {
  return linear(sheen_roughness_cell(roughness), [](int j) { return sheen_average_albedo_entry(j); });
}

// The lobe at mu_o: the transform's a and b, and the frame's tangent (towards the view) in the shading frame.
struct SheenLobe {
  float a, b;
  vec3 t, s;  // tangent and bitangent
};

CUDAPT_HD inline SheenLobe sheen_lobe(vec3 wo, float roughness) {
  static_assert(kSheenLtcSize == kSheenAlbedoSize, "the sheen tables share their cells");
  TableCell y = sheen_roughness_cell(roughness), x = sheen_mu_cell(wo.z);
  SheenLobe l;
  l.a = glm::max(bilinear(y, x, [](int j, int i) { return sheen_ltc_entry(0, j, i); }), 1e-3f);
  l.b = bilinear(y, x, [](int j, int i) { return sheen_ltc_entry(1, j, i); });
  float len = glm::sqrt(wo.x * wo.x + wo.y * wo.y);
  l.t = len > 1e-6f ? vec3(wo.x / len, wo.y / len, 0.0f) : vec3(1.0f, 0.0f, 0.0f);
  l.s = vec3(-l.t.y, l.t.x, 0.0f);  // normal x tangent
  return l;
}

// The LTC's density of a local direction (which is f cos up to the albedo, and the sampling pdf).
CUDAPT_HD inline float sheen_density(const SheenLobe& l, vec3 wi) {
  float x = glm::dot(wi, l.t), y = glm::dot(wi, l.s), z = wi.z;
  if (!(z > 0.0f)) return 0.0f;
  float length2 = (l.a * x + l.b * z) * (l.a * x + l.b * z) + (l.a * y) * (l.a * y) + z * z;
  float r = l.a / length2;
  return kInvPi * z * r * r;
}

// f |cos| for local directions (wo above the surface), and the pdf of sheen_sample giving wi.
CUDAPT_HD inline float sheen_eval(vec3 wo, vec3 wi, float roughness, float& pdf) {
  SheenLobe l = sheen_lobe(wo, roughness);
  pdf = sheen_density(l, wi);
  return sheen_albedo(wo.z, roughness) * pdf;
}

CUDAPT_HD inline BsdfSample sheen_sample(const Frame& frame, vec3 wo, vec3 ng, float roughness, vec2 u) {
  BsdfSample s;
  SheenLobe l = sheen_lobe(wo, roughness);
  vec3 c = sample_cosine_hemisphere(u);  // the cosine the transform maps: (x, y) on the disk, z above
  vec3 wi = glm::normalize((c.x - c.z * l.b) * l.t + c.y * l.s + vec3(0.0f, 0.0f, c.z * l.a));
  s.direction = frame.to_world(wi);
  s.pdf = sheen_density(l, wi);
  s.weight = vec3(s.pdf > 0.0f ? sheen_albedo(wo.z, roughness) : 0.0f);
  s.transmitted = s.delta = s.transparent = false;
  s.diffuse = true;  // as Cycles labels it
  s.valid = s.pdf > 0.0f && glm::dot(s.direction, ng) > 0.0f;
  return s;
}

}  // namespace cudapt
