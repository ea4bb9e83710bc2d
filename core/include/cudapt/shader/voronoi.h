// Blender's Voronoi Texture in 1D, 2D and 3D: cells jittered by the PCG hash of their integer position
// (Jarzynski and Olano 2020, as Blender uses it; in 1D lookup3 of the cell's float, as Blender), the F1,
// F2, smooth F1, distance-to-edge and n-sphere-radius features under four metrics (all one in 1D), and
// its fractal octaves. The same hashes give the same cells as Cycles.
#pragma once
#include "math_nodes.h"
#include "noise.h"

namespace cudapt {

#define CUDAPT_VORONOI_FEATURES(X) \
  X(kF1, "F1") X(kF2, "F2") X(kSmoothF1, "SMOOTH_F1") X(kDistanceToEdge, "DISTANCE_TO_EDGE") X(kNSphereRadius, "N_SPHERE_RADIUS")
#define CUDAPT_VORONOI_METRICS(X) X(kEuclidean, "EUCLIDEAN") X(kManhattan, "MANHATTAN") X(kChebychev, "CHEBYCHEV") X(kMinkowski, "MINKOWSKI")
enum class VoronoiFeature : uint32_t { CUDAPT_VORONOI_FEATURES(CUDAPT_MODE_ENUM) kCount };
enum class VoronoiMetric : uint32_t { CUDAPT_VORONOI_METRICS(CUDAPT_MODE_ENUM) kCount };

// The variant word of a voronoi instruction: feature and metric together.
CUDAPT_HD inline uint32_t voronoi_variant(VoronoiFeature f, VoronoiMetric m) {
  return uint32_t(f) * uint32_t(VoronoiMetric::kCount) + uint32_t(m);
}

struct VoronoiParams {
  float detail, roughness, lacunarity, smoothness, exponent, randomness, max_distance;
  bool normalize;
  VoronoiFeature feature;
  VoronoiMetric metric;
  int dims;  // 1, 2 or 3 (the unused axes are 0)
};

struct VoronoiResult {
  float distance;
  vec3 color;
  vec3 position;
};

// The jitter of cell c in [0, 1]^dims (z 0 in 2D), and a cell's colour (its 3D hash, z = 0 in 2D).
CUDAPT_HD inline vec3 pcg_hash_unit(int x, int y, int z, int dims) {
  // Signed arithmetic that wraps, as Blender's: done on unsigned words.
  uint32_t v[3] = {uint32_t(x), uint32_t(y), uint32_t(z)};
  const uint32_t m = 1664525u, a = 1013904223u;
  for (int i = 0; i < 3; ++i) v[i] = v[i] * m + a;
  // Blender shifts signed integers: arithmetically, the sign copied into the high bits.
  auto shift = [](uint32_t x) { return x ^ uint32_t(int32_t(x) >> 16); };
  if (dims == 2) {
    v[0] += v[1] * m;
    v[1] += v[0] * m;
    v[0] = shift(v[0]);
    v[1] = shift(v[1]);
    v[0] += v[1] * m;
    v[1] += v[0] * m;
    v[2] = 0;
  } else {
    v[0] += v[1] * v[2];
    v[1] += v[2] * v[0];
    v[2] += v[0] * v[1];
    for (int i = 0; i < 3; ++i) v[i] = shift(v[i]);
    v[0] += v[1] * v[2];
    v[1] += v[2] * v[0];
    v[2] += v[0] * v[1];
  }
  const float scale = 1.0f / float(0x7fffffffu);
  return vec3(float(v[0] & 0x7fffffffu), float(v[1] & 0x7fffffffu), float(v[2] & 0x7fffffffu)) * scale;
}

CUDAPT_HD inline float voronoi_metric_distance(vec3 a, vec3 b, const VoronoiParams& p, bool bound) {
  vec3 d = glm::abs(a - b);
  switch (p.metric) {
    case VoronoiMetric::kManhattan: return d.x + d.y + d.z;
    case VoronoiMetric::kChebychev: return glm::max(d.x, glm::max(d.y, d.z));
    case VoronoiMetric::kMinkowski: {
      float s = glm::pow(d.x, p.exponent) + glm::pow(d.y, p.exponent) + (p.dims == 3 ? glm::pow(d.z, p.exponent) : 0.0f);
      return bound ? s : glm::pow(s, 1.0f / p.exponent);
    }
    default: return bound ? glm::dot(d, d) : glm::length(d);
  }
}

// Visits the cells around `cell` (radius 1, or 2 for smooth F1) with each one's offset and point.
template <typename Visit>
CUDAPT_HD inline void for_each_cell(const VoronoiParams& p, const vec3& cell, int radius, Visit&& visit) {
  int zr = p.dims == 3 ? radius : 0, yr = p.dims >= 2 ? radius : 0;
  for (int k = -zr; k <= zr; ++k)
    for (int j = -yr; j <= yr; ++j)
      for (int i = -radius; i <= radius; ++i) {
        vec3 offset = vec3(float(i), float(j), float(k));
        vec3 jitter = p.dims == 1 ? vec3(hash_floats(vec4(cell.x + offset.x, 0.0f, 0.0f, 0.0f), 1), 0.0f, 0.0f)
                                  : pcg_hash_unit(to_int(cell.x) + i, to_int(cell.y) + j, to_int(cell.z) + k, p.dims);
        if (p.dims == 2) jitter.z = 0.0f;
        visit(offset, offset + jitter * p.randomness);
      }
}

CUDAPT_HD inline vec3 voronoi_cell_color(const VoronoiParams& p, vec3 cell) {
  if (p.dims == 1)
    return vec3(hash_floats(vec4(cell.x, 0.0f, 0.0f, 0.0f), 1), hash_floats(vec4(cell.x, 1.0f, 0.0f, 0.0f), 2),
                hash_floats(vec4(cell.x, 2.0f, 0.0f, 0.0f), 2));
  return pcg_hash_unit(to_int(cell.x), to_int(cell.y), to_int(cell.z), 3);  // 2D cells hash with z = 0
}

CUDAPT_HD inline VoronoiResult voronoi_octave(const VoronoiParams& p, vec3 coord) {
  vec3 cell = glm::floor(coord), local = coord - cell;
  VoronoiResult r{};
  if (p.feature == VoronoiFeature::kSmoothF1 && p.smoothness != 0.0f) {
    float h = -1.0f;
    vec3 color(0.0f), position(0.0f);
    float distance = 0.0f;
    for_each_cell(p, cell, 2, [&](vec3 offset, vec3 point) {
      float d = voronoi_metric_distance(point, local, p, false);
      h = h == -1.0f ? 1.0f : smoothstep_edges(0.0f, 1.0f, 0.5f + 0.5f * (distance - d) / p.smoothness);
      float correction = p.smoothness * h * (1.0f - h);
      distance = glm::mix(distance, d, h) - correction;
      correction /= 1.0f + 3.0f * p.smoothness;
      color = glm::mix(color, voronoi_cell_color(p, cell + offset), h) - vec3(correction);
      position = glm::mix(position, point, h) - vec3(correction);
    });
    r.distance = distance;
    r.color = color;
    r.position = cell + position;
    return r;
  }
  bool second = p.feature == VoronoiFeature::kF2;
  float d1 = 3.4e38f, d2 = 3.4e38f;
  vec3 o1(0.0f), o2(0.0f), p1(0.0f), p2(0.0f);
  for_each_cell(p, cell, 1, [&](vec3 offset, vec3 point) {
    float d = voronoi_metric_distance(point, local, p, !second);  // F1 compares bounds, as Blender's
    if (d < d1) {
      d2 = d1, o2 = o1, p2 = p1;
      d1 = d, o1 = offset, p1 = point;
    } else if (d < d2) {
      d2 = d, o2 = offset, p2 = point;
    }
  });
  if (second) {
    r.distance = d2;
    r.color = voronoi_cell_color(p, cell + o2);
    r.position = p2 + cell;
  } else {
    r.distance = voronoi_metric_distance(p1, local, p, false);
    r.color = voronoi_cell_color(p, cell + o1);
    r.position = p1 + cell;
  }
  return r;
}

CUDAPT_HD inline float voronoi_edge_octave(const VoronoiParams& p, vec3 coord) {
  vec3 cell = glm::floor(coord), local = coord - cell;
  if (p.dims == 1) {  // the edges either side of this cell's own point, as Blender measures in 1D
    auto point = [&](float offset) {
      return offset + hash_floats(vec4(cell.x + offset, 0.0f, 0.0f, 0.0f), 1) * p.randomness;
    };
    float mid = point(0.0f);
    return glm::min(glm::abs(0.5f * (mid + point(-1.0f)) - local.x), glm::abs(0.5f * (mid + point(1.0f)) - local.x));
  }
  vec3 closest(0.0f);
  float best = 3.4e38f;
  for_each_cell(p, cell, 1, [&](vec3, vec3 point) {
    vec3 to = point - local;
    if (glm::dot(to, to) < best) best = glm::dot(to, to), closest = to;
  });
  best = 3.4e38f;
  for_each_cell(p, cell, 1, [&](vec3, vec3 point) {
    vec3 to = point - local, across = to - closest;
    if (glm::dot(across, across) > 0.0001f) best = glm::min(best, glm::dot((closest + to) * 0.5f, glm::normalize(across)));
  });
  return best;
}

CUDAPT_HD inline float voronoi_sphere_radius(const VoronoiParams& p, vec3 coord) {
  vec3 cell = glm::floor(coord), local = coord - cell;
  vec3 closest(0.0f), closest_offset(0.0f);
  float best = 3.4e38f;
  for_each_cell(p, cell, 1, [&](vec3 offset, vec3 point) {
    float d = glm::dot(point - local, point - local);
    if (d < best) best = d, closest = point, closest_offset = offset;
  });
  best = 3.4e38f;
  vec3 neighbour(0.0f);
  for_each_cell(p, cell + closest_offset, 1, [&](vec3 offset, vec3 point) {
    if (offset == vec3(0.0f)) return;
    point += closest_offset;
    float d = glm::dot(closest - point, closest - point);
    if (d < best) best = d, neighbour = point;
  });
  return glm::length(neighbour - closest) * 0.5f;
}

// The texture at the scaled coordinates: Distance, Color, Position (unscaled), Radius.
CUDAPT_HD inline VoronoiResult voronoi_texture(VoronoiParams p, vec3 coord, float scale, float& radius) {
  p.detail = glm::clamp(p.detail, 0.0f, 15.0f);
  p.roughness = glm::clamp(p.roughness, 0.0f, 1.0f);
  p.randomness = glm::clamp(p.randomness, 0.0f, 1.0f);
  p.smoothness = glm::clamp(p.smoothness * 0.5f, 0.0f, 0.5f);
  if (p.dims <= 2) coord.z = 0.0f;
  if (p.dims == 1) coord.y = 0.0f;
  // Cells numbered in int range however far the point (octaves scale it by the lacunarity too).
  coord = glm::clamp(coord, vec3(-1.0e6f), vec3(1.0e6f));
  p.lacunarity = glm::clamp(p.lacunarity, -64.0f, 64.0f);
  radius = 0.0f;
  VoronoiResult out{};
  bool single = p.detail == 0.0f || p.roughness == 0.0f;
  float amplitude = 1.0f, octave_scale = 1.0f;
  if (p.feature == VoronoiFeature::kNSphereRadius) {
    radius = voronoi_sphere_radius(p, coord);
    return out;
  }
  if (p.feature == VoronoiFeature::kDistanceToEdge) {
    p.max_distance = 0.5f + 0.5f * p.randomness;
    float max_amplitude = p.max_distance, distance = 8.0f;
    for (int i = 0; i <= to_int(glm::ceil(p.detail)); ++i) {
      float d = voronoi_edge_octave(p, coord * octave_scale);
      if (single) {
        distance = d;
        break;
      }
      if (float(i) <= p.detail) {
        max_amplitude = glm::mix(max_amplitude, p.max_distance / octave_scale, amplitude);
        distance = glm::mix(distance, glm::min(distance, d / octave_scale), amplitude);
        octave_scale *= p.lacunarity;
        amplitude *= p.roughness;
      } else {
        float rmd = p.detail - glm::floor(p.detail);
        if (rmd != 0.0f) {
          float lerp_amplitude = glm::mix(max_amplitude, p.max_distance / octave_scale, amplitude);
          max_amplitude = glm::mix(max_amplitude, lerp_amplitude, rmd);
          float lerp_distance = glm::mix(distance, glm::min(distance, d / octave_scale), amplitude);
          distance = glm::mix(distance, glm::min(distance, lerp_distance), rmd);
        }
      }
    }
    out.distance = p.normalize ? distance / max_amplitude : distance;
    return out;
  }
  float edge = 0.5f + 0.5f * p.randomness;
  p.max_distance = voronoi_metric_distance(vec3(0.0f), vec3(edge, p.dims >= 2 ? edge : 0.0f, p.dims == 3 ? edge : 0.0f),
                                           p, false) *
                   (p.feature == VoronoiFeature::kF2 ? 2.0f : 1.0f);
  float max_amplitude = 0.0f;
  for (int i = 0; i <= to_int(glm::ceil(p.detail)); ++i) {
    VoronoiResult o = voronoi_octave(p, coord * octave_scale);
    if (single) {
      max_amplitude = 1.0f;
      out = o;
      break;
    }
    if (float(i) <= p.detail) {
      max_amplitude += amplitude;
      out.distance += o.distance * amplitude;
      out.color += o.color * amplitude;
      out.position = glm::mix(out.position, o.position / octave_scale, amplitude);
      octave_scale *= p.lacunarity;
      amplitude *= p.roughness;
    } else {
      float rmd = p.detail - glm::floor(p.detail);
      if (rmd != 0.0f) {
        max_amplitude = glm::mix(max_amplitude, max_amplitude + amplitude, rmd);
        out.distance = glm::mix(out.distance, out.distance + o.distance * amplitude, rmd);
        out.color = glm::mix(out.color, out.color + o.color * amplitude, rmd);
        out.position = glm::mix(out.position, glm::mix(out.position, o.position / octave_scale, amplitude), rmd);
      }
    }
  }
  if (p.normalize) {
    out.distance /= max_amplitude * p.max_distance;
    out.color /= max_amplitude;
  }
  out.position = vec3(safe_divide(out.position.x, scale), safe_divide(out.position.y, scale),
                      safe_divide(out.position.z, scale));
  return out;
}

}  // namespace cudapt
