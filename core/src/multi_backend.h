// One render over several devices (Cycles' multi-GPU rendering): each device has its own backend, so
// its own copy of the scene, and its own film. Tiles are handed out in chunks as devices ask for them,
// so a faster card takes more and unequal cards finish together; the films are then summed per pixel
// (sums and sample counts), which weighs every device's samples in proportion to how many it took.
#pragma once
#include <memory>
#include <vector>

#include "backend.h"

namespace cudapt {

class MultiBackend : public Backend {
 public:
  explicit MultiBackend(std::vector<std::unique_ptr<Backend>> devices);
  std::string name() const override;
  void upload(const Scene& scene, const SceneView& view) override;
  void render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
              const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
              BackendCounters& counters, const std::function<void(size_t)>& tile_done) override;
  std::vector<uint64_t> samples_per_device() const override;
  bool adapts() const override { return false; }  // each device's film would need the others' flags
  uint32_t shared_bvh_below() const override;

  // Tiles per chunk: about four chunks per device, so the slowest device's last chunk is short.
  static size_t chunk_size(size_t tiles, size_t devices) { return std::max<size_t>(1, (tiles + 4 * devices - 1) / (4 * devices)); }

 private:
  std::vector<std::unique_ptr<Backend>> devices_;
  std::vector<std::unique_ptr<Film>> films_;  // one per device, kept across the passes of a render
  std::unique_ptr<std::atomic<uint64_t>[]> samples_;  // per device; read while rendering
};

}  // namespace cudapt
