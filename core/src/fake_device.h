// A stand-in device for testing the multi-device split on a machine without GPUs: a one-thread CPU
// backend that takes `slowdown` times as long as it needs (it sleeps for the difference).
#pragma once
#include <chrono>
#include <thread>

#include "cpu/cpu_backend.h"

namespace cudapt {

class FakeDevice : public Backend {
 public:
  FakeDevice(int index, double slowdown) : cpu_(1, true), index_(index), slowdown_(slowdown) {}
  std::string name() const override { return "fake:" + std::to_string(index_); }
  void upload(const Scene& scene, const SceneView& view) override { cpu_.upload(scene, view); }
  uint32_t shared_bvh_below() const override { return cpu_.shared_bvh_below(); }
  void render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
              const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
              BackendCounters& counters, const std::function<void(size_t)>& tile_done) override {
    auto start = std::chrono::steady_clock::now();
    cpu_.render(tiles, sample_begin, sample_end, settings, film, cancel, counters, nullptr);
    std::this_thread::sleep_for((std::chrono::steady_clock::now() - start) * (slowdown_ - 1.0));
    if (tile_done && !cancel)
      for (size_t i = 0; i < tiles.size(); ++i) tile_done(i);
  }

 private:
  CpuBackend cpu_;
  int index_;
  double slowdown_;
};

}  // namespace cudapt
