// Builds without Embree: meshes keep the shared BVH on the CPU too (CUDAPT_HAS_EMBREE unset, so the
// traversal never calls host_bvh_intersect).
#include "embree_bvh.h"

namespace cudapt {

struct HostBvh {};

bool host_bvh_available() { return false; }

std::shared_ptr<const HostBvh> build_host_bvh(const std::vector<vec3>&) { return nullptr; }

}  // namespace cudapt
