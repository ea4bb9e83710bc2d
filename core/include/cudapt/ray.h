// Rays, and spawning new rays from a surface without self-intersection at any scene scale.
#pragma once
#include "math.h"

namespace cudapt {

// What a ray is for, so that an instance hidden from that kind of ray (Blender's Object > Visibility >
// Ray Visibility, InstanceView::visibility) is passed through. A query ray (0) sees every instance.
// kRayUnblocked: the shadow ray of a lamp that casts no shadow, which no instance is visible to.
enum RayKind : uint32_t {
  kRayQuery = 0,
  kRayCamera = 1u << 0,
  kRayShadow = 1u << 1,
  kRayIndirect = 1u << 2,
  kRayUnblocked = 1u << 3,
  // A path's ray after a subsurface walk (subsurface.h): its hit, the walk's exit, is already known and
  // the trace step keeps it. It arrives from outside the object, so the exit is shaded from that side.
  kRaySubsurfaceExit = 1u << 4,
};
constexpr uint32_t kVisibleToAll = kRayCamera | kRayShadow | kRayIndirect;

struct Ray {
  vec3 origin;
  float tmax;
  vec3 direction;
  uint32_t kind;  // a RayKind
};

// Moves p off the surface along the normal by just more than its floating-point error bound, to the
// side that w points to, then rounds away from p (pbrt-v4's OffsetRayOrigin). Because the offset scales
// with the error of the hit point, it works from 1e-4 to 1e6 scene units without an epsilon setting.
CUDAPT_HD inline vec3 offset_ray_origin(vec3 p, vec3 p_error, vec3 n, vec3 w) {
  float d = glm::dot(glm::abs(n), p_error);
  vec3 offset = d * n;
  if (glm::dot(w, n) < 0.0f) offset = -offset;
  vec3 po = p + offset;
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0.0f)
      po[i] = next_float_up(po[i]);
    else if (offset[i] < 0.0f)
      po[i] = next_float_down(po[i]);
  }
  return po;
}

}  // namespace cudapt
