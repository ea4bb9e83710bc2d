// What a shader program may read at its shading point: the surface (render space), the ray that
// reached it and the object hit. Filled by the path step (path.h) or, for the world, by the miss.
#pragma once
#include "../scene_view.h"

namespace cudapt {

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
  const MeshView* mesh;          // the mesh hit, or null (attributes are read from it)
  uint32_t primitive;            // the triangle, and its barycentrics
  float b1, b2;
  const CameraView* camera;
  bool backfacing;
  uint32_t ray_depth;     // bounces before this hit (0: a camera ray's)
  uint32_t diffuse_depth, glossy_depth, transmission_depth;
  float ray_length;
  vec3 texspace_scale;    // Generated coordinates per object-space unit (1 for the unit shapes)
  float pixel_spread;     // a pixel's width at unit distance (in scene units when orthographic)
};

}  // namespace cudapt
