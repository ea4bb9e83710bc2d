#include "bvh_build.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <stdexcept>
#include <system_error>

namespace cudapt {
namespace {

// The SAH bucket (of `buckets`) of a centroid coordinate, safe for any float (huge or non-finite bounds
// included).
int bucket_of(float coordinate, float lo, float scale, int buckets) {
  float f = (coordinate - lo) * scale;
  if (!(f > 0.0f)) return 0;
  if (!(f < float(buckets))) return buckets - 1;
  return int(f);
}

// A primitive's box and index, moved by the partitions so that every pass over a node reads memory in
// order (through an index array into the boxes each pass was a gather).
struct PrimitiveRef {
  Aabb box;
  uint32_t primitive;
};

bool centroid_less(const PrimitiveRef& a, const PrimitiveRef& b, int axis) {
  return a.box.centroid()[axis] < b.box.centroid()[axis];
}

int ceil_log2(uint32_t n) {
  int d = 0;
  while ((1u << d) < n) ++d;
  return d;
}

// The nodes of one subtree, depth-first from its root at index 0; leaves point into the shared refs.
struct Subtree {
  std::vector<BvhNode> nodes;
  BvhStatistics stats;

  // Appends `right` after this subtree's nodes (its interior offsets shifted by where it lands).
  void append(const Subtree& right) {
    uint32_t base = uint32_t(nodes.size());
    for (BvhNode n : right.nodes) {
      if (n.count == 0) n.offset += base;
      nodes.push_back(n);
    }
    stats.leaves += right.stats.leaves;
    stats.max_depth = std::max(stats.max_depth, right.stats.max_depth);
    stats.sah_cost += right.stats.sah_cost;
  }
};

// The top levels build their two children on two threads. The depth is fixed (not the core count) so
// that the statistics' sums, and so the whole result, are the same on every machine.
constexpr uint32_t kParallelDepth = 3;
constexpr uint32_t kParallelMinimum = 16384;  // smaller subtrees build faster than a thread starts

// An SAH bucket: its primitives' box and count.
struct Bucket {
  Aabb box;
  uint32_t count = 0;
};

struct NodeBounds {
  Aabb box, centroids;
};

struct Builder {
  std::vector<PrimitiveRef>& refs;
  float root_area;

  void make_leaf(Subtree& out, const Aabb& box, uint32_t begin, uint32_t end, uint32_t depth) const {
    out.nodes.push_back(BvhNode{box.min, begin, box.max, end - begin});
    out.stats.leaves++;
    out.stats.max_depth = std::max(out.stats.max_depth, depth);
    out.stats.sah_cost += double(box.surface_area()) / root_area * double(end - begin);
  }

  // The box of refs[begin, end) and of their centroids.
  NodeBounds bounds_of(uint32_t begin, uint32_t end) const {
    NodeBounds b;
    for (uint32_t i = begin; i < end; ++i) {
      b.box.grow(refs[i].box);
      b.centroids.grow(refs[i].box.centroid());
    }
    return b;
  }

  // Halves refs[begin, end) by count along `axis`.
  uint32_t median_split(uint32_t begin, uint32_t end, int axis, NodeBounds& left, NodeBounds& right) const {
    uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(refs.begin() + begin, refs.begin() + mid, refs.begin() + end,
                     [axis](const PrimitiveRef& a, const PrimitiveRef& b) { return centroid_less(a, b, axis); });
    left = bounds_of(begin, mid);
    right = bounds_of(mid, end);
    return mid;
  }

  // Chooses a split of refs[begin, end) and partitions it; returns the middle, or begin for "make a leaf",
  // and the two sides' bounds (the boxes from the chosen buckets, the centroids' from the partition: no
  // separate pass over each child).
  uint32_t split(const NodeBounds& node, uint32_t begin, uint32_t end, uint32_t depth, NodeBounds& left,
                 NodeBounds& right) const {
    const Aabb& box = node.box;
    const Aabb& centroid_box = node.centroids;
    uint32_t count = end - begin;
    vec3 extent = centroid_box.max - centroid_box.min;
    int axis = extent.x > extent.y ? (extent.x > extent.z ? 0 : 2) : (extent.y > extent.z ? 1 : 2);
    bool degenerate = !(extent[axis] > 0.0f);
    // Near the depth limit, or when all centroids coincide, halve by count: depth stays bounded.
    if (degenerate || int(depth) + ceil_log2(count) >= kBvhMaxDepth - 1)
      return median_split(begin, end, axis, left, right);
    // Binned SAH over the three axes, binned in one pass over the primitives; a node of fewer primitives
    // than buckets takes one bucket per primitive.
    const int buckets = int(std::min<uint32_t>(kSahBuckets, count));
    Bucket bins[3][kSahBuckets];
    vec3 scale;
    for (int a = 0; a < 3; ++a) scale[a] = extent[a] > 0.0f ? buckets / extent[a] : 0.0f;
    for (uint32_t i = begin; i < end; ++i) {
      const Aabb& b = refs[i].box;
      vec3 c = b.centroid();
      for (int a = 0; a < 3; ++a) {
        Bucket& bin = bins[a][bucket_of(c[a], centroid_box.min[a], scale[a], buckets)];
        bin.box.grow(b);
        bin.count++;
      }
    }
    float best_cost = kInfinity;
    int best_axis = -1, best_bucket = 0;
    for (int a = 0; a < 3; ++a) {
      if (!(extent[a] > 0.0f)) continue;
      // Sweep from the right to get the suffix areas, then from the left.
      float right_area[kSahBuckets];
      uint32_t right_count[kSahBuckets];
      Aabb acc;
      uint32_t n = 0;
      for (int b = buckets - 1; b > 0; --b) {
        acc.grow(bins[a][b].box);
        n += bins[a][b].count;
        right_area[b] = acc.surface_area();
        right_count[b] = n;
      }
      acc = Aabb();
      n = 0;
      for (int b = 0; b < buckets - 1; ++b) {
        acc.grow(bins[a][b].box);
        n += bins[a][b].count;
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
      return median_split(begin, end, axis, left, right);  // no SAH split found (all in one bucket)
    }
    for (int b = 0; b < buckets; ++b) (b <= best_bucket ? left : right).box.grow(bins[best_axis][b].box);
    float lo = centroid_box.min[best_axis], s = scale[best_axis];
    auto goes_left = [&](const PrimitiveRef& r) { return bucket_of(r.box.centroid()[best_axis], lo, s, buckets) <= best_bucket; };
    // Hoare's partition (std::partition's order), growing each side's centroid box on the way.
    uint32_t i = begin, j = end;
    for (;;) {
      while (i < j && goes_left(refs[i])) left.centroids.grow(refs[i++].box.centroid());
      while (i < j && !goes_left(refs[j - 1])) right.centroids.grow(refs[--j].box.centroid());
      if (i == j) return i;
      std::swap(refs[i], refs[j - 1]);
    }
  }

  void build(const NodeBounds& node, uint32_t begin, uint32_t end, uint32_t depth, Subtree& out) const {
    NodeBounds left, right;
    uint32_t mid = end - begin <= 1 ? begin : split(node, begin, end, depth, left, right);
    if (mid == begin || mid == end) return make_leaf(out, node.box, begin, end, depth);
    uint32_t index = uint32_t(out.nodes.size());
    out.nodes.push_back(BvhNode{node.box.min, 0, node.box.max, 0});
    out.stats.sah_cost += double(node.box.surface_area()) / root_area;
    Subtree second;
    std::future<void> task;  // after `second`: on an exception its destructor waits for the thread first
    if (depth < kParallelDepth && end - begin >= kParallelMinimum) {
      try {
        task = std::async(std::launch::async, [&, mid, end, depth] { build(right, mid, end, depth + 1, second); });
      } catch (const std::system_error&) {
        // No thread to be had (a process or memory limit): this thread builds both halves.
      }
    }
    if (task.valid()) {
      build(left, begin, mid, depth + 1, out);
      task.get();  // rethrows what the other thread threw (bad_alloc)
      out.nodes[index].offset = uint32_t(out.nodes.size());
      out.append(second);
    } else {
      build(left, begin, mid, depth + 1, out);
      out.nodes[index].offset = uint32_t(out.nodes.size());
      build(right, mid, end, depth + 1, out);
    }
  }
};

}  // namespace

BvhBuild build_bvh(const std::vector<Aabb>& primitive_bounds) {
  auto start = std::chrono::steady_clock::now();
  // Callers never build over nothing: an empty mesh is refused and an empty top level is not traced.
  if (primitive_bounds.empty()) throw std::logic_error("build_bvh: no primitives");
  std::vector<PrimitiveRef> refs(primitive_bounds.size());
  for (uint32_t i = 0; i < refs.size(); ++i) refs[i] = PrimitiveRef{primitive_bounds[i], i};
  Builder builder{refs, 1.0f};
  NodeBounds root = builder.bounds_of(0, uint32_t(refs.size()));
  if (root.box.surface_area() > 0.0f) builder.root_area = root.box.surface_area();
  Subtree tree;
  tree.nodes.reserve(2 * refs.size() / kMaxLeafPrimitives + 2);
  builder.build(root, 0, uint32_t(refs.size()), 0, tree);
  BvhBuild out;
  out.statistics = tree.stats;
  out.statistics.primitives = uint32_t(refs.size());
  out.statistics.nodes = uint32_t(tree.nodes.size());
  out.nodes = std::move(tree.nodes);
  out.order.resize(refs.size());
  for (size_t i = 0; i < refs.size(); ++i) out.order[i] = refs[i].primitive;
  out.statistics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace cudapt
