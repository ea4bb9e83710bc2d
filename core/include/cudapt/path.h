// The path tracer as small steps over a PathState, shared by the CPU loop and the CUDA wavefront
// kernels: start a camera path, account for a miss, shade a hit (emission, light sample, scattering,
// roulette). The light sample's shadow ray is handed back to the caller to trace: the CPU traces it at
// once, the CUDA backend in its own kernel.
#pragma once
#include "bsdf.h"
#include "camera.h"
#include "emitters.h"
#include "passes.h"
#include "shader/eval.h"
#include "subsurface.h"
#include "surface.h"

namespace cudapt {

// A path's bounces by kind, as Cycles counts them; transparent: passes through see-through surfaces;
// subsurface: walks inside objects, each of which adds a segment (to its exit) that is no bounce.
struct BounceCounts {
  uint16_t diffuse, glossy, transmission, transparent, subsurface;
};

struct PathState {
  Ray ray;
  vec3 throughput;
  uint32_t depth;  // segments traced so far, the camera ray included once it is traced
  vec3 radiance;
  PathRng rng;
  float mis_pdf;  // solid-angle pdf of the BSDF sample that made `ray`; 0: camera ray or delta lobe
  // How far ray.origin lies along the ray from the vertex that sampled it: 0 but after passing see-through
  // surfaces, which move the origin and keep the direction, the pdf and the ray's kind (as Cycles moves
  // its ray's tmin), so an emitter met behind them is weighted from that vertex.
  float mis_offset;
  // The receiver normal light selection weighed by at that vertex (LightReceiver; encode_direction,
  // kNoDirection: none), so that an emitter the BSDF sample finds is weighted with the same choice pdf.
  uint32_t mis_normal;
  BounceCounts bounces;
  uint16_t flags;  // PathFlags (shader/globals.h)
  // The smallest pdf of the path's BSDF samples so far (a delta lobe's counts as very large; infinity
  // before the first): how unlikely the path is, for Filter Glossy (Cycles' min_ray_pdf).
  float min_ray_pdf;
};

// Next-event estimation's shadow ray: when the ray reaches its end unoccluded, `contribution` is added
// to the path's radiance (shadow.h: times what see-through surfaces on the way let through). Zero
// contribution: no shadow ray. depth and bounces: the path's at the vertex that sent it.
struct ShadowRay {
  Ray ray;
  vec3 contribution;
  uint32_t depth;
  BounceCounts bounces;
};

CUDAPT_HD inline bool shadow_wanted(const ShadowRay& s) { return max_component(s.contribution) > 0.0f; }

// Stops a shadow ray just short of a sampled light point, so the emitter itself does not occlude it.
constexpr float kShadowRayEnd = 1.0f - 1e-4f;

template <uint32_t F = kFeatureAll>
CUDAPT_HD inline PathState start_path(const SceneView& scene, const RenderSettings& settings,
                                      uint32_t x, uint32_t y, uint32_t sample) {
  PathState s;
  s.rng = PathRng::make(x, y, sample, settings.seed, settings.sampler, settings.width);
  s.ray = generate_camera_ray<F>(scene.camera, settings, x, y, s.rng);
  s.throughput = vec3(1.0f);
  s.radiance = vec3(0.0f);
  s.depth = 0;
  s.mis_pdf = 0.0f;
  s.mis_offset = 0.0f;
  s.mis_normal = kNoDirection;
  s.bounces = BounceCounts{0, 0, 0, 0, 0};
  s.flags = 0;
  s.min_ray_pdf = kInfinity;
  return s;
}

// A receiver normal (LightReceiver::n, zero: none) as PathState keeps it, and back.
CUDAPT_HD inline uint32_t encode_receiver_normal(vec3 n) { return n == vec3(0.0f) ? kNoDirection : encode_direction(n); }
CUDAPT_HD inline vec3 receiver_normal(uint32_t code) { return code == kNoDirection ? vec3(0.0f) : decode_direction(code); }

// The vertex that sampled s's ray, as light selection saw it there.
CUDAPT_HD inline LightReceiver mis_receiver(const PathState& s, vec3 direction) {
  return LightReceiver{s.ray.origin - s.mis_offset * direction, receiver_normal(s.mis_normal)};
}

// The segments the path has traced that count against max_depth: passes through see-through surfaces
// have their own limit (max_transparent_bounces), as in Cycles, and a subsurface walk with its exit is
// one bounce (counted at the exit).
CUDAPT_HD inline uint32_t counted_depth(uint32_t depth, const BounceCounts& b) {
  return depth - b.transparent - b.subsurface;
}
CUDAPT_HD inline uint32_t counted_depth(const PathState& s) { return counted_depth(s.depth, s.bounces); }

// The most segments a path can trace: its bounces and, between them, its passes through see-through
// surfaces, and with subsurface scattering a walk's exit for each bounce.
CUDAPT_HD inline uint32_t max_segments(const RenderSettings& settings, bool subsurface) {
  return settings.max_depth * (subsurface ? 2u : 1u) + settings.max_transparent_bounces;
}

// Whether the hit of the path's next segment is already known (a subsurface walk's exit), so that the
// trace step keeps the one it has.
CUDAPT_HD inline bool hit_known(const PathState& s) { return s.ray.kind == kRaySubsurfaceExit; }

// Whether the path may trace another segment.
CUDAPT_HD inline bool path_wants_segment(const PathState& s, const RenderSettings& settings) {
  return counted_depth(s) < settings.max_depth;
}

// Counts a pass through a see-through surface; the path ends at the next surface once there have been
// max_transparent_bounces (Cycles' transparent_max_bounce, counted the same way).
CUDAPT_HD inline void count_transparent_pass(PathState& s, const RenderSettings& settings) {
  if (s.bounces.transparent < 0xffffu) ++s.bounces.transparent;
  if (s.bounces.transparent >= settings.max_transparent_bounces) s.flags |= kPathEmissionOnly;
}

// Counts the bounce by lobe, as Cycles does, and marks the path to end after the next hit's emission
// once a count passes its limit. Counts saturate, so a limit of 65535 or more never ends a path. The
// ray's kind is kept for the Light Path node; passing through a transparent surface changes neither.
CUDAPT_HD inline void count_bounce(PathState& s, const RenderSettings& settings, const BsdfSample& bs) {
  if (bs.transparent) {
    count_transparent_pass(s, settings);
    return;
  }
  s.flags = uint16_t((s.flags & kPathEmissionOnly) | kPathBounced | (bs.diffuse ? kPathDiffuseRay : kPathGlossyRay) |
                     (bs.delta ? kPathSingularRay : 0) | (bs.transmitted ? kPathTransmissionRay : 0));
  // Each count is named, never reached through a pointer: a pointer into the path state would make
  // the CUDA compiler keep the whole state in local memory.
  auto count = [&](uint16_t& n, uint32_t limit) {
    if (n < 0xffffu) ++n;
    if (n > limit) s.flags |= kPathEmissionOnly;
  };
  if (bs.transmitted)
    count(s.bounces.transmission, settings.max_transmission_bounces);
  else if (bs.diffuse)
    count(s.bounces.diffuse, settings.max_diffuse_bounces);
  else
    count(s.bounces.glossy, settings.max_glossy_bounces);
}

// Whether light that the BSDF sample making s.ray finds is MIS-weighted against light sampling (not for
// camera rays, delta lobes or with NEE off): only then is the light-sampling pdf worth computing.
CUDAPT_HD inline bool mis_weighted(const PathState& s, const RenderSettings& settings) {
  return settings.next_event_estimation && s.mis_pdf > 0.0f;
}

// Cycles' Clamping: light that reaches the camera from its first surface (that vertex's light sample,
// or an emitter its BSDF sample finds) or is seen directly is limited to clamp_direct, later light to
// clamp_indirect, each contribution by the sum of its channels against 3x the setting (0: off).
// bounce: the bounces before the vertex that gathers it (0: the camera ray's hit).
CUDAPT_HD inline vec3 clamped_light(vec3 light, uint32_t bounce, const RenderSettings& settings) {
  float limit = 3.0f * (bounce > 0 ? settings.clamp_indirect : settings.clamp_direct);
  float sum = glm::abs(light.x) + glm::abs(light.y) + glm::abs(light.z);
  return limit > 0.0f && sum > limit ? light * (limit / sum) : light;
}

// Adds light that s's current segment found (an emitter hit, a lamp on the way, the world): gathered by
// the vertex the segment left.
CUDAPT_HD inline void add_found_light(PathState& s, vec3 light, const RenderSettings& settings) {
  uint32_t segment = counted_depth(s);
  s.radiance += clamped_light(light, segment >= 2 ? segment - 2 : 0, settings);
}

// The light a shadow ray brings, once what arrives of it is known (shadow.h).
CUDAPT_HD inline vec3 shadow_light(const ShadowRay& shadow, vec3 arrives, const RenderSettings& settings) {
  return clamped_light(shadow.contribution * arrives, counted_depth(shadow.depth, shadow.bounces) - 1, settings);
}

// Whether s's ray is still the camera's (it may have passed see-through surfaces).
CUDAPT_HD inline bool is_camera_ray(const PathState& s) { return !(s.flags & kPathBounced); }

// Adds the lamps that the segment of s meets before t_end (its hit's t, or the ray's tmax after a miss),
// MIS-weighted like any emitter a BSDF sample finds. Camera rays see only lamps visible to the camera.
// Lamps are met, and their pdfs taken, from the vertex that sampled the ray (mis_offset behind its origin).
CUDAPT_HD inline void add_lamp_hits(const SceneView& scene, const RenderSettings& settings, PathState& s, float t_end) {
  const LightsView& lights = scene.lights;
  if (lights.lamp_count == 0) return;
  float length = glm::length(s.ray.direction);
  vec3 d = s.ray.direction / length;
  LightReceiver vertex = mis_receiver(s, d);
  float t_max = t_end < kInfinity ? s.mis_offset + t_end * length : kInfinity;
  bool camera_ray = is_camera_ray(s), weighted = mis_weighted(s, settings);
  for (uint32_t i = 0; i < lights.lamp_count; ++i) {
    const Light& l = lights.lights[i];
    if (camera_ray && !(l.flags & kLightVisibleCamera)) continue;
    vec3 radiance;
    float pdf;
    if (!intersect_lamp(l, vertex.p, d, s.mis_offset, t_max, radiance, pdf)) continue;
    float w = weighted ? power_heuristic(s.mis_pdf, pdf * light_choice_pdf(lights, settings, vertex, i)) : 1.0f;
    add_found_light(s, s.throughput * radiance * w, settings);
  }
}

// passes: where the render passes of this sample go, or nullptr when none are asked for.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline void shade_miss(const SceneView& scene, const RenderSettings& settings, PathState& s,
                                 PathPasses* passes = nullptr) {
  if (passes) record_miss_passes(is_camera_ray(s), s.throughput, *passes);
  add_lamp_hits(scene, settings, s, s.ray.tmax);
  if (settings.film_transparent && is_camera_ray(s)) return;  // the world behind the objects is left out
  vec3 emitted = environment_radiance<F>(scene, s.ray.direction);
  if (max_component(emitted) <= 0.0f) return;
  float w = 1.0f;
  if (mis_weighted(s, settings)) {
    w = power_heuristic(s.mis_pdf, environment_light_pdf<F>(scene, settings, mis_receiver(s, glm::normalize(s.ray.direction)),
                                                           s.ray.direction));
  }
  add_found_light(s, s.throughput * emitted * w, settings);
}

// How a surface scatters at one shading point, in one of two forms with the same shape: a material
// record (MaterialShader: the fixed models of bsdf.h with their textures) or a shader program's closure
// set (ProgramShader). shade_surface() is written once over either.
struct MaterialShader {
  Material m;
  ShadingPoint sp;

  CUDAPT_HD vec3 emission() const { return m.emission; }
  CUDAPT_HD vec3 transparency() const { return vec3(0.0f); }
  CUDAPT_HD bool absorbs() const { return m.kind == MaterialKind::kEmission; }
  CUDAPT_HD bool all_delta() const { return is_delta(m); }
  CUDAPT_HD vec3 albedo() const { return material_albedo(m); }
  // The normal light selection may weigh by (LightReceiver): the shading normal where m only reflects.
  CUDAPT_HD vec3 light_normal() const { return only_reflects(m) ? sp.frame.n : vec3(0.0f); }
  template <uint32_t F>
  CUDAPT_HD void prepare(vec3 wo, const SurfaceInteraction& si, const RenderSettings& settings) {
    sp = shading_point<F>(m, wo, si.shading_normal, vec3(0.0f), settings);  // anisotropy comes with programs
  }
  CUDAPT_HD void drop_caustics(bool reflective, bool refractive) { drop_caustic_lobes(sp.lobes, reflective, refractive); }
  CUDAPT_HD void blur(float roughness) { blur_material(m, roughness); }
  template <uint32_t F>
  CUDAPT_HD vec3 eval(vec3 wi, const SurfaceInteraction& si, const RenderSettings& settings, float& pdf) const {
    return eval_bsdf<F>(m, sp, wi, si.geometric_normal, si.front_face, settings, pdf);
  }
  template <uint32_t F>
  CUDAPT_HD BsdfSample sample(vec3, const SurfaceInteraction& si, vec3 u, const RenderSettings& settings) const {
    return scatter<F>(m, sp, si.geometric_normal, si.front_face, u, settings);
  }
  // The material whose lobe made bs, and its shading normal (a subsurface walk's parameters).
  CUDAPT_HD const Material& scattering_material(const BsdfSample&) const { return m; }
  CUDAPT_HD vec3 scattering_normal(const BsdfSample&) const { return sp.frame.n; }
};

struct ProgramShader {
  ClosureSet set;

  CUDAPT_HD vec3 emission() const { return set.emission; }
  CUDAPT_HD vec3 transparency() const { return closures_transparency(set); }
  CUDAPT_HD bool absorbs() const { return set.count == 0; }
  CUDAPT_HD bool all_delta() const { return closures_all_delta(set); }
  CUDAPT_HD vec3 albedo() const { return closures_albedo(set); }
  CUDAPT_HD vec3 light_normal() const { return closures_light_normal(set); }
  template <uint32_t F>
  CUDAPT_HD void prepare(vec3 wo, const SurfaceInteraction&, const RenderSettings& settings) {
    prepare_closures<F>(set, wo, settings);
  }
  CUDAPT_HD void drop_caustics(bool reflective, bool refractive) { drop_caustic_closures(set, reflective, refractive); }
  CUDAPT_HD void blur(float roughness) { blur_closures(set, roughness); }
  template <uint32_t F>
  CUDAPT_HD vec3 eval(vec3 wi, const SurfaceInteraction& si, const RenderSettings& settings, float& pdf) const {
    return eval_closures<F>(set, wi, si.geometric_normal, si.front_face, settings, pdf);
  }
  template <uint32_t F>
  CUDAPT_HD BsdfSample sample(vec3 wo, const SurfaceInteraction& si, vec3 u, const RenderSettings& settings) const {
    return sample_closures<F>(set, wo, si.geometric_normal, si.front_face, u, settings);
  }
  CUDAPT_HD const Material& scattering_material(const BsdfSample& bs) const { return set.closures[bs.closure].material; }
  CUDAPT_HD vec3 scattering_normal(const BsdfSample& bs) const { return set.closures[bs.closure].sp.frame.n; }
};

// Where a subsurface walk comes out: Lambertian reflection of all that arrives there (the walk's
// throughput carries the colour) about the exit's shading normal, as Cycles shades its exit points.
struct SubsurfaceExitShader {
  vec3 n;
  template <uint32_t F>
  CUDAPT_HD vec3 eval(vec3 wi, const SurfaceInteraction& si, const RenderSettings&, float& pdf) const {
    float cos_theta = glm::dot(wi, n);
    pdf = glm::dot(wi, si.geometric_normal) > 0.0f ? cosine_hemisphere_pdf(cos_theta) : 0.0f;
    return vec3(pdf);
  }
};

// What a program reads at the hit of `ray` (a path's or a shadow ray's) about the ray's path.
CUDAPT_HD inline void set_path_globals(ShaderGlobals& g, uint32_t ray_depth, const BounceCounts& b, uint32_t flags) {
  g.ray_depth = ray_depth;
  g.diffuse_depth = b.diffuse;
  g.glossy_depth = b.glossy;
  g.transmission_depth = b.transmission;
  g.transparent_depth = b.transparent;
  g.ray_flags = flags;
}

// What a program reads at the hit of `ray` about the surface (set_path_globals: the rest).
CUDAPT_HD inline ShaderGlobals shader_globals(const SceneView& scene, const RenderSettings& settings, const Ray& ray,
                                              const Hit& hit, const SurfaceInteraction& si) {
  ShaderGlobals g;
  const InstanceView& inst = scene.instances[hit.instance];
  g.position = si.position;
  g.normal = si.shading_normal;
  g.true_normal = si.geometric_normal;
  float length = glm::length(ray.direction);
  g.incoming = -ray.direction / length;
  g.object_position = si.object_position;
  if (inst.shape == ShapeKind::kMesh) {
    const MeshView& mesh = scene.meshes[inst.mesh];
    g.generated = (si.object_position - mesh.texspace_low) * mesh.texspace_scale;
    g.texspace_scale = mesh.texspace_scale;
  } else {
    g.generated = si.object_position + vec3(0.5f);  // the unit shapes span [-0.5, 0.5]
    g.texspace_scale = vec3(1.0f);
  }
  g.pixel_spread = (scene.camera.window[1] - scene.camera.window[0]) / float(settings.width);
  g.uv = si.uv;
  g.dpdu = si.dpdu;
  g.dpdv = si.dpdv;
  g.world_offset = scene.render_origin;
  g.instance = &inst;
  g.info = &scene.instance_info[hit.instance];
  g.mesh = inst.shape == ShapeKind::kMesh ? &scene.meshes[inst.mesh] : nullptr;
  g.primitive = hit.primitive;
  g.b1 = hit.b1;
  g.b2 = hit.b2;
  g.camera = &scene.camera;
  g.backfacing = !si.front_face;
  g.ray_length = hit.t * length;
  return g;
}

// The light sample at a non-delta vertex: its contribution, weighted against BSDF sampling, and the
// shadow ray that decides whether it arrives. receiver_code: the vertex's receiver normal as
// encode_receiver_normal gives it (the path keeps the same for its BSDF sample's MIS).
template <uint32_t F, typename Shader>
CUDAPT_HD inline void sample_direct_light(const SceneView& scene, const RenderSettings& settings, const PathState& s,
                                          const SurfaceInteraction& si, const Shader& shader, uint32_t receiver_code,
                                          ShadowRay& shadow) {
  LightSample ls;
  LightReceiver receiver{si.position, receiver_normal(receiver_code)};
  if (!sample_light<F>(scene, settings, receiver, s.rng, s.depth, ls)) return;
  float bsdf_pdf;
  vec3 f = shader.template eval<F>(ls.direction, si, settings, bsdf_pdf);
  vec3 contribution = s.throughput * f * ls.radiance * ((ls.light_only ? 1.0f : power_heuristic(ls.pdf, bsdf_pdf)) / ls.pdf);
  if (!(max_component(contribution) > 0.0f)) return;
  Ray& r = shadow.ray;
  r.origin = offset_ray_origin(si.position, si.position_error, si.geometric_normal, ls.direction);
  if (ls.distance < kInfinity) {
    r.direction = (si.position + ls.direction * ls.distance) - r.origin;
    r.tmax = kShadowRayEnd;
  } else {
    r.direction = ls.direction;
    r.tmax = kInfinity;
  }
  r.kind = ls.unshadowed ? kRayUnblocked : kRayShadow;
  shadow.contribution = contribution;
  shadow.depth = s.depth;
  shadow.bounces = s.bounces;
}

// Moves s's ray past the see-through surface it hit, unbent; its direction, pdf and kind stay.
CUDAPT_HD inline void pass_surface(PathState& s, const Hit& hit, const SurfaceInteraction& si) {
  s.mis_offset += hit.t * glm::length(s.ray.direction);
  s.ray.origin = offset_ray_origin(si.position, si.position_error, si.geometric_normal, s.ray.direction);
  s.ray.tmax = kInfinity;
}

// A path past its last bounce still passes see-through surfaces, weighted by how much light they let
// through, to the emitters behind them (as Cycles' paths do after their last bounce). As there, the
// first pass is always allowed (count_transparent_pass ends the path at the next surface after it).
CUDAPT_HD inline bool pass_after_last_bounce(PathState& s, const RenderSettings& settings, const Hit& hit,
                                             const SurfaceInteraction& si, vec3 transparency) {
  if (!(max_component(transparency) > 0.0f) ||
      s.bounces.transparent >= glm::max(settings.max_transparent_bounces, 1u))
    return false;
  s.throughput *= transparency;
  count_transparent_pass(s, settings);
  pass_surface(s, hit, si);
  return true;
}

// Sends s on along the BSDF sample bs taken at si.
CUDAPT_HD inline void follow_sample(PathState& s, const SurfaceInteraction& si, const BsdfSample& bs,
                                    uint32_t receiver_code) {
  s.mis_pdf = bs.delta ? 0.0f : bs.pdf;
  s.mis_normal = receiver_code;
  if (!bs.delta) s.min_ray_pdf = glm::min(s.min_ray_pdf, bs.pdf);
  s.mis_offset = 0.0f;
  s.ray.origin = offset_ray_origin(si.position, si.position_error, si.geometric_normal, bs.direction);
  s.ray.direction = bs.direction;
  s.ray.tmax = kInfinity;
  s.ray.kind = kRayIndirect;
}

// Walks the light that the sample bs sent into the surface at si (of m, whose shading normal is n) inside
// the object hit. When it comes out, the path's next segment arrives at the exit from outside (hit then
// holds the exit, for the trace step to keep) and s carries what the walk let through.
template <uint32_t F>
CUDAPT_HD inline bool enter_subsurface(const SceneView& scene, PathState& s, Hit& hit, const SurfaceInteraction& si,
                                       const Material& m, vec3 n, const BsdfSample& bs) {
  Ray walk;
  walk.origin = offset_ray_origin(si.position, si.position_error, si.geometric_normal, bs.direction);
  walk.direction = bs.direction;
  walk.kind = kRayQuery;
  uint32_t key = pcg_hash(s.rng.key ^ pcg_hash(s.rng.sample ^ pcg_hash(s.depth ^ 0x5bd1e995u)));
  Hit exit;
  if (!random_walk<F>(scene, hit.instance, m.subsurface, m.base_color, n, key, walk, s.throughput, exit)) return false;
  s.ray.origin = walk.origin + exit.t * walk.direction;  // exit.t before the exit, reversed
  s.ray.direction = -walk.direction;
  s.ray.tmax = kInfinity;
  s.ray.kind = kRaySubsurfaceExit;
  s.mis_offset = 0.0f;
  if (s.bounces.subsurface < 0xffffu) ++s.bounces.subsurface;
  hit = exit;
  return true;
}

// Shades a subsurface walk's exit (hit, reached by s.ray from outside): its light sample and a diffuse
// bounce, with neither emission nor roulette, which the entry had (as Cycles).
template <uint32_t F>
CUDAPT_HD inline bool shade_subsurface_exit(const SceneView& scene, const RenderSettings& settings, PathState& s,
                                            const Hit& hit, ShadowRay& shadow) {
  SurfaceInteraction si = surface_interaction(scene, s.ray, hit);
  SubsurfaceExitShader shader{si.shading_normal};
  uint32_t receiver = encode_receiver_normal(shader.n);  // its Lambertian lobe only reflects
  if (settings.next_event_estimation && scene.lights.count > 0)
    sample_direct_light<F>(scene, settings, s, si, shader, receiver, shadow);
  RngGroup r = s.rng.group(s.depth, kDimBsdfU);
  BsdfSample bs;
  bs.direction = Frame::from_normal(shader.n).to_world(sample_cosine_hemisphere(vec2(r[kDimBsdfU], r[kDimBsdfV])));
  bs.pdf = cosine_hemisphere_pdf(glm::dot(bs.direction, shader.n));
  bs.weight = vec3(1.0f);
  bs.valid = bs.diffuse = true;
  bs.transmitted = bs.delta = bs.transparent = false;
  if (!(glm::dot(bs.direction, si.geometric_normal) > 0.0f && bs.pdf > 0.0f)) return false;
  count_bounce(s, settings, bs);
  follow_sample(s, si, bs, receiver);
  return true;
}

// Shades hit segment s.depth with a surface's shader: emission, the light sample, the BSDF sample
// and roulette. Returns false when the path ends.
template <uint32_t F, typename Shader>
CUDAPT_HD inline bool shade_surface(const SceneView& scene, const RenderSettings& settings, PathState& s,
                                    Hit& hit, const SurfaceInteraction& si, Shader& shader, ShadowRay& shadow,
                                    PathPasses* passes) {
  const Material& base = scene.materials[si.material];
  if (passes) record_hit_passes(scene.camera, s.depth, s.throughput, si, shader.all_delta(), shader.albedo(), *passes);
  vec3 emitted = shader.emission();
  if (max_component(emitted) > 0.0f && (si.front_face || !(base.flags & kMaterialOneSidedEmission))) {
    float w = mis_weighted(s, settings) ? power_heuristic(s.mis_pdf, emitter_hit_pdf(scene, settings, s.ray, s.mis_offset,
                                                                                     receiver_normal(s.mis_normal), hit))
                                        : 1.0f;
    add_found_light(s, s.throughput * emitted * w, settings);
  }
  if (shader.absorbs()) return false;
  if (counted_depth(s) >= settings.max_depth || (s.flags & kPathEmissionOnly))
    return pass_after_last_bounce(s, settings, hit, si, shader.transparency());

  uint32_t bounce = s.depth;
  vec3 wo = -s.ray.direction;
  // Cycles' Filter Glossy: a path that has become unlikely (a diffuse or rough bounce) sees glossy
  // surfaces blurred, so that it finds light they focus less rarely; the less likely, the rougher.
  float blur_pdf = settings.filter_glossy * s.min_ray_pdf;
  if (settings.filter_glossy > 0.0f && blur_pdf < 1.0f) shader.blur(filter_glossy_roughness(blur_pdf));
  // One frame and one set of lobes for the light sample's evaluation and the BSDF sample.
  shader.template prepare<F>(wo, si, settings);
  // Cycles' Caustics: where a diffuse bounce led, the glossy reflections or refractions switched off.
  if ((s.flags & kPathDiffuseRay) && !(settings.caustics_reflective && settings.caustics_refractive))
    shader.drop_caustics(settings.caustics_reflective, settings.caustics_refractive);
  // The normal light selection weighs by here, kept for what the BSDF sample finds.
  uint32_t receiver = encode_receiver_normal(shader.light_normal());
  if (settings.next_event_estimation && scene.lights.count > 0 && !shader.all_delta())
    sample_direct_light<F>(scene, settings, s, si, shader, receiver, shadow);
  RngGroup r = s.rng.group(bounce, kDimBsdfU);
  vec3 u(r[kDimBsdfLobe], r[kDimBsdfU], r[kDimBsdfV]);
  BsdfSample bs = shader.template sample<F>(wo, si, u, settings);
  if (!bs.valid) return false;
  s.throughput *= bs.weight;
  if (!bs.subsurface) count_bounce(s, settings, bs);  // a walk's bounce is counted at its exit (as Cycles)

  if (settings.russian_roulette && s.depth >= settings.rr_start_depth) {
    float survive = glm::min(settings.rr_survival, max_component(s.throughput));
    if (!(r[kDimRoulette] < survive)) return false;
    s.throughput /= survive;
  }
  if (max_component(s.throughput) <= 0.0f) return false;

  if (bs.transparent) {
    pass_surface(s, hit, si);
    return true;
  }
  if constexpr ((F & kFeatureSubsurface) != 0)
    if (bs.subsurface)
      return enter_subsurface<F>(scene, s, hit, si, shader.scattering_material(bs), shader.scattering_normal(bs), bs);
  follow_sample(s, si, bs, receiver);
  return true;
}

// Shades the hit of segment s.depth (already counted). Returns false when the path ends. A light
// sample, when taken, is left in shadow for the caller to trace. After a subsurface walk the path's ray
// is of kind kRaySubsurfaceExit and hit holds the next segment's hit (hit_known).
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline bool shade_hit(const SceneView& scene, const RenderSettings& settings,
                                PathState& s, Hit& hit, ShadowRay& shadow, PathPasses* passes = nullptr) {
  shadow.contribution = vec3(0.0f);
  if constexpr ((F & kFeatureSubsurface) != 0)
    if (hit_known(s)) return shade_subsurface_exit<F>(scene, settings, s, hit, shadow);
  add_lamp_hits(scene, settings, s, hit.t);
  SurfaceInteraction si = surface_interaction(scene, s.ray, hit);
  if constexpr ((F & kFeaturePrograms) != 0) {
    const Material& base = scene.materials[si.material];
    if (has_program(base)) {
      ProgramShader shader;
      vec4 registers[kShaderRegisters];
      ShaderGlobals g = shader_globals(scene, settings, s.ray, hit, si);
      set_path_globals(g, counted_depth(s) - 1, s.bounces, s.flags);  // bounces before this hit
      eval_program(scene, base.program_begin, base.program_end, g, shader.set, registers);
      shader.set.emission += base.emission;  // the constant part the compiler folded out (a light)
      return shade_surface<F>(scene, settings, s, hit, si, shader, shadow, passes);
    }
  }
  MaterialShader shader;
  shader.m = textured_material(scene, si);
  apply_normal_map(scene, shader.m, si);
  return shade_surface<F>(scene, settings, s, hit, si, shader, shadow, passes);
}

// The radiance a finished path adds to its pixel: scaled down to sample_clamp when that is set (a
// non-finite value stays non-finite, so the film still drops and counts it).
CUDAPT_HD inline vec3 sample_value(const PathState& s, const RenderSettings& settings) {
  float m = max_component(s.radiance);
  if (settings.sample_clamp > 0.0f && m > settings.sample_clamp) return s.radiance * (settings.sample_clamp / m);
  return s.radiance;
}

}  // namespace cudapt
