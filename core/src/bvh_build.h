// SAH BVH builder (binned, 12 buckets, as in the seed and pbrt-v4) over primitive bounding boxes,
// producing the linear depth-first node array that traversal.h walks. Used for both levels.
#pragma once
#include <cudapt/bvh_node.h>

#include <vector>

namespace cudapt {

struct Aabb {
  vec3 min = vec3(kInfinity);
  vec3 max = vec3(-kInfinity);

  void grow(vec3 p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  void grow(const Aabb& b) {
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
  bool empty() const { return min.x > max.x; }
  vec3 centroid() const { return 0.5f * (min + max); }
  float surface_area() const {
    if (empty()) return 0.0f;
    vec3 e = max - min;
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
};

struct BvhStatistics {
  double seconds = 0.0;
  uint32_t primitives = 0;
  uint32_t nodes = 0;
  uint32_t leaves = 0;
  uint32_t max_depth = 0;
  double sah_cost = 0.0;  // expected cost per ray: traversal 1, intersection 1 per primitive
};

struct BvhBuild {
  std::vector<BvhNode> nodes;
  std::vector<uint32_t> order;  // order[i] = primitive stored at leaf slot i
  BvhStatistics statistics;
};

constexpr int kSahBuckets = 12;
constexpr uint32_t kMaxLeafPrimitives = 4;

BvhBuild build_bvh(const std::vector<Aabb>& primitive_bounds);

}  // namespace cudapt
