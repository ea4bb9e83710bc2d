// Random numbers: every number is a pure function of (pixel, sample, bounce, dimension, seed), so
// images do not depend on thread count, schedule or backend. Samplers: independent hashed numbers;
// Owen-scrambled Sobol points (Burley 2020, as Cycles' Sobol-Burley): the dimensions of a bounce form
// 4D groups (camera, BSDF, light), each drawn from the first four Sobol dimensions with the sample order
// shuffled and the digits scrambled per pixel and group; and, to measure against, the CIS 565 seed's
// two ways: a minstd LCG (thrust::default_random_engine) seeded per vertex by
// utilhash((1 << 31) | (depth << 22) | iter) ^ utilhash(index), or by a hash of the packed sum
// index + (iter << 16) + (depth << 8), each dimension the next number the engine draws. The renderer
// takes the numbers a group at a time (PathRng::group), so that Sobol's shuffle and point are computed
// once for the four.
#pragma once
#include "config.h"
#include "math.h"
#include "settings.h"
#include "sobol_matrices.h"

namespace cudapt {

// PCG's output permutation used as an integer hash (Jarzynski & Olano 2020, "Hash Functions for GPU
// Rendering"): a bijection on 32 bits with good avalanche.
CUDAPT_HD inline uint32_t pcg_hash(uint32_t v) {
  uint32_t state = v * 747796405u + 2891336453u;
  uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// The 32-bit integer hash of the CIS 565 seed (Bob Jenkins' six shifts).
CUDAPT_HD inline uint32_t utilhash(uint32_t a) {
  a = (a + 0x7ed55d16u) + (a << 12);
  a = (a ^ 0xc761c23cu) ^ (a >> 19);
  a = (a + 0x165667b1u) + (a << 5);
  a = (a + 0xd3a2646cu) ^ (a << 9);
  a = (a + 0xfd7046c5u) + (a << 3);
  a = (a ^ 0xb55a4f09u) ^ (a >> 16);
  return a;
}

// Numbers n to n + 3 (n >= 1) of minstd_rand seeded with s (x <- 48271 x mod 2^31 - 1), in [0, 1).
CUDAPT_HD inline vec4 minstd_uniform4(uint32_t s, uint32_t n) {
  constexpr uint64_t kModulus = 2147483647u;
  uint64_t x = s % kModulus;
  if (x == 0) x = 1;
  for (uint32_t i = 1; i < n; ++i) x = x * 48271u % kModulus;
  vec4 u;
  for (uint32_t c = 0; c < 4; ++c) {
    x = x * 48271u % kModulus;
    u[c] = glm::min(float(double(x - 1) / double(kModulus - 1)), kOneMinusEpsilon);
  }
  return u;
}

CUDAPT_HD inline uint32_t reverse_bits(uint32_t v) {
#if defined(__CUDA_ARCH__)
  return __brev(v);
#else
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
  return (v >> 16) | (v << 16);
#endif
}

// A random permutation of 32-bit words in which each bit depends only on the bits below it (the
// Laine-Karras form, with Burley's constants): applied to bit-reversed values it is an Owen scramble,
// which keeps a (t, s)-sequence's stratification.
CUDAPT_HD inline uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

CUDAPT_HD inline uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

// Sobol's dimensions 0-3 of point `index`, each bit-reversed (the form the Owen scramble takes): the XOR
// of four byte tables' entries, one per byte of the index (sobol_matrices.h).
CUDAPT_HD inline uvec4 sobol_reversed4(uint32_t index) {
  uvec4 x(0u);
  for (uint32_t position = 0; position < 4; ++position) {
    const uint32_t* e = sobol_reversed_byte(position, (index >> (8 * position)) & 0xffu);
    x ^= uvec4(e[0], e[1], e[2], e[3]);
  }
  return x;
}

CUDAPT_HD inline float unit_float(uint32_t bits) { return float(bits >> 8) * (1.0f / 16777216.0f); }

// Dimensions used per bounce; bounce 0 is the camera ray. Each 4D group puts its most important 2D
// pair first: Sobol's first two dimensions are the best stratified together.
enum RngDimension : uint32_t {
  kDimPixelX = 0,
  kDimPixelY = 1,
  kDimLensU = 2,
  kDimLensV = 3,
  kDimBsdfU = 4,
  kDimBsdfV = 5,
  kDimBsdfLobe = 6,
  kDimRoulette = 7,
  kDimLightU = 8,
  kDimLightV = 9,
  kDimLightSelect = 10,
  kDimLightFace = 11,
};

// The four numbers of one bounce's 4D group, read by dimension.
struct RngGroup {
  vec4 u;
  CUDAPT_HD float operator[](RngDimension d) const { return u[d & 3u]; }
};

// The per-path key: hashing each coordinate in turn keeps distinct tuples from colliding the way a
// packed sum such as index + (iter << 16) does once images exceed 65536 pixels.
struct PathRng {
  uint32_t key;     // independent: of (pixel, sample, seed); Sobol: of (pixel, seed); CIS 565: the pixel index
  uint32_t sample;  // Sobol: the point's index; CIS 565: the iteration
  Sampler kind;

  // width: the image's, for the CIS 565 samplers' pixel index y * width + x.
  CUDAPT_HD static PathRng make(uint32_t x, uint32_t y, uint32_t sample, uint32_t seed,
                                Sampler kind = Sampler::kIndependent, uint32_t width = 0) {
    if (kind == Sampler::kCis565 || kind == Sampler::kCis565FastHash)
      return PathRng{(y * width + x) ^ (seed * 0x9e3779b9u), sample, kind};  // seed 0: exactly the seed's
    uint32_t pixel = pcg_hash(x ^ pcg_hash(y ^ pcg_hash(seed)));
    if (kind == Sampler::kSobol) return PathRng{pixel, sample, kind};
    return PathRng{pcg_hash(x ^ pcg_hash(y ^ pcg_hash(sample ^ pcg_hash(seed)))), sample, kind};
  }

  // The uniform floats in [0, 1) of the 4D group holding dimension `first` of one bounce. Call sites take
  // a whole group at once: Sobol's index shuffle and point are then computed once for four numbers.
  CUDAPT_HD RngGroup group(uint32_t bounce, RngDimension first) const {
    const uint32_t group_index = first >> 2;
    RngGroup g;
    if (kind == Sampler::kSobol) {
      uint32_t group_seed = pcg_hash(key ^ pcg_hash((bounce << 3) ^ group_index));
      uint32_t index = nested_uniform_scramble(sample, group_seed);  // one shuffle for the whole group
      uvec4 x = sobol_reversed4(index);
      for (uint32_t c = 0; c < 4; ++c)
        g.u[c] = unit_float(reverse_bits(laine_karras_permutation(x[c], pcg_hash(group_seed ^ (c + 1u)))));
      return g;
    }
    // The CIS 565 samplers: dimension d is the engine's number d + 1.
    if (kind == Sampler::kCis565) {
      g.u = minstd_uniform4(utilhash((1u << 31) | (bounce << 22) | sample) ^ utilhash(key), 4 * group_index + 1);
    } else if (kind == Sampler::kCis565FastHash) {
      g.u = minstd_uniform4(pcg_hash(key + (sample << 16) + (bounce << 8)), 4 * group_index + 1);
    } else {
      for (uint32_t c = 0; c < 4; ++c) g.u[c] = unit_float(pcg_hash(key ^ pcg_hash((bounce << 5) ^ (4 * group_index + c))));
    }
    return g;
  }

  // One number (tests and probes; the renderer takes groups).
  CUDAPT_HD float uniform(uint32_t bounce, RngDimension dimension) const { return group(bounce, dimension)[dimension]; }
};

}  // namespace cudapt
