// The backend-neutral renderer: runs a render on its own thread, pass by pass (progressive) or tile by
// tile, and queues finished passes/tiles for a poller. Native threads never call into Python.
#pragma once
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "backend.h"
#include "film.h"
#include "scene.h"

namespace cudapt {

struct TileUpdate {
  TileRect rect;
  std::vector<float> rgba;  // rect.w * rect.h * 4, row 0 at the top
  uint32_t samples;         // samples per pixel the update holds
};

struct RenderStatistics {
  std::string device;
  uint64_t samples_done = 0;    // pixel samples
  uint64_t samples_total = 0;   // what the render will take (adaptive sampling lowers it at each check)
  uint64_t segments = 0;        // ray segments traced
  uint64_t dropped_samples = 0; // NaN/Inf samples not accumulated
  uint32_t passes_done = 0;
  // Pixels still taking samples: all of them, unless adaptive sampling has stopped some (as of its last check).
  uint64_t pixels_sampling = 0;
  double seconds_prepare = 0.0; // top-level BVH build and scene view
  double seconds_upload = 0.0;
  double seconds_render = 0.0;
  double seconds_first_update = 0.0;  // render start to the first pass/tile queued
  double elapsed = 0.0;
  // The finished image's relative MSE as its two half buffers estimate it (Film::error_estimate); 0
  // until the render has ended.
  double error_estimate = 0.0;
  double stage_seconds[kStageCount] = {};  // device backends only
  bool finished = false;
  bool cancelled = false;
  std::vector<uint64_t> device_samples;  // per device when several render together
};

// Returns the backend for settings.device; `message` tells of a fallback (auto without CUDA).
std::unique_ptr<Backend> make_backend(const RenderSettings& settings, std::string& message);

class Renderer {
 public:
  Renderer() = default;
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Validates the settings, prepares the scene and starts rendering on a native thread.
  void start(std::shared_ptr<Scene> scene, const RenderSettings& settings);
  // The same on a given backend (tests: fake devices).
  void start(std::shared_ptr<Scene> scene, const RenderSettings& settings, std::unique_ptr<Backend> backend);
  // Waits up to timeout_s for at least one update (or the end) and returns all queued updates.
  std::vector<TileUpdate> poll(double timeout_s);
  void cancel();
  // Waits for the render thread; rethrows an error it hit.
  void wait();
  bool running() const;
  RenderStatistics statistics() const;
  // The whole film (mean per pixel) as RGBA float32, once the render has ended (a device backend
  // copies its film back then; while it runs, the passes and tiles come through poll()).
  std::vector<float> image() const;
  // Samples each pixel took (Film::sample_counts), once the render has ended.
  std::vector<uint32_t> sample_counts() const;
  // Each pixel's estimated relative MSE (Film::pixel_errors), once the render has ended.
  std::vector<float> noise() const;
  // The render passes (passes.h), kPassFloats floats a pixel; empty unless settings.render_passes. While
  // a progressive render runs: those of its newest pass (what the viewport's denoiser is guided by).
  std::vector<float> passes() const;
  const RenderSettings& settings() const { return settings_; }
  std::string message() const { return message_; }

 private:
  void run();
  void push(TileUpdate update);
  // Copies the film's passes for passes() to hand out while the next pass renders.
  void snapshot_passes();
  void finish_thread();

  std::shared_ptr<Scene> scene_;
  RenderSettings settings_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<Film> film_;
  BackendCounters counters_;
  std::atomic<bool> cancel_{false};
  std::thread thread_;
  std::string message_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<TileUpdate> queue_;
  std::vector<float> passes_snapshot_;  // progressive renders: the passes at the newest update
  bool done_ = true;
  std::exception_ptr error_;
  RenderStatistics stats_;
  std::chrono::steady_clock::time_point start_time_;
};

void validate_settings(const RenderSettings& settings);

}  // namespace cudapt
