// The GGX (Trowbridge-Reitz) microfacet distribution in the shading frame (normal +z): its normal
// distribution, Smith masking, sampling of the normals visible from a direction, and the rough
// conductor and rough dielectric (Walter et al. 2007) lobes built on it. Directions are local and
// unit; wo.z > 0 always (the shading frame is flipped to the outgoing side).
#pragma once
#include "fresnel.h"
#include "ggx_albedo.h"
#include "specular_albedo.h"
#include "sampling.h"

namespace cudapt {

// Blender's roughness is perceptual: alpha = roughness^2 (Cycles, Principled BSDF).
CUDAPT_HD inline float ggx_alpha(float roughness) { return glm::max(roughness * roughness, 1e-4f); }

// Anisotropic GGX: alpha = (alpha_x, alpha_y), the roughness along the frame's first and second axes
// (the tangent and the bitangent); alpha_x == alpha_y is the isotropic lobe.
CUDAPT_HD inline float ggx_d(vec3 m, vec2 alpha) {
  if (m.z <= 0.0f) return 0.0f;
  float t = (m.x * m.x) / (alpha.x * alpha.x) + (m.y * m.y) / (alpha.y * alpha.y) + m.z * m.z;
  return 1.0f / (kPi * alpha.x * alpha.y * t * t);
}

CUDAPT_HD inline float ggx_lambda(vec3 w, vec2 alpha) {
  float cos2 = w.z * w.z;
  if (cos2 >= 1.0f) return 0.0f;
  float tan2_alpha2 = (alpha.x * alpha.x * w.x * w.x + alpha.y * alpha.y * w.y * w.y) / glm::max(cos2, 1e-20f);
  return 0.5f * (glm::sqrt(1.0f + tan2_alpha2) - 1.0f);
}

CUDAPT_HD inline float ggx_g1(vec3 w, vec2 alpha) { return 1.0f / (1.0f + ggx_lambda(w, alpha)); }

// Height-correlated masking-shadowing.
CUDAPT_HD inline float ggx_g2(vec3 wo, vec3 wi, vec2 alpha) {
  return 1.0f / (1.0f + ggx_lambda(wo, alpha) + ggx_lambda(wi, alpha));
}

// Density of the normals visible from wo: G1(wo) max(0, wo.m) D(m) / wo.z.
CUDAPT_HD inline float ggx_visible_pdf(vec3 wo, vec3 m, vec2 alpha) {
  return ggx_g1(wo, alpha) * glm::max(0.0f, glm::dot(wo, m)) * ggx_d(m, alpha) / wo.z;
}

// A visible normal: wo is stretched to the unit-roughness configuration, where visible normals are
// sampled as a spherical cap (Dupuy & Benyoub 2023, equivalent to Heitz 2018), then unstretched.
CUDAPT_HD inline vec3 ggx_sample_visible(vec3 wo, vec2 alpha, vec2 u) {
  vec3 wh = glm::normalize(vec3(alpha.x * wo.x, alpha.y * wo.y, wo.z));
  float phi = 2.0f * kPi * u.x;
  float z = (1.0f - u.y) * (1.0f + wh.z) - wh.z;
  float sin_theta = glm::sqrt(glm::clamp(1.0f - z * z, 0.0f, 1.0f));
  vec3 c = vec3(sin_theta * glm::cos(phi), sin_theta * glm::sin(phi), z) + wh;
  return glm::normalize(vec3(alpha.x * c.x, alpha.y * c.y, glm::max(c.z, 1e-7f)));
}

CUDAPT_HD inline vec3 reflect_local(vec3 wo, vec3 m) { return 2.0f * glm::dot(wo, m) * m - wo; }

// Refraction of wo through a facet m (wo.m > 0), eta = n_transmitted / n_incident; false under total
// internal reflection.
CUDAPT_HD inline bool refract_local(vec3 wo, vec3 m, float eta, vec3& wi) {
  float cos_i = glm::dot(wo, m);
  float sin2_t = (1.0f - cos_i * cos_i) / (eta * eta);
  if (sin2_t >= 1.0f) return false;
  float cos_t = glm::sqrt(1.0f - sin2_t);
  wi = glm::normalize(-wo / eta + (cos_i / eta - cos_t) * m);
  return true;
}

// The rough dielectric's value f |cos_i| and pdf for a given pair (wo.z > 0; wi below for refraction),
// before the Fresnel weight: reflection is weighted by F and refraction by 1 - F (F at the facet cosine
// cos_m), so sampling by F picks between them. Like the smooth glass (and Cycles), refraction does not
// scale radiance by 1 / eta^2: closed glass objects conserve energy. False where the pair cannot scatter.
struct RoughDielectricTerms {
  float value, pdf, cos_m;
  bool reflect;
};
CUDAPT_HD inline bool rough_dielectric_terms(vec3 wo, vec3 wi, vec2 alpha, float eta, RoughDielectricTerms& t) {
  t.reflect = wi.z > 0.0f;
  vec3 m = t.reflect ? wo + wi : wo + wi * eta;
  float len2 = glm::dot(m, m);
  if (!(len2 > 0.0f)) return false;
  m /= glm::sqrt(len2);
  if (m.z < 0.0f) m = -m;
  float wo_m = glm::dot(wo, m), wi_m = glm::dot(wi, m);
  // Facets seen from the wrong side cannot scatter this pair.
  if (wo_m <= 0.0f || (t.reflect ? wi_m <= 0.0f : wi_m >= 0.0f)) return false;
  t.cos_m = wo_m;
  float visible = ggx_visible_pdf(wo, m, alpha);
  float d = ggx_d(m, alpha), g = ggx_g2(wo, wi, alpha);
  if (t.reflect) {
    t.pdf = visible / (4.0f * wo_m);
    t.value = d * g / (4.0f * wo.z);
    return true;
  }
  float denom = wi_m + wo_m / eta;
  denom *= denom;
  float dm_dwi = glm::abs(wi_m) / denom;
  t.pdf = visible * dm_dwi;
  t.value = d * g * wo_m * dm_dwi / wo.z;
  return true;
}

// Where position x (in table samples) falls in a table of `size` samples, clamped to it: the lower
// sample and the weight of the one above (NaN: the first cell).
struct TableCell {
  int i;
  float t;
};
CUDAPT_HD inline TableCell table_cell(float x, int size) {
  float c = clamp_or_low(x, 0.0f, float(size - 1));
  int i = glm::min(int(c), size - 2);
  return TableCell{i, c - float(i)};
}

// A generated table read between its samples: entry(row) linearly at row cell y, entry(row, column)
// bilinearly at row cell y and column cell x.
template <typename Entry>
CUDAPT_HD inline float linear(TableCell y, Entry entry) {
  return (1.0f - y.t) * entry(y.i) + y.t * entry(y.i + 1);
}
template <typename Entry>
CUDAPT_HD inline float bilinear(TableCell y, TableCell x, Entry entry) {
  float top = (1.0f - x.t) * entry(y.i, x.i) + x.t * entry(y.i, x.i + 1);
  float bottom = (1.0f - x.t) * entry(y.i + 1, x.i) + x.t * entry(y.i + 1, x.i + 1);
  return (1.0f - y.t) * top + y.t * bottom;
}

// E(mu, roughness) of the single-scattering conductor with F = 1, bilinear in the generated table.
CUDAPT_HD inline float ggx_albedo(float mu, float roughness) {
  return bilinear(table_cell(roughness * (kGgxAlbedoSize - 1), kGgxAlbedoSize),
                  table_cell(mu * kGgxAlbedoSize - 0.5f, kGgxAlbedoSize),
                  [](int j, int i) { return ggx_albedo_entry(j, i); });
}

CUDAPT_HD inline float ggx_average_albedo(float roughness) {
  return linear(table_cell(roughness * (kGgxAlbedoSize - 1), kGgxAlbedoSize),
                [](int j) { return ggx_average_albedo_entry(j); });
}

// How far a dielectric GGX specular layer's reflection towards mu = cos(theta_o) is from F0 to 1, as
// Cycles estimates it to weigh the base beneath: its albedo is F0 + (1 - F0) s(roughness, mu, IOR), s the
// generated table's facet-averaged Fresnel factor (trilinear; z = sqrt(sqrt(F0)) spaces its IOR axis).
CUDAPT_HD inline float specular_layer_share(float mu, float roughness, float eta) {
  float r = (eta - 1.0f) / (eta + 1.0f);
  TableCell x = table_cell(glm::clamp(mu, 0.0f, 1.0f) * (kSpecularAlbedoSize - 1), kSpecularAlbedoSize);
  TableCell y = table_cell(roughness * (kSpecularAlbedoSize - 1), kSpecularAlbedoSize);
  TableCell z = table_cell(glm::sqrt(glm::abs(r)) * (kSpecularAlbedoSize - 1), kSpecularAlbedoSize);
  float s = 0.0f;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy) {
      float row = (1.0f - x.t) * specular_albedo_entry(z.i + dz, y.i + dy, x.i) +
                  x.t * specular_albedo_entry(z.i + dz, y.i + dy, x.i + 1);
      s += (dz ? z.t : 1.0f - z.t) * (dy ? y.t : 1.0f - y.t) * row;
    }
  return s;
}

// E(mu, roughness, eta) of the white single-scattering rough dielectric (reflection + transmission),
// trilinear in the generated table (its mu and IOR axes are square-root spaced); eta = n_transmitted /
// n_incident picks the side.
CUDAPT_HD inline float ggx_glass_albedo(float mu, float roughness, float eta) {
  int side = eta >= 1.0f ? 0 : 1;
  float ior = side == 0 ? eta : 1.0f / eta;
  TableCell x = table_cell(glm::sqrt(glm::max(mu, 0.0f)) * (kGgxAlbedoSize - 1), kGgxAlbedoSize);
  TableCell y = table_cell(roughness * (kGgxAlbedoSize - 1), kGgxAlbedoSize);
  TableCell z = table_cell(glm::sqrt((ior - 1.0f) / (ior + 1.0f) / kGlassAlbedoZMax) * (kGlassAlbedoIorSize - 1),
                           kGlassAlbedoIorSize);
  float result = 0.0f;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy) {
      float row = (1.0f - x.t) * ggx_glass_albedo_entry(side, z.i + dz, y.i + dy, x.i) +
                  x.t * ggx_glass_albedo_entry(side, z.i + dz, y.i + dy, x.i + 1);
      result += (dz ? z.t : 1.0f - z.t) * (dy ? y.t : 1.0f - y.t) * row;
    }
  return result;
}

// f |cos_i| and pdf of the rough conductor with reflectance F (constant: the seed's mirror tint).
CUDAPT_HD inline float rough_conductor_eval(vec3 wo, vec3 wi, vec2 alpha, float& pdf) {
  pdf = 0.0f;
  if (wi.z <= 0.0f) return 0.0f;
  vec3 m = glm::normalize(wo + wi);
  float wo_m = glm::dot(wo, m);
  if (wo_m <= 0.0f) return 0.0f;
  pdf = ggx_visible_pdf(wo, m, alpha) / (4.0f * wo_m);
  return ggx_d(m, alpha) * ggx_g2(wo, wi, alpha) / (4.0f * wo.z);
}

}  // namespace cudapt
