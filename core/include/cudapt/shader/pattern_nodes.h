// The Wave, Magic and Brick textures: Blender's bands and rings (distorted by its fBm noise), its
// turbulence of nested sines and its rows of bricks, as Cycles draws them.
#pragma once
#include "math_nodes.h"
#include "noise.h"

namespace cudapt {

#define CUDAPT_WAVE_TYPES(X)                                                                                        \
  X(kBandsX, "BANDS/X") X(kBandsY, "BANDS/Y") X(kBandsZ, "BANDS/Z") X(kBandsDiagonal, "BANDS/DIAGONAL")              \
  X(kRingsX, "RINGS/X") X(kRingsY, "RINGS/Y") X(kRingsZ, "RINGS/Z") X(kRingsSpherical, "RINGS/SPHERICAL")
#define CUDAPT_WAVE_PROFILES(X) X(kSin, "SIN") X(kSaw, "SAW") X(kTri, "TRI")
enum class WaveType : uint32_t { CUDAPT_WAVE_TYPES(CUDAPT_MODE_ENUM) kCount };
enum class WaveProfile : uint32_t { CUDAPT_WAVE_PROFILES(CUDAPT_MODE_ENUM) kCount };
constexpr uint32_t kMagicMaxDepth = 10;

// p: the scaled coordinates.
CUDAPT_HD inline float wave_texture(WaveType type, WaveProfile profile, vec3 p, float distortion, float detail,
                                    float detail_scale, float detail_roughness, float phase) {
  p = (p + vec3(1e-6f)) * 0.999999f;  // unit coordinates away from a band's edge
  float n;
  switch (type) {
    case WaveType::kBandsX: n = p.x * 20.0f; break;
    case WaveType::kBandsY: n = p.y * 20.0f; break;
    case WaveType::kBandsZ: n = p.z * 20.0f; break;
    case WaveType::kBandsDiagonal: n = (p.x + p.y + p.z) * 10.0f; break;
    case WaveType::kRingsX: n = glm::length(vec3(0.0f, p.y, p.z)) * 20.0f; break;
    case WaveType::kRingsY: n = glm::length(vec3(p.x, 0.0f, p.z)) * 20.0f; break;
    case WaveType::kRingsZ: n = glm::length(vec3(p.x, p.y, 0.0f)) * 20.0f; break;
    default: n = glm::length(p) * 20.0f; break;
  }
  n += phase;
  if (distortion != 0.0f) {
    float noise = fractal_noise(NoiseType::kFbm, vec4(p * detail_scale, 0.0f), 3, glm::clamp(detail, 0.0f, 15.0f),
                                glm::max(detail_roughness, 0.0f), 2.0f, 0.0f, 0.0f, true);
    n += distortion * (noise * 2.0f - 1.0f);
  }
  switch (profile) {
    case WaveProfile::kSin: return 0.5f + 0.5f * glm::sin(n - 0.5f * kPi);
    case WaveProfile::kSaw: return fract(n / (2.0f * kPi));
    default: {
      float t = n / (2.0f * kPi);
      return glm::abs(t - glm::floor(t + 0.5f)) * 2.0f;
    }
  }
}

// The Magic texture's colour at p of turbulence depth (0 to 10).
CUDAPT_HD inline vec3 magic_texture(vec3 p, float scale, uint32_t depth, float distortion) {
  // Angles wrapped first: far coordinates keep their precision and the sines stay finite.
  float px = fmodf(p.x, 2.0f * kPi), py = fmodf(p.y, 2.0f * kPi), pz = fmodf(p.z, 2.0f * kPi);
  float x = glm::sin((px + py + pz) * 5.0f * scale);
  float y = glm::cos((-px + py - pz) * 5.0f * scale);
  float z = -glm::cos((-px - py + pz) * 5.0f * scale);
  if (depth > 0) {
    x *= distortion;
    y *= distortion;
    z *= distortion;
  }
  // Each level turns one coordinate by the others, as Blender nests them.
  for (uint32_t level = 1; level <= glm::min(depth, kMagicMaxDepth); ++level) {
    switch (level) {
      case 1: y = -glm::cos(x - y + z) * distortion; break;
      case 2: x = glm::cos(x - y - z) * distortion; break;
      case 3: z = glm::sin(-x - y - z) * distortion; break;
      case 4: x = -glm::cos(-x + y - z) * distortion; break;
      case 5: y = -glm::sin(-x + y + z) * distortion; break;
      case 6: y = -glm::cos(-x + y + z) * distortion; break;
      case 7: x = glm::cos(x + y + z) * distortion; break;
      case 8: z = glm::sin(x + y - z) * distortion; break;
      case 9: x = -glm::cos(-x - y + z) * distortion; break;
      default: y = -glm::sin(x - y + z) * distortion; break;
    }
  }
  if (distortion != 0.0f) {
    float d = 2.0f * distortion;
    x /= d;
    y /= d;
    z /= d;
  }
  return vec3(0.5f - x, 0.5f - y, 0.5f - z);
}

// Blender's integer noise of a brick's number: a tint in [0, 1).
CUDAPT_HD inline float brick_noise(uint32_t n) {
  n = (n + 1013u) & 0x7fffffffu;
  n = (n >> 13) ^ n;
  uint32_t nn = (n * (n * n * 60493u + 19990303u) + 1376312589u) & 0x7fffffffu;
  return 0.5f * (float(nn) / 1073741824.0f);
}

// The Brick texture at the scaled p: each brick's tint (in [0, 1]) and how much mortar covers the point.
CUDAPT_HD inline vec2 brick_texture(vec3 p, float mortar_size, float mortar_smooth, float bias, float brick_width,
                                    float row_height, float offset_amount, int offset_frequency, float squash_amount,
                                    int squash_frequency) {
  // Rows and bricks numbered in int range whatever the input (a far point, a zero height), and the
  // frequencies kept to Blender's range: no integer division can trap.
  int row = glm::clamp(to_int(glm::floor(p.y / row_height)), -1000000000, 1000000000);
  offset_frequency = glm::clamp(offset_frequency, 0, 99);
  squash_frequency = glm::clamp(squash_frequency, 0, 99);
  float offset = 0.0f;
  if (offset_frequency && squash_frequency) {
    brick_width *= (row % squash_frequency) ? 1.0f : squash_amount;
    offset = (row % offset_frequency) ? 0.0f : brick_width * offset_amount;
  }
  int brick = glm::clamp(to_int(glm::floor((p.x + offset) / brick_width)), -1000000000, 1000000000);
  float x = (p.x + offset) - brick_width * float(brick), y = p.y - row_height * float(row);
  float tint = glm::clamp(brick_noise(uint32_t((row << 16) + (brick & 0xffff))) + bias, 0.0f, 1.0f);
  float edge = glm::min(glm::min(x, y), glm::min(brick_width - x, row_height - y));
  float mortar;
  if (edge >= mortar_size) {
    mortar = 0.0f;
  } else if (mortar_smooth == 0.0f) {
    mortar = 1.0f;
  } else {
    float t = glm::clamp((1.0f - edge / mortar_size) / mortar_smooth, 0.0f, 1.0f);
    mortar = t * t * (3.0f - 2.0f * t);
  }
  return vec2(tint, mortar);
}

}  // namespace cudapt
