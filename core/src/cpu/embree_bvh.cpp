#include "embree_bvh.h"

#include <embree3/rtcore.h>

#include <cudapt/host_bvh.h>
#include <new>
#include <string>

#include "../errors.h"

namespace cudapt {

namespace {

// One device for the process (its thread pool builds every mesh's BVH); made on first use.
RTCDevice device() {
  static RTCDevice d = rtcNewDevice(nullptr);
  if (!d) throw SceneError("Embree: no device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  return d;
}

}  // namespace

struct HostBvh {
  RTCScene scene = nullptr;
  ~HostBvh() {
    if (scene) rtcReleaseScene(scene);
  }
};

bool host_bvh_available() { return true; }

std::shared_ptr<const HostBvh> build_host_bvh(const std::vector<vec3>& corners) {
  auto bvh = std::make_shared<HostBvh>();
  size_t triangles = corners.size() / 3;
  bvh->scene = rtcNewScene(device());
  // Robust: rays aimed at a closed mesh's edges and vertices hit it (a subsurface walk must not leak out
  // between two triangles): without it 9% of them slipped through, with it 0.03%, for 9% of the render
  // time (a 1M-triangle heightfield). Medium quality: the render as fast as High's, built in 0.25 s
  // instead of 0.34 s (bench/NOTES.md, v0.4.8).
  rtcSetSceneFlags(bvh->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(bvh->scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry g = rtcNewGeometry(device(), RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree reads vertex buffers 16 bytes at a time: one float of slack after the last corner.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), corners.size() + 1));
  auto* index = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), triangles));
  for (size_t i = 0; i < corners.size(); ++i)
    for (int c = 0; c < 3; ++c) v[3 * i + c] = corners[i][c];
  for (size_t i = 0; i < 3 * triangles; ++i) index[i] = unsigned(i);
  rtcCommitGeometry(g);
  rtcAttachGeometry(bvh->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(bvh->scene);
  RTCError error = rtcGetDeviceError(device());
  if (error == RTC_ERROR_OUT_OF_MEMORY) throw std::bad_alloc();
  if (error != RTC_ERROR_NONE) throw SceneError("Embree: the BVH build failed (error " + std::to_string(int(error)) + ")");
  return bvh;
}

bool host_bvh_intersect(const void* bvh, vec3 o, vec3 d, float tmax, bool any_hit, HostBvhHit& hit) {
  RTCScene scene = static_cast<const HostBvh*>(bvh)->scene;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  RTCRay& r = rh.ray;
  r.org_x = o.x, r.org_y = o.y, r.org_z = o.z;
  r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
  r.tnear = 0.0f;
  r.tfar = tmax;
  r.time = 0.0f;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
  if (any_hit) {
    rtcOccluded1(scene, &context, &r);
    hit.t = tmax;  // (where is not known: an occlusion query)
    return r.tfar < 0.0f;  // Embree sets tfar to -inf when something is in the way
  }
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit = HostBvhHit{r.tfar, rh.hit.u, rh.hit.v, rh.hit.primID};
  return true;
}

}  // namespace cudapt
