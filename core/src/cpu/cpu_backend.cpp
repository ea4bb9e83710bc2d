#include "cpu_backend.h"

#include <cudapt/shadow.h>

#include "../scene.h"

namespace cudapt {

CpuBackend::CpuBackend(unsigned threads, bool embree) : pool_(threads), embree_(embree) {}

std::string CpuBackend::name() const {
  return "cpu (" + std::to_string(pool_.size()) + (pool_.size() == 1 ? " thread)" : " threads)");
}

SceneView with_host_bvhs(const Scene& scene, const SceneView& view, std::vector<MeshView>& meshes) {
  if (!host_bvh_available()) return view;
  meshes.assign(view.meshes, view.meshes + view.mesh_count);
  for (uint32_t m = 0; m < view.mesh_count; ++m)
    if (scene.meshes()[m].slots.size() >= kHostBvhMinTriangles) meshes[m].host_bvh = scene.host_bvh(m);
  SceneView with = view;
  with.meshes = meshes.data();
  return with;
}

uint32_t CpuBackend::shared_bvh_below() const {
  return embree_ && host_bvh_available() ? kHostBvhMinTriangles : kAllMeshes;
}

void CpuBackend::upload(const Scene& scene, const SceneView& view) {
  view_ = embree_ ? with_host_bvhs(scene, view, meshes_) : view;
}

void CpuBackend::render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
                        const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
                        BackendCounters& counters, const std::function<void(size_t)>& tile_done) {
  const SceneView& scene = view_;
  pool_.parallel_for(tiles.size(), [&](size_t index) {
    const TileRect& tile = tiles[index];
    uint64_t segments = 0;
    // Samples in the outer loop: each sweep of the tile is short, so cancellation is seen quickly,
    // and every pixel still adds its samples in sample order.
    for (uint32_t sample = sample_begin; sample < sample_end; ++sample) {
      if (cancel.load(std::memory_order_relaxed)) break;
      uint64_t taken = 0;
      for (uint32_t y = tile.y; y < tile.y + tile.h; ++y)
        for (uint32_t x = tile.x; x < tile.x + tile.w; ++x) {
          if (!film.needs_samples(x, y)) continue;  // adaptive sampling found it converged
          taken++;
          PathState path = start_path(scene, settings, x, y, sample);
          PathPasses passes;
          PathPasses* record = nullptr;
          if (records_passes(settings)) {
            start_passes(passes);
            record = &passes;
          }
          Hit hit;
          while (path_wants_segment(path, settings)) {
            path.depth++;
            segments++;
            if (!hit_known(path) && !trace<false>(scene, path.ray, hit)) {
              shade_miss(scene, settings, path, record);
              break;
            }
            ShadowRay shadow;
            bool more = shade_hit(scene, settings, path, hit, shadow, record);
            if (shadow_wanted(shadow))
              path.radiance += shadow_light(shadow, shadow_transmittance<kFeatureAll>(scene, settings, shadow), settings);
            if (!more) break;
          }
          film.add(x, y, sample_value(path, settings), record);
        }
      counters.samples.fetch_add(taken, std::memory_order_relaxed);
    }
    counters.segments.fetch_add(segments, std::memory_order_relaxed);
    if (!cancel.load() && tile_done) tile_done(index);
  });
}

}  // namespace cudapt
