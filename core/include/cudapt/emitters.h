// Next-event estimation over the scene's lights: choosing a light, sampling a direction towards it,
// and the pdf with which light sampling would have produced a direction that a BSDF sample took (the
// other half of multiple importance sampling).
#pragma once
#include "environment.h"
#include "lamp_hits.h"
#include "light.h"
#include "rng.h"
#include "traversal.h"

namespace cudapt {

// The unit shapes' surface areas: quad 1, box 6, sphere of diameter 1 pi.
CUDAPT_HD inline float unit_shape_area(ShapeKind shape) {
  return shape == ShapeKind::kQuad ? 1.0f : shape == ShapeKind::kBox ? 6.0f : kPi;
}

// A uniform point on a unit shape (object space) and its unit outward normal; w picks a box's face.
CUDAPT_HD inline vec3 sample_unit_shape(ShapeKind shape, vec2 u, float w, vec3& normal) {
  if (shape == ShapeKind::kSphere) {
    normal = sample_uniform_sphere(u);
    return 0.5f * normal;
  }
  if (shape == ShapeKind::kQuad) {
    normal = vec3(0.0f, 0.0f, 1.0f);
    return vec3(u.x - 0.5f, u.y - 0.5f, 0.0f);
  }
  int face = glm::min(int(w * 6.0f), 5);
  int axis = face >> 1;
  float side = (face & 1) ? 0.5f : -0.5f;
  vec3 p;
  p[axis] = side;
  p[(axis + 1) % 3] = u.x - 0.5f;
  p[(axis + 2) % 3] = u.y - 0.5f;
  normal = vec3(0.0f);
  normal[axis] = side * 2.0f;
  return p;
}

// Area pdf in render space of a uniform object-space sample on a shape light: object area times the
// area scale of the transform at that normal (|det M| |M^-T n|).
CUDAPT_HD inline float shape_area_pdf(const Light& l, const InstanceView& inst, vec3 object_normal, vec3& render_normal) {
  vec3 n = inst.to_object.transpose_vector(object_normal);
  float scale = glm::length(n);
  render_normal = n / scale;
  return 1.0f / (unit_shape_area(inst.shape) * l.area * scale);
}

// Whether the world is sampled through its map's distribution (else uniformly over the sphere).
template <uint32_t F>
CUDAPT_HD inline bool samples_environment_map(const SceneView& scene, const RenderSettings& settings) {
  return (F & kFeatureEnvironmentMap) && settings.environment_sampling && scene.environment.marginal_cdf;
}

// Chooses the light that lights the receiver, by the light tree or by power alone; pdf: the probability
// of the choice. kNoLight where no light can reach it.
CUDAPT_HD inline uint32_t choose_light(const LightsView& lights, const RenderSettings& settings, const LightReceiver& r,
                                       float u, float& pdf) {
  if (settings.light_tree) return light_tree_choose(lights.tree, r, u, pdf);
  float scaled = u * float(lights.count);
  uint32_t i = glm::min(uint32_t(scaled), lights.count - 1);
  i = scaled - float(i) < lights.alias[i].threshold ? i : lights.alias[i].alias;
  pdf = lights.lights[i].select_pdf;
  return i;
}

// The probability that choose_light picks `light` for the receiver.
CUDAPT_HD inline float light_choice_pdf(const LightsView& lights, const RenderSettings& settings, const LightReceiver& r,
                                        uint32_t light) {
  return settings.light_tree ? light_tree_pdf(lights.tree, r, lights.tree_paths[light]) : lights.lights[light].select_pdf;
}

// Picks a light and samples it from the receiver. Returns false when it adds nothing.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline bool sample_light(const SceneView& scene, const RenderSettings& settings, const LightReceiver& receiver,
                                   const PathRng& rng, uint32_t bounce, LightSample& ls) {
  float select_pdf;
  RngGroup r = rng.group(bounce, kDimLightU);
  uint32_t chosen = choose_light(scene.lights, settings, receiver, r[kDimLightSelect], select_pdf);
  vec3 p = receiver.p;
  if (chosen == kNoLight) return false;
  const Light& l = scene.lights.lights[chosen];
  vec2 u(r[kDimLightU], r[kDimLightV]);
  bool ok = false;
  switch (l.kind) {
    case LightKind::kPoint:
    case LightKind::kSpot: ok = sample_point_light(l, p, u, ls); break;
    case LightKind::kSun: ok = sample_sun(l, u, ls); break;
    case LightKind::kRectangle: {
      vec3 q = l.position + (2.0f * u.x - 1.0f) * l.axis_u + (2.0f * u.y - 1.0f) * l.axis_v;
      ok = area_to_solid_angle(p, q, l.direction, l.area, false, l.radiance, ls);
      break;
    }
    case LightKind::kEllipse: {
      vec2 d = sample_uniform_disk(u);
      ok = area_to_solid_angle(p, l.position + d.x * l.axis_u + d.y * l.axis_v, l.direction, l.area, false,
                               l.radiance, ls);
      break;
    }
    case LightKind::kTriangle: {
      vec2 b = sample_uniform_triangle(u);
      vec3 n = glm::cross(l.axis_u, l.axis_v);
      ok = area_to_solid_angle(p, l.position + b.x * l.axis_u + b.y * l.axis_v, n / glm::length(n), l.area,
                               l.flags & kLightTwoSided, l.radiance, ls);
      break;
    }
    case LightKind::kShape: {
      const InstanceView& inst = scene.instances[l.instance];
      vec3 object_normal, render_normal;
      vec3 q = inst.to_render.point(sample_unit_shape(inst.shape, u, r[kDimLightFace], object_normal));
      float area_pdf = shape_area_pdf(l, inst, object_normal, render_normal);
      ok = area_to_solid_angle(p, q, render_normal, 1.0f / area_pdf, l.flags & kLightTwoSided, l.radiance, ls);
      break;
    }
    case LightKind::kEnvironment: {
      float pdf;
      if (samples_environment_map<F>(scene, settings)) {
        ls.direction = sample_environment_map(scene.environment, u, pdf);
      } else {
        ls.direction = sample_uniform_sphere(u);
        pdf = 0.25f * kInvPi;
      }
      if (!(pdf > 0.0f)) return false;
      ls.distance = kInfinity;
      ls.pdf = pdf;
      ls.radiance = environment_radiance<F>(scene, ls.direction);
      ok = true;
      break;
    }
  }
  if (!ok || !(ls.pdf > 0.0f)) return false;
  ls.pdf *= select_pdf;
  ls.light_only = is_lamp(l.kind) && !lamp_is_hittable(l);
  ls.unshadowed = (l.flags & kLightNoShadow) != 0;
  return true;
}

// The solid-angle pdf with which sample_light, from the receiver, picks `direction` towards the world.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline float environment_light_pdf(const SceneView& scene, const RenderSettings& settings,
                                             const LightReceiver& receiver, vec3 direction) {
  const LightsView& lights = scene.lights;
  if (lights.environment == kNoLight) return 0.0f;
  float pdf = samples_environment_map<F>(scene, settings) ? environment_map_pdf(scene.environment, direction)
                                                         : 0.25f * kInvPi;
  return pdf * light_choice_pdf(lights, settings, receiver, lights.environment);
}

// The solid-angle pdf with which sample_light picks the emitter point a ray hit (0: not a light), from
// the vertex mis_offset behind the ray's origin, whose receiver normal (LightReceiver) was vertex_normal.
CUDAPT_HD inline float emitter_hit_pdf(const SceneView& scene, const RenderSettings& settings, const Ray& ray,
                                       float mis_offset, vec3 vertex_normal, const Hit& hit) {
  const InstanceView& inst = scene.instances[hit.instance];
  if (inst.light == kNoLight) return 0.0f;
  float length = glm::length(ray.direction);
  vec3 d = ray.direction / length;
  float distance = mis_offset + hit.t * length;
  LightReceiver vertex{ray.origin - mis_offset * d, vertex_normal};
  if (inst.shape == ShapeKind::kMesh) {
    uint32_t light = scene.lights.triangle_lights[inst.light + hit.primitive];
    if (light == kNoLight) return 0.0f;
    const Light& l = scene.lights.lights[light];
    vec3 n = glm::cross(l.axis_u, l.axis_v);
    float cos_light = glm::abs(glm::dot(d, n)) / glm::length(n);
    float select = light_choice_pdf(scene.lights, settings, vertex, light);
    return cos_light > 0.0f ? select * distance * distance / (cos_light * l.area) : 0.0f;
  }
  const Light& l = scene.lights.lights[inst.light];
  vec3 p = inst.to_object.point(ray.origin) + hit.t * inst.to_object.vector(ray.direction);
  vec3 object_normal;
  if (inst.shape == ShapeKind::kSphere) {
    object_normal = glm::normalize(p);
  } else if (inst.shape == ShapeKind::kBox) {
    object_normal = vec3(0.0f);
    object_normal[hit.primitive] = p[hit.primitive] >= 0.0f ? 1.0f : -1.0f;
  } else {
    object_normal = vec3(0.0f, 0.0f, 1.0f);
  }
  vec3 render_normal;
  float area_pdf = shape_area_pdf(l, inst, object_normal, render_normal);
  float cos_light = glm::abs(glm::dot(d, render_normal));
  float select = light_choice_pdf(scene.lights, settings, vertex, inst.light);
  return cos_light > 0.0f ? select * area_pdf * distance * distance / cos_light : 0.0f;
}

}  // namespace cudapt
