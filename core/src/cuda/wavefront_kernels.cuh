// The wavefront's kernels and their launch-time specialisation, for the CUDA backend
// (cuda_backend.cu). Each calls the shared path steps (core/include/cudapt/path.h) for the slots named
// by an index list whose length lives on the device, over the per-path state of a Wavefront.
#pragma once
#include <cudapt/shadow.h>
#include <cudapt/pixel_mean.h>

#include <cstddef>
#include <type_traits>

#include "soa_buffer.h"

namespace cudapt {

constexpr uint32_t kMissKey = 0xffffffffu;  // the sort key of a slot with nothing to shade
constexpr uint32_t kBlock = 256;           // threads per block of every launch

// The byte ranges of PathState and ShadowRay that kernels read or write alone (SoaSpan words).
constexpr size_t kPathRayBegin = offsetof(PathState, ray), kPathRayEnd = kPathRayBegin + sizeof(Ray);
constexpr size_t kPathRadianceBegin = offsetof(PathState, radiance);
constexpr size_t kPathRadianceEnd = kPathRadianceBegin + sizeof(vec3);
constexpr size_t kShadowContributionBegin = offsetof(ShadowRay, contribution);
constexpr size_t kShadowContributionEnd = kShadowContributionBegin + sizeof(vec3);
constexpr size_t kShadowSegmentBegin = offsetof(ShadowRay, ray), kShadowSegmentEnd = kShadowSegmentBegin + sizeof(Ray);
constexpr size_t kShadowVertexBegin = offsetof(ShadowRay, depth), kShadowVertexEnd = sizeof(ShadowRay);

constexpr uint32_t kNoJob = 0xffffffffu;

// A batch's jobs are its pixels' samples: job j is sample j % sample_count of pixel j / sample_count.
struct BatchJobs {
  const uint2* pixels;
  uint32_t sample_begin, sample_count;
  uint32_t count;  // pixels x samples
};

// Path refill keeps a finished path's sample by its job (results, job_passes) before the slot is reused.
struct RefillState {
  uint32_t* slot_job;  // per slot: its job, or kNoJob
  uint32_t* next_job;  // the first job not started
  vec3* results;       // per job: its sample
  PathPasses* job_passes;
};

// The per-path state every wavefront kernel works on, passed by value: device pointers owned by the
// backend's WavefrontState (wavefront_state.h).
struct Wavefront {
  SoaSpan<PathState> paths;    // per slot
  SoaSpan<Hit> hits;           // per slot: what its last segment hit
  SoaSpan<ShadowRay> shadows;  // per slot: this bounce's light sample
  uint32_t* indices;           // the slots in schedule order; the first *live ones are live
  uint32_t* live;
  uint32_t* alive;             // per slot: its path wants another segment
  uint32_t* found;             // per slot: what its segment found (Found)
  uint32_t* keys;              // per position: the material its slot hit, to sort by
  PathPasses* passes;          // per slot, while render passes are recorded; else null
  RefillState refill;          // with path refill; else null members
};

// The slots a shading or shadow launch works on: the first *count entries of indices.
struct Queue {
  const uint32_t* count;
  const uint32_t* indices;
};

// Starts job j's camera path in slot i.
template <uint32_t F>
__device__ void start_job(const SceneView& scene, const RenderSettings& settings, const BatchJobs& jobs, uint32_t j,
                          uint32_t i, const Wavefront& w) {
  uint2 xy = jobs.pixels[j / jobs.sample_count];
  PathState path = start_path<F>(scene, settings, xy.x, xy.y, jobs.sample_begin + j % jobs.sample_count);
  w.paths.store(i, path);
  if (w.passes) start_passes(w.passes[i]);
  w.alive[i] = path_wants_segment(path, settings) ? 1u : 0u;
}

// Jobs [0, slots) into slots [0, slots). With path refill, slot_job records each slot's job and
// next_job the first job not started.
template <uint32_t F>
__global__ void generate_kernel(SceneView scene, RenderSettings settings, BatchJobs jobs, uint32_t slots, Wavefront w) {
  uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i == 0) {
    *w.live = slots;
    if (w.refill.next_job) *w.refill.next_job = slots;
  }
  if (i >= slots) return;
  start_job<F>(scene, settings, jobs, i, i, w);
  w.indices[i] = i;
  if (w.refill.slot_job) w.refill.slot_job[i] = i;
}

__device__ void retire_slot(const RenderSettings& settings, uint32_t i, const Wavefront& w) {
  const RefillState& refill = w.refill;
  uint32_t j = refill.slot_job[i];
  if (j == kNoJob) return;
  PathState path;
  w.paths.load(i, path, kPathRadianceBegin, kPathRadianceEnd);
  refill.results[j] = sample_value(path, settings);
  if (w.passes) refill.job_passes[j] = w.passes[i];
  refill.slot_job[i] = kNoJob;
}

// After a compaction: the slots at positions [*live, bound) of indices are finished; each keeps its
// path's sample and takes the next job, in position order (refill_advance_kernel then counts them live,
// so they follow the live ones). Which slot runs which job does not change any job's result.
template <uint32_t F>
__global__ void refill_kernel(SceneView scene, RenderSettings settings, BatchJobs jobs, uint32_t bound, Wavefront w) {
  uint32_t k = *w.live + blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= bound) return;
  uint32_t i = w.indices[k];
  retire_slot(settings, i, w);
  uint32_t j = *w.refill.next_job + (k - *w.live);
  if (j >= jobs.count) return;
  start_job<F>(scene, settings, jobs, j, i, w);
  w.refill.slot_job[i] = j;
}

__global__ void refill_advance_kernel(uint32_t jobs, uint32_t bound, Wavefront w) {
  uint32_t started = min(bound - *w.live, jobs - min(*w.refill.next_job, jobs));
  *w.live += started;
  *w.refill.next_job += started;
}

__global__ void retire_kernel(RenderSettings settings, uint32_t slots, Wavefront w) {
  uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < slots) retire_slot(settings, i, w);
}

// found[i]: what path i's segment hit, for shading and the material queues.
enum Found : uint32_t { kFoundNothing = 0, kFoundSurface = 1, kFoundSpecularSurface = 2 };

// classify: tell surfaces that need the specular code apart (kFoundSpecularSurface), for the queues.
// segments: this bounce's count of traced segments.
template <uint32_t F>
__global__ void intersect_kernel(SceneView scene, uint32_t bound, Wavefront w, unsigned long long* segments,
                                 bool classify) {
  uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= bound) return;
  uint32_t i = w.indices[k];
  if (k >= *w.live || !w.alive[i]) {  // a sort over the whole bound moves these slots to the end
    w.keys[k] = kMissKey;
    return;
  }
  PathState path;
  w.paths.load(i, path, kPathRayBegin, kPathRayEnd);
  Hit hit;
  bool known = hit_known(path), f = true;  // a subsurface walk's exit: its hit is in place
  if (known) {
    w.hits.load(i, hit);
  } else {
    f = trace<false, F>(scene, path.ray, hit);
    w.hits.store(i, hit);
  }
  uint32_t material = f ? hit_material(scene, hit) : kMissKey - 1;
  // An exit goes to the queue whose kernel has the subsurface code, whatever the exit's material (a miss
  // has none to read).
  w.found[i] = !f ? kFoundNothing
                  : classify && (known || needs_specular_code(scene.materials[material])) ? kFoundSpecularSurface
                                                                                         : kFoundSurface;
  w.keys[k] = material;
  atomicAdd(segments, 1ull);
}

// At most 128 registers, so that two blocks fit on a multiprocessor: ptxas gave the specular variant 136
// (one block, half the occupancy of 39268e5's 112, and 1.4x its time; bench/NOTES.md, v0.4.7).
template <uint32_t F>
__global__ void __launch_bounds__(kBlock, 2) shade_kernel(SceneView scene, RenderSettings settings, Queue q, Wavefront w) {
  uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= *q.count) return;
  uint32_t i = q.indices[k];
  ShadowRay shadow;
  shadow.contribution = vec3(0.0f);
  if (!w.alive[i]) {
    w.shadows.store(i, shadow, kShadowContributionBegin, kShadowContributionEnd);
    return;
  }
  PathState path;
  w.paths.load(i, path);
  path.depth++;  // the segment the intersect kernel traced
  PathPasses* record = w.passes ? w.passes + i : nullptr;
  if (w.found[i] == kFoundNothing) {
    shade_miss<F>(scene, settings, path, record);
    w.paths.store(i, path);
    w.shadows.store(i, shadow, kShadowContributionBegin, kShadowContributionEnd);
    w.alive[i] = 0;
    return;
  }
  Hit hit;
  w.hits.load(i, hit);
  bool more = shade_hit<F>(scene, settings, path, hit, shadow, record);
  if constexpr ((F & kFeatureSubsurface) != 0)
    if (hit_known(path)) w.hits.store(i, hit);  // a walk's exit, for the next segment
  w.paths.store(i, path);
  w.shadows.store(i, shadow);
  w.alive[i] = more && path_wants_segment(path, settings) ? 1u : 0u;
}

template <uint32_t F>
__global__ void shadow_kernel(SceneView scene, RenderSettings settings, Queue q, Wavefront w) {
  uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= *q.count) return;
  uint32_t i = q.indices[k];
  ShadowRay shadow;
  w.shadows.load(i, shadow, kShadowContributionBegin, kShadowContributionEnd);
  if (!shadow_wanted(shadow)) return;
  w.shadows.load(i, shadow, kShadowSegmentBegin, kShadowSegmentEnd);
  if (shadow_reads_vertex(scene, settings)) w.shadows.load(i, shadow, kShadowVertexBegin, kShadowVertexEnd);
  vec3 arrives = shadow_transmittance<F>(scene, settings, shadow);
  if (!(max_component(arrives) > 0.0f)) return;
  PathState path;
  w.paths.load(i, path, kPathRadianceBegin, kPathRadianceEnd);
  path.radiance += shadow_light(shadow, arrives, settings);
  w.paths.store(i, path, kPathRadianceBegin, kPathRadianceEnd);
}

// The film on the device, laid out as the host's Film (film.h) keeps it: per pixel, row-major, the sums of
// its samples and their count, the half buffer's (every other sample), the pass sums where passes are
// recorded (else null), and the count of samples dropped as not finite.
struct FilmTarget {
  double* sums;
  uint32_t* counts;
  float* half_sums;
  uint32_t* half_counts;
  double* pass_sums;
  unsigned long long* dropped;
  uint32_t width;
};

// One thread per pixel adds its samples in sample order: the same order as the CPU backend. A job's
// sample is in its slot (slot j holds job j), or with path refill in results (passes: by job too).
__global__ void accumulate_kernel(RenderSettings settings, uint32_t pixel_count, uint32_t sample_count, const uint2* pixels,
                                  Wavefront w, FilmTarget film) {
  uint32_t p = blockIdx.x * blockDim.x + threadIdx.x;
  if (p >= pixel_count) return;
  const vec3* results = w.refill.results;
  const PathPasses* passes = results ? w.refill.job_passes : w.passes;
  double* sums = film.sums;
  float* half_sums = film.half_sums;
  double* pass_sums = film.pass_sums;
  uint2 xy = pixels[p];
  size_t f = size_t(xy.y) * film.width + xy.x;
  double r = sums[3 * f], g = sums[3 * f + 1], b = sums[3 * f + 2];
  float hr = half_sums[3 * f], hg = half_sums[3 * f + 1], hb = half_sums[3 * f + 2];
  uint32_t n = film.counts[f], half_n = film.half_counts[f], bad = 0;
  double pass_acc[kPassFloats];  // the pixel's pass sums, in registers while its samples add
  if (passes)
    for (uint32_t k = 0; k < kPassFloats; ++k) pass_acc[k] = pass_sums[kPassFloats * f + k];
  for (uint32_t s = 0; s < sample_count; ++s) {
    size_t job = size_t(p) * sample_count + s;
    vec3 L;
    if (results) {
      L = results[job];
    } else {
      PathState path;
      w.paths.load(job, path, kPathRadianceBegin, kPathRadianceEnd);
      L = sample_value(path, settings);
    }
    if (!is_finite(L)) {
      bad++;
      continue;
    }
    if (passes) {  // as the CPU's Film::add: the sample's passes count with its radiance
      float values[kPassFloats];
      pass_values(passes[job], values);
      for (uint32_t k = 0; k < kPassFloats; ++k) pass_acc[k] += values[k];
    }
    if (in_half_buffer(n)) {  // as Film::add
      hr += L.x;
      hg += L.y;
      hb += L.z;
      half_n++;
    }
    r += L.x;
    g += L.y;
    b += L.z;
    n++;
  }
  sums[3 * f] = r;
  sums[3 * f + 1] = g;
  sums[3 * f + 2] = b;
  film.counts[f] = n;
  half_sums[3 * f] = hr;
  half_sums[3 * f + 1] = hg;
  half_sums[3 * f + 2] = hb;
  film.half_counts[f] = half_n;
  if (passes)
    for (uint32_t k = 0; k < kPassFloats; ++k) pass_sums[kPassFloats * f + k] = pass_acc[k];
  if (bad) atomicAdd(film.dropped, (unsigned long long)bad);
}

// The image a progressive pass streams: each pixel's mean, resolved where the film lives. pass_sums: a
// transparent film's passes, whose Alpha is the image's alpha (null: alpha 1).
__global__ void mean_kernel(uint32_t pixel_count, const double* sums, const uint32_t* counts, const double* pass_sums,
                            float exposure, float4* rgba) {
  uint32_t p = blockIdx.x * blockDim.x + threadIdx.x;
  if (p >= pixel_count) return;
  pixel_mean(sums + 3 * size_t(p), counts[p], pass_sums ? pass_sums + kPassFloats * size_t(p) : nullptr, exposure,
             &rgba[p].x);
}

// Each kernel is instantiated only over the features it depends on: generation on depth of field,
// traversal on the shape kinds, shading on specular materials and the environment map. The generic
// variant (kFeatureAll) is one of them, so the switch costs no extra instantiations.
template <typename Launch>
void dispatch_generate(uint32_t f, Launch&& launch) {
  if (f & kFeatureDepthOfField) launch(std::integral_constant<uint32_t, kFeatureDepthOfField>());
  else launch(std::integral_constant<uint32_t, 0>());
}

template <typename Launch>
void dispatch_intersect(uint32_t f, Launch&& launch) {
  constexpr uint32_t T = kFeatureTriangles, A = kFeatureAnalytic;
  switch (f & (T | A)) {
    case T: launch(std::integral_constant<uint32_t, T>()); break;
    case A: launch(std::integral_constant<uint32_t, A>()); break;
    default: launch(std::integral_constant<uint32_t, T | A>()); break;
  }
}

// Programs come with the specular code and subsurface scattering with programs (feature_mask), so
// shading has eight variants.
template <typename Launch>
void dispatch_shade(uint32_t f, Launch&& launch) {
  constexpr uint32_t S = kFeatureSpecular, E = kFeatureEnvironmentMap, P = kFeaturePrograms, U = kFeatureSubsurface;
  switch (f & (S | E | P | U)) {
    case 0: launch(std::integral_constant<uint32_t, 0>()); break;
    case S: launch(std::integral_constant<uint32_t, S>()); break;
    case E: launch(std::integral_constant<uint32_t, E>()); break;
    case S | E: launch(std::integral_constant<uint32_t, S | E>()); break;
    case S | P: launch(std::integral_constant<uint32_t, S | P>()); break;
    case S | E | P: launch(std::integral_constant<uint32_t, S | E | P>()); break;
    case S | P | U: launch(std::integral_constant<uint32_t, S | P | U>()); break;
    default: launch(std::integral_constant<uint32_t, S | E | P | U>()); break;
  }
}

// Window-major keys: a stable sort by them orders paths by material inside each window only.
__global__ void window_keys_kernel(uint32_t count, uint32_t window, const uint32_t* keys, unsigned long long* out) {
  uint32_t k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= count) return;
  out[k] = (static_cast<unsigned long long>(k / window) << 32) | keys[k];
}

template <bool AnyHit>
__global__ void trace_kernel(SceneView scene, uint32_t n, const Ray* rays, float* t_out) {
  uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  Hit hit;
  bool found = trace<AnyHit>(scene, rays[i], hit);
  t_out[i] = found ? (AnyHit ? 0.0f : hit.t) : kInfinity;
}

}  // namespace cudapt
