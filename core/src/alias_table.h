// Walker's alias table (Vose's construction): picks index i with probability weights[i] / sum in O(1).
#pragma once
#include <cudapt/light.h>

#include <vector>

namespace cudapt {

// Weights must be finite, >= 0, with a positive sum.
std::vector<AliasEntry> build_alias_table(const std::vector<double>& weights);

}  // namespace cudapt
