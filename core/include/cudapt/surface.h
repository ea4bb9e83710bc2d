// What a path needs to know about the point it hit: position with its error bound, normals, and the
// material, in render space.
#pragma once
#include "material.h"
#include "ray.h"
#include "texture.h"
#include "traversal.h"

namespace cudapt {

struct SurfaceInteraction {
  vec3 position;
  vec3 position_error;
  vec3 geometric_normal;  // unit, facing the incoming ray's origin side
  vec3 shading_normal;    // unit, on the same side as geometric_normal
  bool front_face;        // the ray arrived against the surface's outward normal
  uint32_t material;
  vec2 uv;                // texture coordinates: the mesh's UVs, or the shape's own mapping
  vec3 dpdu;              // render-space tangent along u (meshes with UVs; zero elsewhere)
  vec3 dpdv;
  vec3 object_position;   // the hit in the object's own space
};

// The material of a hit: the instance's slot table, indexed by the triangle's slot for meshes. The
// CUDA backend also sorts paths by it.
CUDAPT_HD inline uint32_t hit_material(const SceneView& scene, const Hit& hit) {
  const InstanceView& inst = scene.instances[hit.instance];
  uint32_t slot = inst.shape == ShapeKind::kMesh ? scene.meshes[inst.mesh].material_slots[hit.primitive] : 0;
  if (slot >= inst.material_count) slot = 0;
  return scene.material_slots[inst.material_base + slot];
}

// Object-space point, error bound, normals and texture coordinates of the hit, per shape. Shapes map
// their surface as Blender's generated coordinates would: the quad and box faces over [0, 1]^2, the
// sphere by longitude and latitude.
CUDAPT_HD inline void object_space_hit(const SceneView& scene, const InstanceView& inst,
                                       const Ray& ray, const Hit& hit, vec3& p, vec3& p_error,
                                       vec3& ng, vec3& ns, vec2& uv, vec3& dpdu, vec3& dpdv) {
  switch (inst.shape) {
    case ShapeKind::kMesh: {
      const MeshView& mesh = scene.meshes[inst.mesh];
      const vec3* v = mesh.vertices + 3 * hit.primitive;
      float b0 = 1.0f - hit.b1 - hit.b2;
      p = b0 * v[0] + hit.b1 * v[1] + hit.b2 * v[2];
      p_error = gamma_bound(7) * (glm::abs(b0 * v[0]) + glm::abs(hit.b1 * v[1]) + glm::abs(hit.b2 * v[2]));
      ng = glm::cross(v[1] - v[0], v[2] - v[0]);
      ns = ng;
      if (mesh.normals) {
        const vec3* n = mesh.normals + 3 * hit.primitive;
        vec3 interpolated = b0 * n[0] + hit.b1 * n[1] + hit.b2 * n[2];
        if (glm::dot(interpolated, interpolated) > 0.0f) ns = interpolated;
      }
      if (mesh.uvs) {
        const vec2* t = mesh.uvs + 3 * hit.primitive;
        uv = b0 * t[0] + hit.b1 * t[1] + hit.b2 * t[2];
        // The triangle's position derivatives along u and v: the tangent frame of normal maps.
        vec2 d1 = t[1] - t[0], d2 = t[2] - t[0];
        float det = d1.x * d2.y - d1.y * d2.x;
        if (glm::abs(det) > 1e-20f) {
          vec3 e1 = v[1] - v[0], e2 = v[2] - v[0];
          dpdu = (d2.y * e1 - d1.y * e2) / det;
          dpdv = (d1.x * e2 - d2.x * e1) / det;
        }
      } else {
        uv = vec2(hit.b1, hit.b2);
      }
      return;
    }
    case ShapeKind::kSphere: {
      vec3 o = inst.to_object.point(ray.origin);
      vec3 d = inst.to_object.vector(ray.direction);
      p = o + hit.t * d;
      p *= 0.5f / glm::length(p);  // reproject onto the surface: the error is then a few ulps
      p_error = gamma_bound(5) * glm::abs(p);
      ng = p;
      ns = p;
      uv = vec2(0.5f + glm::atan(p.y, p.x) * (0.5f * kInvPi), 0.5f + glm::asin(glm::clamp(2.0f * p.z, -1.0f, 1.0f)) * kInvPi);
      return;
    }
    case ShapeKind::kBox: {
      vec3 o = inst.to_object.point(ray.origin);
      vec3 d = inst.to_object.vector(ray.direction);
      int axis = int(hit.primitive);
      p = o + hit.t * d;
      p_error = gamma_bound(5) * (glm::abs(o) + glm::abs(hit.t * d));
      float side = p[axis] >= 0.0f ? 0.5f : -0.5f;
      p[axis] = side;  // exactly on the face plane
      p_error[axis] = 0.0f;
      ng = vec3(0.0f);
      ng[axis] = side;
      ns = ng;
      uv = vec2(p[(axis + 1) % 3] + 0.5f, p[(axis + 2) % 3] + 0.5f);
      return;
    }
    case ShapeKind::kQuad: {
      vec3 o = inst.to_object.point(ray.origin);
      vec3 d = inst.to_object.vector(ray.direction);
      p = o + hit.t * d;
      p_error = gamma_bound(5) * (glm::abs(o) + glm::abs(hit.t * d));
      p.z = 0.0f;
      p_error.z = 0.0f;
      ng = vec3(0.0f, 0.0f, 1.0f);
      ns = ng;
      uv = vec2(p.x + 0.5f, p.y + 0.5f);
      return;
    }
  }
}

CUDAPT_HD inline float luminance(vec4 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

// The material at the hit with its textures applied: an image replaces base colour, roughness or
// metallic (the last two by the image's luminance), as an Image Texture linked to those inputs does.
CUDAPT_HD inline Material textured_material(const SceneView& scene, const SurfaceInteraction& si) {
  Material m = scene.materials[si.material];
  if (m.base_color_texture >= 0) m.base_color = vec3(sample_texture(scene.textures[m.base_color_texture], si.uv));
  if (m.roughness_texture >= 0)
    m.roughness = glm::clamp(luminance(sample_texture(scene.textures[m.roughness_texture], si.uv)), 0.0f, 1.0f);
  if (m.metallic_texture >= 0)
    m.metallic = glm::clamp(luminance(sample_texture(scene.textures[m.metallic_texture], si.uv)), 0.0f, 1.0f);
  return m;
}

// Bends the shading normal by a tangent-space normal map (Blender's Normal Map node, tangent space):
// the texel's (2 rgb - 1) in the frame of dpdu, dpdv and the normal, mixed with the normal by strength.
// The result stays on the geometric normal's side (a map cannot turn a surface inside out).
CUDAPT_HD inline void apply_normal_map(const SceneView& scene, const Material& m, SurfaceInteraction& si) {
  if (m.normal_texture < 0 || !(glm::dot(si.dpdu, si.dpdu) > 0.0f)) return;
  vec3 n = si.front_face ? si.shading_normal : -si.shading_normal;  // the outward normal
  vec3 t = si.dpdu - n * glm::dot(n, si.dpdu);
  float t_length = glm::length(t);
  if (!(t_length > 0.0f)) return;
  t /= t_length;
  vec3 b = glm::cross(n, t);
  if (glm::dot(b, si.dpdv) < 0.0f) b = -b;  // mirrored UVs
  vec4 texel = sample_texture(scene.textures[m.normal_texture], si.uv);
  vec3 local = 2.0f * vec3(texel) - vec3(1.0f);
  vec3 mapped = local.x * t + local.y * b + local.z * n;
  vec3 mixed = n + m.normal_strength * (mapped - n);
  float length = glm::length(mixed);
  if (!(length > 0.0f)) return;
  vec3 shading = mixed / length;
  if (!si.front_face) shading = -shading;
  if (glm::dot(shading, si.geometric_normal) <= 0.0f) return;
  si.shading_normal = shading;
}

CUDAPT_HD inline SurfaceInteraction surface_interaction(const SceneView& scene, const Ray& ray,
                                                        const Hit& hit) {
  const InstanceView& inst = scene.instances[hit.instance];
  vec3 p, p_error, ng, ns;
  vec2 uv(0.0f);
  vec3 dpdu(0.0f), dpdv(0.0f);
  object_space_hit(scene, inst, ray, hit, p, p_error, ng, ns, uv, dpdu, dpdv);
  SurfaceInteraction si;
  si.position = inst.to_render.point(p);
  si.position_error = inst.to_render.point_error(p, p_error);
  // Normals go through the inverse transpose: the transpose of the render->object transform.
  vec3 n_geo = glm::normalize(inst.to_object.transpose_vector(ng));
  vec3 n_sh = glm::normalize(inst.to_object.transpose_vector(ns));
  si.front_face = glm::dot(ray.direction, n_geo) < 0.0f;
  if (!si.front_face) n_geo = -n_geo;
  if (glm::dot(n_sh, n_geo) < 0.0f) n_sh = -n_sh;
  si.geometric_normal = n_geo;
  si.shading_normal = n_sh;
  si.material = hit_material(scene, hit);
  si.uv = uv;
  si.dpdu = inst.to_render.vector(dpdu);
  si.dpdv = inst.to_render.vector(dpdv);
  si.object_position = p;
  return si;
}

}  // namespace cudapt
