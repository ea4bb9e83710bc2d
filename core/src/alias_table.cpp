#include "alias_table.h"

namespace cudapt {

std::vector<AliasEntry> build_alias_table(const std::vector<double>& weights) {
  size_t n = weights.size();
  double sum = 0.0;
  for (double w : weights) sum += w;
  std::vector<double> scaled(n);
  std::vector<uint32_t> small, large;
  for (size_t i = 0; i < n; ++i) {
    scaled[i] = weights[i] * double(n) / sum;
    (scaled[i] < 1.0 ? small : large).push_back(uint32_t(i));
  }
  std::vector<AliasEntry> table(n, AliasEntry{1.0f, 0});
  for (size_t i = 0; i < n; ++i) table[i].alias = uint32_t(i);
  while (!small.empty() && !large.empty()) {
    uint32_t s = small.back(), l = large.back();
    small.pop_back();
    table[s] = AliasEntry{float(scaled[s]), l};
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left holds probability 1 up to rounding: it keeps itself.
  return table;
}

}  // namespace cudapt
