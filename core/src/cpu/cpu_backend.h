// The CPU backend: the shared path steps in a per-path loop, tiles spread over a thread pool.
#pragma once
#include <memory>

#include "../backend.h"
#include "thread_pool.h"

namespace cudapt {

class CpuBackend : public Backend {
 public:
  explicit CpuBackend(unsigned threads);
  std::string name() const override;
  // Empty, or why fewer worker threads run than were asked for.
  const std::string& shortfall() const { return pool_.shortfall(); }
  void upload(const Scene& scene, const SceneView& view) override;
  void render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
              const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
              BackendCounters& counters, const std::function<void(size_t)>& tile_done) override;

 private:
  ThreadPool pool_;
  SceneView view_{};
};

}  // namespace cudapt
