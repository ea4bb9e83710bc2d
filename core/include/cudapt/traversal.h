// Stack-based traversal of the two-level BVH: the top level over instances in render space, then each
// instance's mesh BVH (or analytic shape) in object space. AnyHit = true stops at the first hit (shadow
// rays); false finds the closest.
#pragma once
#include "host_bvh.h"
#include "intersect.h"
#include "features.h"
#include "scene_view.h"

namespace cudapt {

struct Hit {
  float t;
  uint32_t instance;  // index into SceneView::instances
  uint32_t primitive; // triangle (in BVH order) for meshes, face axis for boxes
  float b1, b2;       // barycentrics of p1 and p2
};

namespace detail {

CUDAPT_HD inline vec3 safe_inverse(vec3 d) {
  // 1/0 = inf is what the slab test wants; the sign of zero matters, so keep it.
  return vec3(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
}

// A node the ray enters, as traversal keeps it: an interior node's two children (a, b), or a leaf's
// primitives (first a, count b | kLeafBit); t is where the ray enters its box.
struct NodeVisit {
  uint32_t a, b;
  float t;
};
constexpr uint32_t kLeafBit = 0x80000000u;

CUDAPT_HD inline NodeVisit visit_of(const BvhNode& node, uint32_t index, float t) {
  if (node.count > 0) return NodeVisit{node.offset, node.count | kLeafBit, t};
  return NodeVisit{index + 1, node.offset, t};
}

// Visits the nodes of `nodes` whose box the ray enters, calling leaf(first, count) for leaves; leaf
// returns true to stop. tmax is read through the reference so leaves can shrink it. Both children's
// boxes are tested at their parent (two independent loads in flight, as Aila & Laine's GPU kernels do),
// the nearer is entered and the farther pushed only when the ray enters it; a popped node is skipped
// once a hit closer than its box has been found.
template <typename Leaf>
CUDAPT_HD inline void traverse(const BvhNode* nodes, vec3 o, vec3 d, const float& tmax, Leaf&& leaf) {
  vec3 inv_d = safe_inverse(d);
  const float slack = 1.0f + 2.0f * gamma_bound(3);  // intersect_aabb's conservative far bound
  float t_root;
  BvhNode root = nodes[0];
  if (!intersect_aabb(root.bounds_min, root.bounds_max, o, inv_d, tmax, t_root)) return;
  NodeVisit stack[kBvhStackSize];
  int top = 0;
  NodeVisit current = visit_of(root, 0, t_root);
  for (;;) {
    if (current.b & kLeafBit) {
      if (leaf(current.a, current.b & ~kLeafBit)) return;
    } else {
      BvhNode first = nodes[current.a], second = nodes[current.b];
      float t_first, t_second;
      bool hit_first = intersect_aabb(first.bounds_min, first.bounds_max, o, inv_d, tmax, t_first);
      bool hit_second = intersect_aabb(second.bounds_min, second.bounds_max, o, inv_d, tmax, t_second);
      if (hit_first && hit_second) {
        NodeVisit near = visit_of(first, current.a, t_first), far = visit_of(second, current.b, t_second);
        if (t_second < t_first) {
          NodeVisit swap = near;
          near = far;
          far = swap;
        }
        stack[top++] = far;
        current = near;
        continue;
      }
      if (hit_first || hit_second) {
        current = hit_first ? visit_of(first, current.a, t_first) : visit_of(second, current.b, t_second);
        continue;
      }
    }
    do {
      if (top == 0) return;
      current = stack[--top];
    } while (current.t > tmax * slack);
  }
}

}  // namespace detail

// Intersects instance i (a mesh's BVH, or its unit shape) with the render-space ray up to tmax, which a
// hit shrinks. AnyHit = true stops at the mesh's first hit. F removes the shape tests a scene cannot need
// (see features.h).
template <bool AnyHit, uint32_t F = kFeatureAll>
CUDAPT_HD inline bool intersect_instance(const SceneView& scene, uint32_t i, const Ray& ray, float& tmax, Hit& hit) {
  const InstanceView& inst = scene.instances[i];
  float t;
  if (inst.shape == ShapeKind::kQuad) {
    if constexpr (!(F & kFeatureAnalytic)) return false;
    if (!intersect_unit_quad(inst.to_object, ray.origin, ray.direction, tmax, t)) return false;
    tmax = t;
    hit = Hit{t, i, 0, 0.0f, 0.0f};
    return true;
  }
  vec3 o = inst.to_object.point(ray.origin);
  vec3 d = inst.to_object.vector(ray.direction);
  bool found = false;
  switch (inst.shape) {
    case ShapeKind::kMesh: {
      if constexpr (!(F & kFeatureTriangles)) break;
      const MeshView& mesh = scene.meshes[inst.mesh];
#if defined(CUDAPT_HAS_EMBREE) && !defined(__CUDA_ARCH__)
      if (mesh.host_bvh) {
        HostBvhHit h;
        if (!host_bvh_intersect(mesh.host_bvh, o, d, tmax, AnyHit, h)) break;
        tmax = h.t;
        hit = Hit{h.t, i, h.triangle, h.b1, h.b2};
        found = true;
        break;
      }
#endif
      detail::traverse(mesh.nodes, o, d, tmax, [&](uint32_t first, uint32_t count) {
        for (uint32_t k = first; k < first + count; ++k) {
          TriangleHit th;
          const vec3* v = mesh.vertices + 3 * k;
          if (intersect_triangle(o, d, tmax, v[0], v[1], v[2], th)) {
            tmax = th.t;
            hit = Hit{th.t, i, k, th.b1, th.b2};
            found = true;
            if (AnyHit) return true;
          }
        }
        return false;
      });
      break;
    }
    case ShapeKind::kSphere:
      if constexpr (!(F & kFeatureAnalytic)) break;
      if (intersect_unit_sphere(o, d, tmax, t)) {
        tmax = t;
        hit = Hit{t, i, 0, 0.0f, 0.0f};
        found = true;
      }
      break;
    case ShapeKind::kBox: {
      if constexpr (!(F & kFeatureAnalytic)) break;
      int axis;
      if (intersect_unit_box(o, d, tmax, t, axis)) {
        tmax = t;
        hit = Hit{t, i, uint32_t(axis), 0.0f, 0.0f};
        found = true;
      }
      break;
    }
    case ShapeKind::kQuad: break;  // above
  }
  return found;
}

// The closest hit of the ray (AnyHit: any hit) among the instances visible to its kind.
template <bool AnyHit, uint32_t F = kFeatureAll>
CUDAPT_HD inline bool trace(const SceneView& scene, const Ray& ray, Hit& hit) {
  float tmax = ray.tmax;
  bool found = false;
  if (scene.instance_count == 0) return false;
  detail::traverse(scene.tlas_nodes, ray.origin, ray.direction, tmax,
                   [&](uint32_t first, uint32_t count) {
    for (uint32_t i = first; i < first + count; ++i) {
      if (ray.kind & ~scene.instances[i].visibility) continue;  // hidden from this kind of ray
      found |= intersect_instance<AnyHit, F>(scene, i, ray, tmax, hit);
      if (AnyHit && found) return true;
    }
    return false;
  });
  return found;
}

// The closest hit of the ray on instance i alone, whatever its visibility (a walk inside the object,
// as Cycles' local intersection).
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline bool trace_local(const SceneView& scene, uint32_t i, const Ray& ray, Hit& hit) {
  float tmax = ray.tmax;
  return intersect_instance<false, F>(scene, i, ray, tmax, hit);
}

}  // namespace cudapt
