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
#include <memory>

#include "../scene.h"
#include "adaptive_kernels.cuh"
#include "cuda_backend.h"
#include "cuda_check.h"
#include "cuda_device.h"
#include "device_buffer.h"
#include "device_texture.h"
#include "path_partition.cuh"
#include "soa_buffer.h"
#include "stage_timer.h"
#include "wavefront_kernels.cuh"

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

  ~CudaBackend() override {
    for (cudaEvent_t e : bounce_done_) cudaEventDestroy(e);
  }

  std::string name() const override { return name_; }

  void upload(const Scene& scene, const SceneView& host) override {
    CUDAPT_CUDA(cudaSetDevice(device_));
    view_ = host;
    features_ = feature_mask(scene.features());
    tlas_.upload(scene.top_level_nodes());
    instances_.upload(host.instances, host.instance_count);
    instance_info_.upload(host.instance_info, host.instance_count);
    std::vector<MeshView> meshes(host.mesh_count);
    mesh_nodes_.resize(host.mesh_count);
    mesh_vertices_.resize(host.mesh_count);
    mesh_normals_.resize(host.mesh_count);
    mesh_slots_.resize(host.mesh_count);
    mesh_uvs_.resize(host.mesh_count);
    mesh_attribute_data_.resize(host.mesh_count);
    mesh_attributes_.resize(host.mesh_count);
    for (uint32_t m = 0; m < host.mesh_count; ++m) {
      const MeshData& data = scene.meshes()[m];
      mesh_nodes_[m].upload(data.nodes);
      mesh_vertices_[m].upload(data.vertices);
      mesh_slots_[m].upload(data.slots);
      if (data.smooth) mesh_normals_[m].upload(data.normals);
      mesh_uvs_[m].upload(data.uvs);
      meshes[m] = host.meshes[m];
      meshes[m].nodes = mesh_nodes_[m].data();
      meshes[m].vertices = mesh_vertices_[m].data();
      meshes[m].normals = data.smooth ? mesh_normals_[m].data() : nullptr;
      meshes[m].uvs = data.uvs.empty() ? nullptr : mesh_uvs_[m].data();
      meshes[m].material_slots = mesh_slots_[m].data();
      // Attributes: each one's corners, then the table of (id, pointer) the programs search.
      mesh_attribute_data_[m].resize(data.attributes.size());
      std::vector<MeshAttribute> attributes;
      for (size_t a = 0; a < data.attributes.size(); ++a) {
        mesh_attribute_data_[m][a].upload(data.attributes[a].second);
        attributes.push_back(MeshAttribute{data.attributes[a].first, 0, mesh_attribute_data_[m][a].data()});
      }
      mesh_attributes_[m].upload(attributes);
      meshes[m].attributes = mesh_attributes_[m].data();
    }
    meshes_.upload(meshes);
    materials_.upload(host.materials, host.material_count);
    slots_.upload(scene.material_slot_table());
    program_code_.upload(host.programs.code, host.programs.code_size);
    program_constants_.upload(host.programs.constants, host.programs.constant_count);
    view_.programs.code = program_code_.data();
    view_.programs.constants = program_constants_.data();
    view_.tlas_nodes = tlas_.data();
    view_.instances = instances_.data();
    view_.instance_info = instance_info_.data();
    view_.meshes = meshes_.data();
    view_.materials = materials_.data();
    view_.material_slots = slots_.data();
    view_.environment.marginal_cdf = nullptr;
    view_.environment.conditional_cdf = nullptr;
    view_.environment.image.pixels = nullptr;
    view_.environment.image.texture = 0;
    if (host.has_environment_map) view_.environment.image = env_image_.upload(host.environment.image);
    // Only the textures some instance's material uses go to the device; the others stay empty views.
    std::vector<bool> used = scene.used_textures();
    textures_ = std::vector<DeviceTexture>(host.texture_count);
    std::vector<TextureView> texture_views(host.texture_count, TextureView{});
    for (uint32_t t = 0; t < host.texture_count; ++t)
      if (used[t]) texture_views[t] = textures_[t].upload(host.textures[t]);
    texture_views_.upload(texture_views);
    view_.textures = texture_views_.data();
    const EnvironmentDistribution& distribution = scene.environment_distribution();
    if (!distribution.empty()) {
      env_marginal_.upload(distribution.marginal);
      env_conditional_.upload(distribution.conditional);
      view_.environment.marginal_cdf = env_marginal_.data();
      view_.environment.conditional_cdf = env_conditional_.data();
    }
    lights_.upload(scene.lights());
    light_table_.upload(scene.light_table());
    light_tree_.upload(scene.light_tree().nodes);
    light_tree_paths_.upload(scene.light_tree().paths);
    triangle_lights_.upload(scene.triangle_lights());
    view_.lights.lights = lights_.data();
    view_.lights.alias = light_table_.data();
    view_.lights.tree = light_tree_.data();
    view_.lights.tree_paths = light_tree_paths_.data();
    view_.lights.triangle_lights = triangle_lights_.data();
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
      if (any_hit) trace_kernel<true><<<blocks_for(n), kBlock>>>(view_, n, d_rays.data(), d_t.data());
      else trace_kernel<false><<<blocks_for(n), kBlock>>>(view_, n, d_rays.data(), d_t.data());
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
    ensure_film(film.width(), film.height(), records_passes(settings));
    upload_pixels(tiles);
    uint32_t samples = sample_end - sample_begin;
    if (adaptive_) {  // adaptive sampling has stopped some pixels: the others, in one chunk (passes have no tiles)
      render_pixels(settings, sampling_pixels_.data(), sampling_count_host_, sample_begin, samples, cancel, counters);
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
    size_t pixel_count = size_t(film_width_) * film_height_;
    if (!sums_.size() || pixels_.size() != pixel_count) return pixel_count;  // nothing rendered, or not every pixel
    uint32_t n = uint32_t(pixel_count);
    if (converged_.size() != pixel_count) {
      converged_.allocate(pixel_count);
      converged_.zero();
      stopped_.allocate(pixel_count);
      sampling_.allocate(pixel_count);
      sampling_pixels_.allocate(pixel_count);
      sampling_count_.allocate(1);
      size_t bytes = 0;
      select_sampling(nullptr, bytes, pixels_.data(), sampling_.data(), sampling_pixels_.data(), sampling_count_.data(), n);
      select_temp_.allocate(bytes);
    }
    convergence_kernel<<<blocks_for(n), kBlock>>>(n, sums_.data(), counts_.data(), half_sums_.data(),
                                                  half_counts_.data(), film.exposure(), threshold, converged_.data());
    CUDAPT_CUDA_LAUNCH("convergence_kernel");
    dilate_kernel<<<blocks_for(n), kBlock>>>(n, pixels_.data(), converged_.data(), film_width_, film_height_,
                                             stopped_.data(), sampling_.data());
    CUDAPT_CUDA_LAUNCH("dilate_kernel");
    std::swap(converged_, stopped_);
    size_t bytes = select_temp_.size();
    select_sampling(select_temp_.data(), bytes, pixels_.data(), sampling_.data(), sampling_pixels_.data(),
                    sampling_count_.data(), n);
    sampling_count_.download(&sampling_count_host_);
    adaptive_ = true;
    return sampling_count_host_;
  }

  // The device film into the host film's own storage (same size: ensure_film made it so).
  void download(Film& film) override {
    if (!sums_.size()) return;  // nothing rendered yet
    CUDAPT_CUDA(cudaSetDevice(device_));
    Film::Storage storage = film.storage();
    sums_.download(storage.sums);
    counts_.download(storage.counts);
    half_sums_.download(storage.half_sums);
    half_counts_.download(storage.half_counts);
    if (storage.pass_sums && pass_sums_.size()) pass_sums_.download(storage.pass_sums);
    download_dropped(film);
  }

  void read_image(Film& film, float* rgba) override {
    if (!sums_.size()) return Backend::read_image(film, rgba);  // nothing on the device yet
    CUDAPT_CUDA(cudaSetDevice(device_));
    size_t pixel_count = size_t(film_width_) * film_height_;
    if (image_.size() != pixel_count) {
      image_.allocate(pixel_count);
      image_host_.allocate(pixel_count);
    }
    const double* pass_sums = film.transparent() && pass_sums_.size() ? pass_sums_.data() : nullptr;
    mean_kernel<<<blocks_for(pixel_count), kBlock>>>(uint32_t(pixel_count), sums_.data(), counts_.data(), pass_sums,
                                                     film.exposure(), image_.data());
    CUDAPT_CUDA_LAUNCH("mean_kernel");
    // Into page-locked memory: a full-speed copy, then one host copy into the caller's image.
    CUDAPT_CUDA(cudaMemcpy(image_host_.data(), image_.data(), pixel_count * sizeof(float4), cudaMemcpyDeviceToHost));
    std::copy_n(&image_host_.data()->x, 4 * pixel_count, rgba);
    download_dropped(film);
  }

 private:
  void ensure_film(uint32_t width, uint32_t height, bool passes) {
    if (film_width_ == width && film_height_ == height && sums_.size() && (pass_sums_.size() > 0) == passes) return;
    film_width_ = width;
    film_height_ = height;
    sums_.allocate(size_t(width) * height * 3);
    counts_.allocate(size_t(width) * height);
    half_sums_.allocate(size_t(width) * height * 3);
    half_counts_.allocate(size_t(width) * height);
    dropped_.allocate(1);
    sums_.zero();
    counts_.zero();
    half_sums_.zero();
    half_counts_.zero();
    dropped_.zero();
    if (passes) {
      pass_sums_.allocate(size_t(width) * height * kPassFloats);
      pass_sums_.zero();
    } else {
      pass_sums_.release();
    }
  }

  void download_dropped(Film& film) {
    unsigned long long dropped = 0;
    dropped_.download(&dropped);
    film.set_dropped(dropped);
  }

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
        run_batch(settings, pixels + p0, p_count, sample_begin + s0, s_count, cancel, counters);
      }
    }
  }

  // Path refill needs the live paths at the front after every bounce, so it runs with compaction only.
  static bool refills(const RenderSettings& settings) { return settings.path_refill && settings.stream_compaction; }

  void run_batch(const RenderSettings& settings, const uint2* pixels, uint32_t pixel_count, uint32_t sample_begin,
                 uint32_t sample_count, const std::atomic<bool>& cancel, BackendCounters& counters) {
    BatchJobs jobs{pixels, sample_begin, sample_count, pixel_count * sample_count};
    // A slot per job, or with path refill at most kBatchPaths slots that take the jobs in turn.
    bool refill = refills(settings) && jobs.count > kBatchPaths;
    uint32_t n = refill ? uint32_t(kBatchPaths) : jobs.count;
    if (paths_.size() < n) {
      paths_.allocate(n);
      hits_.allocate(n);
      indices_.allocate(n);
      spare_indices_.allocate(n);
      live_.allocate(1);
      queues_.allocate(2 * n);
      queue_counts_.allocate(2);
      size_t bytes = 0, slot_bytes = 0, queue_bytes = 0;
      partition_alive(nullptr, bytes, indices_.data(), spare_indices_.data(), live_.data(), uint32_t(n), nullptr);
      partition_alive(nullptr, slot_bytes, all_slots(), spare_indices_.data(), live_.data(), uint32_t(n), nullptr);
      partition_queues(nullptr, queue_bytes, indices_.data(), queues_.data(), queues_.data() + n, queue_counts_.data(),
                       uint32_t(n), nullptr, nullptr);
      partition_temp_.allocate(std::max({bytes, slot_bytes, queue_bytes}));
      keys_.allocate(n);
      wide_keys_.allocate(n);
      alive_.allocate(n);
      found_.allocate(n);
      shadows_.allocate(n);
    }
    bool keep_passes = records_passes(settings);
    if (keep_passes && passes_.size() < n) passes_.allocate(n);
    PathPasses* passes = keep_passes ? passes_.data() : nullptr;
    RefillState refill_state{nullptr, nullptr, nullptr, nullptr};
    if (refill) {
      if (slot_job_.size() < n) slot_job_.allocate(n);
      if (results_.size() < jobs.count) results_.allocate(jobs.count);
      if (passes && job_passes_.size() < jobs.count) job_passes_.allocate(jobs.count);
      if (!next_job_.size()) next_job_.allocate(1);
      refill_state = {slot_job_.data(), next_job_.data(), results_.data(), passes ? job_passes_.data() : nullptr};
    }
    uint32_t f = settings.kernel_specialization ? features_ : kFeatureAll;
    // Queues pay only where both kinds of surface may be hit.
    bool queues = settings.material_queues && (f & kFeatureSpecular);
    StageTimer& timer = timer_;
    timer.begin(kStageGenerate);
    dispatch_generate(f, [&](auto F) {
      generate_kernel<F.value><<<blocks_for(n), kBlock>>>(view_, settings, jobs, n, paths_.span(), indices_.data(),
                                                          alive_.data(), live_.data(), passes, refill_state.slot_job,
                                                          refill_state.next_job);
    });
    CUDAPT_CUDA_LAUNCH("generate_kernel");
    timer.end();
    uint32_t bound = n;  // at least the live count on the device
    // Every max_segments bounces each slot has finished a path at least once, so refill has started every
    // job after max_segments x (jobs / slots) bounces, and those finish within max_segments more.
    uint32_t segments = max_segments(settings, (features_ & kFeatureSubsurface) != 0);
    uint32_t max_bounces = refill ? segments * ((jobs.count + n - 1) / n + 1) : segments;
    if (traced_.size() < max_bounces) {
      traced_.allocate(max_bounces);
      traced_host_.allocate(max_bounces);
      next_job_host_.allocate(max_bounces);
      while (bounce_done_.size() < max_bounces) {
        cudaEvent_t e;
        CUDAPT_CUDA(cudaEventCreateWithFlags(&e, cudaEventDisableTiming));
        bounce_done_.push_back(e);
      }
    }
    traced_.zero();
    // The host reads bounce b's traced count while bounce b + 1 already runs, so the GPU never waits
    // for the host; the launch bound, compaction and the early exit act on that one-bounce-old count.
    uint32_t bounces = 0;
    bool refilling = refill;  // jobs remain, as far as the host knows (a bounce late)
    int64_t last_refill = -1;
    for (uint32_t bounce = 0; bounce < max_bounces && !cancel; ++bounce) {
      timer.begin(kStageIntersect);
      dispatch_intersect(f, [&](auto F) {
        intersect_kernel<F.value><<<blocks_for(bound), kBlock>>>(view_, bound, live_.data(), indices_.data(),
                                                                 paths_.span(), hits_.span(), found_.data(),
                                                                 keys_.data(), alive_.data(), traced_.data() + bounce,
                                                                 queues);
      });
      CUDAPT_CUDA_LAUNCH("intersect_kernel");
      timer.end();
      if (settings.sort_by_material) {
        timer.begin(kStageSort);
        auto policy = thrust::cuda::par_nosync;
        if (settings.sort_window > 0 && settings.sort_window < bound) {
          window_keys_kernel<<<blocks_for(bound), kBlock>>>(bound, settings.sort_window, keys_.data(), wide_keys_.data());
          CUDAPT_CUDA_LAUNCH("window_keys_kernel");
          thrust::stable_sort_by_key(policy, wide_keys_.data(), wide_keys_.data() + bound, indices_.data());
        } else {
          thrust::stable_sort_by_key(policy, keys_.data(), keys_.data() + bound, indices_.data());
        }
        CUDAPT_CUDA_LAUNCH("thrust::stable_sort_by_key");
        timer.end();
      }
      // Each step below runs over (count on the device, index list) pairs: every slot up to the live
      // count, or with queues the live paths of each queue, shaded by a kernel compiled for it.
      struct Work {
        uint32_t features;
        const uint32_t* count;
        const uint32_t* indices;
      };
      Work work[2] = {{f, live_.data(), indices_.data()}, {0, nullptr, nullptr}};
      if (queues) {
        timer.begin(kStageQueue);
        size_t bytes = partition_temp_.size();
        uint32_t* diffuse_queue = queues_.data();
        uint32_t* specular_queue = queues_.data() + paths_.size();
        partition_queues(partition_temp_.data(), bytes, indices_.data(), diffuse_queue, specular_queue,
                         queue_counts_.data(), bound, alive_.data(), found_.data());
        CUDAPT_CUDA_LAUNCH("cub::DevicePartition::If (queues)");
        timer.end();
        work[0] = {f & ~(kFeatureSpecular | kFeaturePrograms | kFeatureSubsurface), queue_counts_.data(), diffuse_queue};
        work[1] = {f, queue_counts_.data() + 1, specular_queue};
      }
      timer.begin(kStageShade);
      for (const Work& w : work) {
        if (!w.count) continue;
        dispatch_shade(w.features, [&](auto F) {
          shade_kernel<F.value><<<blocks_for(bound), kBlock>>>(view_, settings, w.count, w.indices, paths_.span(),
                                                               hits_.span(), found_.data(), alive_.data(),
                                                               shadows_.span(), passes);
        });
        CUDAPT_CUDA_LAUNCH("shade_kernel");
      }
      timer.end();
      if (view_.lights.count > 0 && settings.next_event_estimation) {
        timer.begin(kStageShadow);
        for (const Work& w : work) {
          if (!w.count) continue;
          // See-through surfaces need the shader interpreter in the shadow kernel: one generic variant.
          auto launch = [&](auto F) {
            shadow_kernel<F.value><<<blocks_for(bound), kBlock>>>(view_, settings, w.count, w.indices, paths_.span(),
                                                                  shadows_.span());
          };
          if (view_.see_through_materials) launch(std::integral_constant<uint32_t, kFeatureAll>());
          else dispatch_intersect(f, launch);
          CUDAPT_CUDA_LAUNCH("shadow_kernel");
        }
        timer.end();
      }
      if (refilling) {
        compact(bound, true);
        timer.begin(kStageRefill);
        dispatch_generate(f, [&](auto F) {
          refill_kernel<F.value><<<blocks_for(bound), kBlock>>>(view_, settings, jobs, bound, live_.data(), indices_.data(),
                                                                paths_.span(), alive_.data(), passes, refill_state);
        });
        CUDAPT_CUDA_LAUNCH("refill_kernel");
        refill_advance_kernel<<<1, 1>>>(jobs.count, bound, live_.data(), next_job_.data());
        CUDAPT_CUDA_LAUNCH("refill_advance_kernel");
        timer.end();
        last_refill = bounce;
        CUDAPT_CUDA(cudaMemcpyAsync(next_job_host_.data() + bounce, next_job_.data(), sizeof(uint32_t),
                                    cudaMemcpyDeviceToHost));
      }
      CUDAPT_CUDA(cudaMemcpyAsync(traced_host_.data() + bounce, traced_.data() + bounce, sizeof(unsigned long long),
                                  cudaMemcpyDeviceToHost));
      CUDAPT_CUDA(cudaEventRecord(bounce_done_[bounce]));
      bounces = bounce + 1;
      if (bounce == 0) continue;
      CUDAPT_CUDA(cudaEventSynchronize(bounce_done_[bounce - 1]));
      if (refilling) {
        // The refill of bounce - 1 started the last jobs: the one launched above retires slots only.
        if (next_job_host_.data()[bounce - 1] >= jobs.count) refilling = false;
        continue;
      }
      uint32_t traced = uint32_t(traced_host_.data()[bounce - 1]);
      if (traced == 0) break;  // bounce `bounce` had nothing to do either
      // Compaction costs a partition: worth it only once enough slots are idle. After it, the live
      // paths are at most those that traced bounce - 1, unless a refill started more after that.
      if (settings.stream_compaction && double(traced) < settings.compaction_threshold * double(bound)) {
        compact(bound, false);
        if (last_refill < int64_t(bounce) - 1) bound = traced;
      }
    }
    // A cancelled refill batch has jobs that never started (no sample to add): it leaves the film alone.
    bool complete = !(refill && cancel);
    if (refill && complete) {
      retire_kernel<<<blocks_for(n), kBlock>>>(settings, n, paths_.span(), passes, refill_state);
      CUDAPT_CUDA_LAUNCH("retire_kernel");
    }
    if (complete) {
      timer.begin(kStageAccumulate);
      accumulate_kernel<<<blocks_for(pixel_count), kBlock>>>(settings, pixel_count, sample_count, pixels, paths_.span(),
                                                             refill ? results_.data() : nullptr, film_width_,
                                                             sums_.data(), counts_.data(), half_sums_.data(),
                                                             half_counts_.data(), dropped_.data(),
                                                             refill ? refill_state.job_passes : passes,
                                                             pass_sums_.data());
      CUDAPT_CUDA_LAUNCH("accumulate_kernel");
      timer.end();
    }
    CUDAPT_CUDA(cudaDeviceSynchronize());
    timer.collect(counters);
    for (uint32_t b = 0; b < bounces; ++b) counters.segments += traced_host_.data()[b];
    if (complete) counters.samples += jobs.count;
  }

  // The live paths to the front of indices_ (their count into live_), over positions [0, bound), in
  // their previous order or, with every slot in use (path refill), in slot order.
  void compact(uint32_t bound, bool slot_order) {
    timer_.begin(kStageCompact);
    size_t bytes = partition_temp_.size();
    if (slot_order)
      partition_alive(partition_temp_.data(), bytes, all_slots(), spare_indices_.data(), live_.data(), bound,
                      alive_.data());
    else
      partition_alive(partition_temp_.data(), bytes, indices_.data(), spare_indices_.data(), live_.data(), bound,
                      alive_.data());
    CUDAPT_CUDA_LAUNCH("cub::DevicePartition::If");
    std::swap(indices_, spare_indices_);
    timer_.end();
  }

  int device_;
  std::string name_;
  uint32_t features_ = kFeatureAll;
  SceneView view_{};
  DeviceBuffer<BvhNode> tlas_;
  DeviceBuffer<InstanceView> instances_;
  DeviceBuffer<InstanceInfo> instance_info_;
  std::vector<DeviceBuffer<BvhNode>> mesh_nodes_;
  std::vector<DeviceBuffer<vec3>> mesh_vertices_, mesh_normals_;
  std::vector<DeviceBuffer<uint32_t>> mesh_slots_;
  std::vector<DeviceBuffer<vec2>> mesh_uvs_;
  std::vector<std::vector<DeviceBuffer<vec4>>> mesh_attribute_data_;
  std::vector<DeviceBuffer<MeshAttribute>> mesh_attributes_;
  DeviceBuffer<MeshView> meshes_;
  DeviceBuffer<Material> materials_;
  DeviceBuffer<uint32_t> slots_;
  DeviceBuffer<uint32_t> program_code_;
  DeviceBuffer<vec4> program_constants_;
  DeviceTexture env_image_;
  std::vector<DeviceTexture> textures_;
  DeviceBuffer<TextureView> texture_views_;
  DeviceBuffer<float> env_marginal_, env_conditional_;
  DeviceBuffer<Light> lights_;
  DeviceBuffer<AliasEntry> light_table_;
  DeviceBuffer<LightTreeNode> light_tree_;
  DeviceBuffer<uint32_t> light_tree_paths_;
  DeviceBuffer<uint32_t> triangle_lights_;

  uint32_t film_width_ = 0, film_height_ = 0;
  DeviceBuffer<double> sums_;
  DeviceBuffer<double> pass_sums_;  // only when render passes are asked for
  DeviceBuffer<PathPasses> passes_;
  DeviceBuffer<uint32_t> counts_;
  DeviceBuffer<float> half_sums_;       // Film's half buffer: every other sample of each pixel
  DeviceBuffer<uint32_t> half_counts_;
  DeviceBuffer<unsigned long long> dropped_;

  DeviceBuffer<float4> image_;        // the streamed image (mean_kernel)
  PinnedBuffer<float4> image_host_;
  std::vector<TileRect> pixel_tiles_;  // the tile layout pixels_ holds
  std::vector<size_t> tile_pixel_begin_;
  DeviceBuffer<uint2> pixels_;
  // Adaptive sampling: per pixel (row-major) the converged flags and the next check's; per entry of pixels_
  // whether it still samples; those pixels, and their number (also on the host).
  DeviceBuffer<uint8_t> converged_, stopped_, sampling_;
  DeviceBuffer<uint2> sampling_pixels_;
  DeviceBuffer<uint32_t> sampling_count_;
  DeviceBuffer<uint8_t> select_temp_;
  uint32_t sampling_count_host_ = 0;
  bool adaptive_ = false;  // a check has run: render() takes sampling_pixels_ only
  SoaBuffer<PathState> paths_;
  SoaBuffer<Hit> hits_;
  DeviceBuffer<uint32_t> indices_, spare_indices_, keys_, alive_, found_;
  DeviceBuffer<uint32_t> live_;        // live slots at the front of indices_ (the rest are finished)
  DeviceBuffer<uint32_t> queues_;        // with material queues: the diffuse queue, then the specular one
  DeviceBuffer<uint32_t> queue_counts_;  // their lengths
  DeviceBuffer<char> partition_temp_;  // CUB's scratch for the partition, sized once per batch size
  SoaBuffer<ShadowRay> shadows_;
  DeviceBuffer<unsigned long long> wide_keys_;
  DeviceBuffer<unsigned long long> traced_;  // segments traced per bounce of the current batch
  PinnedBuffer<unsigned long long> traced_host_;
  // Path refill: each slot's job, the next job to start, and the finished jobs' samples.
  DeviceBuffer<uint32_t> slot_job_, next_job_;
  PinnedBuffer<uint32_t> next_job_host_;
  DeviceBuffer<vec3> results_;
  DeviceBuffer<PathPasses> job_passes_;
  std::vector<cudaEvent_t> bounce_done_;
  StageTimer timer_;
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
