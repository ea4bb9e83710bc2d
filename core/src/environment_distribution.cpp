#include "environment_distribution.h"

#include <algorithm>
#include <cmath>

namespace cudapt {

EnvironmentDistribution build_environment_distribution(const std::vector<vec4>& pixels, uint32_t width,
                                                       uint32_t height) {
  EnvironmentDistribution d;
  if (pixels.empty()) return d;
  std::vector<double> luminance(pixels.size());
  for (size_t i = 0; i < pixels.size(); ++i)
    luminance[i] = 0.2126 * pixels[i].x + 0.7152 * pixels[i].y + 0.0722 * pixels[i].z;
  // The renderer filters the map bilinearly, so a texel's weight is the mean of that filtered function
  // over the texel: weights (1/8, 3/4, 1/8) per axis (wrapping in u, clamped in v). Every direction the
  // filtered map lights then has a non-zero pdf.
  auto at = [&](int64_t x, int64_t y) {
    x = (x + width) % width;
    y = std::min<int64_t>(std::max<int64_t>(y, 0), height - 1);
    return luminance[size_t(y) * width + size_t(x)];
  };
  const double tap[3] = {0.125, 0.75, 0.125};
  std::vector<double> row_sums(height);
  std::vector<double> cumulative(width + 1);
  d.conditional.resize(size_t(height) * (width + 1));
  double total = 0.0;
  for (uint32_t y = 0; y < height; ++y) {
    double sin_theta = std::sin(M_PI * (y + 0.5) / height);
    cumulative[0] = 0.0;
    for (uint32_t x = 0; x < width; ++x) {
      double filtered = 0.0;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) filtered += tap[j + 1] * tap[i + 1] * at(int64_t(x) + i, int64_t(y) + j);
      cumulative[x + 1] = cumulative[x] + filtered * sin_theta;
    }
    row_sums[y] = cumulative[width];
    total += row_sums[y];
    float* row = d.conditional.data() + size_t(y) * (width + 1);
    for (uint32_t x = 0; x <= width; ++x)
      row[x] = row_sums[y] > 0.0 ? float(cumulative[x] / row_sums[y]) : float(x) / float(width);
    row[width] = 1.0f;
  }
  if (!(total > 0.0)) {
    d.conditional.clear();
    return d;
  }
  d.marginal.resize(height + 1);
  double running = 0.0;
  for (uint32_t y = 0; y < height; ++y) {
    d.marginal[y] = float(running / total);
    running += row_sums[y];
  }
  d.marginal[height] = 1.0f;
  // Sum of luminance x solid angle (texel: 2pi/width x pi/height x sin(theta)) over 4 pi.
  d.average_luminance = total * (2.0 * M_PI / width) * (M_PI / height) / (4.0 * M_PI);
  return d;
}

}  // namespace cudapt
