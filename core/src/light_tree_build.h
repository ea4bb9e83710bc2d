// Builds the light tree (cudapt/light_tree.h) over the scene's lights.
#pragma once
#include <vector>

#include <cudapt/light_tree.h>

namespace cudapt {

// One light as the tree sees it: where it is, which way it faces, what it emits.
struct LightTreeItem {
  vec3 bounds_min, bounds_max;
  vec3 axis;
  float theta_o, theta_e;
  float power;   // W; distant: irradiance, W/m^2
  bool distant;  // a sun or the world: importance `power` wherever the receiver is
};

struct LightTree {
  std::vector<LightTreeNode> nodes;  // the root first; empty without lights
  std::vector<uint32_t> paths;       // per light: its path from the root, a bit per level (light_tree_pdf)
};

// items[i] is light i. Local lights are split at the median along their centroids' widest axis, so
// the depth stays below 32 (the bits of a path) for any count; distant lights go under a subtree of
// their own beside them.
LightTree build_light_tree(const std::vector<LightTreeItem>& items);

}  // namespace cudapt
