// The converter nodes' arithmetic (Math, Vector Math, Map Range, Clamp), with Blender's guards: a
// division by zero, the root of a negative number or the power of a negative base to a fraction give 0,
// never NaN.
#pragma once
#include "program.h"

namespace cudapt {

CUDAPT_HD inline float safe_divide(float a, float b) { return b != 0.0f ? a / b : 0.0f; }
CUDAPT_HD inline float fract(float a) { return a - glm::floor(a); }
CUDAPT_HD inline float wrap_float(float value, float max, float min) {
  float range = max - min;
  return range != 0.0f ? value - range * glm::floor((value - min) / range) : min;
}
CUDAPT_HD inline float safe_pow(float a, float b) {
  if (a < 0.0f && b != glm::trunc(b)) return 0.0f;
  if (b == 0.0f) return 1.0f;
  return a < 0.0f ? (glm::mod(b, 2.0f) == 0.0f ? 1.0f : -1.0f) * glm::pow(-a, b) : glm::pow(a, b);
}
CUDAPT_HD inline float sign_of(float a) { return a > 0.0f ? 1.0f : a < 0.0f ? -1.0f : 0.0f; }
CUDAPT_HD inline float smooth_min(float a, float b, float k) {
  if (k == 0.0f) return glm::min(a, b);
  float h = glm::max(k - glm::abs(a - b), 0.0f) / k;
  return glm::min(a, b) - h * h * h * k * (1.0f / 6.0f);
}
CUDAPT_HD inline float snap(float a, float b) { return glm::floor(safe_divide(a, b)) * b; }
CUDAPT_HD inline float safe_fmod(float a, float b) { return b != 0.0f ? fmodf(a, b) : 0.0f; }

CUDAPT_HD inline float math_node(MathMode mode, float a, float b, float c) {
  switch (mode) {
    case MathMode::kAdd: return a + b;
    case MathMode::kSubtract: return a - b;
    case MathMode::kMultiply: return a * b;
    case MathMode::kDivide: return safe_divide(a, b);
    case MathMode::kMultiplyAdd: return a * b + c;
    case MathMode::kPower: return safe_pow(a, b);
    case MathMode::kLogarithm: return a <= 0.0f || b <= 0.0f ? 0.0f : safe_divide(glm::log(a), glm::log(b));
    case MathMode::kSqrt: return a > 0.0f ? glm::sqrt(a) : 0.0f;
    case MathMode::kInverseSqrt: return a > 0.0f ? 1.0f / glm::sqrt(a) : 0.0f;
    case MathMode::kAbsolute: return glm::abs(a);
    case MathMode::kExponent: return glm::exp(a);
    case MathMode::kMinimum: return glm::min(a, b);
    case MathMode::kMaximum: return glm::max(a, b);
    case MathMode::kLessThan: return a < b ? 1.0f : 0.0f;
    case MathMode::kGreaterThan: return a > b ? 1.0f : 0.0f;
    case MathMode::kSign: return sign_of(a);
    case MathMode::kCompare: return a == b || glm::abs(a - b) <= glm::max(c, 1.1920929e-7f) ? 1.0f : 0.0f;
    case MathMode::kSmoothMin: return smooth_min(a, b, c);
    case MathMode::kSmoothMax: return -smooth_min(-a, -b, c);
    case MathMode::kRound: return glm::floor(a + 0.5f);
    case MathMode::kFloor: return glm::floor(a);
    case MathMode::kCeil: return glm::ceil(a);
    case MathMode::kTrunc: return glm::trunc(a);
    case MathMode::kFract: return fract(a);
    case MathMode::kModulo: return safe_fmod(a, b);
    case MathMode::kFlooredModulo: return b != 0.0f ? a - glm::floor(a / b) * b : 0.0f;
    case MathMode::kWrap: return wrap_float(a, b, c);
    case MathMode::kSnap: return snap(a, b);
    case MathMode::kPingPong: return b != 0.0f ? glm::abs(fract((a - b) / (b * 2.0f)) * b * 2.0f - b) : 0.0f;
    case MathMode::kSine: return glm::sin(a);
    case MathMode::kCosine: return glm::cos(a);
    case MathMode::kTangent: return glm::tan(a);
    case MathMode::kArcSine: return glm::asin(glm::clamp(a, -1.0f, 1.0f));
    case MathMode::kArcCosine: return glm::acos(glm::clamp(a, -1.0f, 1.0f));
    case MathMode::kArcTangent: return glm::atan(a);
    case MathMode::kArcTan2: return a == 0.0f && b == 0.0f ? 0.0f : glm::atan(a, b);
    case MathMode::kSinh: return glm::sinh(a);
    case MathMode::kCosh: return glm::cosh(a);
    case MathMode::kTanh: return glm::tanh(a);
    case MathMode::kRadians: return a * (kPi / 180.0f);
    case MathMode::kDegrees: return a * (180.0f / kPi);
    default: return 0.0f;
  }
}

CUDAPT_HD inline vec3 safe_normalize(vec3 v) {
  float l = glm::length(v);
  return l > 0.0f ? v / l : vec3(0.0f);
}

// Vector Math: the vector result, and the float one for the products and lengths.
CUDAPT_HD inline void vector_math_node(VectorMathMode mode, vec3 a, vec3 b, vec3 c, float scale, vec3& vector,
                                       float& value) {
  vector = vec3(0.0f);
  value = 0.0f;
  auto each = [](vec3 x, vec3 y, float (*f)(float, float)) { return vec3(f(x.x, y.x), f(x.y, y.y), f(x.z, y.z)); };
  switch (mode) {
    case VectorMathMode::kAdd: vector = a + b; break;
    case VectorMathMode::kSubtract: vector = a - b; break;
    case VectorMathMode::kMultiply: vector = a * b; break;
    case VectorMathMode::kDivide: vector = each(a, b, safe_divide); break;
    case VectorMathMode::kMultiplyAdd: vector = a * b + c; break;
    case VectorMathMode::kCross: vector = glm::cross(a, b); break;
    case VectorMathMode::kProject: {
      float bb = glm::dot(b, b);
      vector = bb != 0.0f ? b * (glm::dot(a, b) / bb) : vec3(0.0f);
      break;
    }
    case VectorMathMode::kReflect: {
      vec3 n = safe_normalize(b);
      vector = a - 2.0f * glm::dot(n, a) * n;
      break;
    }
    case VectorMathMode::kRefract: {
      vec3 n = safe_normalize(b);
      float d = glm::dot(n, a), k = 1.0f - scale * scale * (1.0f - d * d);
      vector = k < 0.0f ? vec3(0.0f) : scale * a - (scale * d + glm::sqrt(k)) * n;
      break;
    }
    case VectorMathMode::kFaceforward: vector = glm::dot(c, b) < 0.0f ? a : -a; break;
    case VectorMathMode::kDot: value = glm::dot(a, b); break;
    case VectorMathMode::kDistance: value = glm::length(a - b); break;
    case VectorMathMode::kLength: value = glm::length(a); break;
    case VectorMathMode::kScale: vector = a * scale; break;
    case VectorMathMode::kNormalize: vector = safe_normalize(a); break;
    case VectorMathMode::kAbsolute: vector = glm::abs(a); break;
    case VectorMathMode::kPower: vector = each(a, b, safe_pow); break;
    case VectorMathMode::kSign: vector = vec3(sign_of(a.x), sign_of(a.y), sign_of(a.z)); break;
    case VectorMathMode::kMinimum: vector = glm::min(a, b); break;
    case VectorMathMode::kMaximum: vector = glm::max(a, b); break;
    case VectorMathMode::kFloor: vector = glm::floor(a); break;
    case VectorMathMode::kCeil: vector = glm::ceil(a); break;
    case VectorMathMode::kFraction: vector = a - glm::floor(a); break;
    case VectorMathMode::kModulo: vector = each(a, b, safe_fmod); break;
    case VectorMathMode::kWrap:
      vector = vec3(wrap_float(a.x, b.x, c.x), wrap_float(a.y, b.y, c.y), wrap_float(a.z, b.z, c.z));
      break;
    case VectorMathMode::kSnap: vector = each(a, b, snap); break;
    case VectorMathMode::kRound: vector = glm::floor(a + vec3(0.5f)); break;
    case VectorMathMode::kSine: vector = glm::sin(a); break;
    case VectorMathMode::kCosine: vector = glm::cos(a); break;
    case VectorMathMode::kTangent: vector = glm::tan(a); break;
    default: break;
  }
}

CUDAPT_HD inline float smoothstep_edges(float edge0, float edge1, float x) {
  if (x < edge0) return 0.0f;
  if (x >= edge1) return 1.0f;
  float t = (x - edge0) / (edge1 - edge0);
  return t * t * (3.0f - 2.0f * t);
}

CUDAPT_HD inline float map_range_node(MapRangeMode mode, bool clamp, float value, float from_min, float from_max,
                                      float to_min, float to_max, float steps) {
  if (from_max == from_min) return 0.0f;
  float factor;
  switch (mode) {
    case MapRangeMode::kStepped: {
      factor = safe_divide(value - from_min, from_max - from_min);
      factor = steps > 0.0f ? glm::floor(factor * (steps + 1.0f)) / steps : 0.0f;
      break;
    }
    case MapRangeMode::kSmoothStep:
      factor = from_min > from_max ? 1.0f - smoothstep_edges(from_max, from_min, value)
                                   : smoothstep_edges(from_min, from_max, value);
      break;
    case MapRangeMode::kSmootherStep: {
      bool reversed = from_min > from_max;
      float lo = reversed ? from_max : from_min, hi = reversed ? from_min : from_max;
      float x = glm::clamp(safe_divide(value - lo, hi - lo), 0.0f, 1.0f);
      x = x * x * x * (x * (x * 6.0f - 15.0f) + 10.0f);
      factor = reversed ? 1.0f - x : x;
      break;
    }
    default: factor = safe_divide(value - from_min, from_max - from_min); break;
  }
  float result = to_min + factor * (to_max - to_min);
  if (clamp && (mode == MapRangeMode::kLinear || mode == MapRangeMode::kStepped))
    result = to_min > to_max ? glm::clamp(result, to_max, to_min) : glm::clamp(result, to_min, to_max);
  return result;
}

CUDAPT_HD inline float clamp_node(ClampMode mode, float value, float lo, float hi) {
  if (mode == ClampMode::kRange && lo > hi) return glm::clamp(value, hi, lo);
  return glm::min(glm::max(value, lo), hi);
}

}  // namespace cudapt
