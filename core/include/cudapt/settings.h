// Render settings: every speed/accuracy switch is a runtime field here (never a #define), declared once in
// CUDAPT_RENDER_SETTINGS. The README's settings table gives each one's name in Python, on the CLI and in JSON.
#pragma once
#include "config.h"

namespace cudapt {

enum class FresnelModel : uint32_t { kExact = 0, kSchlick = 1 };
enum class DeviceKind : uint32_t { kAuto = 0, kCpu = 1, kCuda = 2 };
// kCis565 and kCis565FastHash: the seed's two ways of seeding a minstd LCG per path vertex, kept to be
// measured against (rng.h).
enum class Sampler : uint32_t { kIndependent = 0, kSobol = 1, kCis565 = 2, kCis565FastHash = 3 };
// What the host's denoiser (Python: cudapt.denoise, Intel Open Image Denoise) does with the guiding passes,
// and how hard it works: Cycles' Denoising Prefilter and Quality.
enum class DenoisePrefilter : uint32_t { kNone = 0, kFast = 1, kAccurate = 2 };
enum class DenoiseQuality : uint32_t { kHigh = 0, kBalanced = 1, kFast = 2 };
// The passes that guide the viewport's denoiser: Cycles' Denoising Input Passes.
enum class DenoiseInput : uint32_t { kRgb = 0, kRgbAlbedo = 1, kRgbAlbedoNormal = 2 };

// The choices of an enum setting, in the enum's order: the name is what Python, the CLI and JSON say, the
// label and help are what Blender shows.
struct SettingChoice {
  const char* name;
  const char* label;
  const char* help;
};
struct SettingChoices {
  const SettingChoice* items;
  uint32_t count;
};
inline constexpr SettingChoice kFresnelChoices[] = {
    {"exact", "Exact", "The dielectric Fresnel equations"},
    {"schlick", "Schlick", "Schlick's approximation: a little faster, up to 0.04 off near grazing angles"}};
inline constexpr SettingChoice kSamplerChoices[] = {
    {"independent", "Independent", "Hashed random numbers"},
    {"sobol", "Sobol-Burley", "Owen-scrambled Sobol points (Cycles' Sobol-Burley): less noise at low sample counts"},
    {"cis565", "CIS 565 LCG", "The seed's LCG seeded by utilhash"},
    {"cis565_fasthash", "CIS 565 LCG, packed hash",
     "The seed's LCG seeded by a hash of index + (iter << 16) + (depth << 8)"}};
inline constexpr SettingChoice kDeviceChoices[] = {
    {"auto", "Auto", "CUDA when a device exists, else the CPU"},
    {"cpu", "CPU", "Every core of this machine"},
    {"cuda", "CUDA", "Every NVIDIA GPU together, or those named as cuda:0,2"}};
inline constexpr SettingChoice kDenoisePrefilterChoices[] = {
    {"none", "None", "The albedo and normal passes go in as they are (use when they are noise-free)"},
    {"fast", "Fast", "The albedo and normal passes are denoised together with the image"},
    {"accurate", "Accurate", "The albedo and normal passes are denoised first, each on its own (Cycles' default)"}};
inline constexpr SettingChoice kDenoiseQualityChoices[] = {
    {"high", "High", "The best quality"},
    {"balanced", "Balanced", "Between speed and quality"},
    {"fast", "Fast", "The fastest"}};
inline constexpr SettingChoice kDenoiseInputChoices[] = {
    {"rgb", "None", "The image alone"},
    {"rgb_albedo", "Albedo", "The image guided by the albedo pass"},
    {"rgb_albedo_normal", "Albedo and Normal", "The image guided by the albedo and normal passes"}};
inline constexpr SettingChoices setting_choices(FresnelModel) { return {kFresnelChoices, 2}; }
inline constexpr SettingChoices setting_choices(DenoiseInput) { return {kDenoiseInputChoices, 3}; }
inline constexpr SettingChoices setting_choices(DenoisePrefilter) { return {kDenoisePrefilterChoices, 3}; }
inline constexpr SettingChoices setting_choices(DenoiseQuality) { return {kDenoiseQualityChoices, 3}; }
inline constexpr SettingChoices setting_choices(Sampler) { return {kSamplerChoices, 4}; }
inline constexpr SettingChoices setting_choices(DeviceKind) { return {kDeviceChoices, 3}; }

// Every render setting, once: X(type, name, default, minimum, maximum, label, help). The struct below and
// the bindings' fields, table and range checks are generated from this list; Python's table
// (cudapt.settings: CLI flags, JSON keys, Blender's properties, the README's table) is read from the
// bindings. Minimum and maximum bound numbers (unused for bool and enum settings). Depth: max_depth
// counts path segments (1 = emitters seen directly; Cycles' max bounces + 2). The per-kind bounce limits
// count as Cycles does: a path goes on from a vertex while it has made at most that many bounces of each
// kind (the last bounce past a limit still collects emission).
#define CUDAPT_RENDER_SETTINGS(X)                                                                                      \
  X(uint32_t, width, 512, 1, 65536, "Width", "image width in pixels")                                                  \
  X(uint32_t, height, 512, 1, 65536, "Height", "image height in pixels")                                               \
  X(uint32_t, samples, 64, 1, 1 << 24, "Samples", "samples per pixel")                                                 \
  X(uint32_t, max_depth, 8, 0, 1 << 20, "Max Depth",                                                                   \
    "path segments traced: 1 = emitters seen directly (= Cycles' max bounces + 2)")                                    \
  X(uint32_t, max_diffuse_bounces, 1024, 0, 1024, "Diffuse",                                                           \
    "diffuse bounces as Cycles counts them (Blender: scene.cycles' value)")                                            \
  X(uint32_t, max_glossy_bounces, 1024, 0, 1024, "Glossy", "mirror and glass reflections as Cycles counts them")       \
  X(uint32_t, max_transmission_bounces, 1024, 0, 1024, "Transmission", "refractions as Cycles counts them")            \
  X(uint32_t, max_transparent_bounces, 8, 0, 1024, "Transparent",                                                      \
    "see-through surfaces (Alpha, Transparent BSDF) a path or shadow ray passes before they block it, as Cycles' "     \
    "Transparent max bounces (not counted in max depth; Blender: scene.cycles' value)")                                \
  X(Sampler, sampler, Sampler::kSobol, 0, 0, "Sampler",                                                                \
    "random numbers: independent hashes, Owen-scrambled Sobol points (Cycles' Sobol-Burley, the default: less noise, " \
    "most where the integrand is smooth, as lens blur or a sun's penumbra), or the CIS 565 seed's LCG seeded by "      \
    "utilhash or by a hash of a packed sum (kept to be measured)")                                                     \
  X(uint32_t, seed, 0, 0, 4294967295.0, "Seed", "seed of the hashed random numbers")                                   \
  X(bool, anti_aliasing, true, 0, 0, "Anti-Aliasing",                                                                  \
    "jitter samples inside the pixel (off: through its centre; aliased edges)")                                        \
  X(bool, depth_of_field, true, 0, 0, "Depth of Field", "use the camera's lens (off: pinhole, everything sharp)")      \
  X(bool, russian_roulette, true, 0, 0, "Russian Roulette",                                                            \
    "end low-throughput paths at random, unbiased (off: trace to max depth)")                                          \
  X(uint32_t, rr_start_depth, 5, 0, 4096, "Roulette Start", "segments before roulette starts")                         \
  X(float, rr_survival, 0.95f, 0.001, 1, "Roulette Survival",                                                          \
    "survival probability cap: p = min(rr_survival, max throughput)")                                                  \
  X(FresnelModel, fresnel, FresnelModel::kExact, 0, 0, "Fresnel",                                                      \
    "dielectric Fresnel: exact equations or Schlick's approximation")                                                  \
  X(bool, multiscatter_ggx, true, 0, 0, "Multiscatter GGX",                                                            \
    "rough metal and glass keep the energy single-scattering GGX loses, as Cycles' Multiscatter GGX (off: single "     \
    "scattering, darker)")                                                                                             \
  X(bool, next_event_estimation, true, 0, 0, "Light Sampling",                                                         \
    "sample a light at every non-specular bounce, weighted by MIS (off: light only when a path hits an emitter; "      \
    "lamps then go dark)")                                                                                             \
  X(bool, light_tree, true, 0, 0, "Light Tree",                                                                       \
    "choose the light to sample by a tree that favours near lights facing the receiver, as Cycles' Light Tree (off: " \
    "by power alone; Blender: scene.cycles' value)")                                                                   \
  X(bool, environment_sampling, true, 0, 0, "World Importance Sampling",                                               \
    "sample the world map in proportion to its brightness (off: uniformly)")                                           \
  X(float, clamp_direct, 0.0f, 0, 3.4e38, "Direct Light",                                                             \
    "Cycles' Clamping > Direct Light: largest light a sample gathers at its first surface or sees directly "          \
    "(a channel sum of 3x this), fewer fireflies, biased darker; 0: off (Blender: scene.cycles' value)")             \
  X(float, clamp_indirect, 0.0f, 0, 3.4e38, "Indirect Light",                                                         \
    "Cycles' Clamping > Indirect Light: the same for light after more bounces (Blender: scene.cycles' value, 10 by " \
    "default); 0: off")                                                                                                \
  X(float, filter_glossy, 0.0f, 0, 3.4e38, "Filter Glossy",                                                          \
    "Cycles' Caustics > Filter Glossy: glossy surfaces an unlikely path (after diffuse or rough bounces) reaches "  \
    "are blurred towards roughness 0.7, the more the unlikelier, trading caustic noise for blur; 0: off "          \
    "(Blender: scene.cycles' value, 1 by default there)")                                                             \
  X(bool, caustics_reflective, true, 0, 0, "Reflective Caustics",                                                     \
    "Cycles' Caustics > Reflective: off, a surface a diffuse bounce reaches reflects no glossy light (metal, "     \
    "specular layers, glass reflection), fewer fireflies, darker (Blender: scene.cycles' value)")                   \
  X(bool, caustics_refractive, true, 0, 0, "Refractive Caustics",                                                     \
    "Cycles' Caustics > Refractive: off, no refraction where a diffuse bounce leads (Blender: scene.cycles' value)") \
  X(float, sample_clamp, 0.0f, 0, 3.4e38, "Sample Clamp",                                                              \
    "largest value a whole sample may add (fewer fireflies, biased darker); 0: off")                                   \
  X(float, time_limit, 0.0f, 0, 3.4e38, "Time Limit",                                                                 \
    "seconds of rendering (after the scene is built and uploaded) after which the render ends with the samples "     \
    "it has, as Cycles' Time Limit; renders in whole-frame passes sized to end on time; 0: off (Blender: "           \
    "scene.cycles' value)")                                                                                            \
  X(float, target_error, 0.0f, 0, 3.4e38, "Target Error",                                                             \
    "beyond Cycles: the render ends once the image's estimated relMSE (error_estimate, from its half buffers) is "  \
    "under this, checked after each pass from 16 samples on, the next pass sized as the error falls with 1 / "     \
    "samples; samples stay the cap; whole-frame passes; 0: off")                                                      \
  X(bool, adaptive_sampling, false, 0, 0, "Adaptive Sampling",                                                        \
    "Cycles' Noise Threshold checkbox: a pixel stops taking samples once its noise (its two half buffers' "         \
    "difference relative to its brightness) is under the threshold, checked every 16 samples after Min Samples; "  \
    "whole-frame passes; off: every pixel takes every sample (Blender: scene.cycles' value)")                        \
  X(float, adaptive_threshold, 0.01f, 0, 1, "Noise Threshold",                                                         \
    "adaptive sampling's noise level at which a pixel stops, as Cycles'; 0: automatic, max(0.001, 1 / samples) "   \
    "(Blender: scene.cycles' value)")                                                                                  \
  X(uint32_t, adaptive_min_samples, 0, 0, 4294967295.0, "Min Samples",                                                 \
    "samples every pixel takes before adaptive sampling may stop it, as Cycles'; 0: automatic, "                    \
    "max(4, 16 / threshold^0.3) (Blender: scene.cycles' value)")                                                       \
  X(float, exposure, 1.0f, 0, 4294967296.0, "Exposure",                                                                \
    "image brightness scale, as Cycles' Film > Exposure (Blender: follows scene.cycles' until set)")                   \
  X(bool, stream_compaction, true, 0, 0, "Stream Compaction", "CUDA: remove finished paths between bounces")           \
  X(float, compaction_threshold, 1.0f, 0, 1, "Compaction Threshold",                                                   \
    "CUDA: compact when fewer than this fraction of paths trace (1: every bounce)")                                    \
  X(bool, sort_by_material, false, 0, 0, "Sort by Material", "CUDA: sort paths by material before shading")            \
  X(uint32_t, sort_window, 0, 0, 4294967295.0, "Sort Window",                                                          \
    "CUDA: sort within windows of this many paths (Cycles: 65536; 0: whole batch)")                                    \
  X(bool, material_queues, false, 0, 0, "Material Queues",                                                             \
    "CUDA: shade paths on diffuse surfaces apart from the others, each queue with its own kernel (pbrt-v4's "          \
    "per-material queues; pays on scenes mixing many kinds of material)")                                              \
  X(bool, path_refill, false, 0, 0, "Path Refill",                                                                     \
    "CUDA: a finished path's slot starts the next camera path at once, so the card stays full (with stream "           \
    "compaction only; pays on open scenes where paths escape early)")                                                  \
  X(bool, kernel_specialization, true, 0, 0, "Kernel Specialisation",                                                  \
    "CUDA: kernels compiled for the scene's features only (off: generic)")                                             \
  X(bool, progressive, true, 0, 0, "Progressive", "deliver whole-frame passes (off: finished tiles)")                  \
  X(bool, render_passes, false, 0, 0, "Render Passes",                                                                 \
    "also render Depth, Normal and the Denoising Albedo / Normal passes (Blender's compositor Denoise node takes "     \
    "them)")                                                                                                           \
  X(bool, denoise, false, 0, 0, "Denoise",                                                                             \
    "denoise the finished image with Intel Open Image Denoise (the pyoidn package) guided by the albedo and "        \
    "normal passes, as Cycles' render denoiser; the noisy image is kept as the Noisy Image pass (Blender: "         \
    "scene.cycles' value until set)")                                                                                  \
  X(DenoisePrefilter, denoise_prefilter, DenoisePrefilter::kAccurate, 0, 0, "Prefilter",                              \
    "what the denoiser does with the albedo and normal passes, as Cycles' Denoising Prefilter")                       \
  X(DenoiseQuality, denoise_quality, DenoiseQuality::kHigh, 0, 0, "Quality", "the denoiser's quality, as Cycles'")   \
  X(bool, viewport_denoise, false, 0, 0, "Viewport Denoise",                                                           \
    "denoise the viewport's preview once it has Start Sample samples, as Cycles' viewport denoising (Blender: "     \
    "scene.cycles' value until set)")                                                                                  \
  X(DenoiseInput, viewport_denoise_input, DenoiseInput::kRgbAlbedo, 0, 0, "Passes",                                   \
    "the passes that guide the viewport's denoiser, as Cycles' Denoising Input Passes")                              \
  X(DenoisePrefilter, viewport_denoise_prefilter, DenoisePrefilter::kFast, 0, 0, "Prefilter",                         \
    "what the viewport's denoiser does with its guiding passes")                                                    \
  X(DenoiseQuality, viewport_denoise_quality, DenoiseQuality::kBalanced, 0, 0, "Quality",                             \
    "the viewport denoiser's quality")                                                                              \
  X(uint32_t, viewport_denoise_start_sample, 1, 1, 1 << 24,  "Start Sample",                                           \
    "the samples the viewport's preview takes before it is denoised")                                               \
  X(bool, film_transparent, false, 0, 0, "Transparent",                                                                \
    "Blender's Film > Transparent: the world is left out behind the objects and alpha is the share of camera rays "    \
    "that hit something (the world still lights the scene)")                                                           \
  X(uint32_t, tile_size, 64, 1, 65536, "Tile Size", "tile edge in pixels")                                             \
  X(uint32_t, threads, 0, 0, 4096, "Threads", "CPU worker threads (0: every core)")                                    \
  X(bool, embree, true, 0, 0, "Embree",                                                                                \
    "CPU: trace meshes through Intel Embree's BVHs where the build has Embree (off: the shared BVH the GPU traces)")   \
  X(DeviceKind, device, DeviceKind::kAuto, 0, 0, "Device",                                                             \
    "backend: auto (CUDA when a device exists, else the CPU), cpu, cuda (every visible device together) or "           \
    "cuda:0,2 (those devices)")

struct RenderSettings {
#define CUDAPT_SETTING_FIELD(type, name, value, lo, hi, label, help) type name = value;
  CUDAPT_RENDER_SETTINGS(CUDAPT_SETTING_FIELD)
#undef CUDAPT_SETTING_FIELD
  // CUDA devices to render on together ("cuda:0,2"); 0 = every visible one. A device may be named twice
  // (two scene copies on one card: how one GPU tests the split).
  static constexpr uint32_t kMaxDevices = 16;
  uint32_t cuda_device_count = 0;
  int32_t cuda_devices[kMaxDevices] = {};
};

}  // namespace cudapt
