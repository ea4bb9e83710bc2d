// The input and vector nodes: Texture Coordinate, Geometry, Fresnel, Layer Weight, Mapping, Normal
// Map and Light Path, over the shading point's globals. Positions and directions are in world space
// as Blender's are (render space plus the render origin).
#pragma once
#include "globals.h"
#include "math_nodes.h"

namespace cudapt {

// Dielectric Fresnel reflectance for the cosine between the incoming direction and the normal
// (unpolarised, exact; 1 under total internal reflection), as the Fresnel and Layer Weight nodes use.
CUDAPT_HD inline float fresnel_node_reflectance(float cos_i, float eta) {
  float c = glm::abs(cos_i);
  float g = eta * eta - 1.0f + c * c;
  if (g <= 0.0f) return 1.0f;
  g = glm::sqrt(g);
  float a = (g - c) / (g + c);
  float b = (c * (g + c) - 1.0f) / (c * (g - c) + 1.0f);
  return 0.5f * a * a * (1.0f + b * b);
}

CUDAPT_HD inline vec3 normal_or_default(const ShaderGlobals& g, vec3 n) {
  return glm::dot(n, n) > 0.0f ? glm::normalize(n) : g.normal;
}

// A closure's Normal input: the default where unlinked, and where it is turned away from the viewer (a bent
// or flipped map), which would shade nothing, the surface's own normal.
CUDAPT_HD inline vec3 closure_normal(const ShaderGlobals& g, vec3 n) {
  n = normal_or_default(g, n);
  return glm::dot(n, g.true_normal) > 0.0f ? n : g.normal;
}

CUDAPT_HD inline float fresnel_node(const ShaderGlobals& g, float ior, vec3 n) {
  float eta = glm::max(ior, 1e-5f);
  return fresnel_node_reflectance(glm::dot(g.incoming, n), g.backfacing ? 1.0f / eta : eta);
}

CUDAPT_HD inline void layer_weight_node(const ShaderGlobals& g, float blend, vec3 n, float& fresnel, float& facing) {
  float eta = glm::max(1.0f - blend, 1e-5f);
  fresnel = fresnel_node_reflectance(glm::dot(g.incoming, n), g.backfacing ? eta : 1.0f / eta);
  float f = glm::abs(glm::dot(g.incoming, n));
  if (blend != 0.5f) {
    blend = glm::clamp(blend, 0.0f, 1.0f - 1e-5f);
    f = glm::pow(f, blend < 0.5f ? 2.0f * blend : 0.5f / (1.0f - blend));
  }
  facing = 1.0f - f;
}

// Blender's XYZ Euler rotation, applied to v (transposed: its inverse).
CUDAPT_HD inline vec3 euler_rotate(vec3 euler, vec3 v, bool inverse) {
  float cx = glm::cos(euler.x), sx = glm::sin(euler.x), cy = glm::cos(euler.y), sy = glm::sin(euler.y);
  float cz = glm::cos(euler.z), sz = glm::sin(euler.z);
  // Rows of Rz Ry Rx.
  vec3 r0(cy * cz, sy * sx * cz - cx * sz, sy * cx * cz + sx * sz);
  vec3 r1(cy * sz, sy * sx * sz + cx * cz, sy * cx * sz - sx * cz);
  vec3 r2(-sy, cy * sx, cy * cx);
  if (inverse) return v.x * r0 + v.y * r1 + v.z * r2;
  return vec3(glm::dot(r0, v), glm::dot(r1, v), glm::dot(r2, v));
}

CUDAPT_HD inline vec3 mapping_node(MappingMode mode, vec3 v, vec3 location, vec3 rotation, vec3 scale) {
  auto divide = [](vec3 a, vec3 b) { return vec3(safe_divide(a.x, b.x), safe_divide(a.y, b.y), safe_divide(a.z, b.z)); };
  switch (mode) {
    case MappingMode::kPoint: return euler_rotate(rotation, v * scale, false) + location;
    case MappingMode::kTexture: return divide(euler_rotate(rotation, v - location, true), scale);
    case MappingMode::kVector: return euler_rotate(rotation, v * scale, false);
    case MappingMode::kNormal: return safe_normalize(euler_rotate(rotation, divide(v, scale), false));
    default: return v;
  }
}

// The Vector Rotate node: v turned about centre by an axis and angle (or one of the axes, or Euler XYZ
// angles), or back when inverse.
CUDAPT_HD inline vec3 vector_rotate_node(RotateMode mode, bool inverse, vec3 v, vec3 centre, vec3 axis, float angle,
                                         vec3 euler) {
  vec3 p = v - centre;
  if (mode == RotateMode::kEulerXyz) return euler_rotate(euler, p, inverse) + centre;
  if (mode == RotateMode::kAxisX) axis = vec3(1.0f, 0.0f, 0.0f);
  if (mode == RotateMode::kAxisY) axis = vec3(0.0f, 1.0f, 0.0f);
  if (mode == RotateMode::kAxisZ) axis = vec3(0.0f, 0.0f, 1.0f);
  float length = glm::length(axis);
  if (!(length > 0.0f)) return v;
  axis /= length;
  if (inverse) angle = -angle;
  float c = glm::cos(angle), s = glm::sin(angle);
  return p * c + glm::cross(axis, p) * s + axis * (glm::dot(axis, p) * (1.0f - c)) + centre;  // Rodrigues
}

// The Vector Transform node: v (a point, direction or normal) from one of world, object and camera
// space into another, through render space. Camera space has +z ahead, as Cycles'; without an object
// (the world) object space is world space. Normals come out unit length.
CUDAPT_HD inline vec3 vector_transform_node(const ShaderGlobals& g, TransformType type, TransformSpace from,
                                            TransformSpace to, vec3 v) {
  bool point = type == TransformType::kPoint, normal = type == TransformType::kNormal;
  const CameraView& cam = *g.camera;
  vec3 r = v;  // into render space
  if (from == TransformSpace::kWorld) {
    if (point) r = v - g.world_offset;
  } else if (from == TransformSpace::kObject) {
    if (g.instance)
      r = normal ? g.instance->to_object.transpose_vector(v)
                 : point ? g.instance->to_render.point(v) : g.instance->to_render.vector(v);
    else if (point)
      r = v - g.world_offset;
  } else {
    r = v.x * cam.right + v.y * cam.up - v.z * cam.back + (point ? cam.origin : vec3(0.0f));
  }
  vec3 out = r;  // out of render space
  if (to == TransformSpace::kWorld) {
    if (point) out = r + g.world_offset;
  } else if (to == TransformSpace::kObject) {
    if (g.instance)
      out = normal ? g.instance->to_render.transpose_vector(r)
                   : point ? g.instance->to_object.point(r) : g.instance->to_object.vector(r);
    else if (point)
      out = r + g.world_offset;
  } else {
    vec3 d = point ? r - cam.origin : r;
    out = vec3(glm::dot(d, cam.right), glm::dot(d, cam.up), -glm::dot(d, cam.back));
  }
  return normal ? safe_normalize(out) : out;
}

// Output k of Texture Coordinate, in Blender's order: Generated, Normal, UV, Object, Camera, Window,
// Reflection (each computed only when read).
CUDAPT_HD inline vec3 tex_coord_node(const ShaderGlobals& g, uint32_t k) {
  switch (k) {
    case 0: return g.generated;
    case 1: return g.instance ? safe_normalize(g.instance->to_render.transpose_vector(g.normal)) : g.normal;  // object space
    case 2: return vec3(g.uv, 0.0f);
    case 3: return g.object_position;
    case 6: return 2.0f * glm::dot(g.normal, g.incoming) * g.normal - g.incoming;
    default: break;
  }
  const CameraView& cam = *g.camera;
  vec3 d = g.position - cam.origin;
  vec3 camera_space(glm::dot(d, cam.right), glm::dot(d, cam.up), -glm::dot(d, cam.back));  // +z ahead, as Cycles
  if (k == 4) return camera_space;
  vec2 window(0.0f);
  if (cam.orthographic) {
    window = vec2(camera_space.x, camera_space.y);
  } else if (camera_space.z != 0.0f) {
    window = vec2(camera_space.x, camera_space.y) / camera_space.z;
  }
  return vec3((window.x - cam.window[0]) / (cam.window[1] - cam.window[0]),
              (window.y - cam.window[2]) / (cam.window[3] - cam.window[2]), 0.0f);
}

// The Tangent node's radial tangent, as Cycles computes it: about the object's X, Y or Z axis through
// the centre of its texture space (Z is Cycles' default tangent: Geometry's Tangent, and what an
// anisotropic BSDF's unlinked Tangent reads), carried to render space as a normal is (Cycles'
// object_normal_transform) and made perpendicular to the shading normal; zero on the axis. (Its UV Map
// mode reads the mesh's MikkTSpace tangents as an attribute: the exporter composes it.)
CUDAPT_HD inline vec3 tangent_node(const ShaderGlobals& g, TangentMode mode) {
  vec3 c = g.generated - vec3(0.5f), t;
  switch (mode) {
    case TangentMode::kAxisX: t = vec3(0.0f, -c.z, c.y); break;
    case TangentMode::kAxisY: t = vec3(-c.z, 0.0f, c.x); break;
    default: t = vec3(-c.y, c.x, 0.0f); break;
  }
  if (g.instance) t = g.instance->to_object.transpose_vector(t);
  return glm::cross(g.normal, safe_normalize(glm::cross(t, g.normal)));
}

// Output k of Geometry: Position, Normal, Tangent, True Normal, Incoming, Backfacing.
CUDAPT_HD inline vec3 geometry_node(const ShaderGlobals& g, uint32_t k) {
  switch (k) {
    case 0: return g.position + g.world_offset;
    case 1: return g.normal;
    case 2: return tangent_node(g, TangentMode::kAxisZ);
    case 3: return g.true_normal;
    case 4: return g.incoming;
    default: return vec3(g.backfacing ? 1.0f : 0.0f);
  }
}

// The Normal Map node: a colour-coded normal in tangent, object or world space; strength scales the
// tangent-space bend, or blends an object- or world-space normal with the shading normal. Tangent space needs the surface's UV tangents; without them, or for a
// result that is not a direction, the shading normal stays.
CUDAPT_HD inline vec3 normal_map_node(const ShaderGlobals& g, NormalMapMode mode, float strength, vec3 color) {
  vec3 c = 2.0f * (color - vec3(0.5f));
  vec3 n;
  if (mode == NormalMapMode::kTangent) {
    vec3 base = g.normal;
    vec3 t = g.dpdu - base * glm::dot(base, g.dpdu);
    float t_length = glm::length(t);
    if (!(t_length > 0.0f)) return g.normal;
    t /= t_length;
    vec3 b = glm::cross(base, t);
    if (glm::dot(b, g.dpdv) < 0.0f) b = -b;  // mirrored UVs
    // A back face maps in the outward frame and is flipped after: its tangents point the other way.
    if (g.backfacing) {
      t = -t;
      b = -b;
    }
    // Strength scales the tangent-plane part, as Blender does since 4.0.
    float s = glm::max(strength, 0.0f);
    n = safe_normalize(c.x * s * t + c.y * s * b + glm::mix(1.0f, c.z, glm::min(s, 1.0f)) * base);
  } else {
    n = mode == NormalMapMode::kObject && g.instance ? g.instance->to_object.transpose_vector(c) : c;
    if (g.backfacing) n = -n;
    n = safe_normalize(n);
    if (strength != 1.0f) n = safe_normalize(g.normal + (n - g.normal) * glm::max(strength, 0.0f));
  }
  if (!(glm::dot(n, n) > 0.0f) || !is_finite(n)) return g.normal;
  return n;
}

// The value of attribute `id` at the shading point: 0 where the mesh has none.
CUDAPT_HD inline vec4 attribute_node(const ShaderGlobals& g, uint32_t id) {
  if (!g.mesh) return vec4(0.0f);
  for (uint32_t k = 0; k < g.mesh->attribute_count; ++k) {
    const MeshAttribute& a = g.mesh->attributes[k];
    if (a.id != id) continue;
    const vec4* c = a.corners + 3 * size_t(g.primitive);
    return (1.0f - g.b1 - g.b2) * c[0] + g.b1 * c[1] + g.b2 * c[2];
  }
  return vec4(0.0f);
}

// The Bump node's step across the surface: its Filter Width (in pixels) of the pixel's footprint here.
CUDAPT_HD inline float bump_step(const ShaderGlobals& g, float filter_width) {
  float footprint = g.camera && g.camera->orthographic ? g.pixel_spread : g.pixel_spread * g.ray_length;
  return glm::max(glm::max(filter_width, 1e-3f) * footprint, 1e-6f * (1.0f + glm::length(g.position)));
}

// The shading point moved by a bump step along the surface (kAlongX: the first tangent of the shading
// normal's frame, kAlongY: the second), with every coordinate that follows the point: what the Bump
// node's height is evaluated at, as Cycles evaluates it at the ray differentials' neighbours.
CUDAPT_HD inline ShaderGlobals bump_neighbour(const ShaderGlobals& g, BumpPoint point, float filter_width) {
  if (point == BumpPoint::kCentre) return g;
  Frame frame = Frame::from_normal(g.normal);
  vec3 d = bump_step(g, filter_width) * (point == BumpPoint::kAlongX ? frame.s : frame.t);
  ShaderGlobals moved = g;
  moved.position += d;
  vec3 object_d = g.instance ? g.instance->to_object.vector(d) : d;
  moved.object_position += object_d;
  moved.generated += object_d * g.texspace_scale;
  // The UV step: d in the basis of the UV tangents (least squares; no UVs, no step).
  float a = glm::dot(g.dpdu, g.dpdu), b = glm::dot(g.dpdu, g.dpdv), c = glm::dot(g.dpdv, g.dpdv);
  float det = a * c - b * b;
  if (det > 0.0f) {
    float pu = glm::dot(d, g.dpdu), pv = glm::dot(d, g.dpdv);
    moved.uv += vec2(c * pu - b * pv, a * pv - b * pu) / det;
  }
  return moved;
}

// The Bump node: the normal bent by the height's gradient over the surface (h at the point and at its
// two bump neighbours), scaled by distance and blended with the input normal by strength.
CUDAPT_HD inline vec3 bump_node(const ShaderGlobals& g, float strength, float distance, float filter_width, float h,
                                float h_x, float h_y, vec3 normal, bool invert) {
  Frame frame = Frame::from_normal(g.normal);
  float step = bump_step(g, filter_width);
  vec3 dx = step * frame.s, dy = step * frame.t;
  vec3 rx = glm::cross(dy, normal), ry = glm::cross(normal, dx);
  float det = glm::dot(dx, rx);
  vec3 gradient = (h_x - h) * rx + (h_y - h) * ry;
  if (invert) distance = -distance;
  vec3 bent = safe_normalize(glm::abs(det) * normal - distance * sign_of(det) * gradient);
  strength = glm::max(strength, 0.0f);
  vec3 n = safe_normalize(strength * bent + (1.0f - strength) * normal);
  return glm::dot(n, n) > 0.0f && is_finite(n) ? n : normal;
}

// Is Camera / Diffuse / Glossy / Singular / Reflection / Transmission Ray, Ray Length, Ray Depth,
// Diffuse, Glossy and Transmission Depth, Is Shadow Ray, Transparent Depth. A shadow ray is of no other
// kind (as in Cycles).
constexpr uint32_t kLightPathOutputs = 13;
CUDAPT_HD inline void light_path_node(const ShaderGlobals& g, float out[kLightPathOutputs]) {
  uint32_t f = g.ray_flags;
  auto is = [f](uint32_t bits) { return (f & bits) ? 1.0f : 0.0f; };
  out[0] = 1.0f - is(kPathBounced | kPathShadowRay);
  out[1] = is(kPathDiffuseRay);
  out[2] = is(kPathGlossyRay);
  out[3] = is(kPathSingularRay);
  out[4] = is(kPathBounced) * (1.0f - is(kPathTransmissionRay));
  out[5] = is(kPathTransmissionRay);
  out[6] = g.ray_length;
  out[7] = float(g.ray_depth);
  out[8] = float(g.diffuse_depth);
  out[9] = float(g.glossy_depth);
  out[10] = float(g.transmission_depth);
  out[11] = is(kPathShadowRay);
  out[12] = float(g.transparent_depth);
}

}  // namespace cudapt
