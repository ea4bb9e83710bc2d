// The CPU backend's own BVH of a mesh (Intel Embree, in builds that have it: CUDAPT_HAS_EMBREE): the
// shared traversal calls it for a mesh whose MeshView carries one (traversal.h), keeping the top level,
// visibility and the analytic shapes its own. The GPU never does; its meshes carry none.
#pragma once
#include "math.h"

namespace cudapt {

// A hit in intersect_triangle's terms: t along the ray, the barycentrics of p1 and p2, the triangle in
// MeshView's order.
struct HostBvhHit {
  float t, b1, b2;
  uint32_t triangle;
};

// A mesh is traced through a host BVH only from this many triangles: below it the shared traversal of
// the mesh costs less than a call into Embree (a Blender Cornell box of 2- and 12-triangle meshes rendered
// 1.3-1.4x faster with them traced through the shared BVH; bench/NOTES.md, v0.4.9).
constexpr uint32_t kHostBvhMinTriangles = 64;
// Backend::shared_bvh_below of a backend that traces every mesh through its shared BVH.
constexpr uint32_t kAllMeshes = 0xffffffffu;

// The closest hit (any_hit: whether there is any) of o + t d for 0 <= t <= tmax among bvh's triangles.
bool host_bvh_intersect(const void* bvh, vec3 o, vec3 d, float tmax, bool any_hit, HostBvhHit& hit);

}  // namespace cudapt
