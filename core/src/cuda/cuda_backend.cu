// The CUDA backend: a wavefront path tracer over the shared path steps (core/include/cudapt/path.h).
// Per batch of paths: generate -> (intersect -> [sort by material] -> [material queues] -> shade ->
// shadow -> [compact])* -> accumulate, the kernels in wavefront_kernels.cuh. Shading leaves each light
// sample's shadow ray in a queue slot; the shadow kernel traces them (any hit) and adds the unoccluded
// contributions, so shading carries no traversal code.
// Every path owns a slot (with path refill a finished path's slot starts another, and its sample waits
// by its job); a pixel's samples sit next to each other and one thread adds them to the film in sample
// order, so images do not depend on the schedule (compaction, sorting, queues, refill, batch size).
// The number of live slots stays on the device (CUB's partition writes it there): kernels are launched
// over a host-side upper bound and read the exact count, so the bounce loop never waits for the GPU.
#include <thrust/execution_policy.h>
#include <thrust/sort.h>

#include <algorithm>
#include <array>
#include <memory>

#include "../scene.h"
#include "cuda_backend.h"
#include "cuda_check.h"
#include "cuda_device.h"
#include "device_film.h"
#include "device_scene.h"
#include "stage_timer.h"
#include "wavefront_state.h"

namespace cudapt {
namespace {

// Paths in flight per batch: enough to fill an H100 (132 SMs x 2048 threads) several times over.
constexpr uint64_t kBatchPaths = uint64_t(1) << 21;
// Jobs (pixel samples) per batch with path refill: several per slot, so the card stays full until the
// batch's last paths.
constexpr uint64_t kRefillJobs = 4 * kBatchPaths;

uint32_t blocks_for(uint64_t n) { return uint32_t((n + kBlock - 1) / kBlock); }

class CudaBackend : public Backend {
 public:
  explicit CudaBackend(int device) : device_(device) {
    CUDAPT_CUDA(cudaSetDevice(device));
    cudaDeviceProp prop;
    CUDAPT_CUDA(cudaGetDeviceProperties(&prop, device));
    name_ = "cuda:" + std::to_string(device) + " (" + prop.name + ")";
  }

  std::string name() const override { return name_; }

  void upload(const Scene& scene, const SceneView& host) override {
    CUDAPT_CUDA(cudaSetDevice(device_));
    features_ = feature_mask(scene.features());
    scene_.upload(scene, host);
  }

  // Traversal alone, for the micro-benchmark: rays in render space, timed with events over repeats.
  TraceTiming trace_rays(const std::vector<Ray>& rays, bool any_hit, int repeats, std::vector<float>& t) {
    CUDAPT_CUDA(cudaSetDevice(device_));
    DeviceBuffer<Ray> d_rays;
    d_rays.upload(rays);
    DeviceBuffer<float> d_t(rays.size());
    cudaEvent_t start, stop;
    CUDAPT_CUDA(cudaEventCreate(&start));
    CUDAPT_CUDA(cudaEventCreate(&stop));
    uint32_t n = uint32_t(rays.size());
    auto launch = [&] {
      if (any_hit) trace_kernel<true><<<blocks_for(n), kBlock>>>(scene_.view(), n, d_rays.data(), d_t.data());
      else trace_kernel<false><<<blocks_for(n), kBlock>>>(scene_.view(), n, d_rays.data(), d_t.data());
      CUDAPT_CUDA_LAUNCH("trace_kernel");
    };
    launch();  // warm-up
    std::vector<float> times;
    for (int r = 0; r < repeats; ++r) {
      CUDAPT_CUDA(cudaEventRecord(start));
      launch();
      CUDAPT_CUDA(cudaEventRecord(stop));
      CUDAPT_CUDA(cudaEventSynchronize(stop));
      float ms = 0;
      CUDAPT_CUDA(cudaEventElapsedTime(&ms, start, stop));
      times.push_back(ms);
    }
    cudaEventDestroy(start);
    cudaEventDestroy(stop);
    std::sort(times.begin(), times.end());
    d_t.download(t);
    uint64_t hits = 0;
    for (float v : t) hits += v < kInfinity;
    return TraceTiming{times[times.size() / 2] * 1e-3, hits};
  }

  void render(const std::vector<TileRect>& tiles, uint32_t sample_begin, uint32_t sample_end,
              const RenderSettings& settings, Film& film, const std::atomic<bool>& cancel,
              BackendCounters& counters, const std::function<void(size_t)>& tile_done) override {
    CUDAPT_CUDA(cudaSetDevice(device_));
    film_.ensure(film.width(), film.height(), records_passes(settings));
    upload_pixels(tiles);
    uint32_t samples = sample_end - sample_begin;
    if (film_.adaptive()) {  // adaptive sampling has stopped some pixels: the others, in one chunk (passes have no tiles)
      render_pixels(settings, film_.sampling_pixels(), film_.sampling_count(), sample_begin, samples, cancel, counters);
      return;
    }
    // Group whole tiles into chunks of about batch_jobs paths, so a tile is finished with its chunk.
    uint64_t batch_jobs = batch_jobs_for(settings);
    uint32_t sample_chunk = uint32_t(std::min<uint64_t>(samples, batch_jobs));
    size_t t = 0;
    while (t < tiles.size() && !cancel) {
      size_t t_end = t + 1;
      while (t_end < tiles.size() && (tile_pixel_begin_[t_end + 1] - tile_pixel_begin_[t]) * sample_chunk <= batch_jobs)
        t_end++;
      render_pixels(settings, pixels_.data() + tile_pixel_begin_[t], tile_pixel_begin_[t_end] - tile_pixel_begin_[t],
                    sample_begin, samples, cancel, counters);
      if (cancel) break;
      if (tile_done) {
        download(film);
        for (size_t i = t; i < t_end; ++i) tile_done(i);
      }
      t = t_end;
    }
  }

  uint64_t update_convergence(Film& film, float threshold) override {
    CUDAPT_CUDA(cudaSetDevice(device_));
    // Nothing rendered, or not every pixel: no check.
    if (film_.empty() || pixels_.size() != film_.pixel_count()) return film_.pixel_count();
    return film_.update_convergence(pixels_.data(), film.exposure(), threshold);
  }

  void download(Film& film) override {
    if (film_.empty()) return;
    CUDAPT_CUDA(cudaSetDevice(device_));
    film_.download(film);
  }

  void read_image(Film& film, float* rgba) override {
    if (film_.empty()) return Backend::read_image(film, rgba);
    CUDAPT_CUDA(cudaSetDevice(device_));
    film_.read_image(film, rgba);
  }

 private:
  // Every pixel of tiles in order, on the device once per tile layout (passes reuse it), and where
  // each tile's pixels begin (one entry more than tiles).
  void upload_pixels(const std::vector<TileRect>& tiles) {
    if (tiles == pixel_tiles_) return;
    std::vector<uint2> pixels;
    tile_pixel_begin_.assign(1, 0);
    for (const TileRect& r : tiles) {
      for (uint32_t y = r.y; y < r.y + r.h; ++y)
        for (uint32_t x = r.x; x < r.x + r.w; ++x) pixels.push_back(make_uint2(x, y));
      tile_pixel_begin_.push_back(pixels.size());
    }
    pixel_tiles_.clear();  // a failed upload must not leave the layout looking current
    pixels_.upload(pixels);
    pixel_tiles_ = tiles;
  }

  uint64_t batch_jobs_for(const RenderSettings& settings) const { return refills(settings) ? kRefillJobs : kBatchPaths; }

  // Samples [sample_begin, sample_begin + samples) of pixels[0, pixel_count), in batches of about batch_jobs
  // paths: split by samples, and a list too large for one batch (one huge tile) by pixels too.
  void render_pixels(const RenderSettings& settings, const uint2* pixels, size_t pixel_count, uint32_t sample_begin,
                     uint32_t samples, const std::atomic<bool>& cancel, BackendCounters& counters) {
    if (samples == 0 || pixel_count == 0) return;
    uint64_t batch_jobs = batch_jobs_for(settings);
    uint32_t sample_chunk = uint32_t(std::min<uint64_t>(samples, batch_jobs));
    uint32_t pixels_per_batch = uint32_t(std::max<uint64_t>(1, batch_jobs / sample_chunk));
    for (uint32_t s0 = 0; s0 < samples && !cancel; s0 += sample_chunk) {
      uint32_t s_count = std::min(sample_chunk, samples - s0);
      for (size_t p0 = 0; p0 < pixel_count && !cancel; p0 += pixels_per_batch) {
        uint32_t p_count = uint32_t(std::min<size_t>(pixels_per_batch, pixel_count - p0));
        run_batch(settings, BatchJobs{pixels + p0, sample_begin + s0, s_count, p_count * s_count}, cancel, counters);
      }
    }
  }

  // Path refill needs the live paths at the front after every bounce, so it runs with compaction only.
  static bool refills(const RenderSettings& settings) { return settings.path_refill && settings.stream_compaction; }

  // A batch's schedule, fixed when it starts, and the launch bound the bounce loop lowers.
  struct Batch {
    const RenderSettings& settings;
    BatchJobs jobs;
    uint32_t slots;     // one per job, or with path refill at most kBatchPaths that take the jobs in turn
    bool refill;
    uint32_t features;  // the kernels' variant
    bool queues;        // material queues
    uint32_t bound;     // launches cover positions [0, bound): at least the live count on the device
  };

  void run_batch(const RenderSettings& settings, const BatchJobs& jobs, const std::atomic<bool>& cancel,
                 BackendCounters& counters) {
    bool refill = refills(settings) && jobs.count > kBatchPaths;
    uint32_t slots = refill ? uint32_t(kBatchPaths) : jobs.count;
    uint32_t f = settings.kernel_specialization ? features_ : kFeatureAll;
    // Queues pay only where both kinds of surface may be hit.
    Batch batch{settings, jobs, slots, refill, f, settings.material_queues && (f & kFeatureSpecular) != 0, slots};
    state_.reserve(slots, records_passes(settings), refill, jobs.count);
    generate(batch);
    uint32_t bounces = trace_bounces(batch, cancel);
    // A cancelled refill batch has jobs that never started (no sample to add): it leaves the film alone.
    bool complete = !(refill && cancel);
    if (complete) accumulate(batch);
    CUDAPT_CUDA(cudaDeviceSynchronize());
    timer_.collect(counters);
    for (uint32_t b = 0; b < bounces; ++b) counters.segments += state_.traced_host(b);
    if (complete) counters.samples += jobs.count;
  }

  // The bounce loop; returns the bounces launched. The host reads bounce b's traced count while bounce
  // b + 1 already runs, so the GPU never waits for the host; the launch bound, compaction and the early
  // exit act on that one-bounce-old count.
  uint32_t trace_bounces(Batch& b, const std::atomic<bool>& cancel) {
    // Every max_segments bounces each slot has finished a path at least once, so refill has started every
    // job after max_segments x (jobs / slots) bounces, and those finish within max_segments more.
    uint32_t segments = max_segments(b.settings, (features_ & kFeatureSubsurface) != 0);
    uint32_t max_bounces = b.refill ? segments * ((b.jobs.count + b.slots - 1) / b.slots + 1) : segments;
    state_.reserve_bounces(max_bounces);
    uint32_t bounces = 0;
    bool refilling = b.refill;  // jobs remain, as far as the host knows (a bounce late)
    int64_t last_refill = -1;
    for (uint32_t bounce = 0; bounce < max_bounces && !cancel; ++bounce) {
      intersect(b, bounce);
      if (b.settings.sort_by_material) sort_by_material(b);
      std::array<Queue, 2> work = split_work(b);
      shade(b, work);
      if (scene_.view().lights.count > 0 && b.settings.next_event_estimation) trace_shadows(b, work);
      if (refilling) {
        refill_slots(b);
        last_refill = bounce;
      }
      state_.end_bounce(bounce, refilling);
      bounces = bounce + 1;
      if (bounce == 0) continue;
      state_.wait_bounce(bounce - 1);
      if (refilling) {
        // The refill of bounce - 1 started the last jobs: the one launched above retires slots only.
        if (state_.next_job_host(bounce - 1) >= b.jobs.count) refilling = false;
        continue;
      }
      uint32_t traced = uint32_t(state_.traced_host(bounce - 1));
      if (traced == 0) break;  // bounce `bounce` had nothing to do either
      // Compaction costs a partition: worth it only once enough slots are idle. After it, the live
      // paths are at most those that traced bounce - 1, unless a refill started more after that.
      if (b.settings.stream_compaction && double(traced) < b.settings.compaction_threshold * double(b.bound)) {
        compact(b.bound, false);
        if (last_refill < int64_t(bounce) - 1) b.bound = traced;
      }
    }
    return bounces;
  }

  void generate(const Batch& b) {
    timer_.begin(kStageGenerate);
    dispatch_generate(b.features, [&](auto F) {
      generate_kernel<F.value><<<blocks_for(b.slots), kBlock>>>(scene_.view(), b.settings, b.jobs, b.slots, state_.view());
    });
    CUDAPT_CUDA_LAUNCH("generate_kernel");
    timer_.end();
  }

  void intersect(const Batch& b, uint32_t bounce) {
    timer_.begin(kStageIntersect);
    dispatch_intersect(b.features, [&](auto F) {
      intersect_kernel<F.value><<<blocks_for(b.bound), kBlock>>>(scene_.view(), b.bound, state_.view(),
                                                                 state_.traced(bounce), b.queues);
    });
    CUDAPT_CUDA_LAUNCH("intersect_kernel");
    timer_.end();
  }

  // The positions [0, bound) ordered by the material each hit (finished slots last), over the whole
  // bound or inside windows of sort_window positions.
  void sort_by_material(const Batch& b) {
    timer_.begin(kStageSort);
    auto policy = thrust::cuda::par_nosync;
    Wavefront w = state_.view();
    uint32_t window = b.settings.sort_window;
    if (window > 0 && window < b.bound) {
      unsigned long long* keys = state_.wide_keys();
      window_keys_kernel<<<blocks_for(b.bound), kBlock>>>(b.bound, window, w.keys, keys);
      CUDAPT_CUDA_LAUNCH("window_keys_kernel");
      thrust::stable_sort_by_key(policy, keys, keys + b.bound, w.indices);
    } else {
      thrust::stable_sort_by_key(policy, w.keys, w.keys + b.bound, w.indices);
    }
    CUDAPT_CUDA_LAUNCH("thrust::stable_sort_by_key");
    timer_.end();
  }

  // What shading and shadows run over: every slot up to the live count, or with material queues the
  // live paths of each queue (the second entry's count null when there is one).
  std::array<Queue, 2> split_work(const Batch& b) {
    if (!b.queues) return {state_.live_paths(), Queue{nullptr, nullptr}};
    timer_.begin(kStageQueue);
    std::array<Queue, 2> queues = state_.split_queues(b.bound);
    timer_.end();
    return queues;
  }

  // The features each queue's kernel is compiled for: the diffuse queue's lack the specular code.
  uint32_t work_features(const Batch& b, size_t queue) const {
    return b.queues && queue == 0 ? b.features & ~(kFeatureSpecular | kFeaturePrograms | kFeatureSubsurface)
                                  : b.features;
  }

  void shade(const Batch& b, const std::array<Queue, 2>& work) {
    timer_.begin(kStageShade);
    for (size_t q = 0; q < work.size(); ++q) {
      if (!work[q].count) continue;
      dispatch_shade(work_features(b, q), [&](auto F) {
        shade_kernel<F.value><<<blocks_for(b.bound), kBlock>>>(scene_.view(), b.settings, work[q], state_.view());
      });
      CUDAPT_CUDA_LAUNCH("shade_kernel");
    }
    timer_.end();
  }

  void trace_shadows(const Batch& b, const std::array<Queue, 2>& work) {
    timer_.begin(kStageShadow);
    for (const Queue& q : work) {
      if (!q.count) continue;
      auto launch = [&](auto F) {
        shadow_kernel<F.value><<<blocks_for(b.bound), kBlock>>>(scene_.view(), b.settings, q, state_.view());
      };
      // See-through surfaces need the shader interpreter in the shadow kernel: one generic variant.
      if (scene_.view().see_through_materials) launch(std::integral_constant<uint32_t, kFeatureAll>());
      else dispatch_intersect(b.features, launch);
      CUDAPT_CUDA_LAUNCH("shadow_kernel");
    }
    timer_.end();
  }

  // Path refill: the finished slots, compacted behind the live ones in slot order, keep their samples and
  // start the next jobs.
  void refill_slots(const Batch& b) {
    compact(b.bound, true);
    timer_.begin(kStageRefill);
    dispatch_generate(b.features, [&](auto F) {
      refill_kernel<F.value><<<blocks_for(b.bound), kBlock>>>(scene_.view(), b.settings, b.jobs, b.bound, state_.view());
    });
    CUDAPT_CUDA_LAUNCH("refill_kernel");
    refill_advance_kernel<<<1, 1>>>(b.jobs.count, b.bound, state_.view());
    CUDAPT_CUDA_LAUNCH("refill_advance_kernel");
    timer_.end();
  }

  void compact(uint32_t bound, bool slot_order) {
    timer_.begin(kStageCompact);
    state_.compact(bound, slot_order);
    timer_.end();
  }

  // The batch's samples into the film, each pixel's in sample order (refill first keeps the last paths').
  void accumulate(const Batch& b) {
    if (b.refill) {
      retire_kernel<<<blocks_for(b.slots), kBlock>>>(b.settings, b.slots, state_.view());
      CUDAPT_CUDA_LAUNCH("retire_kernel");
    }
    timer_.begin(kStageAccumulate);
    uint32_t pixel_count = b.jobs.count / b.jobs.sample_count;
    accumulate_kernel<<<blocks_for(pixel_count), kBlock>>>(b.settings, pixel_count, b.jobs.sample_count, b.jobs.pixels,
                                                           state_.view(), film_.target());
    CUDAPT_CUDA_LAUNCH("accumulate_kernel");
    timer_.end();
  }

  int device_;
  std::string name_;
  uint32_t features_ = kFeatureAll;
  DeviceScene scene_;
  DeviceFilm film_;
  WavefrontState state_;
  StageTimer timer_;
  std::vector<TileRect> pixel_tiles_;  // the tile layout pixels_ holds
  std::vector<size_t> tile_pixel_begin_;
  DeviceBuffer<uint2> pixels_;
};

}  // namespace

std::unique_ptr<Backend> make_cuda_backend(int device) { return std::make_unique<CudaBackend>(device); }

TraceTiming cuda_trace_rays(Scene& scene, const std::vector<Ray>& rays, bool any_hit, int repeats,
                            std::vector<float>& t) {
  std::string why;
  if (!cuda_available(why)) throw DeviceError("cuda: " + why);
  const SceneView& view = scene.prepare();
  CudaBackend backend(0);
  backend.upload(scene, view);
  return backend.trace_rays(rays, any_hit, repeats, t);
}

}  // namespace cudapt
