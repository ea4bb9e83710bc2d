#include "bvh_build.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace cudapt {
namespace {

// The SAH bucket of a centroid coordinate, safe for any float (huge or non-finite bounds included).
int bucket_of(float coordinate, float lo, float scale) {
  float f = (coordinate - lo) * scale;
  if (!(f > 0.0f)) return 0;
  if (!(f < float(kSahBuckets))) return kSahBuckets - 1;
  return int(f);
}

struct Builder {
  const std::vector<Aabb>& bounds;
  std::vector<vec3> centroids;
  std::vector<uint32_t> refs;
  std::vector<BvhNode> nodes;
  BvhStatistics stats;
  float root_area = 1.0f;

  explicit Builder(const std::vector<Aabb>& b) : bounds(b) {
    centroids.reserve(b.size());
    for (const Aabb& a : b) centroids.push_back(a.centroid());
    refs.resize(b.size());
    for (uint32_t i = 0; i < refs.size(); ++i) refs[i] = i;
    nodes.reserve(2 * b.size() / kMaxLeafPrimitives + 2);
  }

  static int ceil_log2(uint32_t n) {
    int d = 0;
    while ((1u << d) < n) ++d;
    return d;
  }

  uint32_t make_leaf(const Aabb& box, uint32_t begin, uint32_t end, uint32_t depth) {
    uint32_t index = uint32_t(nodes.size());
    nodes.push_back(BvhNode{box.min, begin, box.max, end - begin});
    stats.leaves++;
    stats.max_depth = std::max(stats.max_depth, depth);
    stats.sah_cost += double(box.surface_area()) / root_area * double(end - begin);
    return index;
  }

  // Chooses a split of refs[begin, end) and partitions it; returns the middle, or begin for "make a leaf".
  uint32_t split(const Aabb& box, const Aabb& centroid_box, uint32_t begin, uint32_t end, uint32_t depth) {
    uint32_t count = end - begin;
    vec3 extent = centroid_box.max - centroid_box.min;
    int axis = extent.x > extent.y ? (extent.x > extent.z ? 0 : 2) : (extent.y > extent.z ? 1 : 2);
    bool degenerate = !(extent[axis] > 0.0f);
    // Near the depth limit, or when all centroids coincide, halve by count: depth stays bounded.
    if (degenerate || int(depth) + ceil_log2(count) >= kBvhMaxDepth - 1) {
      uint32_t mid = begin + count / 2;
      std::nth_element(refs.begin() + begin, refs.begin() + mid, refs.begin() + end,
                       [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
      return mid;
    }
    // Binned SAH over the three axes.
    float best_cost = kInfinity;
    int best_axis = -1, best_bucket = 0;
    for (int a = 0; a < 3; ++a) {
      if (!(extent[a] > 0.0f)) continue;
      Aabb bucket_box[kSahBuckets];
      uint32_t bucket_count[kSahBuckets] = {};
      float scale = kSahBuckets / extent[a];
      for (uint32_t i = begin; i < end; ++i) {
        int b = bucket_of(centroids[refs[i]][a], centroid_box.min[a], scale);
        bucket_count[b]++;
        bucket_box[b].grow(bounds[refs[i]]);
      }
      // Sweep from the right to get the suffix areas, then from the left.
      float right_area[kSahBuckets];
      uint32_t right_count[kSahBuckets];
      Aabb acc;
      uint32_t n = 0;
      for (int b = kSahBuckets - 1; b > 0; --b) {
        acc.grow(bucket_box[b]);
        n += bucket_count[b];
        right_area[b] = acc.surface_area();
        right_count[b] = n;
      }
      acc = Aabb();
      n = 0;
      for (int b = 0; b < kSahBuckets - 1; ++b) {
        acc.grow(bucket_box[b]);
        n += bucket_count[b];
        if (n == 0 || right_count[b + 1] == 0) continue;
        float cost = acc.surface_area() * n + right_area[b + 1] * right_count[b + 1];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = a;
          best_bucket = b;
        }
      }
    }
    float leaf_cost = float(count);
    float split_cost = 1.0f + best_cost / box.surface_area();
    if (best_axis < 0 || (count <= kMaxLeafPrimitives && leaf_cost <= split_cost)) {
      if (count <= kMaxLeafPrimitives) return begin;
      best_axis = axis;  // no SAH split found (all in one bucket): fall back to the median
      uint32_t mid = begin + count / 2;
      std::nth_element(refs.begin() + begin, refs.begin() + mid, refs.begin() + end,
                       [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
      return mid;
    }
    axis = best_axis;
    float scale = kSahBuckets / extent[axis];
    float lo = centroid_box.min[axis];
    auto mid_it = std::partition(refs.begin() + begin, refs.begin() + end, [&](uint32_t r) {
      return bucket_of(centroids[r][axis], lo, scale) <= best_bucket;
    });
    return uint32_t(mid_it - refs.begin());
  }

  uint32_t build(uint32_t begin, uint32_t end, uint32_t depth) {
    Aabb box, centroid_box;
    for (uint32_t i = begin; i < end; ++i) {
      box.grow(bounds[refs[i]]);
      centroid_box.grow(centroids[refs[i]]);
    }
    if (end - begin <= 1) return make_leaf(box, begin, end, depth);
    uint32_t mid = split(box, centroid_box, begin, end, depth);
    if (mid == begin || mid == end) return make_leaf(box, begin, end, depth);
    uint32_t index = uint32_t(nodes.size());
    nodes.push_back(BvhNode{box.min, 0, box.max, 0});
    stats.sah_cost += double(box.surface_area()) / root_area;
    build(begin, mid, depth + 1);
    nodes[index].offset = uint32_t(nodes.size());
    build(mid, end, depth + 1);
    return index;
  }
};

}  // namespace

BvhBuild build_bvh(const std::vector<Aabb>& primitive_bounds) {
  auto start = std::chrono::steady_clock::now();
  Builder b(primitive_bounds);
  Aabb root;
  for (const Aabb& a : primitive_bounds) root.grow(a);
  b.root_area = root.surface_area() > 0.0f ? root.surface_area() : 1.0f;
  // Callers never build over nothing: an empty mesh is refused and an empty top level is not traced.
  if (primitive_bounds.empty()) throw std::logic_error("build_bvh: no primitives");
  b.build(0, uint32_t(primitive_bounds.size()), 0);
  BvhBuild out;
  out.statistics = b.stats;
  out.statistics.primitives = uint32_t(primitive_bounds.size());
  out.statistics.nodes = uint32_t(b.nodes.size());
  out.nodes = std::move(b.nodes);
  out.order = std::move(b.refs);
  out.statistics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace cudapt
