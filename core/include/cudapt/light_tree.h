// The light tree (Conty Estevez & Kulla 2018, "Importance Sampling of Many Lights with Adaptive Tree
// Splitting"; Cycles' since 3.5): a binary tree over the lights whose nodes bound their lights' positions,
// the directions they face and their power. A light is chosen by walking down from the root, taking each
// child with probability proportional to an estimate of what its lights give the receiver point (power
// over squared distance, less where they face away or lie low over the receiver's horizon), so near lamps
// are sampled more than far ones and lamps behind a reflecting surface not at all. The
// pdf of a given light retraces its path (a bit per level) with the same estimates. Distant lights (suns,
// the world) sit under their own subtree, weighted by the irradiance they bring wherever the receiver is.
#pragma once
#include "math.h"

namespace cudapt {

// 64 bytes.
struct LightTreeNode {
  vec3 bounds_min;
  float power;    // what the lights below emit, W; distant lights: their irradiance, W/m^2
  vec3 bounds_max;
  float theta_o;  // the lights' facing directions lie within theta_o of axis
  vec3 axis;
  float theta_e;  // each emits up to theta_e beyond its facing direction (pi/2: a one-sided area)
  uint32_t child;  // interior: the first child (the second follows it)
  uint32_t light;  // leaf: the light's index; interior: kLightTreeInterior
  uint32_t distant;  // 1: suns and the world below, weighted by `power` alone
  uint32_t unused;
};

constexpr uint32_t kLightTreeInterior = 0xffffffffu;

// Where a light is chosen for: the receiving point and, for a surface that only reflects, its shading
// normal on the side light arrives from (zero: light from every direction counts, as at a surface that
// transmits).
struct LightReceiver {
  vec3 p;
  vec3 n;
};

// An estimate of what node n's lights give the receiver (zero only where they cannot light it).
CUDAPT_HD inline float light_tree_importance(const LightTreeNode& n, const LightReceiver& r) {
  if (n.distant) return n.power;
  vec3 p = r.p;
  vec3 centre = 0.5f * (n.bounds_min + n.bounds_max);
  vec3 half = 0.5f * (n.bounds_max - n.bounds_min);
  float r2 = glm::dot(half, half);
  vec3 to_p = p - centre;
  float d2 = glm::dot(to_p, to_p);
  // The irradiance an isotropic emitter of that power gives at distance d: power / (4 pi d^2). Inside the
  // bounding sphere every direction is possible: take the distance to be the radius.
  constexpr float kInv4Pi = 0.25f * kInvPi;
  if (d2 <= r2) return n.power * kInv4Pi / glm::max(r2, 1e-12f);
  float d = glm::sqrt(d2);
  // The angle from the cone of facing directions to p, less what the bounding sphere subtends.
  float theta = glm::acos(glm::clamp(glm::dot(n.axis, to_p) / d, -1.0f, 1.0f));
  float theta_u = glm::asin(glm::min(glm::sqrt(r2 / d2), 1.0f));
  float outside = glm::max(theta - n.theta_o - theta_u, 0.0f);
  if (outside >= n.theta_e) return 0.0f;
  float importance = n.power * kInv4Pi * glm::cos(outside) / d2;
  if (r.n == vec3(0.0f)) return importance;
  // The receiver's cosine towards the closest direction into the bounding sphere: nothing where all of
  // it lies below the horizon (Cycles' importance weighs it so too).
  float theta_i = glm::acos(glm::clamp(-glm::dot(r.n, to_p) / d, -1.0f, 1.0f));
  float below = glm::max(theta_i - theta_u, 0.0f);
  return below >= 0.5f * kPi ? 0.0f : importance * glm::cos(below);
}

// The probability of the first child of interior node n for receiver r (0 and 1 included); false where
// neither child can light it.
CUDAPT_HD inline bool light_tree_split(const LightTreeNode* tree, const LightTreeNode& n, const LightReceiver& r,
                                       float& first) {
  float a = light_tree_importance(tree[n.child], r);
  float b = light_tree_importance(tree[n.child + 1], r);
  if (!(a + b > 0.0f)) return false;
  first = a / (a + b);
  return true;
}

// Walks down from the root for receiver r, u choosing each child (and rescaled to be reused below).
// Returns the light and its probability, or kLightTreeInterior where no light can reach it.
CUDAPT_HD inline uint32_t light_tree_choose(const LightTreeNode* tree, const LightReceiver& r, float u, float& pdf) {
  pdf = 1.0f;
  const LightTreeNode* n = tree;
  while (n->light == kLightTreeInterior) {
    float first;
    if (!light_tree_split(tree, *n, r, first)) return kLightTreeInterior;
    if (u < first) {
      u /= first;
      pdf *= first;
      n = &tree[n->child];
    } else {
      u = (u - first) / (1.0f - first);
      pdf *= 1.0f - first;
      n = &tree[n->child + 1];
    }
    u = glm::min(u, kOneMinusEpsilon);
  }
  return n->light;
}

// The probability that light_tree_choose picks the light whose path from the root is `path` (bit k: the
// second child at depth k).
CUDAPT_HD inline float light_tree_pdf(const LightTreeNode* tree, const LightReceiver& r, uint32_t path) {
  float pdf = 1.0f;
  const LightTreeNode* n = tree;
  while (n->light == kLightTreeInterior) {
    float first;
    if (!light_tree_split(tree, *n, r, first)) return 0.0f;
    bool second = path & 1u;
    path >>= 1;
    pdf *= second ? 1.0f - first : first;
    n = &tree[n->child + (second ? 1u : 0u)];
  }
  return pdf;
}

}  // namespace cudapt
