// The render passes beside Combined, as Cycles names them: Depth (distance along the camera's view
// axis to the first hit), Normal (world shading normal there), and the Denoising Albedo and Normal
// that Blender's Denoise node (OIDN) takes: recorded at the first vertex that is not a perfect mirror or
// smooth glass, the albedo through the tints of those before it. Alpha is 1 where the camera ray hit
// something: a transparent film's alpha. Both backends record them per sample with the same calls, only
// when the settings ask for passes or a transparent film.
#pragma once
#include "bsdf.h"
#include "scene_view.h"
#include "surface.h"

namespace cudapt {

constexpr float kBackgroundDepth = 1e10f;  // Cycles' depth where a camera ray hits nothing

struct PathPasses {
  float depth;
  vec3 normal;
  vec3 denoising_albedo;
  vec3 denoising_normal;
  uint32_t denoising_done;
  float alpha;
};
// The passes under Cycles' names with their channels, in the order pass_values() writes them.
struct PassChannels {
  const char* name;
  uint32_t channels;
};
constexpr PassChannels kPassLayout[] = {{"Depth", 1}, {"Normal", 3}, {"Denoising Albedo", 3}, {"Denoising Normal", 3}};
// After them, a transparent film's alpha (Combined's, not a pass of its own).
constexpr uint32_t kPassAlpha =
    kPassLayout[0].channels + kPassLayout[1].channels + kPassLayout[2].channels + kPassLayout[3].channels;
constexpr uint32_t kPassFloats = kPassAlpha + 1;

// Denoising needs the albedo and normal passes as its guides.
CUDAPT_HD inline bool records_passes(const RenderSettings& settings) {
  return settings.render_passes || settings.film_transparent || settings.denoise;
}

CUDAPT_HD inline void start_passes(PathPasses& p) {
  p.depth = kBackgroundDepth;
  p.normal = p.denoising_albedo = p.denoising_normal = vec3(0.0f);
  p.denoising_done = 0;
  p.alpha = 0.0f;
}

// The colour a denoiser should keep apart from lighting: what the material reflects at most.
CUDAPT_HD inline vec3 material_albedo(const Material& m) {
  switch (m.kind) {
    case MaterialKind::kMirror: return m.specular_color;
    case MaterialKind::kEmission: return vec3(0.0f);
    case MaterialKind::kPrincipled: {
      vec3 dielectric = m.base_color * (1.0f - glm::clamp(m.transmission, 0.0f, 1.0f)) +
                        vec3(glm::clamp(m.transmission, 0.0f, 1.0f));
      return glm::mix(dielectric, m.base_color, glm::clamp(m.metallic, 0.0f, 1.0f));
    }
    default: return m.base_color;
  }
}

// At a hit of segment `depth` (1: the camera ray's) with the path's throughput before scattering.
CUDAPT_HD inline void record_hit_passes(const CameraView& camera, uint32_t depth, vec3 throughput,
                                        const SurfaceInteraction& si, bool all_delta, vec3 albedo, PathPasses& p) {
  if (depth == 1) {
    p.depth = glm::dot(si.position - camera.origin, -camera.back);
    p.normal = si.shading_normal;
    p.alpha = 1.0f;
  }
  if (p.denoising_done || all_delta) return;
  p.denoising_albedo = glm::clamp(throughput * albedo, vec3(0.0f), vec3(1.0f));
  p.denoising_normal = si.shading_normal;
  p.denoising_done = 1;
}

// A path that escapes before any rough vertex leaves the background's zeros (and Cycles' depth). A
// camera ray that escapes, after passing see-through surfaces or none, leaves the film as transparent
// as its throughput: the light they let through (their passes were chosen at random, weighted).
CUDAPT_HD inline void record_miss_passes(bool camera_ray, vec3 throughput, PathPasses& p) {
  p.denoising_done = 1;
  if (camera_ray) p.alpha = glm::clamp(1.0f - average(throughput), 0.0f, 1.0f);
}

CUDAPT_HD inline void pass_values(const PathPasses& p, float* out) {
  out[0] = p.depth;
  for (int c = 0; c < 3; ++c) {
    out[1 + c] = p.normal[c];
    out[4 + c] = p.denoising_albedo[c];
    out[7 + c] = p.denoising_normal[c];
  }
  out[kPassAlpha] = p.alpha;
}

}  // namespace cudapt
