// Scene::build_lights: everything next-event estimation samples, in render space, with the light tree
// over them and each light's selection probability by power alone (Cycles' units: see DESIGN.md and
// LightData).
#include <cmath>

#include "alias_table.h"
#include "light_tree_build.h"
#include "scene.h"

namespace cudapt {
namespace {

vec3 axis(const Matrix4d& m, int c) { return vec3(glm::dvec3(m[c])); }

// 1 - cos(x) without cancellation for small angles.
float one_minus_cos(float x) {
  float s = std::sin(0.5f * x);
  return 2.0f * s * s;
}

// A lamp in render space; its power (for selection) in `power`.
Light lamp_light(const LightData& d, const glm::dvec3& origin, float scene_radius, double& power) {
  Light l{};
  l.kind = d.kind;
  l.instance = kNoLight;
  l.position = vec3(glm::dvec3(d.to_world[3]) - origin);
  vec3 z = axis(d.to_world, 2);
  float z_length = glm::length(z);
  vec3 down = z_length > 0.0f ? -z / z_length : vec3(0.0f, 0.0f, -1.0f);
  switch (d.kind) {
    case LightKind::kPoint:
    case LightKind::kSpot: {
      // Intensity P / (4 pi) W/sr; with a radius, the radiance of a sphere (or disk) of that intensity.
      vec3 intensity = d.power * float(0.25 / M_PI);
      l.radius = d.radius;
      l.radiance = d.radius > 0.0f ? intensity / (kPi * d.radius * d.radius) : intensity;
      l.flags = d.soft_falloff ? kLightSoftFalloff : 0u;
      l.direction = down;
      power = average(d.power);
      if (d.kind == LightKind::kSpot) {
        l.spot_cos_half_angle = std::cos(0.5f * d.spot_angle);
        l.spot_blend = d.spot_blend;
        power *= 0.5 * one_minus_cos(0.5f * d.spot_angle);  // the cone's share of the sphere
      }
      break;
    }
    case LightKind::kSun: {
      // Irradiance E; the disk of angular radius a has radiance E / (pi sin^2 a).
      float half = 0.5f * d.sun_angle;
      l.direction = -down;
      l.sun_one_minus_cos = one_minus_cos(half);
      float sin_half = std::sin(half);
      l.radiance = l.sun_one_minus_cos > 0.0f ? d.power / (kPi * sin_half * sin_half) : d.power;
      power = average(d.power) * M_PI * double(scene_radius) * scene_radius;
      break;
    }
    case LightKind::kRectangle:
    case LightKind::kEllipse: {
      l.axis_u = axis(d.to_world, 0) * (0.5f * d.size_x);
      l.axis_v = axis(d.to_world, 1) * (0.5f * d.size_y);
      vec3 n = glm::cross(l.axis_u, l.axis_v);
      float n_length = glm::length(n);
      l.area = (d.kind == LightKind::kRectangle ? 4.0f : kPi) * n_length;
      l.direction = n_length > 0.0f ? n / n_length : down;
      if (glm::dot(l.direction, down) < 0.0f) l.direction = -l.direction;
      // One-sided radiance P / (pi A).
      l.radiance = l.area > 0.0f ? d.power / (kPi * l.area) : vec3(0.0f);
      power = l.area > 0.0f ? average(d.power) : 0.0;
      break;
    }
    default: power = 0.0; break;
  }
  if (d.visible_camera) l.flags |= kLightVisibleCamera;
  if (!d.cast_shadow) l.flags |= kLightNoShadow;
  if (!is_finite(l.radiance)) power = 0.0;  // a radius or size so small the radiance overflows
  return l;
}

// Area of the unit shape under the linear part m: exact for quads and boxes; for a sphere pi |det|^(2/3)
// (exact under uniform scale), enough for choosing lights.
float shape_area(ShapeKind shape, const glm::mat3& m) {
  auto face = [&](int a, int b) { return glm::length(glm::cross(m[a], m[b])); };
  if (shape == ShapeKind::kQuad) return face(0, 1);
  if (shape == ShapeKind::kBox) return 2.0f * (face(0, 1) + face(1, 2) + face(2, 0));
  return kPi * std::pow(std::abs(glm::determinant(m)), 2.0f / 3.0f);
}

glm::mat3 linear_part(const Affine3& a) {
  glm::mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[c][r] = a.rows[r][c];
  return m;
}

// How the light tree sees light l of the given power (as build_lights counts it). The tree weighs a
// light by its brightest intensity I, as the power 4 pi I of an isotropic emitter that bright: a spot's
// whole lamp power (not its cone's share), 4x a one-sided area's power (I = P / pi along its normal), 2x
// a two-sided triangle's.
LightTreeItem tree_item(const Light& l, double power, float scene_radius, const std::vector<InstanceView>& instances) {
  LightTreeItem t{};
  t.power = float(power);
  t.axis = vec3(0.0f, 0.0f, 1.0f);
  t.theta_o = kPi;  // facing every way
  t.theta_e = 0.5f * kPi;
  t.bounds_min = vec3(kInfinity);
  t.bounds_max = vec3(-kInfinity);
  auto grow = [&](vec3 p) {
    t.bounds_min = glm::min(t.bounds_min, p);
    t.bounds_max = glm::max(t.bounds_max, p);
  };
  switch (l.kind) {
    case LightKind::kPoint:
    case LightKind::kSpot:
      grow(l.position - vec3(l.radius));
      grow(l.position + vec3(l.radius));
      t.power = 4.0f * kPi * average(l.radiance) * (l.radius > 0.0f ? kPi * l.radius * l.radius : 1.0f);
      if (l.kind == LightKind::kSpot) {
        t.axis = l.direction;
        t.theta_o = 0.0f;
        t.theta_e = std::acos(glm::clamp(l.spot_cos_half_angle, -1.0f, 1.0f));
      }
      break;
    case LightKind::kRectangle:
    case LightKind::kEllipse:
      for (float su : {-1.0f, 1.0f})
        for (float sv : {-1.0f, 1.0f}) grow(l.position + su * l.axis_u + sv * l.axis_v);
      t.axis = l.direction;
      t.theta_o = 0.0f;
      t.power = float(4.0 * power);
      break;
    case LightKind::kTriangle: {
      grow(l.position);
      grow(l.position + l.axis_u);
      grow(l.position + l.axis_v);
      vec3 n = glm::cross(l.axis_u, l.axis_v);
      t.axis = n / glm::length(n);  // the area, and so the power, is not zero
      if (!(l.flags & kLightTwoSided)) t.theta_o = 0.0f;
      t.power = float((l.flags & kLightTwoSided ? 2.0 : 4.0) * power);
      break;
    }
    case LightKind::kShape: {
      const InstanceView& inst = instances[l.instance];
      for (int corner = 0; corner < 8; ++corner)
        grow(inst.to_render.point(vec3(corner & 1 ? 0.5f : -0.5f, corner & 2 ? 0.5f : -0.5f, corner & 4 ? 0.5f : -0.5f)));
      break;
    }
    case LightKind::kSun:
    case LightKind::kEnvironment:
      // Their power is their irradiance over a disk of the scene's radius.
      t.distant = true;
      t.power = float(power / (M_PI * double(scene_radius) * scene_radius));
      t.bounds_min = t.bounds_max = vec3(0.0f);
      break;
  }
  return t;
}

// Whether the world's map holds more than one colour.
bool world_varies(const WorldData& world) {
  for (const vec4& p : world.pixels)
    if (vec3(p) != vec3(world.pixels[0])) return true;
  return false;
}

}  // namespace

void Scene::build_lights() {
  lights_.clear();
  light_table_.clear();
  triangle_lights_.clear();
  std::vector<double> powers;
  std::vector<LightTreeItem> tree_items;
  // The scene's extent sizes the power of the sun and the world, which light all of it.
  float scene_radius = 1.0f;
  if (!tlas_nodes_.empty()) {
    vec3 extent = tlas_nodes_[0].bounds_max - tlas_nodes_[0].bounds_min;
    float r = 0.5f * glm::length(extent);
    if (r > 0.0f && std::isfinite(r)) scene_radius = r;
  }
  auto add = [&](const Light& l, double power) {
    if (!(power > 0.0) || !std::isfinite(power)) return kNoLight;
    lights_.push_back(l);
    powers.push_back(power);
    tree_items.push_back(tree_item(l, power, scene_radius, instance_views_));
    return uint32_t(lights_.size() - 1);
  };
  for (const LightData& d : lamps_) {
    double power;
    Light l = lamp_light(d, origin_, scene_radius, power);
    add(l, power);
  }
  for (uint32_t i = 0; i < instance_views_.size(); ++i) {
    InstanceView& inst = instance_views_[i];
    inst.light = kNoLight;
    bool emissive = false;
    for (uint32_t k = 0; k < inst.material_count; ++k)
      emissive |= has_emission(materials_[slot_table_[inst.material_base + k]]);
    // An emitter that scattered rays do not see lights nothing (only the camera sees it): light sampling
    // leaves it out too, so that both sides of MIS agree.
    if (!emissive || !(inst.visibility & kRayIndirect)) continue;
    if (inst.shape != ShapeKind::kMesh) {
      const Material& m = materials_[slot_table_[inst.material_base]];
      if (!has_emission(m)) continue;
      glm::mat3 lin = linear_part(inst.to_render);
      Light l{};
      l.kind = LightKind::kShape;
      l.flags = (m.flags & kMaterialOneSidedEmission) ? 0u : kLightTwoSided;
      l.instance = i;
      l.radiance = m.emission;
      l.area = std::abs(glm::determinant(lin));
      inst.light = add(l, emitter_power(m.emission, shape_area(inst.shape, lin), l.flags & kLightTwoSided));
      continue;
    }
    const MeshData& mesh = meshes_[inst.mesh];
    inst.light = uint32_t(triangle_lights_.size());
    triangle_lights_.resize(triangle_lights_.size() + mesh.slots.size(), kNoLight);
    for (uint32_t k = 0; k < mesh.slots.size(); ++k) {
      uint32_t slot = mesh.slots[k] < inst.material_count ? mesh.slots[k] : 0;
      const Material& m = materials_[slot_table_[inst.material_base + slot]];
      if (!has_emission(m)) continue;
      const vec3* v = mesh.vertices.data() + 3 * size_t(k);
      Light l{};
      l.kind = LightKind::kTriangle;
      l.flags = (m.flags & kMaterialOneSidedEmission) ? 0u : kLightTwoSided;
      l.instance = i;
      l.position = inst.to_render.point(v[0]);
      l.axis_u = inst.to_render.vector(v[1] - v[0]);
      l.axis_v = inst.to_render.vector(v[2] - v[0]);
      l.area = 0.5f * glm::length(glm::cross(l.axis_u, l.axis_v));
      l.radiance = m.emission;
      triangle_lights_[inst.light + k] = add(l, emitter_power(m.emission, l.area, l.flags & kLightTwoSided));
    }
  }
  // As Cycles, the world is a light only where its radiance varies with direction: a constant world is
  // found by BSDF samples alone, which for a diffuse surface under it have no variance at all, where
  // choosing between it and the lamps would add the choice's.
  double world_luminance = world_varies(world_) ? environment_distribution_.average_luminance * world_.strength : 0.0;
  if (world_luminance > 0.0) {
    Light l{};
    l.kind = LightKind::kEnvironment;
    l.instance = kNoLight;
    // Radiance L from every direction crosses a disk of the scene's radius with power pi L (pi r^2).
    add(l, M_PI * world_luminance * M_PI * double(scene_radius) * scene_radius);
  }
  if (lights_.empty()) return;
  double total = 0.0;
  for (double p : powers) total += p;
  for (size_t i = 0; i < lights_.size(); ++i) lights_[i].select_pdf = float(powers[i] / total);
  light_table_ = build_alias_table(powers);
  light_tree_ = build_light_tree(tree_items);
}

}  // namespace cudapt
