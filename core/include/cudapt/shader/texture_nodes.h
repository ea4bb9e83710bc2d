// The texture nodes: Checker, Gradient and Image, and the baked lookup tables of Color Ramp and RGB
// Curves (the add-on evaluates Blender's own curve and ramp code into a table of evenly spaced
// entries, so every interpolation mode Blender has is reproduced).
#pragma once
#include "../environment.h"
#include "program.h"

namespace cudapt {

// 1 on the squares of the first colour.
CUDAPT_HD inline float checker_node(vec3 p) {
  p = (p + vec3(1e-6f)) * 0.999999f;  // unit coordinates fall inside a square, not on its edge
  int x = glm::abs(to_int(glm::floor(glm::clamp(p.x, -2.0e9f, 2.0e9f))));
  int y = glm::abs(to_int(glm::floor(glm::clamp(p.y, -2.0e9f, 2.0e9f))));
  int z = glm::abs(to_int(glm::floor(glm::clamp(p.z, -2.0e9f, 2.0e9f))));
  return ((x % 2 == y % 2) == bool(z % 2)) ? 1.0f : 0.0f;
}

CUDAPT_HD inline float gradient_node(GradientMode mode, vec3 p) {
  float f = 0.0f;
  switch (mode) {
    case GradientMode::kLinear: f = p.x; break;
    case GradientMode::kQuadratic: {
      float r = glm::max(p.x, 0.0f);
      f = r * r;
      break;
    }
    case GradientMode::kEasing: {
      float r = glm::clamp(p.x, 0.0f, 1.0f), t = r * r;
      f = 3.0f * t - 2.0f * t * r;
      break;
    }
    case GradientMode::kDiagonal: f = (p.x + p.y) * 0.5f; break;
    case GradientMode::kRadial: f = glm::atan(p.y, p.x) / (2.0f * kPi) + 0.5f; break;
    default: {
      float r = glm::max(0.999999f - glm::length(p), 0.0f);  // exactly 0 on a unit vector
      f = mode == GradientMode::kQuadraticSphere ? r * r : r;
      break;
    }
  }
  return glm::clamp(f, 0.0f, 1.0f);
}

// The texel nearest to uv (Blender's Closest interpolation). Rows are counted from the bottom, as
// Blender counts them, before the flip to the stored order: v = 0 is the bottom row's lower edge.
CUDAPT_HD inline vec4 sample_texture_closest(const TextureView& t, vec2 uv) {
  float fx = glm::clamp(glm::floor(uv.x * float(t.width)), -4.0e8f, 4.0e8f);
  float fy = glm::clamp(glm::floor(uv.y * float(t.height)), -4.0e8f, 4.0e8f);
  int row = wrap_texel(to_int(fy), int(t.height), t.wrap_y);
  return texel(t, wrap_texel(to_int(fx), int(t.width), t.wrap_x), row < 0 ? -1 : int(t.height) - 1 - row);
}

// The Image Texture's Sphere and Tube projections of a point of the unit box [0, 1]^3 (Blender's texture
// space): centred to [-1, 1]^3, then longitude and latitude about z, or the angle about z and the height.
CUDAPT_HD inline vec3 image_projection(ImageProjection mode, vec3 p) {
  vec3 c = 2.0f * p - vec3(1.0f);
  if (mode == ImageProjection::kSphere) {
    float r = glm::length(c);
    if (!(r > 0.0f)) return vec3(0.0f);
    float u = (c.x == 0.0f && c.y == 0.0f) ? 0.0f : 0.5f - glm::atan(c.x, c.y) * (0.5f * kInvPi);
    return vec3(u, 1.0f - glm::acos(glm::clamp(c.z / r, -1.0f, 1.0f)) * kInvPi, 0.0f);
  }
  float r = glm::sqrt(c.x * c.x + c.y * c.y);
  if (!(r > 0.0f)) return vec3(0.0f);
  return vec3(0.5f * (1.0f - glm::atan(c.x / r, c.y / r) * kInvPi), 0.5f * (c.z + 1.0f), 0.0f);
}

// The Image Texture's Box projection: the weights of the three axis-aligned projections for an
// object-space normal n. Each face's image covers the corner of the triangle of |n| (normalised to sum 1)
// nearest its axis; blend widens the bands where two, and the middle where three, fade into each other.
CUDAPT_HD inline vec3 box_projection_weights(vec3 n, float blend) {
  n = glm::abs(n);
  float sum = n.x + n.y + n.z;
  if (!(sum > 0.0f)) return vec3(1.0f, 0.0f, 0.0f);
  n /= sum;
  float limit = 0.5f * (1.0f + blend);
  if (n.x > limit * (n.x + n.y) && n.x > limit * (n.x + n.z)) return vec3(1.0f, 0.0f, 0.0f);
  if (n.y > limit * (n.x + n.y) && n.y > limit * (n.y + n.z)) return vec3(0.0f, 1.0f, 0.0f);
  if (n.z > limit * (n.x + n.z) && n.z > limit * (n.y + n.z)) return vec3(0.0f, 0.0f, 1.0f);
  if (!(blend > 0.0f)) return vec3(1.0f, 0.0f, 0.0f);  // no corner holds it and nothing blends: one face
  auto fade = [&](float a, float b) { return glm::clamp((a / (a + b) - 0.5f * (1.0f - blend)) / blend, 0.0f, 1.0f); };
  if (n.z < (1.0f - limit) * (n.x + n.y)) {
    float x = fade(n.x, n.y);
    return vec3(x, 1.0f - x, 0.0f);
  }
  if (n.x < (1.0f - limit) * (n.y + n.z)) {
    float y = fade(n.y, n.z);
    return vec3(0.0f, y, 1.0f - y);
  }
  if (n.y < (1.0f - limit) * (n.x + n.z)) {
    float x = fade(n.x, n.z);
    return vec3(x, 0.0f, 1.0f - x);
  }
  return ((2.0f - limit) * n + vec3(limit - 1.0f)) / (2.0f * limit - 1.0f);  // all three
}

// The Environment Texture's map coordinates of a direction: equirectangular (environment.h's, as the
// world map uses) or a mirror ball seen from -y.
CUDAPT_HD inline vec2 environment_node_uv(ProjectionMode mode, vec3 d) {
  float length = glm::length(d);
  d = length > 0.0f ? d / length : vec3(0.0f, 0.0f, 1.0f);
  if (mode == ProjectionMode::kEquirectangular) return environment_uv(d);
  d.y -= 1.0f;
  float scale = 2.0f * glm::sqrt(glm::max(-0.5f * d.y, 0.0f));
  if (scale > 0.0f) d /= scale;
  return vec2(0.5f * (d.x + 1.0f), 0.5f * (d.z + 1.0f));
}

// A baked table of n entries over [0, 1]: linear between entries or constant steps; beyond [0, 1] it
// extends the end slopes (extrapolate) or holds the end values.
CUDAPT_HD inline vec4 table_lookup(const vec4* table, uint32_t n, float f, bool interpolate, bool extrapolate) {
  if (extrapolate && n > 1 && (f < 0.0f || f > 1.0f)) {
    vec4 end = f < 0.0f ? table[0] : table[n - 1];
    vec4 slope = f < 0.0f ? table[0] - table[1] : table[n - 1] - table[n - 2];
    float beyond = f < 0.0f ? -f : f - 1.0f;
    return end + slope * beyond * float(n - 1);
  }
  f = glm::clamp(f, 0.0f, 1.0f) * float(n - 1);
  if (!(f == f)) f = 0.0f;  // NaN
  uint32_t i = glm::min(uint32_t(f), n - 1);
  float t = f - float(i);
  vec4 result = table[i];
  if (interpolate && t > 0.0f && i + 1 < n) result = (1.0f - t) * result + t * table[i + 1];
  return result;
}

}  // namespace cudapt
