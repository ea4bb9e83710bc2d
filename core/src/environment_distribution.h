// The importance-sampling distribution of an environment map (sampled in core/include/cudapt/environment.h).
#pragma once
#include <cudapt/math.h>

#include <vector>

namespace cudapt {

struct EnvironmentDistribution {
  std::vector<float> marginal;     // height + 1 entries, 0 .. 1
  std::vector<float> conditional;  // height x (width + 1), each row 0 .. 1
  double average_luminance = 0.0;  // over the sphere of directions, before the world's strength
  bool empty() const { return marginal.empty(); }
};

// Texel weights are the filtered luminance x sin(theta) of the texel's row (rows shrink towards the
// poles). A black map gives an empty distribution.
EnvironmentDistribution build_environment_distribution(const std::vector<vec4>& pixels, uint32_t width,
                                                       uint32_t height);

}  // namespace cudapt
