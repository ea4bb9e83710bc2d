// What a light sample's shadow ray lets through, for both backends: all of the light when nothing is in
// the way, none when an opaque surface is, and where the ray meets see-through surfaces (a material
// whose program yields a Transparent closure: Principled Alpha, the Transparent BSDF, an "Is Shadow
// Ray" mix) the product of their transparencies, evaluated there as Cycles' transparent shadows do. A
// ray that would cross more of them than the path has transparent bounces left is blocked.
#pragma once
#include "path.h"

namespace cudapt {

namespace detail {

// The shadow ray, surface by surface through see-through ones.
template <uint32_t F>
CUDAPT_HD inline vec3 see_through_transmittance(const SceneView& scene, const RenderSettings& settings,
                                                const ShadowRay& shadow) {
  vec3 transmittance(1.0f);
  Ray ray = shadow.ray;
  BounceCounts bounces = shadow.bounces;
  for (;; ++bounces.transparent) {
    Hit hit;
    if (!trace<false, F>(scene, ray, hit)) return transmittance;
    SurfaceInteraction si = surface_interaction(scene, ray, hit);
    const Material& m = scene.materials[si.material];
    if (!(m.flags & kMaterialSeeThrough) || bounces.transparent >= settings.max_transparent_bounces) return vec3(0.0f);
    ShaderGlobals g = shader_globals(scene, settings, ray, hit, si);
    // One bounce further than the vertex, and of no other kind, as Cycles' shadow rays.
    set_path_globals(g, counted_depth(shadow.depth, shadow.bounces), bounces, kPathShadowRay);
    ClosureSet set;
    vec4 registers[kShaderRegisters];
    eval_program(scene, m.program_begin, m.program_end, g, set, registers);
    transmittance *= closures_transparency(set);
    if (!(max_component(transmittance) > 0.0f)) return vec3(0.0f);
    // On from just past the surface; a ray to a light point keeps its end where it was.
    ray.origin = offset_ray_origin(si.position, si.position_error, si.geometric_normal, ray.direction);
    if (ray.tmax < kInfinity) ray.tmax -= hit.t;
  }
}

}  // namespace detail

// Whether what a shadow ray brings depends on its vertex's depth and bounces (ShadowRay::depth, bounces):
// with see-through surfaces to evaluate, or a clamp that tells direct light from indirect (shadow_light).
CUDAPT_HD inline bool shadow_reads_vertex(const SceneView& scene, const RenderSettings& settings) {
  return scene.see_through_materials || settings.clamp_direct > 0.0f || settings.clamp_indirect > 0.0f;
}

// The fraction of shadow.contribution that arrives. Without see-through materials (or shader programs,
// F) an any-hit query.
template <uint32_t F>
CUDAPT_HD inline vec3 shadow_transmittance(const SceneView& scene, const RenderSettings& settings,
                                           const ShadowRay& shadow) {
  if constexpr ((F & kFeaturePrograms) != 0) {
    if (scene.see_through_materials) return detail::see_through_transmittance<F>(scene, settings, shadow);
  }
  Hit blocker;
  return trace<true, F>(scene, shadow.ray, blocker) ? vec3(0.0f) : vec3(1.0f);
}

}  // namespace cudapt
