// Compile-time feature sets: kernels are instantiated for what a scene contains, so a scene without
// spheres, glass or an environment map does not pay for their code paths (branches, registers).
#pragma once
#include "config.h"

namespace cudapt {

enum FeatureBits : uint32_t {
  kFeatureTriangles = 1u << 0,
  kFeatureAnalytic = 1u << 1,   // spheres, boxes, quads
  kFeatureSpecular = 1u << 2,   // mirror, dielectric or Principled materials (specular and GGX lobes)
  kFeatureEnvironmentMap = 1u << 3,
  kFeatureDepthOfField = 1u << 4,
  kFeaturePrograms = 1u << 5,   // shader programs (shader/eval.h): without it the interpreter is not compiled
  kFeatureSubsurface = 1u << 6,  // a program yields subsurface scattering: the random walk (subsurface.h)
  kFeatureAll = (1u << 7) - 1,
};

}  // namespace cudapt
