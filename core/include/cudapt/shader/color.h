// Colour arithmetic of the colour nodes: HSV and HSL conversions (Blender's, hue in [0, 1)) and the
// Mix node's blend modes, as Blender defines them (each channel alone unless the mode works in HSV).
#pragma once
#include "program.h"

namespace cudapt {

CUDAPT_HD inline vec3 rgb_to_hsv(vec3 rgb) {
  float c_max = glm::max(rgb.x, glm::max(rgb.y, rgb.z));
  float c_min = glm::min(rgb.x, glm::min(rgb.y, rgb.z));
  float delta = c_max - c_min;
  float h = 0.0f, s = c_max != 0.0f ? delta / c_max : 0.0f;
  if (s != 0.0f) {
    vec3 c = (vec3(c_max) - rgb) / delta;
    if (rgb.x == c_max) h = c.z - c.y;
    else if (rgb.y == c_max) h = 2.0f + c.x - c.z;
    else h = 4.0f + c.y - c.x;
    h /= 6.0f;
    if (h < 0.0f) h += 1.0f;
  }
  return vec3(h, s, c_max);
}

CUDAPT_HD inline vec3 hsv_to_rgb(vec3 hsv) {
  float h = hsv.x, s = hsv.y, v = hsv.z;
  if (s == 0.0f) return vec3(v);
  if (h == 1.0f) h = 0.0f;
  h *= 6.0f;
  float i = glm::floor(h), f = h - i;
  float p = v * (1.0f - s), q = v * (1.0f - s * f), t = v * (1.0f - s * (1.0f - f));
  switch (to_int(i)) {
    case 0: return vec3(v, t, p);
    case 1: return vec3(q, v, p);
    case 2: return vec3(p, v, t);
    case 3: return vec3(p, q, v);
    case 4: return vec3(t, p, v);
    default: return vec3(v, p, q);
  }
}

CUDAPT_HD inline vec3 rgb_to_hsl(vec3 rgb) {
  float c_max = glm::max(rgb.x, glm::max(rgb.y, rgb.z));
  float c_min = glm::min(rgb.x, glm::min(rgb.y, rgb.z));
  float l = glm::min(1.0f, (c_max + c_min) * 0.5f);
  if (c_max == c_min) return vec3(0.0f, 0.0f, l);
  float d = c_max - c_min;
  float s = l > 0.5f ? d / (2.0f - c_max - c_min) : d / (c_max + c_min);
  float h;
  if (c_max == rgb.x) h = (rgb.y - rgb.z) / d + (rgb.y < rgb.z ? 6.0f : 0.0f);
  else if (c_max == rgb.y) h = (rgb.z - rgb.x) / d + 2.0f;
  else h = (rgb.x - rgb.y) / d + 4.0f;
  return vec3(h / 6.0f, s, l);
}

CUDAPT_HD inline vec3 hsl_to_rgb(vec3 hsl) {
  float h = hsl.x, s = hsl.y, l = hsl.z;
  vec3 k = glm::abs(vec3(h * 6.0f) - vec3(3.0f, 2.0f, 4.0f)) * vec3(1.0f, -1.0f, -1.0f) + vec3(-1.0f, 2.0f, 2.0f);
  vec3 rgb = glm::clamp(k, vec3(0.0f), vec3(1.0f));
  float c = (1.0f - glm::abs(2.0f * l - 1.0f)) * s;
  return (rgb - vec3(0.5f)) * c + vec3(l);
}

CUDAPT_HD inline float color_luminance(vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

namespace blend {
// Per-channel pieces of the modes that need branches.
CUDAPT_HD inline float overlay(float t, float a, float b) {
  float tm = 1.0f - t;
  return a < 0.5f ? a * (tm + 2.0f * t * b) : 1.0f - (tm + 2.0f * t * (1.0f - b)) * (1.0f - a);
}
CUDAPT_HD inline float divide(float t, float a, float b) { return b != 0.0f ? (1.0f - t) * a + t * a / b : a; }
CUDAPT_HD inline float dodge(float t, float a, float b) {
  if (a == 0.0f) return a;
  float d = 1.0f - t * b;
  return d <= 0.0f ? 1.0f : glm::min(a / d, 1.0f);
}
CUDAPT_HD inline float burn(float t, float a, float b) {
  float d = 1.0f - t + t * b;
  return d <= 0.0f ? 0.0f : glm::clamp(1.0f - (1.0f - a) / d, 0.0f, 1.0f);
}
}  // namespace blend

// The Mix node's colour blend of b over a by factor t.
CUDAPT_HD inline vec3 blend_colors(BlendMode mode, float t, vec3 a, vec3 b) {
  float tm = 1.0f - t;
  vec3 one(1.0f);
  switch (mode) {
    case BlendMode::kMix: return t == 1.0f ? b : tm * a + t * b;  // exact at the ends, as Blender's
    case BlendMode::kAdd: return a + t * b;
    case BlendMode::kMultiply: return a * (vec3(tm) + t * b);
    case BlendMode::kScreen: return one - (vec3(tm) + t * (one - b)) * (one - a);
    case BlendMode::kOverlay: return vec3(blend::overlay(t, a.x, b.x), blend::overlay(t, a.y, b.y), blend::overlay(t, a.z, b.z));
    case BlendMode::kSubtract: return a - t * b;
    case BlendMode::kDivide: return vec3(blend::divide(t, a.x, b.x), blend::divide(t, a.y, b.y), blend::divide(t, a.z, b.z));
    case BlendMode::kDifference: return glm::mix(a, glm::abs(a - b), t);
    case BlendMode::kExclusion: return glm::max(glm::mix(a, a + b - 2.0f * a * b, t), vec3(0.0f));
    case BlendMode::kDarken: return glm::mix(a, glm::min(a, b), t);
    case BlendMode::kLighten: return glm::mix(a, glm::max(a, b), t);
    case BlendMode::kDodge: return vec3(blend::dodge(t, a.x, b.x), blend::dodge(t, a.y, b.y), blend::dodge(t, a.z, b.z));
    case BlendMode::kBurn: return vec3(blend::burn(t, a.x, b.x), blend::burn(t, a.y, b.y), blend::burn(t, a.z, b.z));
    case BlendMode::kHue: {
      vec3 hsv_b = rgb_to_hsv(b);
      if (hsv_b.y == 0.0f) return a;
      vec3 hsv = rgb_to_hsv(a);
      hsv.x = hsv_b.x;
      return glm::mix(a, hsv_to_rgb(hsv), t);
    }
    case BlendMode::kSaturation: {
      vec3 hsv = rgb_to_hsv(a);
      if (hsv.y == 0.0f) return a;
      hsv.y = tm * hsv.y + t * rgb_to_hsv(b).y;
      return hsv_to_rgb(hsv);
    }
    case BlendMode::kValue: {
      vec3 hsv = rgb_to_hsv(a);
      hsv.z = tm * hsv.z + t * rgb_to_hsv(b).z;
      return hsv_to_rgb(hsv);
    }
    case BlendMode::kColor: {
      vec3 hsv_b = rgb_to_hsv(b);
      if (hsv_b.y == 0.0f) return a;
      vec3 hsv = rgb_to_hsv(a);
      hsv.x = hsv_b.x;
      hsv.y = hsv_b.y;
      return glm::mix(a, hsv_to_rgb(hsv), t);
    }
    case BlendMode::kSoftLight: {
      vec3 screen = one - (one - b) * (one - a);
      return tm * a + t * ((one - a) * b * a + a * screen);
    }
    case BlendMode::kLinearLight: return a + t * (2.0f * b - one);
    default: return a;
  }
}

}  // namespace cudapt
