// Blender's noise: Bob Jenkins' lookup3 hash over the bits of integer lattice points and of floats,
// Perlin gradient noise in 1 to 4 dimensions with Blender's gradient sets and scales, its five fractal
// sums, and the Noise and White Noise textures built on them. The same hash and lattice give the same
// pattern as Cycles, so a Noise Texture lands where Cycles draws it.
#pragma once

#include "program.h"

namespace cudapt {

#define CUDAPT_NOISE_DIMENSIONS(X) X(k1D, "1D") X(k2D, "2D") X(k3D, "3D") X(k4D, "4D")
#define CUDAPT_NOISE_TYPES(X)                                                                       \
  X(kFbm, "FBM") X(kMultifractal, "MULTIFRACTAL") X(kHybridMultifractal, "HYBRID_MULTIFRACTAL") \
  X(kRidgedMultifractal, "RIDGED_MULTIFRACTAL") X(kHeteroTerrain, "HETERO_TERRAIN")
enum class NoiseDimensions : uint32_t { CUDAPT_NOISE_DIMENSIONS(CUDAPT_MODE_ENUM) kCount };
enum class NoiseType : uint32_t { CUDAPT_NOISE_TYPES(CUDAPT_MODE_ENUM) kCount };

namespace noise_detail {

CUDAPT_HD inline uint32_t rot(uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

CUDAPT_HD inline void mix(uint32_t& a, uint32_t& b, uint32_t& c) {
  a -= c; a ^= rot(c, 4); c += b;
  b -= a; b ^= rot(a, 6); a += c;
  c -= b; c ^= rot(b, 8); b += a;
  a -= c; a ^= rot(c, 16); c += b;
  b -= a; b ^= rot(a, 19); a += c;
  c -= b; c ^= rot(b, 4); b += a;
}

CUDAPT_HD inline void final(uint32_t& a, uint32_t& b, uint32_t& c) {
  c ^= b; c -= rot(b, 14);
  a ^= c; a -= rot(c, 11);
  b ^= a; b -= rot(a, 25);
  c ^= b; c -= rot(b, 16);
  a ^= c; a -= rot(c, 4);
  b ^= a; b -= rot(a, 14);
  c ^= b; c -= rot(b, 24);
}

// A float's bits as the hashes read them, every NaN as one: x86 and CUDA make different NaNs of the
// same operation.
CUDAPT_HD inline uint32_t float_bits(float f) { return f == f ? float_to_bits(f) : 0x7fc00000u; }

}  // namespace noise_detail

// lookup3's hash of n (1 to 4) words, keyed on n as Blender keys it.
CUDAPT_HD inline uint32_t hash_words(const uint32_t* k, int n) {
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (uint32_t(n) << 2) + 13u;
  switch (n) {
    case 1: a += k[0]; break;
    case 2: b += k[1]; a += k[0]; break;
    case 3: c += k[2]; b += k[1]; a += k[0]; break;
    default:
      a += k[0];
      b += k[1];
      c += k[2];
      noise_detail::mix(a, b, c);
      a += k[3];
      break;
  }
  noise_detail::final(a, b, c);
  return c;
}

// A hash of n floats (their bits) in [0, 1].
CUDAPT_HD inline float hash_floats(vec4 v, int n) {
  uint32_t k[4] = {noise_detail::float_bits(v.x), noise_detail::float_bits(v.y), noise_detail::float_bits(v.z),
                   noise_detail::float_bits(v.w)};
  return float(hash_words(k, n)) * (1.0f / float(0xffffffffu));
}

// Blender's gradient sets: the dot product of a hashed lattice gradient with the offset f.
CUDAPT_HD inline float lattice_gradient(uint32_t hash, int n, const float* f) {
  auto negate_if = [](float v, uint32_t c) { return c ? -v : v; };
  switch (n) {
    case 1: {
      uint32_t h = hash & 15u;
      return negate_if(float(1u + (h & 7u)), h & 8u) * f[0];
    }
    case 2: {
      uint32_t h = hash & 7u;
      float u = h < 4 ? f[0] : f[1], v = 2.0f * (h < 4 ? f[1] : f[0]);
      return negate_if(u, h & 1u) + negate_if(v, h & 2u);
    }
    case 3: {
      uint32_t h = hash & 15u;
      float u = h < 8 ? f[0] : f[1];
      float v = h < 4 ? f[1] : (h == 12 || h == 14) ? f[0] : f[2];
      return negate_if(u, h & 1u) + negate_if(v, h & 2u);
    }
    default: {
      uint32_t h = hash & 31u;
      float u = h < 24 ? f[0] : f[1], v = h < 16 ? f[1] : f[2], s = h < 8 ? f[2] : f[3];
      return negate_if(u, h & 1u) + negate_if(v, h & 2u) + negate_if(s, h & 4u);
    }
  }
}

// Signed Perlin noise in n dimensions, in about [-1, 1] (Blender's per-dimension scale), repeating
// every 100000 units so that float precision holds far from the origin.
CUDAPT_HD inline float signed_noise(vec4 p, int n) {
  const float scales[4] = {0.25f, 0.6616f, 0.9820f, 0.8344f};
  int cell[4];
  float f[4], fade[4];
  for (int i = 0; i < n; ++i) {
    float x = fmodf(p[i], 100000.0f) + (glm::abs(p[i]) >= 1000000.0f ? 0.5f : 0.0f);
    float fl = glm::floor(x);
    cell[i] = to_int(fl);
    f[i] = x - fl;
    fade[i] = f[i] * f[i] * f[i] * (f[i] * (f[i] * 6.0f - 15.0f) + 10.0f);
  }
  float sum = 0.0f;
  for (int corner = 0; corner < (1 << n); ++corner) {
    uint32_t k[4];
    float d[4];
    float weight = 1.0f;
    for (int i = 0; i < n; ++i) {
      int bit = (corner >> i) & 1;
      k[i] = uint32_t(cell[i] + bit);
      d[i] = f[i] - float(bit);
      weight *= bit ? fade[i] : 1.0f - fade[i];
    }
    sum += weight * lattice_gradient(hash_words(k, n), n, d);
  }
  return scales[n - 1] * sum;
}

// The Noise Texture's fractal sums of octaves (detail in [0, 15]; its fraction blends in one more).
CUDAPT_HD inline float fractal_noise(NoiseType type, vec4 p, int n, float detail, float roughness, float lacunarity,
                                     float offset, float gain, bool normalize) {
  int octaves = to_int(detail);
  float rmd = detail - glm::floor(detail);
  switch (type) {
    case NoiseType::kMultifractal: {
      float value = 1.0f, pwr = 1.0f;
      for (int i = 0; i <= octaves; ++i) {
        value *= pwr * signed_noise(p, n) + 1.0f;
        pwr *= roughness;
        p *= lacunarity;
      }
      if (rmd != 0.0f) value *= rmd * pwr * signed_noise(p, n) + 1.0f;
      return value;
    }
    case NoiseType::kHybridMultifractal: {
      float pwr = 1.0f, value = 0.0f, weight = 1.0f;
      for (int i = 0; weight > 0.001f && i <= octaves; ++i) {
        weight = glm::min(weight, 1.0f);
        float signal = (signed_noise(p, n) + offset) * pwr;
        pwr *= roughness;
        value += weight * signal;
        weight *= gain * signal;
        p *= lacunarity;
      }
      if (rmd != 0.0f && weight > 0.001f) value += rmd * glm::min(weight, 1.0f) * (signed_noise(p, n) + offset) * pwr;
      return value;
    }
    case NoiseType::kRidgedMultifractal: {
      float pwr = roughness;
      float signal = offset - glm::abs(signed_noise(p, n));
      signal *= signal;
      float value = signal, weight = 1.0f;
      for (int i = 1; i <= octaves; ++i) {
        p *= lacunarity;
        weight = glm::clamp(signal * gain, 0.0f, 1.0f);
        signal = offset - glm::abs(signed_noise(p, n));
        signal *= signal * weight;
        value += signal * pwr;
        pwr *= roughness;
      }
      return value;
    }
    case NoiseType::kHeteroTerrain: {
      float pwr = roughness, value = offset + signed_noise(p, n);
      p *= lacunarity;
      for (int i = 1; i <= octaves; ++i) {
        value += (signed_noise(p, n) + offset) * pwr * value;
        pwr *= roughness;
        p *= lacunarity;
      }
      if (rmd != 0.0f) value += rmd * (signed_noise(p, n) + offset) * pwr * value;
      return value;
    }
    default: {  // fBm
      float scale = 1.0f, amp = 1.0f, max_amp = 0.0f, sum = 0.0f;
      for (int i = 0; i <= octaves; ++i) {
        sum += signed_noise(scale * p, n) * amp;
        max_amp += amp;
        amp *= roughness;
        scale *= lacunarity;
      }
      if (rmd != 0.0f) {
        float sum2 = sum + signed_noise(scale * p, n) * amp;
        return normalize ? glm::mix(0.5f * sum / max_amp + 0.5f, 0.5f * sum2 / (max_amp + amp) + 0.5f, rmd)
                         : glm::mix(sum, sum2, rmd);
      }
      return normalize ? 0.5f * sum / max_amp + 0.5f : sum;
    }
  }
}

// Blender's fixed random offsets of the distortion and colour channels: 100 to 200 units away.
CUDAPT_HD inline vec4 noise_offset(float seed, int n) {
  if (n == 1) return vec4(100.0f + 100.0f * hash_floats(vec4(seed, 0.0f, 0.0f, 0.0f), 1), 0.0f, 0.0f, 0.0f);
  vec4 o(0.0f);
  for (int i = 0; i < n; ++i) o[i] = 100.0f + 100.0f * hash_floats(vec4(seed, float(i), 0.0f, 0.0f), 2);
  return o;
}

// The Noise Texture: its Fac and Color at p (the scaled vector with W as the fourth coordinate, or
// W alone in 1D).
CUDAPT_HD inline void noise_texture(NoiseType type, int n, vec4 p, float detail, float roughness, float lacunarity,
                                    float offset, float gain, float distortion, bool normalize, float& fac,
                                    vec3& color) {
  detail = glm::clamp(detail, 0.0f, 15.0f);
  roughness = glm::max(roughness, 0.0f);
  if (distortion != 0.0f) {
    vec4 d(0.0f);
    for (int i = 0; i < n; ++i) d[i] = signed_noise(p + noise_offset(float(i), n), n) * distortion;
    p += d;
  }
  fac = fractal_noise(type, p, n, detail, roughness, lacunarity, offset, gain, normalize);
  color = vec3(fac, fractal_noise(type, p + noise_offset(float(n), n), n, detail, roughness, lacunarity, offset, gain,
                                  normalize),
               fractal_noise(type, p + noise_offset(float(n + 1), n), n, detail, roughness, lacunarity, offset, gain,
                             normalize));
}

// The point a noise texture of n dimensions reads: W alone in 1D, the vector's x and y in 2D, the vector
// in 3D, the vector and W in 4D.
CUDAPT_HD inline vec4 noise_point(vec3 v, float w, int n) {
  if (n == 1) return vec4(w, 0.0f, 0.0f, 0.0f);
  return vec4(v.x, v.y, n >= 3 ? v.z : 0.0f, n == 4 ? w : 0.0f);
}

// The White Noise Texture at noise_point k: a hash of its bits, and a colour of three such hashes.
CUDAPT_HD inline void white_noise_texture(int n, vec4 k, float& value, vec3& color) {
  value = hash_floats(k, n);
  switch (n) {
    case 1:
      color = vec3(value, hash_floats(vec4(k.x, 1.0f, 0.0f, 0.0f), 2), hash_floats(vec4(k.x, 2.0f, 0.0f, 0.0f), 2));
      break;
    case 2:
      color = vec3(value, hash_floats(vec4(k.x, k.y, 1.0f, 0.0f), 3), hash_floats(vec4(k.x, k.y, 2.0f, 0.0f), 3));
      break;
    case 3:
      color = vec3(value, hash_floats(vec4(k.x, k.y, k.z, 1.0f), 4), hash_floats(vec4(k.x, k.y, k.z, 2.0f), 4));
      break;
    default:
      color = vec3(value, hash_floats(vec4(k.z, k.x, k.w, k.y), 4), hash_floats(vec4(k.w, k.z, k.y, k.x), 4));
      break;
  }
}

}  // namespace cudapt
