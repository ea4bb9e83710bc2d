// Subsurface scattering as the Random Walk of Blender 5.0's Cycles (Chiang, Kutz and Burley 2016): light
// that entered the surface (bsdf.h's subsurface lobe) walks through a homogeneous medium inside the same
// object until it reaches the surface again, where the path goes on (path.h). The medium comes from the
// surface colour, the radius (a mean free path) and the phase anisotropy; free flights are sampled per
// channel with MIS over the channels, and after the first bounce either by the Henyey-Greenstein phase
// function or guided towards the surface (Dwivedi sampling: Krivanek and d'Eon 2014; Meng et al. 2016;
// d'Eon and Krivanek 2020), the strategies combined by MIS.
#pragma once
#include "material.h"
#include "rng.h"
#include "sampling.h"
#include "traversal.h"

namespace cudapt {

constexpr uint32_t kSubsurfaceMaxBounces = 256;
// After this many bounces the walk scatters isotropically in the similar medium (Cycles' level).
constexpr uint32_t kSubsurfaceSimilarityBounces = 9;
constexpr float kSubsurfaceMinAlpha = 0.2f;

// c[0] + c[1] g + ... + c[7] g^7.
CUDAPT_HD inline float polynomial7(const float (&c)[8], float g) {
  float v = c[7];
  for (int i = 6; i >= 0; --i) v = v * g + c[i];
  return v;
}

// The single-scattering albedo whose medium reflects `color` (its multiple-scattering albedo) for phase
// anisotropy g in [0, 0.9]: Wrenninge, Villemin and Hery's fit (Path Traced Subsurface Scattering using
// Anisotropic Phase Functions and Non-Exponential Free Flights, Pixar 2017), as Blender 5.0's Cycles.
CUDAPT_HD inline float anisotropic_fit_alpha(float color, float g) {
  const float a[8] = {1.8260523782f, -1.28451056436f, -1.79904629312f, 9.19393289202f,
                      -22.8215585862f, 32.0234874259f, -23.6264803333f, 7.21067002658f};
  const float b[8] = {0.0f, 31.1491581433f, -201.847017512f, 841.576016723f,
                      -2018.09288505f, 2731.71560286f, -1935.41424244f, 559.009054474f};
  const float c[8] = {1.09686102424f, -0.394704063468f, 1.05258115941f, -8.83963712726f,
                      28.8643230661f, -46.8802913581f, 38.5402837518f, -12.7181042538f};
  const float d[8] = {0.496310210422f, 0.360146581622f, -2.15139309747f, 17.8896899217f,
                      -55.2984010333f, 82.065982243f, -58.5106008578f, 15.8478295021f};
  const float e[8] = {0.0f, 76.7316253952f, -594.356773233f, 2448.8834203f,
                      -5576.68528998f, 7116.60171912f, -4763.54467887f, 1303.5318055f};
  const float f[8] = {2.40602999408f, -2.51814844609f, 9.18494908356f, -79.2191708682f,
                      259.082868209f, -403.613804597f, 302.85712436f, -87.4370473567f};
  float bg = 4.98511194385f + 0.127355959438f * glm::exp(polynomial7(b, g));
  float eg = 4.23190299701f + 0.00310603949088f * glm::exp(polynomial7(e, g));
  float blend = glm::pow(color, 0.25f);
  return (1.0f - blend) * polynomial7(a, g) * glm::pow(glm::atan(bg * color), polynomial7(c, g)) +
         blend * polynomial7(d, g) * glm::pow(glm::atan(eg * color), polynomial7(f, g));
}

// The diffuse reflectance of a semi-infinite medium of reduced albedo alpha_p by the dipole (Jensen et
// al. 2001), with a = (4/3)(1 + Fdr)/(1 - Fdr).
CUDAPT_HD inline float dipole_reflectance(float alpha_p, float four_thirds_a) {
  float s = glm::sqrt(3.0f * (1.0f - alpha_p));
  return 0.5f * alpha_p * (1.0f + glm::exp(-four_thirds_a * s)) * glm::exp(-s);
}

// The skin method's radius: scaled so that its mean free path gives the dipole's look for the colour at
// the interface's IOR, as Cycles adjusts it (the reduced albedo found by bisection).
CUDAPT_HD inline vec3 skin_radius(vec3 radius, vec3 color, float ior) {
  float inv = 1.0f / ior;
  float fdr = inv * (-1.440f * inv + 0.710f) + 0.668f + 0.0636f * ior;  // Egan and Hilgeman's fit
  float four_thirds_a = (4.0f / 3.0f) * (1.0f + fdr) / (1.0f - fdr);
  for (int c = 0; c < 3; ++c) {
    float alpha_p = 0.999999f;
    if (color[c] < 1e-4f) {
      alpha_p = 0.0f;
    } else if (color[c] < 0.995f) {
      float low = 0.0f, high = 1.0f;
      for (int i = 0; i < 12; ++i) {
        alpha_p = 0.5f * (low + high);
        (dipole_reflectance(alpha_p, four_thirds_a) < color[c] ? low : high) = alpha_p;
      }
    }
    radius[c] *= glm::sqrt(3.0f * (1.0f - alpha_p));
  }
  return radius;
}

// The medium inside: extinction and single-scattering albedo per channel, and the phase anisotropy.
struct SubsurfaceMedium {
  vec3 sigma_t, alpha;
  float g;
};

// The medium for ss and the surface colour, and the walk's starting throughput: the colour the walk
// reproduces by scattering is divided out, and channels whose albedo is raised to the smallest the walk
// handles well are darkened for it (as Cycles does). Random Walk's radius is scaled by 1 / (4 pi), which
// makes it look like the older Cubic, Gaussian and Burley falloffs (Cycles' choice); the skin method's
// comes from the dipole.
CUDAPT_HD inline SubsurfaceMedium subsurface_medium(const Subsurface& ss, vec3 color, vec3& throughput) {
  SubsurfaceMedium m;
  m.g = glm::clamp(ss.anisotropy, 0.0f, 0.9f);
  vec3 radius = ss.method == SubsurfaceMethod::kRandomWalkSkin ? skin_radius(ss.radius, color, ss.entry_ior)
                                                               : ss.radius * (0.25f * kInvPi);
  for (int c = 0; c < 3; ++c) {
    m.alpha[c] = glm::clamp(anisotropic_fit_alpha(color[c], m.g), 0.0f, 0.999999f);
    m.sigma_t[c] = 1.0f / (glm::max(radius[c], 1e-16f) * (1.0f - m.g));
    throughput[c] = color[c] > 0.0f ? throughput[c] / color[c] : 0.0f;
    if (m.alpha[c] < kSubsurfaceMinAlpha) {
      throughput[c] *= m.alpha[c] / kSubsurfaceMinAlpha;
      m.alpha[c] = kSubsurfaceMinAlpha;
    }
  }
  return m;
}

// Henyey-Greenstein's phase function of the cosine between the old and new directions, and a direction
// drawn from it about d.
CUDAPT_HD inline float henyey_greenstein(float cos_theta, float g) {
  float denominator = 1.0f + g * g - 2.0f * g * cos_theta;
  return (1.0f - g * g) / (4.0f * kPi * denominator * glm::sqrt(denominator));
}

// The direction at angle acos(cos_theta) from axis, turned by 2 pi u about it.
CUDAPT_HD inline vec3 direction_about(vec3 axis, float cos_theta, float u) {
  float sin_theta = glm::sqrt(glm::max(0.0f, 1.0f - cos_theta * cos_theta)), phi = 2.0f * kPi * u;
  return Frame::from_normal(axis).to_world(vec3(sin_theta * glm::cos(phi), sin_theta * glm::sin(phi), cos_theta));
}

CUDAPT_HD inline vec3 sample_henyey_greenstein(vec3 d, float g, vec2 u, float& pdf) {
  float cos_theta;
  if (glm::abs(g) < 1e-3f) {
    cos_theta = 1.0f - 2.0f * u.x;
  } else {
    float k = (1.0f - g * g) / (1.0f - g + 2.0f * g * u.x);
    cos_theta = glm::clamp((1.0f + g * g - k * k) / (2.0f * g), -1.0f, 1.0f);
  }
  pdf = henyey_greenstein(cos_theta, g);
  return direction_about(d, cos_theta, u.y);
}

// Dwivedi's guiding: the diffusion length for the largest albedo (d'Eon and Krivanek's fit, their eq. 67),
// and the distribution of the cosine to the normal it guides by, with log_ratio = log((v + 1) / (v - 1)).
CUDAPT_HD inline float dwivedi_length(float alpha) {
  return 1.0f / glm::sqrt(1.0f - glm::pow(alpha, 2.44294f - 0.0215813f * alpha + 0.578637f / alpha));
}
CUDAPT_HD inline float dwivedi_pdf(float v, float log_ratio, float cos_theta) { return 1.0f / ((v - cos_theta) * log_ratio); }
CUDAPT_HD inline float dwivedi_sample(float v, float log_ratio, float u) { return v - (v + 1.0f) * glm::exp(-u * log_ratio); }

// The density of a free flight of length t per channel (the probability of passing t, for one that
// reached the surface).
CUDAPT_HD inline vec3 free_flight_pdf(vec3 sigma_t, float t, bool reached_surface) {
  vec3 transmittance = glm::exp(-sigma_t * t);
  return reached_surface ? transmittance : sigma_t * transmittance;
}

// The channel to sample a flight for, in proportion to throughput times albedo, and each channel's
// probability.
CUDAPT_HD inline int pick_channel(vec3 alpha, vec3 throughput, float u, vec3& probabilities) {
  vec3 w = glm::abs(throughput * alpha);
  float sum = w.x + w.y + w.z;
  probabilities = sum > 1e-30f ? w / sum : vec3(1.0f / 3.0f);
  if (u < probabilities.x) return 0;
  return u < probabilities.x + probabilities.y ? 1 : 2;
}

// Walks from ray.origin (just inside instance's surface, entering along ray.direction; n the shading
// normal at the entry, outwards) until the walk reaches the surface of that instance again, scaling
// throughput by what the medium lets through. On success ray ends at the exit point with the last flight's
// direction and exit is that hit (its t the last flight's length). key: the walk's random numbers.
template <uint32_t F>
CUDAPT_HD inline bool random_walk(const SceneView& scene, uint32_t instance, const Subsurface& ss, vec3 color, vec3 n,
                                  uint32_t key, Ray& ray, vec3& throughput, Hit& exit) {
  SubsurfaceMedium medium = subsurface_medium(ss, color, throughput);
  float v = dwivedi_length(max_component(medium.alpha));
  if (!(v > 1.0f && v < kInfinity)) return false;  // the guiding lobe would be a delta
  float log_ratio = glm::log((v + 1.0f) / (v - 1.0f));
  const vec3 entry = ray.origin;
  // Whether the first flight found the far side of the object within ten mean free paths, and how deep
  // below the entry's tangent plane: later bounces then also guide towards it.
  bool far_side = false;
  float far_depth = 0.0f;
  PathRng rng{key, 0, Sampler::kIndependent};
  for (uint32_t bounce = 0; bounce < kSubsurfaceMaxBounces; ++bounce) {
    // Deep in the walk the anisotropic medium is replaced by its similar isotropic one.
    bool similar = bounce > kSubsurfaceSimilarityBounces;
    float g = similar ? 0.0f : medium.g;
    vec3 sigma_t = medium.sigma_t, sigma_s = medium.sigma_t * medium.alpha;
    if (similar) {
      vec3 reduced = sigma_s * (1.0f - medium.g);
      sigma_t += reduced - sigma_s;
      sigma_s = reduced;
    }
    float guided_share = similar ? 0.75f : 1.0f - glm::max(0.5f, glm::pow(glm::abs(medium.g), 0.125f));
    RngGroup r1 = rng.group(bounce, kDimBsdfU), r2 = rng.group(bounce, kDimLightU);
    vec3 channel_pdf;
    int channel = pick_channel(medium.alpha, throughput, r1.u[0], channel_pdf);
    float flight_sigma = sigma_t[channel];
    // The first flight keeps the entry direction; later ones draw a new one, and remember what the
    // guided strategies' densities need once the flight's length is known.
    float forward_factor = 0.0f, backward_factor = 0.0f, forward_stretch = 1.0f, backward_stretch = 1.0f;
    float backward_share = 0.0f;
    if (bounce > 0) {
      bool guided = r1.u[2] < guided_share, backward = false;
      if (far_side) {
        float depth = glm::clamp(glm::dot(ray.origin - entry, -n), 0.0f, far_depth);
        backward_share = 1.0f / (1.0f + glm::exp((far_depth - 2.0f * depth) / v));
        backward = r1.u[3] < backward_share;
      }
      float cos_n, phase_pdf;
      vec3 d;
      if (guided) {
        cos_n = dwivedi_sample(v, log_ratio, r2.u[0]);
        if (backward) cos_n = -cos_n;  // towards the far side: the same lobe mirrored
        d = direction_about(n, cos_n, r2.u[1]);
        phase_pdf = henyey_greenstein(glm::dot(ray.direction, d), g);
      } else {
        d = sample_henyey_greenstein(ray.direction, g, vec2(r2.u[0], r2.u[1]), phase_pdf);
        cos_n = glm::dot(d, n);
      }
      ray.direction = d;
      // The guided direction densities relative to the phase function's (which cancels in the estimate).
      forward_factor = dwivedi_pdf(v, log_ratio, cos_n) / (2.0f * kPi * phase_pdf);
      backward_factor = dwivedi_pdf(v, log_ratio, -cos_n) / (2.0f * kPi * phase_pdf);
      forward_stretch = 1.0f - cos_n / v;
      backward_stretch = 1.0f + cos_n / v;
      if (guided) flight_sigma *= backward ? backward_stretch : forward_stretch;
    }
    float t = -glm::log(1.0f - r1.u[1]) / flight_sigma;
    ray.tmax = bounce == 0 ? glm::max(t, 10.0f / min_component(sigma_t)) : t;
    Hit h;
    // The shading kernels are specialised on materials, not shapes (features.h): the walk's traversal takes
    // both kinds of shape, as the intersect kernels of the scene do.
    bool reached = trace_local<F | kFeatureTriangles | kFeatureAnalytic>(scene, instance, ray, h);
    if (bounce == 0) {
      if (reached) {
        far_side = true;
        far_depth = glm::dot(ray.origin + h.t * ray.direction - entry, -n);
      }
      reached = reached && h.t < t;
    }
    if (reached) t = h.t;
    ray.origin += t * ray.direction;
    vec3 transmittance = glm::exp(-sigma_t * t);
    vec3 pdf = reached ? transmittance : sigma_t * transmittance;
    if (bounce > 0) {
      vec3 guided_pdf = free_flight_pdf(sigma_t * forward_stretch, t, reached) * forward_factor;
      if (far_side)
        guided_pdf = glm::mix(guided_pdf, free_flight_pdf(sigma_t * backward_stretch, t, reached) * backward_factor,
                              backward_share);
      pdf = glm::mix(pdf, guided_pdf, guided_share);
    }
    float mixture = glm::dot(channel_pdf, pdf);
    if (!(mixture > 0.0f)) return false;
    throughput *= (reached ? transmittance : sigma_s * transmittance) / mixture;
    if (reached) {
      exit = h;
      return true;
    }
    if (!(max_component(throughput) >= 1e-6f)) return false;  // too little left to matter (or not finite)
  }
  return false;
}

}  // namespace cudapt
