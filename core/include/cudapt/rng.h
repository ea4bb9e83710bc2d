// Hashed random numbers: every number is a pure function of (pixel, sample, bounce, dimension, seed),
// so images do not depend on thread count, schedule or backend.
#pragma once
#include "config.h"

namespace cudapt {

// PCG's output permutation used as an integer hash (Jarzynski & Olano 2020, "Hash Functions for GPU
// Rendering"): a bijection on 32 bits with good avalanche.
CUDAPT_HD inline uint32_t pcg_hash(uint32_t v) {
  uint32_t state = v * 747796405u + 2891336453u;
  uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// The per-path key: hashing each coordinate in turn keeps distinct tuples from colliding the way a
// packed sum such as index + (iter << 16) does once images exceed 65536 pixels.
struct PathRng {
  uint32_t key;

  CUDAPT_HD static PathRng make(uint32_t x, uint32_t y, uint32_t sample, uint32_t seed) {
    return PathRng{pcg_hash(x ^ pcg_hash(y ^ pcg_hash(sample ^ pcg_hash(seed))))};
  }

  // A uniform float in [0, 1) for one dimension of one bounce.
  CUDAPT_HD float uniform(uint32_t bounce, uint32_t dimension) const {
    uint32_t h = pcg_hash(key ^ pcg_hash((bounce << 5) ^ dimension));
    return float(h >> 8) * (1.0f / 16777216.0f);
  }
};

// Dimensions used per bounce; bounce 0 is the camera ray.
enum RngDimension : uint32_t {
  kDimPixelX = 0,
  kDimPixelY = 1,
  kDimLensU = 2,
  kDimLensV = 3,
  kDimBsdfLobe = 4,
  kDimBsdfU = 5,
  kDimBsdfV = 6,
  kDimRoulette = 7,
  kDimLightSelect = 8,
  kDimLightU = 9,
  kDimLightV = 10,
  kDimLightFace = 11,
};

}  // namespace cudapt
