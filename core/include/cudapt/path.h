// The path tracer as small steps over a PathState, shared by the CPU loop and the CUDA wavefront
// kernels: start a camera path, account for a miss, shade a hit (emission, scattering, roulette).
#pragma once
#include "bsdf.h"
#include "camera.h"
#include "environment.h"
#include "surface.h"

namespace cudapt {

struct PathState {
  Ray ray;
  vec3 throughput;
  uint32_t depth;  // segments traced so far, the camera ray included once it is traced
  vec3 radiance;
  PathRng rng;
};

template <uint32_t F = kFeatureAll>
CUDAPT_HD inline PathState start_path(const SceneView& scene, const RenderSettings& settings,
                                      uint32_t x, uint32_t y, uint32_t sample) {
  PathState s;
  s.rng = PathRng::make(x, y, sample, settings.seed);
  s.ray = generate_camera_ray<F>(scene.camera, settings, x, y, s.rng);
  s.throughput = vec3(1.0f);
  s.radiance = vec3(0.0f);
  s.depth = 0;
  return s;
}

// Whether the path may trace another segment.
CUDAPT_HD inline bool path_wants_segment(const PathState& s, const RenderSettings& settings) {
  return s.depth < settings.max_depth;
}

template <uint32_t F = kFeatureAll>
CUDAPT_HD inline void shade_miss(const SceneView& scene, PathState& s) {
  s.radiance += s.throughput * environment_radiance<F>(scene, s.ray.direction);
}

// Shades the hit of segment s.depth (already counted). Returns false when the path ends.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline bool shade_hit(const SceneView& scene, const RenderSettings& settings,
                                PathState& s, const Hit& hit) {
  SurfaceInteraction si = surface_interaction(scene, s.ray, hit);
  const Material& m = scene.materials[si.material];
  if (has_emission(m) && (si.front_face || !(m.flags & kMaterialOneSidedEmission)))
    s.radiance += s.throughput * m.emission;
  if (m.kind == MaterialKind::kEmission || s.depth >= settings.max_depth) return false;

  uint32_t bounce = s.depth;
  vec3 wo = -s.ray.direction;
  vec3 u(s.rng.uniform(bounce, kDimBsdfLobe), s.rng.uniform(bounce, kDimBsdfU),
         s.rng.uniform(bounce, kDimBsdfV));
  BsdfSample bs = scatter<F>(m, wo, si.shading_normal, si.geometric_normal, si.front_face, u, settings);
  if (!bs.valid) return false;
  s.throughput *= bs.weight;

  if (settings.russian_roulette && s.depth >= settings.rr_start_depth) {
    float survive = glm::min(settings.rr_survival, max_component(s.throughput));
    if (!(s.rng.uniform(bounce, kDimRoulette) < survive)) return false;
    s.throughput /= survive;
  }
  if (max_component(s.throughput) <= 0.0f) return false;

  s.ray.origin = offset_ray_origin(si.position, si.position_error, si.geometric_normal, bs.direction);
  s.ray.direction = bs.direction;
  s.ray.tmax = kInfinity;
  return true;
}

// The radiance a finished path adds to its pixel: scaled down to sample_clamp when that is set (a
// non-finite value stays non-finite, so the film still drops and counts it).
CUDAPT_HD inline vec3 sample_value(const PathState& s, const RenderSettings& settings) {
  float m = max_component(s.radiance);
  if (settings.sample_clamp > 0.0f && m > settings.sample_clamp) return s.radiance * (settings.sample_clamp / m);
  return s.radiance;
}

}  // namespace cudapt
