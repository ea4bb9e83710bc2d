// Intel Embree's BVH of a mesh for the CPU backend (core/include/cudapt/host_bvh.h): one scene of one
// triangle geometry, its triangles in the mesh's own (MeshView's) order, so that a hit's primID is the
// shared code's triangle index and every per-triangle lookup stays as it is.
#pragma once
#include <memory>
#include <vector>

#include <cudapt/math.h>

namespace cudapt {

struct HostBvh;

// Whether this build has Embree; without it build_host_bvh gives null and meshes keep the shared BVH.
bool host_bvh_available();

// The BVH of a mesh's triangles (three corners each), built on every core.
std::shared_ptr<const HostBvh> build_host_bvh(const std::vector<vec3>& corners);

}  // namespace cudapt
