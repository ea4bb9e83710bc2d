#include "multi_backend.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>

namespace cudapt {
namespace {

// Runs work(i) for every device on a thread of its own and rethrows the first error once all are back;
// failed is set as soon as one throws, so the others can stop taking work.
void on_each_device(size_t devices, std::atomic<bool>& failed, const std::function<void(size_t)>& work) {
  std::vector<std::exception_ptr> errors(devices);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < devices; ++i)
    threads.emplace_back([&, i] {
      try {
        work(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    });
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

MultiBackend::MultiBackend(std::vector<std::unique_ptr<Backend>> devices)
    : devices_(std::move(devices)), films_(devices_.size()), samples_(new std::atomic<uint64_t>[devices_.size()]) {
  for (size_t i = 0; i < devices_.size(); ++i) samples_[i] = 0;
}

std::string MultiBackend::name() const {
  std::string name;
  for (const auto& d : devices_) name += (name.empty() ? "" : "+") + d->name();
  return name;
}

uint32_t MultiBackend::shared_bvh_below() const {
  uint32_t below = 0;
  for (const auto& d : devices_) below = std::max(below, d->shared_bvh_below());
  return below;
}

void MultiBackend::upload(const Scene& scene, const SceneView& view) {
  // In parallel: each device copies the scene into its own memory.
  std::atomic<bool> failed{false};
  on_each_device(devices_.size(), failed, [&](size_t i) { devices_[i]->upload(scene, view); });
}

void MultiBackend::render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
                          const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
                          BackendCounters& counters, const std::function<void(size_t)>& tile_done) {
  for (auto& f : films_)
    if (!f || f->width() != film.width() || f->height() != film.height() || f->has_passes() != film.has_passes())
      f = std::make_unique<Film>(film.width(), film.height(), film.has_passes(), film.transparent());
  size_t chunk = chunk_size(tiles.size(), devices_.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex done_mutex;  // tile_done streams to the Renderer's queue one tile at a time
  on_each_device(devices_.size(), failed, [&](size_t i) {
    while (!cancel && !failed) {
      size_t begin = next.fetch_add(chunk);
      if (begin >= tiles.size()) break;
      std::vector<TileRect> part(tiles.begin() + begin, tiles.begin() + std::min(tiles.size(), begin + chunk));
      std::function<void(size_t)> part_done;
      if (tile_done)
        part_done = [&, i, begin](size_t k) {
          // Within one call a tile belongs to one device: its film alone holds the tile.
          std::lock_guard<std::mutex> lock(done_mutex);
          film.copy(*films_[i], part[k]);
          tile_done(begin + k);
        };
      devices_[i]->render(part, sample_begin, sample_end, settings, *films_[i], cancel, counters, part_done);
      if (cancel) break;
      uint64_t pixels = 0;
      for (const TileRect& r : part) pixels += uint64_t(r.w) * r.h;
      samples_[i] += pixels * (sample_end - sample_begin);
    }
    if (!tile_done) devices_[i]->download(*films_[i]);  // the device's share, summed below
  });
  if (!tile_done) {
    std::vector<const Film*> parts;
    for (auto& f : films_) parts.push_back(f.get());
    film.sum_of(parts);
  }
}

std::vector<uint64_t> MultiBackend::samples_per_device() const {
  std::vector<uint64_t> out;
  for (size_t i = 0; i < devices_.size(); ++i) out.push_back(samples_[i].load());
  return out;
}

}  // namespace cudapt
