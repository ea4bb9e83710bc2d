// Render settings: every speed/accuracy switch is a runtime field here (never a #define). The
// README's settings table gives each field's name in Python, on the CLI and in JSON.
#pragma once
#include "config.h"

namespace cudapt {

enum class FresnelModel : uint32_t { kExact = 0, kSchlick = 1 };
enum class DeviceKind : uint32_t { kAuto = 0, kCpu = 1, kCuda = 2 };
// kCis565 and kCis565FastHash: the seed's two ways of seeding a minstd LCG per path vertex, kept to be
// measured against (rng.h).
enum class Sampler : uint32_t { kIndependent = 0, kSobol = 1, kCis565 = 2, kCis565FastHash = 3 };

struct RenderSettings {
  uint32_t width = 512;
  uint32_t height = 512;
  uint32_t samples = 64;      // samples per pixel
  uint32_t max_depth = 8;     // path segments: 1 = emitters seen directly (= max_bounces + 2)
  // Per-lobe bounce limits counted as Cycles counts them: a path goes on from a vertex while it has made
  // at most this many bounces of each kind (the last bounce past a limit still collects emission).
  uint32_t max_diffuse_bounces = 1024;
  uint32_t max_glossy_bounces = 1024;       // mirror reflection and glass reflection
  uint32_t max_transmission_bounces = 1024; // refraction through glass
  uint32_t seed = 0;
  Sampler sampler = Sampler::kIndependent;  // independent hashed numbers, Owen-scrambled Sobol, or the seed's
  bool anti_aliasing = true;  // jitter inside the pixel; off = through the pixel centre
  bool depth_of_field = true; // use the camera's lens radius; off = pinhole
  bool russian_roulette = true;
  uint32_t rr_start_depth = 5;  // segments traced before roulette may end a path
  float rr_survival = 0.95f;    // survival probability = min(rr_survival, max throughput)
  FresnelModel fresnel = FresnelModel::kExact;
  float sample_clamp = 0.0f;
  bool multiscatter_ggx = true;  // add back the energy single-scattering GGX metal and glass lose (off: single scattering)
  bool next_event_estimation = true;  // sample a light at every non-delta vertex, MIS with the BSDF sample
  bool environment_sampling = true;   // world map sampled by luminance (off: uniform directions)  // largest component a sample may have (bounds fireflies, biased); 0 = off
  // Wavefront (CUDA) scheduling switches; the CPU's per-path loop has no use for them.
  bool stream_compaction = true;
  float compaction_threshold = 1.0f;  // compact once fewer than this fraction of the slots still trace (1: every bounce)
  bool sort_by_material = false;
  uint32_t sort_window = 0;  // sort within windows of this many paths (Cycles: 65536); 0 = the whole batch
  bool material_queues = false;  // shade paths that hit diffuse surfaces apart from the others, each with its own kernel
  bool path_refill = false;  // a finished path's slot takes the batch's next camera path (with compaction only)
  bool kernel_specialization = true;  // compile paths only for the scene's features (off: generic kernels)
  // Output: progressive passes of the whole frame, or finished tiles.
  bool progressive = true;
  bool render_passes = false;  // also Depth, Normal, Denoising Albedo and Denoising Normal (passes.h)
  // Blender's Film > Transparent: camera rays that miss add nothing, and each pixel's alpha is the share
  // of its camera rays that hit something (kept with the passes).
  bool film_transparent = false;
  uint32_t tile_size = 64;
  uint32_t threads = 0;  // CPU worker threads, 0 = every core
  DeviceKind device = DeviceKind::kAuto;
  // CUDA devices to render on together ("cuda:0,2"); 0 = every visible one. A device may be named twice
  // (two scene copies on one card: how one GPU tests the split).
  static constexpr uint32_t kMaxDevices = 16;
  uint32_t cuda_device_count = 0;
  int32_t cuda_devices[kMaxDevices] = {};
};

}  // namespace cudapt
