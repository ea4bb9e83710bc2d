// Blender's Transparent BSDF: light passes straight through, unbent (a delta lobe: the ray goes on
// in its own direction from the far side of the surface).
#pragma once
#include "bsdf.h"

namespace cudapt {

CUDAPT_HD inline BsdfSample transparent_sample(vec3 wo) {
  BsdfSample s;
  s.direction = -wo;
  s.pdf = 1.0f;
  s.weight = vec3(1.0f);
  s.transmitted = true;
  s.delta = true;
  s.diffuse = false;
  s.transparent = true;
  s.valid = true;
  return s;
}

}  // namespace cudapt
