// Small math helpers on top of GLM: float bit tricks, floating-point error bounds (pbrt-v4's gamma),
// affine 3x4 transforms and an orthonormal basis. Everything here is host+device.
#pragma once
#include "config.h"

#include <cstring>
#include <limits>

namespace cudapt {

using glm::vec2;
using glm::vec3;
using glm::vec4;
using glm::uvec2;
using glm::uvec4;

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;
constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr float kMachineEpsilon = 5.96046448e-08f;  // 2^-24: half an ulp of 1
constexpr float kOneMinusEpsilon = 0.99999994f;     // the largest float below 1

CUDAPT_HD inline uint32_t float_to_bits(float f) {
#if defined(__CUDA_ARCH__)
  return __float_as_uint(f);
#else
  uint32_t u;
  std::memcpy(&u, &f, sizeof f);
  return u;
#endif
}

CUDAPT_HD inline float bits_to_float(uint32_t u) {
#if defined(__CUDA_ARCH__)
  return __uint_as_float(u);
#else
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
#endif
}

// The next representable float above / below v (v finite or +-inf handled by the callers' ranges).
CUDAPT_HD inline float next_float_up(float v) {
  if (v == kInfinity) return v;
  if (v == -0.0f) v = 0.0f;
  uint32_t u = float_to_bits(v);
  u = v >= 0.0f ? u + 1 : u - 1;
  return bits_to_float(u);
}

CUDAPT_HD inline float next_float_down(float v) {
  if (v == -kInfinity) return v;
  if (v == 0.0f) v = -0.0f;
  uint32_t u = float_to_bits(v);
  u = v > 0.0f ? u - 1 : u + 1;
  return bits_to_float(u);
}

// Bound on the relative error of n chained floating-point operations (Higham; pbrt-v4 section 6.8).
CUDAPT_HD constexpr float gamma_bound(int n) {
  return (n * kMachineEpsilon) / (1.0f - n * kMachineEpsilon);
}

// A float to int alike on both backends. C++ leaves the conversion of NaN and of values beyond int's
// range undefined, and x86 (INT_MIN) and CUDA (saturation, NaN to 0) differ there: a shader node's cell
// number or hash computed that way would split the CPU's image from the GPU's.
CUDAPT_HD inline int to_int(float x) {
  if (!(x == x)) return 0;
  return int(glm::clamp(x, -2147483520.0f, 2147483520.0f));  // the floats nearest int's limits
}

// x clamped to [lo, hi] with NaN to lo. glm::clamp lets NaN through, and a NaN that reaches an index
// (a table cell, a pixel of the world's distribution) reads outside its array.
CUDAPT_HD inline float clamp_or_low(float x, float lo, float hi) { return x > lo ? glm::min(x, hi) : lo; }

// v turned by angle (radians) about the unit axis, counter-clockwise seen from its tip (Rodrigues).
CUDAPT_HD inline vec3 rotate_about(vec3 v, vec3 axis, float angle) {
  float c = glm::cos(angle), s = glm::sin(angle);
  return v * c + glm::cross(axis, v) * s + axis * (glm::dot(axis, v) * (1.0f - c));
}

CUDAPT_HD inline float average(vec3 c) { return (c.x + c.y + c.z) * (1.0f / 3.0f); }

CUDAPT_HD inline float max_component(vec3 v) { return glm::max(v.x, glm::max(v.y, v.z)); }
CUDAPT_HD inline float min_component(vec3 v) { return glm::min(v.x, glm::min(v.y, v.z)); }

CUDAPT_HD inline bool is_finite(vec3 v) {
  return glm::abs(v.x) <= 3.402823466e+38f && glm::abs(v.y) <= 3.402823466e+38f &&
         glm::abs(v.z) <= 3.402823466e+38f;
}

// Row-major affine transform: rows[i] = (m_i0, m_i1, m_i2, t_i). 48 bytes, the form kept on devices.
struct Affine3 {
  vec4 rows[3];

  CUDAPT_HD vec3 point(vec3 p) const { return vec3(point_row(0, p), point_row(1, p), point_row(2, p)); }
  CUDAPT_HD vec3 vector(vec3 v) const { return vec3(vector_row(0, v), vector_row(1, v), vector_row(2, v)); }
  // One coordinate of point(p) or vector(v), for intersection tests that need only some.
  CUDAPT_HD float point_row(int r, vec3 p) const {
    return rows[r].x * p.x + rows[r].y * p.y + rows[r].z * p.z + rows[r].w;
  }
  CUDAPT_HD float vector_row(int r, vec3 v) const { return rows[r].x * v.x + rows[r].y * v.y + rows[r].z * v.z; }
  // Multiplies by the transpose of the linear part: with the inverse transform this maps normals.
  CUDAPT_HD vec3 transpose_vector(vec3 v) const {
    return vec3(rows[0].x * v.x + rows[1].x * v.y + rows[2].x * v.z,
                rows[0].y * v.x + rows[1].y * v.y + rows[2].y * v.z,
                rows[0].z * v.x + rows[1].z * v.y + rows[2].z * v.z);
  }
  // A point transformed together with its absolute error bound (pbrt-v4 Transform on Point3fi).
  CUDAPT_HD vec3 point_error(vec3 p, vec3 p_error) const {
    vec3 out;
    for (int i = 0; i < 3; ++i) {
      vec3 m(glm::abs(rows[i].x), glm::abs(rows[i].y), glm::abs(rows[i].z));
      float mp = m.x * glm::abs(p.x) + m.y * glm::abs(p.y) + m.z * glm::abs(p.z) + glm::abs(rows[i].w);
      float me = m.x * p_error.x + m.y * p_error.y + m.z * p_error.z;
      out[i] = (gamma_bound(3) + 1.0f) * me + gamma_bound(3) * mp;
    }
    return out;
  }
};

// A unit vector in 32 bits: its octahedral projection (Cigolle et al. 2014), 16 bits a coordinate in
// 0..65534, so that kNoDirection is no vector's code. Decoding gives a unit vector within about 1e-4 of it.
constexpr uint32_t kNoDirection = 0xffffffffu;

CUDAPT_HD inline uint32_t encode_direction(vec3 v) {
  vec2 p = vec2(v.x, v.y) / (glm::abs(v.x) + glm::abs(v.y) + glm::abs(v.z));
  if (v.z < 0.0f)
    p = (vec2(1.0f) - glm::abs(vec2(p.y, p.x))) * vec2(p.x >= 0.0f ? 1.0f : -1.0f, p.y >= 0.0f ? 1.0f : -1.0f);
  vec2 q = glm::round((glm::clamp(p, vec2(-1.0f), vec2(1.0f)) * 0.5f + 0.5f) * 65534.0f);
  return uint32_t(q.x) | (uint32_t(q.y) << 16);
}

CUDAPT_HD inline vec3 decode_direction(uint32_t code) {
  vec2 p = vec2(float(code & 0xffffu), float(code >> 16)) * (2.0f / 65534.0f) - 1.0f;
  vec3 v(p.x, p.y, 1.0f - glm::abs(p.x) - glm::abs(p.y));
  float fold = glm::max(-v.z, 0.0f);
  v.x += v.x >= 0.0f ? -fold : fold;
  v.y += v.y >= 0.0f ? -fold : fold;
  return glm::normalize(v);
}

// Orthonormal basis around a unit vector n (Duff et al. 2017, branchless).
struct Frame {
  vec3 s, t, n;

  CUDAPT_HD static Frame from_normal(vec3 n) {
    float sign = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    Frame f;
    f.s = vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    f.t = vec3(b, sign + n.y * n.y * a, -n.y);
    f.n = n;
    return f;
  }
  // The frame whose first axis is `tangent` made perpendicular to n (as Cycles' anisotropic lobes
  // align theirs); a tangent along n, or none, gives from_normal's.
  CUDAPT_HD static Frame from_normal_tangent(vec3 n, vec3 tangent) {
    // Scaled first: the cross product of a huge (finite) tangent overflows to inf, and inf / inf is NaN.
    float scale = max_component(glm::abs(tangent));
    if (!(scale > 0.0f && scale <= 3.4e38f)) return from_normal(n);
    vec3 b = glm::cross(n, tangent / scale);
    float len2 = glm::dot(b, b);
    if (!(len2 > 1e-12f)) return from_normal(n);
    Frame f;
    f.t = b / glm::sqrt(len2);
    f.s = glm::cross(f.t, n);
    f.n = n;
    return f;
  }
  CUDAPT_HD vec3 to_world(vec3 v) const { return v.x * s + v.y * t + v.z * n; }
  CUDAPT_HD vec3 to_local(vec3 v) const { return vec3(glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)); }
};

}  // namespace cudapt
