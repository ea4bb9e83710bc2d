#include "light_tree_build.h"

#include <algorithm>
#include <cmath>

namespace cudapt {

namespace {

struct Cone {
  vec3 axis;
  float theta_o, theta_e;
};

float angle_between(vec3 a, vec3 b) { return std::acos(glm::clamp(glm::dot(a, b), -1.0f, 1.0f)); }

// The smallest cone (of the usual construction) holding both: Conty Estevez & Kulla's union.
Cone cone_union(Cone a, Cone b) {
  if (a.theta_o < b.theta_o) std::swap(a, b);
  float theta_e = std::max(a.theta_e, b.theta_e);
  float theta_d = angle_between(a.axis, b.axis);
  if (std::min(theta_d + b.theta_o, kPi) <= a.theta_o) return {a.axis, a.theta_o, theta_e};
  float theta_o = 0.5f * (a.theta_o + theta_d + b.theta_o);
  vec3 towards = b.axis - glm::dot(a.axis, b.axis) * a.axis;  // in the plane of both axes, normal to a's
  float length = glm::length(towards);
  if (theta_o >= kPi || !(length > 1e-6f)) return {a.axis, kPi, theta_e};
  float turn = theta_o - a.theta_o;
  vec3 axis = std::cos(turn) * a.axis + std::sin(turn) * (towards / length);
  return {glm::normalize(axis), theta_o, theta_e};
}

class Builder {
 public:
  Builder(const std::vector<LightTreeItem>& items, LightTree& tree) : items_(items), tree_(tree) {}

  // Fills node `index` over lights order[begin, end); `path` and `depth`: how the root reaches it.
  void build(uint32_t index, std::vector<uint32_t>& order, size_t begin, size_t end, uint32_t path, uint32_t depth) {
    if (end - begin == 1) {
      LightTreeNode& node = tree_.nodes[index];
      node = LightTreeNode{};
      const LightTreeItem& item = items_[order[begin]];
      node.bounds_min = item.bounds_min;
      node.bounds_max = item.bounds_max;
      node.axis = item.axis;
      node.theta_o = item.theta_o;
      node.theta_e = item.theta_e;
      node.power = item.power;
      node.distant = item.distant ? 1u : 0u;
      node.light = order[begin];
      tree_.paths[order[begin]] = path;
      return;
    }
    size_t middle = begin + (end - begin) / 2;
    int axis = widest_centroid_axis(order, begin, end);
    std::nth_element(order.begin() + begin, order.begin() + middle, order.begin() + end, [&](uint32_t a, uint32_t b) {
      return centroid(a)[axis] < centroid(b)[axis];
    });
    split(index, order, begin, middle, end, path, depth);
  }

  // Node `index` with children over [begin, middle) and [middle, end).
  void split(uint32_t index, std::vector<uint32_t>& order, size_t begin, size_t middle, size_t end, uint32_t path,
             uint32_t depth) {
    uint32_t child = uint32_t(tree_.nodes.size());
    tree_.nodes.resize(tree_.nodes.size() + 2);
    build(child, order, begin, middle, path, depth + 1);
    build(child + 1, order, middle, end, path | (1u << depth), depth + 1);
    const LightTreeNode& a = tree_.nodes[child];
    const LightTreeNode& b = tree_.nodes[child + 1];
    LightTreeNode& node = tree_.nodes[index];
    node = LightTreeNode{};
    node.light = kLightTreeInterior;
    node.bounds_min = glm::min(a.bounds_min, b.bounds_min);
    node.bounds_max = glm::max(a.bounds_max, b.bounds_max);
    Cone c = cone_union({a.axis, a.theta_o, a.theta_e}, {b.axis, b.theta_o, b.theta_e});
    node.axis = c.axis;
    node.theta_o = c.theta_o;
    node.theta_e = c.theta_e;
    node.power = a.power + b.power;
    node.distant = a.distant & b.distant;
    node.child = child;
  }

 private:
  vec3 centroid(uint32_t i) const { return 0.5f * (items_[i].bounds_min + items_[i].bounds_max); }

  int widest_centroid_axis(const std::vector<uint32_t>& order, size_t begin, size_t end) const {
    vec3 lo(kInfinity), hi(-kInfinity);
    for (size_t i = begin; i < end; ++i) {
      lo = glm::min(lo, centroid(order[i]));
      hi = glm::max(hi, centroid(order[i]));
    }
    vec3 extent = hi - lo;
    return extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  }

  const std::vector<LightTreeItem>& items_;
  LightTree& tree_;
};

}  // namespace

LightTree build_light_tree(const std::vector<LightTreeItem>& items) {
  LightTree tree;
  if (items.empty()) return tree;
  tree.paths.assign(items.size(), 0u);
  // Local lights first, then distant ones: the root splits the two kinds when both are there.
  std::vector<uint32_t> order(items.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  auto local_end = std::stable_partition(order.begin(), order.end(), [&](uint32_t i) { return !items[i].distant; });
  size_t locals = size_t(local_end - order.begin());
  tree.nodes.reserve(2 * items.size());
  tree.nodes.resize(1);
  Builder builder(items, tree);
  if (locals == 0 || locals == items.size())
    builder.build(0, order, 0, order.size(), 0u, 0u);
  else
    builder.split(0, order, 0, locals, order.size(), 0u, 0u);
  return tree;
}

}  // namespace cudapt
