// What a shader program may read at its shading point: the surface (render space), the ray that
// reached it and the object hit. Filled by the path step (path.h) or, for the world, by the miss.
#pragma once
#include "../scene_view.h"

namespace cudapt {

// A path's state bits (PathState::flags), which the Light Path node reads.
enum PathFlags : uint16_t {
  kPathEmissionOnly = 1u << 0,  // a lobe's bounce limit is spent: the next hit adds its emission, then the path ends
  // The kind of the bounce that made the ray (Blender's Light Path outputs); none: a camera ray, also
  // after passing through transparent surfaces.
  kPathBounced = 1u << 1,
  kPathDiffuseRay = 1u << 2,
  kPathGlossyRay = 1u << 3,    // rough reflection or refraction, and singular ones
  kPathSingularRay = 1u << 4,  // a perfect mirror or smooth glass
  kPathTransmissionRay = 1u << 5,
  kPathShadowRay = 1u << 6,  // in ShaderGlobals only: a shadow ray evaluating a see-through surface (shadow.h)
};

struct ShaderGlobals {
  vec3 position;          // render space
  vec3 normal;            // shading normal, on the incoming side
  vec3 true_normal;       // geometric normal, on the incoming side
  vec3 incoming;          // unit, towards where the ray came from (Blender's Incoming)
  vec3 object_position;   // object space
  vec3 generated;         // Blender's Generated coordinates: the object's texture space as [0, 1]^3
  vec2 uv;
  vec3 dpdu, dpdv;        // render-space tangents along the UVs (zero without UVs)
  vec3 world_offset;      // render space + world_offset = world space (the render origin)
  const InstanceView* instance;  // null for the world
  const InstanceInfo* info;      // the object's Object Info, or null
  const MeshView* mesh;          // the mesh hit, or null (attributes are read from it)
  uint32_t primitive;            // the triangle, and its barycentrics
  float b1, b2;
  const CameraView* camera;
  bool backfacing;
  uint32_t ray_depth;     // bounces before this hit (0: a camera ray's)
  uint32_t diffuse_depth, glossy_depth, transmission_depth, transparent_depth;
  uint32_t ray_flags;     // the kind of the ray that arrived (path.h's PathFlags)
  float ray_length;
  vec3 texspace_scale;    // Generated coordinates per object-space unit (1 for the unit shapes)
  float pixel_spread;     // a pixel's width at unit distance (in scene units when orthographic)
};

}  // namespace cudapt
