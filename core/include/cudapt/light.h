// Lights for next-event estimation, shared by both backends: Blender's lamps (point, spot, sun, area)
// in Cycles' units, emissive triangles and shapes, and the world. A light is chosen by the light tree
// (light_tree.h: near and facing lights first) or in proportion to its power alone through an alias
// table, then sampled for a direction towards it.
#pragma once
#include "light_tree.h"
#include "sampling.h"

namespace cudapt {

enum class LightKind : uint32_t {
  kPoint = 0,      // a point (radius 0), a sphere, or with soft falloff a disk facing the receiver
  kSpot = 1,       // a point light with a cone
  kSun = 2,        // a distant light with an angular diameter
  kRectangle = 3,  // one-sided area light: centre, half-edge axes
  kEllipse = 4,    // one-sided area light: centre, semi-axes
  kTriangle = 5,   // an emissive triangle of a mesh instance, in render space
  kShape = 6,      // an emissive sphere, box or quad instance
  kEnvironment = 7,
};
constexpr uint32_t kLightKindCount = 8;

enum LightFlags : uint32_t {
  kLightTwoSided = 1u << 0,     // triangles and shapes: emit on both sides
  kLightSoftFalloff = 1u << 1,  // point and spot: Blender's "soft falloff" (a disk facing the receiver)
  kLightVisibleCamera = 1u << 2,  // lamps: camera rays see it (Blender's Ray Visibility > Camera)
  kLightNoShadow = 1u << 3,       // lamps: nothing blocks its light (Blender's Cast Shadow off)
};

constexpr uint32_t kNoLight = 0xffffffffu;

// 96 bytes. Fields unused by a kind are zero.
struct Light {
  LightKind kind;
  uint32_t flags;
  float select_pdf;   // light_tree off: the probability of being chosen, its power over the total
  uint32_t instance;  // kTriangle, kShape: the instance (top-level leaf order); kTriangle: primitive in `axis_w.x`
  vec3 position;      // point/spot centre; area light centre; triangle vertex 0
  float radius;       // point/spot radius
  vec3 radiance;      // W/(sr m^2); for a point of radius 0 the intensity, W/sr; for a sun of angle 0 the irradiance
  float spot_cos_half_angle;
  vec3 axis_u;        // area: half edge (rectangle) or semi-axis (ellipse); triangle: p1 - p0
  float spot_blend;
  vec3 axis_v;        // area: second axis; triangle: p2 - p0
  float sun_one_minus_cos;  // 1 - cos of the sun's half angle (0: a delta direction)
  vec3 direction;     // spot: cone axis; sun: towards the sun; area: the side it emits to
  float area;         // area lights, triangles: render-space area; shapes: |det| of the linear part
};

struct AliasEntry {
  float threshold;  // keep this entry when the uniform fraction is below it, else take alias
  uint32_t alias;
};

struct LightsView {
  const Light* lights;
  const AliasEntry* alias;   // light_tree off: the choice by power alone
  const LightTreeNode* tree;  // light_tree on: the root first (light_tree.h)
  const uint32_t* tree_paths;  // per light: its path from the tree's root
  // Emissive mesh instances: from InstanceView::light on, per triangle its light (kNoLight: not emissive).
  const uint32_t* triangle_lights;
  uint32_t count;
  uint32_t environment;  // index of the world light, or kNoLight
  uint32_t lamp_count;   // the lamps come first in `lights`
};

// A light's contribution to one receiver point: direction and distance to the sampled point, radiance
// arriving (attenuations included), and pdf in solid angle with the selection included.
struct LightSample {
  vec3 direction;
  float distance;  // kInfinity for the sun and the world
  vec3 radiance;
  float pdf;
  bool light_only;  // a point or a sun without size: no BSDF sample can find it, so no MIS weight
  bool unshadowed;  // a lamp that casts no shadow: its shadow ray passes everything
};

CUDAPT_HD inline bool is_lamp(LightKind kind) { return uint32_t(kind) <= uint32_t(LightKind::kEllipse); }

// The power that selects an emissive triangle: one formula for the host's table and the hit's MIS.
CUDAPT_HD inline float emitter_power(vec3 radiance, float area, bool two_sided) {
  return kPi * average(radiance) * area * (two_sided ? 2.0f : 1.0f);
}

CUDAPT_HD inline float smoothstep01(float x) {
  x = glm::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// Cycles' spot cone: smoothstep over the blend region inside the cone's edge.
CUDAPT_HD inline float spot_attenuation(const Light& l, vec3 light_to_point) {
  float c = glm::dot(light_to_point, l.direction);
  float width = (1.0f - l.spot_cos_half_angle) * l.spot_blend;
  if (width > 0.0f) return smoothstep01((c - l.spot_cos_half_angle) / width);
  return c > l.spot_cos_half_angle ? 1.0f : 0.0f;
}

// Point and spot lights: delta point, sphere (uniform cone of the visible cap) or soft-falloff disk.
// A point or spot light as receiver p sees it: the unit direction from the light's centre to p, the
// squared distance and the distance, and the cone's attenuation. False where the light gives p nothing
// (p at the centre, or outside the cone).
struct PointLightView {
  vec3 light_n;
  float d2, distance;
  float attenuation;
};
CUDAPT_HD inline bool view_point_light(const Light& l, vec3 p, PointLightView& v) {
  vec3 to_point = p - l.position;
  v.d2 = glm::dot(to_point, to_point);
  if (!(v.d2 > 0.0f)) return false;
  v.distance = glm::sqrt(v.d2);
  v.light_n = to_point / v.distance;
  v.attenuation = l.kind == LightKind::kSpot ? spot_attenuation(l, v.light_n) : 1.0f;
  return v.attenuation > 0.0f;
}

CUDAPT_HD inline bool sample_point_light(const Light& l, vec3 p, vec2 u, LightSample& ls) {
  PointLightView v;
  if (!view_point_light(l, p, v)) return false;
  float d2 = v.d2, d = v.distance, attenuation = v.attenuation;
  vec3 light_n = v.light_n;
  float r2 = l.radius * l.radius;
  if (r2 == 0.0f) {
    ls.direction = -light_n;
    ls.distance = d;
    ls.radiance = l.radiance * (attenuation / d2);
    ls.pdf = 1.0f;
    return true;
  }
  if (l.flags & kLightSoftFalloff) {
    vec2 disk = sample_uniform_disk(u) * l.radius;
    Frame f = Frame::from_normal(light_n);
    vec3 q = l.position + disk.x * f.s + disk.y * f.t;
    vec3 to_light = q - p;
    float t2 = glm::dot(to_light, to_light);
    ls.distance = glm::sqrt(t2);
    ls.direction = to_light / ls.distance;
    float cos_light = -glm::dot(ls.direction, light_n);
    if (!(cos_light > 0.0f)) return false;
    ls.pdf = t2 / (cos_light * kPi * r2);
    ls.radiance = l.radiance * attenuation;
    return true;
  }
  if (d2 <= r2) return false;  // inside a sphere light: its inside does not light the receiver
  float one_minus_cos = cone_one_minus_cos(r2, d2);
  vec3 local = sample_uniform_cone(u, one_minus_cos);
  ls.direction = Frame::from_normal(-light_n).to_world(local);
  float cos_theta = local.z;
  // Near intersection with the sphere (law of cosines).
  ls.distance = d * cos_theta - glm::sqrt(glm::max(0.0f, r2 - d2 + d2 * cos_theta * cos_theta));
  ls.pdf = 1.0f / (2.0f * kPi * one_minus_cos);
  ls.radiance = l.radiance * attenuation;
  return true;
}

CUDAPT_HD inline bool sample_sun(const Light& l, vec2 u, LightSample& ls) {
  ls.distance = kInfinity;
  ls.radiance = l.radiance;
  if (l.sun_one_minus_cos <= 0.0f) {
    ls.direction = l.direction;
    ls.pdf = 1.0f;
    return true;
  }
  ls.direction = Frame::from_normal(l.direction).to_world(sample_uniform_cone(u, l.sun_one_minus_cos));
  ls.pdf = 1.0f / (2.0f * kPi * l.sun_one_minus_cos);
  return true;
}

// Converts a sampled point q with normal nq (area pdf 1/area) into a solid-angle sample at p.
CUDAPT_HD inline bool area_to_solid_angle(vec3 p, vec3 q, vec3 nq, float area, bool two_sided, vec3 radiance,
                                          LightSample& ls) {
  vec3 to_light = q - p;
  float t2 = glm::dot(to_light, to_light);
  if (!(t2 > 0.0f) || !(area > 0.0f)) return false;
  ls.distance = glm::sqrt(t2);
  ls.direction = to_light / ls.distance;
  float cos_light = -glm::dot(ls.direction, nq);
  if (two_sided) cos_light = glm::abs(cos_light);
  if (!(cos_light > 0.0f)) return false;
  ls.pdf = t2 / (cos_light * area);
  ls.radiance = radiance;
  return true;
}

}  // namespace cudapt
