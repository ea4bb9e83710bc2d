// Camera rays: pinhole or thin lens, perspective or orthographic, through a jittered (anti-aliased) or
// central point of the pixel.
#pragma once
#include "features.h"
#include "ray.h"
#include "rng.h"
#include "sampling.h"
#include "scene_view.h"
#include "settings.h"

namespace cudapt {

// Pixel (x, y) has row 0 at the top of the image.
template <uint32_t F = kFeatureAll>
CUDAPT_HD inline Ray generate_camera_ray(const CameraView& cam, const RenderSettings& settings,
                                         uint32_t x, uint32_t y, const PathRng& rng) {
  const bool lens_sampled = (F & kFeatureDepthOfField) && settings.depth_of_field && cam.lens_radius > 0.0f;
  RngGroup r{vec4(0.5f)};
  if (settings.anti_aliasing || lens_sampled) r = rng.group(0, kDimPixelX);
  float jx = settings.anti_aliasing ? r[kDimPixelX] : 0.5f, jy = settings.anti_aliasing ? r[kDimPixelY] : 0.5f;
  float u = (float(x) + jx) / float(settings.width);
  float v = (float(y) + jy) / float(settings.height);
  // The pixel's point of the window in camera space (the camera looks down -z): perspective rays leave
  // the eye through it at distance 1, orthographic ones leave it along the axis.
  vec2 window(cam.window[0] + u * (cam.window[1] - cam.window[0]), cam.window[3] - v * (cam.window[3] - cam.window[2]));
  vec2 start = cam.orthographic ? window : vec2(0.0f);
  vec3 dir = cam.orthographic ? vec3(0.0f, 0.0f, -1.0f) : vec3(window.x, window.y, -1.0f);
  vec3 lens(0.0f);
  if (lens_sampled) {
    vec2 d = cam.lens_radius * sample_uniform_disk(vec2(r[kDimLensU], r[kDimLensV]));
    lens = vec3(d.x, d.y, 0.0f);
    // Points at the focus distance along the axis stay sharp: aim at them from the lens sample.
    dir = dir * cam.focus_distance - lens;
  }
  vec3 world_dir = glm::normalize(dir.x * cam.right + dir.y * cam.up + dir.z * cam.back);
  vec3 world_start = (start.x + lens.x) * cam.right + (start.y + lens.y) * cam.up;
  Ray ray;
  ray.origin = cam.origin + world_start + cam.clip_near * world_dir;
  ray.direction = world_dir;
  ray.tmax = cam.clip_far > cam.clip_near ? cam.clip_far - cam.clip_near : kInfinity;
  ray.kind = kRayCamera;
  return ray;
}

}  // namespace cudapt
