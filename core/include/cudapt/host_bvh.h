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

// The closest hit (any_hit: whether there is any) of o + t d for 0 <= t <= tmax among bvh's triangles.
bool host_bvh_intersect(const void* bvh, vec3 o, vec3 d, float tmax, bool any_hit, HostBvhHit& hit);

}  // namespace cudapt
