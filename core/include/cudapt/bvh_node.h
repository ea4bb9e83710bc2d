// The linear BVH node: a depth-first array where an interior node's first child follows it and its
// second child sits at `offset`; a leaf holds `count` primitives starting at `offset`. 32 bytes, aligned
// so that a device reads a node with two 16-byte loads.
#pragma once
#include "math.h"

namespace cudapt {

struct alignas(16) BvhNode {
  vec3 bounds_min;
  uint32_t offset;
  vec3 bounds_max;
  uint32_t count;  // 0 for interior nodes
};

// Traversal keeps one stack entry per level: the builder never exceeds this depth.
constexpr int kBvhStackSize = 64;
constexpr int kBvhMaxDepth = kBvhStackSize - 1;

}  // namespace cudapt
