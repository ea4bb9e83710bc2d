// Random numbers: every number is a pure function of (pixel, sample, bounce, dimension, seed), so
// images do not depend on thread count, schedule or backend. Samplers: independent hashed numbers;
// Owen-scrambled Sobol points (Burley 2020, as Cycles' Sobol-Burley): the dimensions of a bounce form
// 4D groups (camera, BSDF, light), each drawn from the first four Sobol dimensions with the sample order
// shuffled and the digits scrambled per pixel and group; and, to measure against, the CIS 565 seed's
// two ways: a minstd LCG (thrust::default_random_engine) seeded per vertex by
// utilhash((1 << 31) | (depth << 22) | iter) ^ utilhash(index), or by a hash of the packed sum
// index + (iter << 16) + (depth << 8), each dimension the next number the engine draws.
#pragma once
#include "config.h"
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

// The n-th number (n >= 1) of minstd_rand seeded with s (x <- 48271 x mod 2^31 - 1), in [0, 1).
CUDAPT_HD inline float minstd_uniform(uint32_t s, uint32_t n) {
  constexpr uint64_t kModulus = 2147483647u;
  uint64_t x = s % kModulus;
  if (x == 0) x = 1;
  for (uint32_t i = 0; i < n; ++i) x = x * 48271u % kModulus;
  return glm::min(float(double(x - 1) / double(kModulus - 1)), kOneMinusEpsilon);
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

CUDAPT_HD inline uint32_t lowest_set_bit(uint32_t v) {
#if defined(__CUDA_ARCH__)
  return uint32_t(__ffs(v) - 1);
#else
  return uint32_t(__builtin_ctz(v));
#endif
}

// The shuffled index is a random 32-bit word: visit only its set bits (about 16), and use that Sobol's
// first dimension is van der Corput's radical inverse, the bits reversed.
CUDAPT_HD inline uint32_t sobol(uint32_t index, uint32_t dimension) {
  if (dimension == 0) return reverse_bits(index);
  uint32_t x = 0;
  for (; index != 0; index &= index - 1) x ^= sobol_direction(dimension, lowest_set_bit(index));
  return x;
}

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

  // A uniform float in [0, 1) for one dimension of one bounce.
  CUDAPT_HD float uniform(uint32_t bounce, uint32_t dimension) const {
    if (kind == Sampler::kSobol) {
      uint32_t group_seed = pcg_hash(key ^ pcg_hash((bounce << 3) ^ (dimension >> 2)));
      uint32_t index = nested_uniform_scramble(sample, group_seed);  // one shuffle for the whole 4D group
      uint32_t component = dimension & 3u;
      uint32_t x = nested_uniform_scramble(sobol(index, component), pcg_hash(group_seed ^ (component + 1u)));
      return float(x >> 8) * (1.0f / 16777216.0f);
    }
    if (kind == Sampler::kCis565)
      return minstd_uniform(utilhash((1u << 31) | (bounce << 22) | sample) ^ utilhash(key), dimension + 1);
    if (kind == Sampler::kCis565FastHash)
      return minstd_uniform(pcg_hash(key + (sample << 16) + (bounce << 8)), dimension + 1);
    uint32_t h = pcg_hash(key ^ pcg_hash((bounce << 5) ^ dimension));
    return float(h >> 8) * (1.0f / 16777216.0f);
  }
};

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

}  // namespace cudapt
