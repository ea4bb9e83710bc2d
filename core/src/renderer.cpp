#include "renderer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <system_error>
#include <type_traits>

#include <cudapt/adaptive.h>

#include "cpu/cpu_backend.h"
#include "cuda/cuda_backend.h"
#include "cuda/cuda_device.h"
#include "multi_backend.h"
#include "errors.h"

namespace cudapt {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::vector<TileRect> make_tiles(uint32_t width, uint32_t height, uint32_t size) {
  std::vector<TileRect> tiles;
  for (uint32_t y = 0; y < height; y += size)
    for (uint32_t x = 0; x < width; x += size)
      tiles.push_back(TileRect{x, y, std::min(size, width - x), std::min(size, height - y)});
  return tiles;
}

// Film memory is 32 bytes a pixel; refuse requests that cannot be held before allocating anything.
constexpr uint64_t kMaxFilmPixels = uint64_t(1) << 30;
// Samples before a target error is first checked: fewer halves describe the error too poorly.
constexpr uint32_t kFirstErrorCheck = 16;
// A poll waits at most a day (an infinite or huge timeout would overflow the clock's arithmetic).
constexpr double kMaxPollSeconds = 86400.0;

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// A numeric setting within its declared range (settings.h), a float finite; bool and enum settings pass.
template <typename T>
void check_range(const char* name, T value, double lo, double hi) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    double v = double(value);
    if (!std::isfinite(v))
      throw SceneError(std::string("settings: ") + name + " must be a finite number, got " + number_text(v));
    if (v < lo)
      throw SceneError(std::string("settings: ") + name + " must be at least " + number_text(lo) + ", got " +
                       number_text(v));
    if (v > hi)
      throw SceneError(std::string("settings: ") + name + " must be at most " + number_text(hi) + ", got " +
                       number_text(v));
  }
}

}  // namespace

void validate_settings(const RenderSettings& s) {
  if (s.width == 0 || s.height == 0)
    throw SceneError("settings: resolution must be at least 1x1, got " + std::to_string(s.width) + "x" +
                     std::to_string(s.height));
  if (uint64_t(s.width) * s.height > kMaxFilmPixels)
    throw SceneError("settings: resolution " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                     " exceeds the limit of " + std::to_string(kMaxFilmPixels) + " pixels");
#define CUDAPT_CHECK_SETTING(type, name, value, lo, hi, label, help) check_range(#name, s.name, lo, hi);
  CUDAPT_RENDER_SETTINGS(CUDAPT_CHECK_SETTING)
#undef CUDAPT_CHECK_SETTING
  if (s.cuda_device_count > RenderSettings::kMaxDevices)
    throw SceneError("settings: at most " + std::to_string(RenderSettings::kMaxDevices) + " CUDA devices");
}

std::unique_ptr<Backend> make_backend(const RenderSettings& settings, std::string& message) {
  message.clear();
  if (settings.device != DeviceKind::kCpu) {
    std::string why;
    if (cuda_available(why)) {
      int visible = int(cuda_devices().size());
      std::vector<int> chosen(settings.cuda_devices, settings.cuda_devices + settings.cuda_device_count);
      if (chosen.empty())
        for (int d = 0; d < visible; ++d) chosen.push_back(d);
      for (int d : chosen)
        if (d < 0 || d >= visible)
          throw DeviceError("device cuda:" + std::to_string(d) + ": no such device (" + std::to_string(visible) +
                            " visible: cuda:0 to cuda:" + std::to_string(visible - 1) + ")");
      if (chosen.size() == 1) return make_cuda_backend(chosen[0]);
      std::vector<std::unique_ptr<Backend>> devices;
      for (int d : chosen) devices.push_back(make_cuda_backend(d));
      return std::make_unique<MultiBackend>(std::move(devices));
    }
    if (settings.device == DeviceKind::kCuda) throw DeviceError("device cuda: " + why);
    message = "device auto: no CUDA device (" + why + "); using the CPU";
  }
  unsigned threads = settings.threads ? settings.threads : std::max(1u, std::thread::hardware_concurrency());
  std::unique_ptr<CpuBackend> cpu;
  try {
    cpu = std::make_unique<CpuBackend>(threads, settings.embree);
  } catch (const std::system_error& e) {
    throw DeviceError(std::string("cpu: could not start a single worker thread (") + e.what() + ")");
  }
  if (!cpu->shortfall().empty()) message += (message.empty() ? "" : "; ") + cpu->shortfall();
  return cpu;
}

Renderer::~Renderer() {
  cancel();
  finish_thread();
}

void Renderer::finish_thread() {
  if (thread_.joinable()) thread_.join();
  if (scene_) {
    scene_->release();
    scene_.reset();
  }
}

void Renderer::start(std::shared_ptr<Scene> scene, const RenderSettings& settings) {
  start(std::move(scene), settings, nullptr);
}

void Renderer::start(std::shared_ptr<Scene> scene, const RenderSettings& settings, std::unique_ptr<Backend> backend) {
  if (running()) throw SceneError("renderer: a render is already running; cancel() or wait() first");
  finish_thread();
  validate_settings(settings);
  if (!scene) throw SceneError("renderer: no scene");
  std::string message;
  if (!backend) backend = make_backend(settings, message);
  auto prepare_start = std::chrono::steady_clock::now();
  const SceneView& view = scene->prepare(backend->shared_bvh_below());
  double prepare_seconds = seconds_since(prepare_start);
  auto upload_start = std::chrono::steady_clock::now();
  backend->upload(*scene, view);
  double upload_seconds = seconds_since(upload_start);

  settings_ = settings;
  if (settings.adaptive_sampling && !backend->adapts())
    message += std::string(message.empty() ? "" : "; ") + "adaptive sampling runs on one device at a time: with " +
               backend->name() + " every pixel takes every sample";
  message_ = message;
  backend_ = std::move(backend);
  try {
    film_ = std::make_unique<Film>(settings.width, settings.height, records_passes(settings), settings.film_transparent,
                                   settings.exposure);
  } catch (const std::bad_alloc&) {
    backend_.reset();
    double gib = double(settings.width) * settings.height * Film::bytes_per_pixel(records_passes(settings)) /
                 double(1ull << 30);
    throw DeviceError("not enough memory for a " + std::to_string(settings.width) + "x" +
                      std::to_string(settings.height) + " film (" + std::to_string(int(gib + 0.5)) + " GiB)");
  }
  counters_.samples = 0;
  counters_.segments = 0;
  for (auto& ns : counters_.stage_ns) ns = 0;
  cancel_ = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
    passes_snapshot_.clear();
    error_ = nullptr;
    done_ = false;
    stats_ = RenderStatistics();
    stats_.device = backend_->name();
    stats_.samples_total = uint64_t(settings.width) * settings.height * settings.samples;
    stats_.pixels_sampling = uint64_t(settings.width) * settings.height;
    stats_.seconds_prepare = prepare_seconds;
    stats_.seconds_upload = upload_seconds;
  }
  scene->acquire();
  scene_ = std::move(scene);
  start_time_ = std::chrono::steady_clock::now();
  try {
    thread_ = std::thread([this] { run(); });
  } catch (const std::system_error& e) {  // the workers took what the system allows (a memory or process limit)
    scene_->release();
    scene_.reset();
    backend_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    throw DeviceError(std::string("could not start the render thread (") + e.what() + "); ask for fewer threads");
  }
}

void Renderer::push(TileUpdate update) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stats_.seconds_first_update == 0.0) stats_.seconds_first_update = seconds_since(start_time_);
  queue_.push_back(std::move(update));
  cv_.notify_all();
}

void Renderer::run() {
  try {
    std::vector<TileRect> tiles = make_tiles(settings_.width, settings_.height, settings_.tile_size);
    auto read = [&](const TileRect& r, uint32_t spp) {
      TileUpdate u{r, std::vector<float>(size_t(r.w) * r.h * 4), spp};
      film_->read(r, u.rgba.data());
      return u;
    };
    // A time limit needs whole-frame passes: each is sized by the time a sample has taken so far, so the
    // render ends within a sample's time of the limit.
    const double limit = settings_.time_limit;
    // Adaptive sampling needs them too: passes end where its checks run.
    AdaptiveSchedule adaptive = adaptive_schedule(settings_);
    adaptive.use = adaptive.use && backend_->adapts();
    // And a target error: the estimate is taken between passes.
    const double target = settings_.target_error;
    if (settings_.progressive || limit > 0.0 || adaptive.use || target > 0.0) {
      // Passes of 1, 1, 2, 4, ... samples (at most 64): a first image fast, little overhead later.
      uint32_t done = 0, pass = 1;
      uint32_t check = adaptive.use ? adaptive.next_check(0) : settings_.samples;
      uint64_t active = uint64_t(settings_.width) * settings_.height;
      uint32_t wanted = settings_.samples;  // with a target error: the samples it is predicted to need
      bool reached = false;
      while (done < settings_.samples && !cancel_ && active > 0 && !reached) {
        uint32_t end = std::min({settings_.samples, done + pass, check, std::max(wanted, done + 1)});
        if (limit > 0.0 && done > 0) {
          double elapsed = seconds_since(start_time_), per_sample = elapsed / done;
          double fits = std::floor((limit - elapsed) / per_sample + 0.5);  // the nearest whole-sample end
          if (fits < 1.0) break;
          end = uint32_t(std::min<double>(end, done + fits));
        }
        backend_->render(tiles, done, end, settings_, *film_, cancel_, counters_, nullptr);
        if (cancel_) break;
        done = end;
        if (adaptive.use && done == check && done < settings_.samples) {
          active = backend_->update_convergence(*film_, adaptive.threshold);
          check = adaptive.next_check(done);
          std::lock_guard<std::mutex> lock(mutex_);
          stats_.pixels_sampling = active;
          // What is left is the pixels still sampling, so progress reads true.
          stats_.samples_total = counters_.samples.load() + active * uint64_t(settings_.samples - done);
        }
        if (target > 0.0 && done >= kFirstErrorCheck && done < settings_.samples) {
          backend_->download(*film_);  // a device backend's film, for the estimate
          double error = film_->error_estimate();
          reached = error <= target;
          // relMSE falls as 1 / samples: the count predicted to reach the target.
          wanted = uint32_t(std::min<double>(settings_.samples, std::ceil(done * error / target)));
        }
        TileUpdate update{TileRect{0, 0, settings_.width, settings_.height},
                          std::vector<float>(size_t(settings_.width) * settings_.height * 4), done};
        backend_->read_image(*film_, update.rgba.data());
        if (settings_.progressive && film_->has_passes()) snapshot_passes();
        push(std::move(update));
        {
          std::lock_guard<std::mutex> lock(mutex_);
          stats_.passes_done++;
        }
        if (done > 1) pass = std::min(pass * 2, 64u);
      }
    } else {
      backend_->render(tiles, 0, settings_.samples, settings_, *film_, cancel_, counters_,
                       [&](size_t i) { push(read(tiles[i], settings_.samples)); });
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.passes_done = cancel_ ? 0 : 1;
    }
    backend_->download(*film_);
    double error = film_->error_estimate();
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.error_estimate = error;
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.seconds_render = seconds_since(start_time_);
  stats_.cancelled = cancel_.load();
  stats_.finished = !error_ && !stats_.cancelled;
  done_ = true;
  cv_.notify_all();
}

std::vector<TileUpdate> Renderer::poll(double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  auto deadline = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(std::clamp(timeout_s, 0.0, kMaxPollSeconds)));
  cv_.wait_until(lock, deadline, [&] { return !queue_.empty() || done_; });
  std::vector<TileUpdate> out(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
  queue_.clear();
  if (out.empty() && done_ && error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
  return out;
}

void Renderer::cancel() { cancel_ = true; }

void Renderer::wait() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return done_; });
  }
  finish_thread();
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

bool Renderer::running() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !done_;
}

RenderStatistics Renderer::statistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  RenderStatistics s = stats_;
  s.samples_done = counters_.samples.load();
  s.segments = counters_.segments.load();
  for (int k = 0; k < kStageCount; ++k) s.stage_seconds[k] = double(counters_.stage_ns[k].load()) * 1e-9;
  s.dropped_samples = film_ ? film_->dropped() : 0;
  if (backend_) s.device_samples = backend_->samples_per_device();
  s.elapsed = done_ ? s.seconds_render : seconds_since(start_time_);
  return s;
}

void Renderer::snapshot_passes() {
  std::vector<float> passes(size_t(film_->width()) * film_->height() * kPassFloats);
  backend_->download(*film_);  // a device backend's film
  film_->read_passes(TileRect{0, 0, film_->width(), film_->height()}, passes.data());
  std::lock_guard<std::mutex> lock(mutex_);
  passes_snapshot_ = std::move(passes);
}

std::vector<float> Renderer::passes() const {
  if (!film_ || !film_->has_passes()) return {};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!done_) return passes_snapshot_;  // the film is being written: the newest pass's copy
  }
  std::vector<float> out(size_t(film_->width()) * film_->height() * kPassFloats);
  film_->read_passes(TileRect{0, 0, film_->width(), film_->height()}, out.data());
  return out;
}

std::vector<uint32_t> Renderer::sample_counts() const { return film_ ? film_->sample_counts() : std::vector<uint32_t>{}; }

std::vector<float> Renderer::noise() const { return film_ ? film_->pixel_errors() : std::vector<float>{}; }

std::vector<float> Renderer::image() const {
  if (!film_) return {};
  std::vector<float> out(size_t(film_->width()) * film_->height() * 4);
  film_->read(TileRect{0, 0, film_->width(), film_->height()}, out.data());
  return out;
}

}  // namespace cudapt
