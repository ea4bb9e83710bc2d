// What a backend does for the Renderer: render a range of samples for a set of tiles into the film.
// The Renderer owns passes, tiles, cancellation, statistics and streaming; backends own parallelism.
#pragma once
#include <cudapt/host_bvh.h>
#include <cudapt/scene_view.h>
#include <cudapt/settings.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "film.h"

namespace cudapt {

class Scene;

// Wavefront stages a device backend times (the CPU's per-path loop has no separate stages).
enum Stage { kStageGenerate, kStageIntersect, kStageSort, kStageQueue, kStageShade, kStageShadow, kStageCompact, kStageRefill, kStageAccumulate, kStageCount };
constexpr const char* kStageNames[kStageCount] = {"generate", "intersect", "sort", "queue", "shade", "shadow", "compact", "refill", "accumulate"};

struct BackendCounters {
  std::atomic<uint64_t> samples{0};   // pixel samples finished
  std::atomic<uint64_t> segments{0};  // ray segments traced (closest-hit queries)
  std::atomic<uint64_t> stage_ns[kStageCount] = {};  // device time per stage
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Makes the scene available to the device (a no-op on the CPU, a copy to device memory on a GPU).
  virtual void upload(const Scene& scene, const SceneView& view) = 0;
  // Adds samples [sample_begin, sample_end) of every pixel of tiles into film. Calls tile_done(i) when
  // tile i has all of them. Returns early, leaving tiles partial, once cancel is set.
  virtual void render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
                      const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
                      BackendCounters& counters, const std::function<void(size_t)>& tile_done) = 0;
  // Brings film up to date with every sample render() added. A device backend accumulates in its own
  // memory and copies the film back only here and before tile_done, not after every progressive pass;
  // the Renderer calls it once a render ends, finished or cancelled.
  virtual void download(Film& film) { (void)film; }
  // The whole image so far (pixel_mean.h) into rgba (width x height x 4, row 0 at the top), for a
  // progressive pass, and film's dropped-sample count brought up to date. A device backend resolves
  // it in its own memory and copies back only the image (16 bytes a pixel instead of the film's 28).
  virtual void read_image(Film& film, float* rgba) { film.read(TileRect{0, 0, film.width(), film.height()}, rgba); }
  // Adaptive sampling: marks the film's pixels that need no more samples (adaptive.h), from every sample
  // render() has added, and returns how many still need them; later render() calls skip the others. A
  // device backend decides on its own copy of the film.
  virtual uint64_t update_convergence(Film& film, float threshold) { return film.update_convergence(threshold); }
  // Whether render() skips converged pixels (a render over several devices takes every sample).
  virtual bool adapts() const { return true; }
  // Meshes of fewer triangles than this are traced through their shared BVHs, which Scene::prepare builds
  // for them only; the others through a host BVH (Embree, on the CPU). kAllMeshes: every mesh's shared BVH.
  virtual uint32_t shared_bvh_below() const { return kAllMeshes; }
  // Pixel samples each device has finished, for a backend over several devices (empty: one device).
  virtual std::vector<uint64_t> samples_per_device() const { return {}; }
};

}  // namespace cudapt
