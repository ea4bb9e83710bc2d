// What a path needs to know about the point it hit: position with its error bound, normals, and the
// material, in render space.
#pragma once
#include "ray.h"
#include "traversal.h"

namespace cudapt {

struct SurfaceInteraction {
  vec3 position;
  vec3 position_error;
  vec3 geometric_normal;  // unit, facing the incoming ray's origin side
  vec3 shading_normal;    // unit, on the same side as geometric_normal
  bool front_face;        // the ray arrived against the surface's outward normal
  uint32_t material;
};

// The material of a hit: the instance's slot table, indexed by the triangle's slot for meshes. The
// CUDA backend also sorts paths by it.
CUDAPT_HD inline uint32_t hit_material(const SceneView& scene, const Hit& hit) {
  const InstanceView& inst = scene.instances[hit.instance];
  uint32_t slot = inst.shape == ShapeKind::kMesh ? scene.meshes[inst.mesh].material_slots[hit.primitive] : 0;
  if (slot >= inst.material_count) slot = 0;
  return scene.material_slots[inst.material_base + slot];
}

// Object-space point, error bound and normal of the hit, per shape.
CUDAPT_HD inline void object_space_hit(const SceneView& scene, const InstanceView& inst,
                                       const Ray& ray, const Hit& hit, vec3& p, vec3& p_error,
                                       vec3& ng, vec3& ns) {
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
      return;
    }
  }
}

CUDAPT_HD inline SurfaceInteraction surface_interaction(const SceneView& scene, const Ray& ray,
                                                        const Hit& hit) {
  const InstanceView& inst = scene.instances[hit.instance];
  vec3 p, p_error, ng, ns;
  object_space_hit(scene, inst, ray, hit, p, p_error, ng, ns);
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
  return si;
}

}  // namespace cudapt
