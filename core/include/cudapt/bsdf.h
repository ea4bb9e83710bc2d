// Sampling and evaluating the BSDF of every material kind: one routine each for both backends (the
// CPU's per-path loop and the CUDA shading kernel call scatter() and eval_bsdf()). Work happens in
// the shading frame, where the normal is +z and wo.z > 0.
//
// A material is a mix of lobes: diffuse (Lambert), specular (GGX reflection with dielectric Fresnel,
// over the diffuse), metal (GGX conductor), glass (rough dielectric, Walter et al. 2007); metal and glass
// add back what single scattering loses unless switched off. Roughness 0 makes the GGX lobes delta
// lobes: exactly the seed's mirror and smooth glass.
#pragma once
#include "features.h"
#include "material.h"
#include "microfacet.h"
#include "oren_nayar.h"
#include "settings.h"
#include "thin_film.h"

namespace cudapt {

struct BsdfSample {
  vec3 direction;
  vec3 weight;  // f * |cos| / pdf
  float pdf;    // solid angle; for a delta lobe the lobe's discrete probability
  bool valid;
  bool transmitted;  // crossed the surface: spawn on the far side
  bool delta;        // a specular lobe: light sampling cannot produce this direction
  bool diffuse;      // the diffuse lobe (bounce limits count it apart)
  bool transparent;  // straight through (a Transparent closure): no bounce is counted, the ray keeps its kind
  // Into the surface to walk inside (subsurface.h): weight is the share that enters, and the path goes
  // on from where the walk comes out, not along this direction's first hit.
  bool subsurface = false;
  uint8_t closure = 0;  // which closure of a set made the sample (sample_closures)
};

// Below this roughness a GGX lobe is a delta lobe (alpha = 1e-6 is numerically a mirror anyway).
constexpr float kSmoothRoughness = 1e-3f;

CUDAPT_HD inline bool is_smooth(const Material& m) { return m.roughness < kSmoothRoughness; }

// n_transmitted / n_incident of the glass lobe. An IOR of exactly 1 leaves rough refraction's half
// vector undefined (wo + eta wi = 0): it is kept 1e-4 away, which renders the same.
CUDAPT_HD inline float relative_eta(const Material& m, bool front_face) {
  float ior = glm::abs(m.ior - 1.0f) < 1e-4f ? (m.ior < 1.0f ? 0.9999f : 1.0001f) : m.ior;
  return front_face ? ior : 1.0f / ior;
}

// Whether the rough lobes add back what single scattering loses (the switch, unless the material asks
// for single scattering as Blender's "GGX" distribution does).
CUDAPT_HD inline bool uses_multiscatter(const Material& m, const RenderSettings& settings) {
  return settings.multiscatter_ggx && !(m.flags & kMaterialSingleScatter);
}

// A dielectric specular layer (Principled's, and its Coat) seen from cos_o: the share of the light it
// reflects (what the layers below do not get) and, with multiscatter, its compensation scale. Specular
// Tint scales F0, as Cycles' generalised Schlick: F = F0 tint + (1 - F0 tint) (F_real - F0) / (1 - F0).
struct SpecularLayer {
  vec3 f0;      // F0 times the tint
  float f0_real;
  vec3 albedo;
  vec3 energy;
  ThinFilm film;  // Principled's Thin Film over the layer
};
CUDAPT_HD inline vec3 tinted_fresnel(const SpecularLayer& layer, float f_real) {
  float s = glm::clamp((f_real - layer.f0_real) / (1.0f - layer.f0_real), 0.0f, 1.0f);
  return layer.f0 + (vec3(1.0f) - layer.f0) * s;
}
// The layer's reflectance at a facet seen from cos_i. Under a thin film the interference's colour may
// fall below F0, so the tint scales it as Cycles does: towards tint x F by how close F is to F0.
CUDAPT_HD inline vec3 layer_fresnel(const SpecularLayer& layer, float cos_i, float eta, FresnelModel model) {
  if (!has_thin_film(layer.film)) return tinted_fresnel(layer, fresnel_dielectric(cos_i, eta, model));
  vec3 f = thin_film_dielectric(cos_i, eta, layer.film);
  if (layer.f0_real > 1e-5f)
    for (int c = 0; c < 3; ++c) {
      float s = glm::clamp((f[c] - 1.0f) / (layer.f0_real - 1.0f), 0.0f, 1.0f);
      f[c] *= 1.0f + s * (layer.f0[c] / layer.f0_real - 1.0f);
    }
  return f;
}
// Energy weights and sampling probabilities of the five lobes for an outgoing cosine.
struct Lobes {
  vec3 diffuse;  // colour weights
  vec3 subsurface;  // the share of the diffuse base that enters the surface instead (under the layer too)
  float specular, metal, glass;
  float p_diffuse, p_subsurface, p_specular, p_metal, p_glass;  // sum to 1
  float total;  // the lobes' summed weights (an estimate of the albedo): how closures are chosen
  // Principled: the diffuse under the specular layer gets 1 - layer_albedo, what the layer does not
  // reflect towards wo, as Cycles layers it (not reciprocal; with the layer's own reflection it adds
  // up to about 1 for a white base). With multiscatter the albedo is that of the compensated layer,
  // (F0 + (1 - F0) s) (E + F_ms (1 - E)), as Cycles' estimate includes the compensation's darkening.
  float layer_eta;  // 0: no layer
  SpecularLayer layer;
  float base_weight;  // 1 - the largest channel of layer.albedo (Cycles' closure_layering_weight)
  // Multiscatter GGX on the specular layer, as Cycles: single scattering scaled by 1 + F_ms (1 - E) / E
  // at wo (E the GGX albedo, F_ms Kulla-Conty's multiple-bounce Fresnel of the layer's average F):
  // layer.energy.
  // The same on the metal lobe, tinted by its average Fresnel (the mirror tint, or Principled's
  // Schlick average f0 + (1 - f0) / 21): Cycles' compensation, not reciprocal, sampled as single scattering.
  vec3 metal_energy;
  // The glass lobe's reflection and refraction, 1 or 0 (Caustics: drop_caustic_lobes).
  float glass_reflection, glass_refraction;
  // GGX alpha of the specular layer and the metal along the frame's tangent and bitangent (equal but
  // for an anisotropic material at a point with a tangent); the glass is isotropic, as in Cycles.
  vec2 alpha;
};

// The aspect of Cycles' anisotropic alphas for Principled's Anisotropic (in [0, 1]): sqrt(1 - 0.9 a),
// the lobe stretched along the tangent.
CUDAPT_HD inline float principled_aspect(float anisotropy) {
  return glm::sqrt(1.0f - 0.9f * glm::clamp(anisotropy, 0.0f, 1.0f));
}

// The same for the Glossy BSDF's Anisotropy (in [-0.99, 0.99]; Cycles' older mapping): a negative one
// stretches the lobe along the tangent by 1 / (1 + a), a positive one across it by 1 / (1 - a).
CUDAPT_HD inline float glossy_aspect(float anisotropy) {
  if (!(glm::abs(anisotropy) > 1e-4f)) return 1.0f;
  float a = glm::clamp(anisotropy, -0.99f, 0.99f);
  return a < 0.0f ? 1.0f + a : 1.0f / (1.0f - a);
}

// The glass lobe's GGX alphas: isotropic, as Cycles' glass.
CUDAPT_HD inline vec2 glass_alpha(const Material& m) { return vec2(ggx_alpha(m.roughness)); }

// The GGX alphas along the tangent and across it, each at most 1 (as Cycles' GGX setup clamps them).
CUDAPT_HD inline vec2 microfacet_alpha(const Material& m, bool anisotropic) {
  float alpha = ggx_alpha(m.roughness);
  if (!anisotropic) return vec2(alpha);
  return glm::min(vec2(alpha / m.aspect, alpha * m.aspect), vec2(1.0f));
}

// 1 + F_ms (1 - E(mu_o)) / E(mu_o) for a GGX lobe whose average Fresnel is f_ss (Kulla and Conty's
// multiple-bounce Fresnel F_ms, as Cycles scales its Multiscatter GGX lobes).
CUDAPT_HD inline vec3 ggx_energy_scale(float cos_o, float roughness, vec3 f_ss) {
  float e = glm::max(ggx_albedo(cos_o, roughness), 1e-3f), e_avg = ggx_average_albedo(roughness);
  f_ss = glm::clamp(f_ss, vec3(0.0f), vec3(1.0f));  // a tint above 1 must not turn the term negative
  vec3 f_ms = f_ss * e_avg / (vec3(1.0f) - f_ss * (1.0f - e_avg));
  return vec3(1.0f) + f_ms * ((1.0f - e) / e);
}

// Hemispherical average of the dielectric Fresnel reflectance, 2 int F(mu) mu dmu (Gauss-Legendre, 6 points).
CUDAPT_HD inline float average_fresnel(float eta, FresnelModel model) {
  const float x[6] = {0.0337652429f, 0.1693953068f, 0.3806904070f, 0.6193095930f, 0.8306046932f, 0.9662347571f};
  const float w[6] = {0.0856622462f, 0.1803807865f, 0.2339569673f, 0.2339569673f, 0.1803807865f, 0.0856622462f};
  float sum = 0.0f;
  for (int i = 0; i < 6; ++i) sum += w[i] * fresnel_dielectric(x[i], eta, model) * x[i];
  return 2.0f * sum;
}

// Principled metal: Blender's F82-tint Fresnel, Schlick's from the base colour less b cos (1 - cos)^6,
// b chosen so that at cos = 1/7 (about 82 degrees) it is Schlick's times the Specular Tint (b = 0 for a
// white tint). f0: the base colour. Under a thin film the metal's index follows from F0 and F82.
CUDAPT_HD inline vec3 f82_tint_b(vec3 f0, vec3 tint) {
  const float f = 6.0f / 7.0f, f5 = f * f * f * f * f;
  return (f0 + (vec3(1.0f) - f0) * f5) * (7.0f / (f5 * f)) * (vec3(1.0f) - glm::clamp(tint, vec3(0.0f), vec3(1.0f)));
}

CUDAPT_HD inline vec3 f82_tint_fresnel(vec3 f0, vec3 tint, float cos_theta) {
  return f82_fresnel(f0, f82_tint_b(f0, tint), cos_theta);
}

// The metal lobe's reflectance: the seed's mirror tint, or Principled's F82-tint Fresnel (under film).
CUDAPT_HD inline vec3 metal_reflectance(const Material& m, float cos_theta, ThinFilm film = ThinFilm{}) {
  if (m.kind != MaterialKind::kPrincipled) return m.specular_color;
  vec3 f0 = glm::clamp(m.base_color, vec3(0.0f), vec3(1.0f));
  if (has_thin_film(film))
    return thin_film_metal(glm::clamp(cos_theta, 0.0f, 1.0f), f0, f82_tint_fresnel(f0, m.specular_color, 1.0f / 7.0f),
                           film);
  return f82_tint_fresnel(f0, m.specular_color, cos_theta);
}

// The material's thin film where the kernel can meet one: only shader programs set a film, so kernels
// compiled without them (features.h) get none, a constant that removes the film's code (on sm_90 it
// took the specular shading kernel from 24 to 338 bytes of spills under its 128 registers).
template <uint32_t F>
CUDAPT_HD inline ThinFilm material_film(const Material& m) {
  if constexpr ((F & kFeaturePrograms) != 0) return m.thin_film;
  return ThinFilm{};
}

// The glass's reflectance at a facet seen from cos_i: Fresnel's, or per channel under Principled's thin
// film. At the back face the film lies between the glass and the outside: its index is taken relative to
// the glass's (eta = 1 / IOR there), as Cycles does.
template <uint32_t F>
CUDAPT_HD inline vec3 glass_fresnel(const Material& m, float cos_i, float eta, bool front_face, FresnelModel model) {
  ThinFilm film = material_film<F>(m);
  if (!has_thin_film(film)) return vec3(fresnel_dielectric(cos_i, eta, model));
  if (!front_face) film.ior *= eta;
  return thin_film_dielectric(cos_i, eta, film);
}

// A thin film has no albedo tables: its layer's albedo is the film's reflectance towards the viewer, as
// Cycles estimates it (the compensation's scale, which ignores the film, as well).
CUDAPT_HD inline SpecularLayer specular_layer(float cos_o, float roughness, float eta, vec3 tint, FresnelModel model,
                                              bool multiscatter, ThinFilm film = ThinFilm{}) {
  SpecularLayer layer;
  float r = (eta - 1.0f) / (eta + 1.0f);
  layer.f0_real = r * r;
  layer.f0 = layer.f0_real * glm::clamp(tint, vec3(0.0f), vec3(1.0f));
  layer.energy = vec3(1.0f);
  layer.film = film;
  bool smooth = roughness < kSmoothRoughness, tables = !smooth && !has_thin_film(film);
  layer.albedo = tables ? layer.f0 + (vec3(1.0f) - layer.f0) * specular_layer_share(cos_o, roughness, eta)
                        : layer_fresnel(layer, cos_o, eta, model);
  if (!smooth && multiscatter) {
    layer.energy = ggx_energy_scale(cos_o, roughness, tinted_fresnel(layer, average_fresnel(eta, model)));
    // E + F_ms (1 - E) from the tables; the film's reflectance has no E to take
    layer.albedo *= tables ? glm::max(ggx_albedo(cos_o, roughness), 1e-3f) * layer.energy : layer.energy;
  }
  return layer;
}

// The lobes' choice probabilities and total from their weights (each lobe's estimated albedo).
CUDAPT_HD inline void choose_lobes(Lobes& l) {
  float wd = glm::max(average(l.diffuse), 0.0f) * l.base_weight, ws = l.specular * average(l.layer.albedo);
  float wss = glm::max(average(l.subsurface), 0.0f) * l.base_weight;
  float wm = l.metal, wg = l.glass;
  float total = wd + wss + ws + wm + wg;
  l.total = total;
  if (!(total > 0.0f)) {
    l.p_diffuse = l.p_subsurface = l.p_specular = l.p_metal = l.p_glass = 0.0f;
    return;
  }
  l.p_diffuse = wd / total;
  l.p_subsurface = wss > 0.0f ? wss / total : 0.0f;  // a constant 0 where the kernel has no walk (registers)
  l.p_specular = ws / total;
  l.p_metal = wm / total;
  l.p_glass = wg / total;
}

// The material's subsurface scattering where the kernel can walk (kFeatureSubsurface): elsewhere none, so
// that its code is not compiled.
template <uint32_t F>
CUDAPT_HD inline float material_subsurface(const Material& m) {
  if constexpr ((F & kFeatureSubsurface) != 0) return m.subsurface.weight;
  return 0.0f;
}

// Splits the diffuse base `base` into what stays diffuse and what enters the surface (weight of it, in
// the channels whose radius is long enough to walk: the others stay diffuse, as Cycles keeps them).
CUDAPT_HD inline void split_subsurface(Lobes& l, vec3 base, const Subsurface& ss, float weight) {
  for (int c = 0; c < 3; ++c) l.subsurface[c] = ss.radius[c] >= 1e-8f ? base[c] * weight : 0.0f;
  l.diffuse = base - l.subsurface;
}

// The direction (local, below the surface) in which light enters to walk inside: refracted through a GGX
// facet of entry_alpha at entry_ior, as Cycles samples its entry; the skin method enters half of it
// diffusely (u_choice picks). False where no direction can be made.
CUDAPT_HD inline bool subsurface_entry(const Subsurface& ss, vec3 wo, vec2 u, float u_choice, vec3& wi) {
  if (ss.method == SubsurfaceMethod::kRandomWalkSkin && u_choice < 0.5f) {
    wi = -sample_cosine_hemisphere(u);
    return true;
  }
  vec3 micro = ggx_sample_visible(wo, vec2(glm::max(ss.entry_alpha, 1e-4f)), u);
  return refract_local(wo, micro, ss.entry_ior, wi);
}

// Without kFeatureSpecular in F (and in the functions below) a scene has only diffuse and emissive
// materials: the other kinds' code is not compiled.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline Lobes material_lobes(const Material& m, float cos_o, const RenderSettings& settings,
                                     bool anisotropic = false) {
  Lobes l;
  l.alpha = microfacet_alpha(m, anisotropic);
  // The albedo and energy tables are read at the isotropic roughness of the same alpha product (Cycles).
  float roughness = anisotropic ? glm::sqrt(glm::sqrt(l.alpha.x * l.alpha.y)) : m.roughness;
  l.diffuse = l.subsurface = vec3(0.0f);
  l.specular = l.metal = l.glass = 0.0f;
  l.glass_reflection = l.glass_refraction = 1.0f;
  l.layer_eta = 0.0f;
  l.layer.albedo = vec3(0.0f);
  l.layer.energy = vec3(1.0f);
  l.base_weight = 1.0f;
  l.metal_energy = vec3(1.0f);
  switch (m.kind) {
    case MaterialKind::kDiffuse:  // the Subsurface Scattering node is this kind, all of it entering
      l.diffuse = m.base_color;
      if (float ss = material_subsurface<F>(m); ss > 0.0f) split_subsurface(l, m.base_color, m.subsurface, ss);
      break;
    case MaterialKind::kMirror: l.metal = 1.0f; break;
    case MaterialKind::kDielectric: l.glass = 1.0f; break;
    case MaterialKind::kPrincipled: {
      if constexpr (!(F & kFeatureSpecular)) break;
      float metallic = glm::clamp(m.metallic, 0.0f, 1.0f), transmission = glm::clamp(m.transmission, 0.0f, 1.0f);
      float base = (1.0f - metallic) * (1.0f - transmission);
      // The specular layer reflects its albedo of the light; the diffuse below gets what it lets through.
      l.layer_eta = glm::max(m.ior, 1.0001f);
      l.layer = specular_layer(cos_o, roughness, l.layer_eta, m.specular_color, settings.fresnel,
                               uses_multiscatter(m, settings), material_film<F>(m));
      l.base_weight = glm::clamp(1.0f - max_component(l.layer.albedo), 0.0f, 1.0f);
      l.specular = base;
      l.diffuse = m.base_color * base;
      if (float ss = material_subsurface<F>(m); ss > 0.0f) split_subsurface(l, l.diffuse, m.subsurface, ss);
      l.metal = metallic;
      l.glass = (1.0f - metallic) * transmission;
      break;
    }
    case MaterialKind::kEmission: break;
  }
  if (l.metal > 0.0f && !is_smooth(m) && uses_multiscatter(m, settings)) {
    vec3 f0 = metal_reflectance(m, 1.0f);  // the average Fresnel: Schlick's, less the F82 term's b / 126
    l.metal_energy = ggx_energy_scale(cos_o, roughness, m.kind == MaterialKind::kPrincipled
                                                                ? f0 + (vec3(1.0f) - f0) * (1.0f / 21.0f) -
                                                                      f82_tint_b(f0, m.specular_color) * (1.0f / 126.0f)
                                                                : f0);
  }
  choose_lobes(l);
  return l;
}

// Cycles' Caustics switches at a vertex a diffuse bounce leads to: without reflective caustics the
// glossy reflections go (the specular layer, whose diffuse base then gets all its weight, as Cycles
// leaves the layer out; metal; the glass's reflection), without refractive ones the glass's refraction.
CUDAPT_HD inline void drop_caustic_lobes(Lobes& l, bool reflective, bool refractive) {
  if (!reflective) {
    l.specular = l.metal = 0.0f;
    l.base_weight = 1.0f;
    l.glass_reflection = 0.0f;
  }
  if (!refractive) l.glass_refraction = 0.0f;
  if (l.glass_reflection == 0.0f && l.glass_refraction == 0.0f) l.glass = 0.0f;
  choose_lobes(l);
}

// Filter Glossy: the Blender roughness a path's microfacet lobes are raised to, from filter_glossy times
// its smallest BSDF pdf (below 1): Cycles' blur, sqrt(1 - blur_pdf) / 2, is in GGX alpha = roughness^2.
CUDAPT_HD inline float filter_glossy_roughness(float blur_pdf) { return glm::sqrt(0.5f * glm::sqrt(1.0f - blur_pdf)); }

// Raises m's microfacet roughness to at least roughness (Filter Glossy); diffuse and emission have none.
// As in Cycles, which blurs a closure after setting it up, a blurred lobe keeps the multiple-scattering
// compensation of its own roughness: none for the smooth mirrors and glass blurring is mostly for.
CUDAPT_HD inline void blur_material(Material& m, float roughness) {
  if (m.kind == MaterialKind::kDiffuse || m.kind == MaterialKind::kEmission || !(roughness > m.roughness)) return;
  m.roughness = roughness;
  m.flags |= kMaterialSingleScatter;
}

// Whether m sends light only back to the side it arrives from (no transmission, no subsurface walk):
// its lobes then take nothing from below the shading normal's horizon.
CUDAPT_HD inline bool only_reflects(const Material& m) {
  switch (m.kind) {
    case MaterialKind::kDielectric: return false;
    case MaterialKind::kPrincipled: return !(m.transmission > 0.0f) && !(m.subsurface.weight > 0.0f);
    case MaterialKind::kDiffuse: return !(m.subsurface.weight > 0.0f);
    default: return true;
  }
}

// Whether every lobe of m is a delta (no light sampling at its vertices).
CUDAPT_HD inline bool is_delta(const Material& m) {
  switch (m.kind) {
    case MaterialKind::kMirror:
    case MaterialKind::kDielectric: return is_smooth(m);
    case MaterialKind::kPrincipled:
      return is_smooth(m) && (m.metallic >= 1.0f || m.transmission >= 1.0f);
    default: return false;
  }
}

// The sum of the non-delta lobes' f |cos_i| for local directions, and their mixture pdf.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline vec3 eval_local(const Material& m, const Lobes& l, vec3 wo, vec3 wi, bool front_face,
                                 const RenderSettings& settings, float& pdf) {
  pdf = 0.0f;
  vec3 f(0.0f);
  float eta = relative_eta(m, front_face);
  if (l.p_diffuse > 0.0f && wi.z > 0.0f) {
    vec3 shape(wi.z * kInvPi);
    if (m.kind == MaterialKind::kPrincipled && m.diffuse_roughness >= kOrenNayarMinRoughness) {
      float unused;
      shape = oren_nayar_eval(m.base_color, m.diffuse_roughness, wo, wi, unused);
    }
    f += l.diffuse * shape * l.base_weight;
    pdf += l.p_diffuse * cosine_hemisphere_pdf(wi.z);
  }
  if constexpr (!(F & kFeatureSpecular)) return f;
  if (is_smooth(m)) return f;
  bool multiscatter = uses_multiscatter(m, settings);
  if ((l.p_specular > 0.0f || l.p_metal > 0.0f) && wi.z > 0.0f) {
    float lobe_pdf;
    float value = rough_conductor_eval(wo, wi, l.alpha, lobe_pdf);
    if (value > 0.0f) {
      float wo_m = glm::dot(wo, glm::normalize(wo + wi));
      if (l.p_specular > 0.0f) {
        f += l.specular * value * l.layer.energy * layer_fresnel(l.layer, wo_m, l.layer_eta, settings.fresnel);
        pdf += l.p_specular * lobe_pdf;
      }
      if (l.p_metal > 0.0f) {
        f += l.metal * value * metal_reflectance(m, wo_m, material_film<F>(m)) * l.metal_energy;
        pdf += l.p_metal * lobe_pdf;
      }
    }
  }
  if (l.p_glass > 0.0f) {
    RoughDielectricTerms t;
    vec3 value(0.0f);
    float lobe_pdf = 0.0f;
    if (rough_dielectric_terms(wo, wi, glass_alpha(m), eta, t)) {
      vec3 fresnel = glass_fresnel<F>(m, t.cos_m, eta, front_face, settings.fresnel);
      vec3 share = t.reflect ? fresnel : vec3(1.0f) - fresnel;
      value = share * t.value;
      lobe_pdf = average(share) * t.pdf;  // scatter() picks reflection by the average
    }
    vec3 tint = wi.z > 0.0f ? m.specular_color * l.glass_reflection : m.base_color * l.glass_refraction;
    // Multiple scattering inside rough glass loses no energy: scaling by 1 / E(mu_o) gives the white
    // lobe albedo 1 at every angle (Turquin 2019; Cycles' Multiscatter GGX glass does the same). The
    // scale depends on wo only, so sampling and pdf are unchanged.
    if (multiscatter) value /= glm::max(ggx_glass_albedo(wo.z, m.roughness, eta), 0.05f);
    f += l.glass * value * tint;
    pdf += l.p_glass * lobe_pdf;
  }
  return f;
}

// What the light sample's evaluation and scatter() share at one vertex, made once: the shading frame
// (n, the shading normal on wo's side), wo in it, and the lobes for wo.
struct ShadingPoint {
  Frame frame;
  vec3 wo_local;  // as given (eval_bsdf needs its sign)
  Lobes lobes;    // for wo_local.z kept above 1e-7
};

// tangent: the direction an anisotropic material's lobes stretch along (zero: none, isotropic).
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline ShadingPoint shading_point(const Material& m, vec3 wo, vec3 n, vec3 tangent,
                                            const RenderSettings& settings) {
  ShadingPoint p;
  bool anisotropic = m.aspect != 1.0f && m.aspect > 0.0f && tangent != vec3(0.0f);
  p.frame = anisotropic ? Frame::from_normal_tangent(n, tangent) : Frame::from_normal(n);
  p.wo_local = p.frame.to_local(wo);
  p.lobes = material_lobes<F>(m, glm::max(p.wo_local.z, 1e-7f), settings, anisotropic);
  return p;
}

// f |cos(wi, n)| of the non-delta lobes and the pdf scatter() gives wi; ng is the geometric normal on
// wo's side.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline vec3 eval_bsdf(const Material& m, const ShadingPoint& p, vec3 wi, vec3 ng, bool front_face,
                                const RenderSettings& settings, float& pdf) {
  pdf = 0.0f;
  vec3 wi_l = p.frame.to_local(wi);
  if (!(p.wo_local.z > 0.0f)) return vec3(0.0f);
  // A shading normal must not send light through the true surface (or block it): the sides agree.
  if ((wi_l.z > 0.0f) != (glm::dot(wi, ng) > 0.0f)) return vec3(0.0f);
  return eval_local<F>(m, p.lobes, p.wo_local, wi_l, front_face, settings, pdf);
}

// The same from wo, the shading normal n and the tangent (the BSDF probes).
CUDAPT_HD inline vec3 eval_bsdf(const Material& m, vec3 wo, vec3 wi, vec3 n, vec3 tangent, vec3 ng, bool front_face,
                                const RenderSettings& settings, float& pdf) {
  return eval_bsdf(m, shading_point(m, wo, n, tangent, settings), wi, ng, front_face, settings, pdf);
}

// wo points away from the surface (towards the previous vertex); n is the shading normal and ng the
// geometric normal, both already flipped to wo's side. u holds three uniform numbers. Without
// kFeatureSpecular in F only the diffuse lobe is compiled.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline BsdfSample scatter(const Material& m, const ShadingPoint& p, vec3 ng, bool front_face, vec3 u,
                                    const RenderSettings& settings) {
  BsdfSample s;
  s.valid = false;
  s.transmitted = false;
  s.delta = false;
  s.diffuse = false;
  s.transparent = false;
  s.pdf = 0.0f;
  s.weight = vec3(0.0f);
  const Frame& frame = p.frame;
  vec3 wo_l = p.wo_local;
  wo_l.z = glm::max(wo_l.z, 1e-7f);
  const Lobes& l = p.lobes;
  if constexpr (!(F & kFeatureSpecular)) {
    if (l.p_diffuse < 1.0f) return s;
  }
  // Pick a lobe with u.x, then reuse what is left of u.x inside the chosen interval.
  float pick = u.x;
  vec3 wi_l;
  float lobe_p;
  enum { kDiffuse, kSubsurface, kSpecular, kMetal, kGlass } lobe;
  if (pick < l.p_diffuse) {
    lobe = kDiffuse;
    lobe_p = l.p_diffuse;
  } else if ((pick -= l.p_diffuse) < l.p_subsurface) {
    lobe = kSubsurface;
    lobe_p = l.p_subsurface;
  } else if ((pick -= l.p_subsurface) < l.p_specular) {
    lobe = kSpecular;
    lobe_p = l.p_specular;
  } else if ((pick -= l.p_specular) < l.p_metal) {
    lobe = kMetal;
    lobe_p = l.p_metal;
  } else {
    pick -= l.p_metal;
    lobe = kGlass;
    lobe_p = l.p_glass;
  }
  if (!(lobe_p > 0.0f)) return s;
  float u_rest = glm::min(pick / lobe_p, kOneMinusEpsilon);
  float eta = relative_eta(m, front_face);
  if (lobe == kDiffuse) {
    wi_l = sample_cosine_hemisphere(vec2(u.y, u.z));
    s.diffuse = true;
  } else if (lobe == kSubsurface) {
    if constexpr (!(F & kFeatureSubsurface)) return s;
    if (!subsurface_entry(m.subsurface, wo_l, vec2(u.y, u.z), u_rest, wi_l)) return s;
    // Only the walk decides where and how the light comes out: the pick's share, no Fresnel (as Cycles).
    s.subsurface = s.transmitted = true;
    s.weight = l.subsurface * (l.base_weight / lobe_p);
    s.pdf = lobe_p;
    s.direction = frame.to_world(wi_l);
    s.valid = glm::dot(s.direction, ng) < 0.0f;
    return s;
  } else if (is_smooth(m)) {
    // Delta lobes: the mirror direction, or Fresnel's choice between reflection and refraction.
    if constexpr (!(F & kFeatureSpecular)) return s;
    s.delta = true;
    vec3 normal(0.0f, 0.0f, 1.0f);
    if (lobe == kGlass) {
      // Reflection by the average reflectance; each channel weighted by its own over that (1 but under a
      // thin film's colours).
      vec3 fresnel = glass_fresnel<F>(m, glm::min(wo_l.z, 1.0f), eta, front_face, settings.fresnel);
      float reflectance = average(fresnel);
      if (u_rest < reflectance || !refract_local(wo_l, normal, eta, wi_l)) {
        wi_l = reflect_local(wo_l, normal);
        s.weight = m.specular_color * l.glass_reflection * (reflectance > 0.0f ? fresnel / reflectance : vec3(1.0f));
      } else {
        s.weight = m.base_color * l.glass_refraction * ((vec3(1.0f) - fresnel) / (1.0f - reflectance));
        s.transmitted = true;
      }
    } else {
      wi_l = reflect_local(wo_l, normal);
      s.weight = lobe == kMetal ? metal_reflectance(m, wo_l.z, material_film<F>(m))
                                : l.layer.albedo;
      s.weight *= (lobe == kMetal ? l.metal : l.specular);
    }
    // A delta lobe's share of the mixture: divide by the probability of having picked it.
    if (lobe == kGlass) s.weight *= l.glass;
    s.weight /= lobe_p;
    s.pdf = lobe_p;
    s.direction = frame.to_world(wi_l);
    s.valid = s.transmitted ? glm::dot(s.direction, ng) < 0.0f : glm::dot(s.direction, ng) > 0.0f;
    return s;
  } else {
    if constexpr (!(F & kFeatureSpecular)) return s;
    vec3 micro = ggx_sample_visible(wo_l, lobe == kGlass ? glass_alpha(m) : l.alpha, vec2(u.y, u.z));
    bool reflected = true;
    if (lobe == kGlass) {
      float reflectance = average(glass_fresnel<F>(m, glm::dot(wo_l, micro), eta, front_face, settings.fresnel));
      reflected = u_rest < reflectance || !refract_local(wo_l, micro, eta, wi_l);
    }
    if (reflected) wi_l = reflect_local(wo_l, micro);
    // A facet can send the sample to the wrong side: that energy is lost (the single-scattering model;
    // its pdf then stays the true sampling density, so the estimate stays unbiased).
    if (reflected ? wi_l.z <= 0.0f : wi_l.z >= 0.0f) return s;
  }
  s.transmitted = wi_l.z < 0.0f;
  vec3 f = eval_local<F>(m, l, wo_l, wi_l, front_face, settings, s.pdf);
  if (!(s.pdf > 0.0f)) return s;
  s.weight = f / s.pdf;
  s.direction = frame.to_world(wi_l);
  s.valid = s.transmitted ? glm::dot(s.direction, ng) < 0.0f : glm::dot(s.direction, ng) > 0.0f;
  return s;
}

// The same from wo and the shading normal n (the BSDF probes).
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline BsdfSample scatter(const Material& m, vec3 wo, vec3 n, vec3 tangent, vec3 ng, bool front_face, vec3 u,
                                    const RenderSettings& settings) {
  return scatter<F>(m, shading_point<F>(m, wo, n, tangent, settings), ng, front_face, u, settings);
}

}  // namespace cudapt
