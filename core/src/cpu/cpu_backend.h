// The CPU backend: the shared path steps in a per-path loop, tiles spread over a thread pool.
#pragma once
#include <memory>
#include <vector>

#include "../backend.h"
#include "thread_pool.h"

namespace cudapt {

class Scene;

// view with its meshes' Embree BVHs (built on first use, kept by the scene), their views in meshes; view
// itself where the build has no Embree.
SceneView with_host_bvhs(const Scene& scene, const SceneView& view, std::vector<MeshView>& meshes);

class CpuBackend : public Backend {
 public:
  // embree: trace meshes with their Embree BVHs where the build has Embree (else the shared BVH).
  CpuBackend(unsigned threads, bool embree);
  std::string name() const override;
  // Empty, or why fewer worker threads run than were asked for.
  const std::string& shortfall() const { return pool_.shortfall(); }
  void upload(const Scene& scene, const SceneView& view) override;
  uint32_t shared_bvh_below() const override;
  void render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
              const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
              BackendCounters& counters, const std::function<void(size_t)>& tile_done) override;

 private:
  ThreadPool pool_;
  bool embree_;
  SceneView view_{};
  std::vector<MeshView> meshes_;  // the scene's, with their Embree BVHs
};

}  // namespace cudapt
