// Issue 21 item 1's measurement: the CPU's ray cost through the shared traversal (traversal.h over the
// SAH BVH of bvh_build.cpp, the watertight triangle test) against Embree 3's (rtcIntersect1 /
// rtcOccluded1 on one thread, as the CPU backend traces one path at a time), on the same triangles and
// the same rays; and the two builds. Not part of the package: built and run by hand,
//   g++ -O3 -std=c++17 -DNDEBUG -Icore/include -Icore/src bench/embree_vs_shared.cpp core/src/bvh_build.cpp \
//       -lembree3 -lpthread -o /tmp/embree_vs_shared && /tmp/embree_vs_shared
// (Debian's libembree-dev). Prints a table: scene, ray kind, Mrays/s shared, Mrays/s Embree, ratio; then
// the same per mesh size (closed cubes of 12 to 49,152 triangles, rays inside), for where a call into
// Embree costs more than the shared traversal of a small mesh.
#include <embree3/rtcore.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <cudapt/traversal.h>

#include "bvh_build.h"

using namespace cudapt;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Triangles {
  const char* name;
  std::vector<vec3> corners;  // three per triangle
  vec3 eye, target;
};

// The F12 benchmark's 1M-triangle rippled grid (scenes/blender_scenes.py million_triangles, z up).
Triangles grid() {
  Triangles t{"1M-triangle grid", {}, vec3(0, -3.5f, 1.2f), vec3(0)};
  const int n = 708;
  std::vector<vec3> p(n * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      float X = -2 + 4.0f * x / (n - 1), Y = -2 + 4.0f * y / (n - 1);
      p[y * n + x] = vec3(X, Y, 0.15f * std::sin(std::sqrt(X * X + Y * Y) / 0.4f * 6.2832f));
    }
  for (int y = 0; y < n - 1; ++y)
    for (int x = 0; x < n - 1; ++x) {
      int a = y * n + x, b = a + 1, c = a + n + 1, d = a + n;
      for (int i : {a, b, c, a, c, d}) t.corners.push_back(p[i]);
    }
  return t;
}

// A closed room of 12 triangles with two boxes (the Cornell box's kind of geometry).
Triangles room() {
  Triangles t{"Cornell-like room", {}, vec3(0, -0.95f, 0.1f), vec3(0)};  // the eye inside
  auto box = [&](vec3 lo, vec3 hi) {
    vec3 c[8];
    for (int i = 0; i < 8; ++i) c[i] = vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (auto& f : faces)
      for (int i : {f[0], f[1], f[2], f[0], f[2], f[3]}) t.corners.push_back(c[i]);
  };
  box(vec3(-1), vec3(1));
  box(vec3(-0.6f, -0.4f, -1), vec3(-0.1f, 0.1f, -0.2f));
  box(vec3(0.1f, 0.0f, -1), vec3(0.6f, 0.5f, 0.3f));
  return t;
}

struct Rays {
  std::vector<vec3> o, d;
  std::vector<float> tmax;
};

// A closed cube [-1, 1]^3 whose faces are k x k quads: 12 k^2 triangles.
Triangles subdivided_cube(int k) {
  Triangles t{"cube", {}, vec3(0), vec3(0)};
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f})
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
          auto corner = [&](int a, int b) {
            vec3 p;
            p[axis] = side;
            p[(axis + 1) % 3] = -1 + 2.0f * (i + a) / k;
            p[(axis + 2) % 3] = -1 + 2.0f * (j + b) / k;
            return p;
          };
          for (auto [a, b] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}}) t.corners.push_back(corner(a, b));
        }
  return t;
}

// Rays between random points inside the cube (any hit: shadow rays short of the far point) or from a
// random point inside in a random direction (closest hit).
Rays inside(bool shadow, int n) {
  Rays r;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.9f, 0.9f);
  for (int i = 0; i < n; ++i) {
    vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    r.o.push_back(a);
    r.d.push_back(shadow ? b - a : glm::normalize(b - a));
    r.tmax.push_back(shadow ? 0.9999f : kInfinity);
  }
  return r;
}

Rays primary(const Triangles& t, int w, int h) {
  Rays r;
  vec3 f = glm::normalize(t.target - t.eye), right = glm::normalize(glm::cross(f, vec3(0, 0, 1))),
       up = glm::cross(right, f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float u = (x + 0.5f) / w * 2 - 1, v = (y + 0.5f) / h * 2 - 1;
      r.o.push_back(t.eye);
      r.d.push_back(glm::normalize(f + 0.6f * (u * right * (float(w) / h) - v * up)));
      r.tmax.push_back(kInfinity);
    }
  return r;
}

struct SharedScene {
  std::vector<BvhNode> nodes;
  std::vector<vec3> corners;  // in the BVH's order
};

SharedScene build_shared(const Triangles& t, double& seconds) {
  double t0 = now();
  size_t n = t.corners.size() / 3;
  std::vector<Aabb> boxes(n);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) boxes[i].grow(t.corners[3 * i + k]);
  BvhBuild b = build_bvh(boxes);
  SharedScene s{std::move(b.nodes), {}};
  s.corners.resize(t.corners.size());
  for (size_t j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) s.corners[3 * j + k] = t.corners[3 * b.order[j] + k];
  seconds = now() - t0;
  return s;
}

template <bool AnyHit>
float trace_shared(const SharedScene& s, vec3 o, vec3 d, float tmax) {
  float best = tmax;
  bool found = false;
  detail::traverse(s.nodes.data(), o, d, best, [&](uint32_t first, uint32_t count) {
    for (uint32_t k = first; k < first + count; ++k) {
      TriangleHit th;
      const vec3* v = s.corners.data() + 3 * k;
      if (intersect_triangle(o, d, best, v[0], v[1], v[2], th)) {
        best = th.t;
        found = true;
        if (AnyHit) return true;
      }
    }
    return false;
  });
  return found ? best : -1.0f;
}

RTCScene build_embree(RTCDevice device, const Triangles& t, double& seconds) {
  double t0 = now();
  size_t n = t.corners.size() / 3;
  RTCScene scene = rtcNewScene(device);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), 3 * n));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), n));
  for (size_t i = 0; i < 3 * n; ++i) {
    v[3 * i] = t.corners[i].x;
    v[3 * i + 1] = t.corners[i].y;
    v[3 * i + 2] = t.corners[i].z;
    idx[i] = unsigned(i);
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  seconds = now() - t0;
  return scene;
}

template <bool AnyHit>
float trace_embree(RTCScene scene, vec3 o, vec3 d, float tmax) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (AnyHit) {
    RTCRay r{o.x, o.y, o.z, 0.0f, d.x, d.y, d.z, 0.0f, tmax, 0xffffffffu, 0, 0};
    rtcOccluded1(scene, &context, &r);
    return r.tfar < 0.0f ? 1.0f : -1.0f;
  }
  RTCRayHit rh{};
  rh.ray = RTCRay{o.x, o.y, o.z, 0.0f, d.x, d.y, d.z, 0.0f, tmax, 0xffffffffu, 0, 0};
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &context, &rh);
  return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0f : rh.ray.tfar;
}

// Mrays/s of `trace` over the rays (best of three), and how many rays hit.
template <typename Trace>
double mrays(const Rays& r, Trace&& trace, size_t& hits) {
  double best = 1e30;
  for (int round = 0; round < 3; ++round) {
    hits = 0;
    double t0 = now();
    for (size_t i = 0; i < r.o.size(); ++i) hits += trace(r.o[i], r.d[i], r.tmax[i]) >= 0.0f;
    best = std::min(best, now() - t0);
  }
  return r.o.size() / best / 1e6;
}

}  // namespace

int main() {
  RTCDevice device = rtcNewDevice(nullptr);
  std::printf("| scene | rays | shared Mrays/s | Embree Mrays/s | Embree / shared | hits shared / Embree |\n|---|---|---|---|---|---|\n");
  for (const Triangles& t : {room(), grid()}) {
    double shared_build, embree_build;
    SharedScene s = build_shared(t, shared_build);
    RTCScene e = build_embree(device, t, embree_build);
    std::printf("| %s | build s | %.3f | %.3f | %.2f | |\n", t.name, shared_build, embree_build, shared_build / embree_build);
    Rays cam = primary(t, 640, 480);
    // Diffuse rays: from the primary hits, cosine-ish random directions above the hit (either side for
    // the room's inside); shadow rays: from the same points towards a point light, any hit.
    Rays diffuse, shadow;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (size_t i = 0; i < cam.o.size(); ++i) {
      float th = trace_shared<false>(s, cam.o[i], cam.d[i], kInfinity);
      if (th < 0.0f) continue;
      vec3 p = cam.o[i] + 0.999f * th * cam.d[i];
      vec3 dir;
      do dir = vec3(u(rng), u(rng), u(rng)); while (glm::dot(dir, dir) > 1.0f || glm::dot(dir, dir) < 1e-4f);
      if (glm::dot(dir, cam.d[i]) > 0.0f) dir = -dir;
      diffuse.o.push_back(p);
      diffuse.d.push_back(glm::normalize(dir));
      diffuse.tmax.push_back(kInfinity);
      vec3 to_light = vec3(0.3f, 0.2f, 0.9f) - p;
      shadow.o.push_back(p);
      shadow.d.push_back(to_light);
      shadow.tmax.push_back(0.9999f);
    }
    struct Case {
      const char* name;
      const Rays* rays;
      bool any;
    } cases[] = {{"primary", &cam, false}, {"diffuse", &diffuse, false}, {"shadow (any hit)", &shadow, true}};
    for (const Case& c : cases) {
      size_t hs, he;
      double ms = c.any ? mrays(*c.rays, [&](vec3 o, vec3 d, float tm) { return trace_shared<true>(s, o, d, tm); }, hs)
                        : mrays(*c.rays, [&](vec3 o, vec3 d, float tm) { return trace_shared<false>(s, o, d, tm); }, hs);
      double me = c.any ? mrays(*c.rays, [&](vec3 o, vec3 d, float tm) { return trace_embree<true>(e, o, d, tm); }, he)
                        : mrays(*c.rays, [&](vec3 o, vec3 d, float tm) { return trace_embree<false>(e, o, d, tm); }, he);
      std::printf("| %s | %s | %.2f | %.2f | %.2f | %zu / %zu |\n", t.name, c.name, ms, me, me / ms, hs, he);
    }
    rtcReleaseScene(e);
  }
  std::printf("\n| cube triangles | rays | shared Mrays/s | Embree Mrays/s | Embree / shared |\n|---|---|---|---|---|\n");
  for (int k : {1, 2, 4, 8, 16, 32, 64}) {
    Triangles t = subdivided_cube(k);
    double seconds;
    SharedScene s = build_shared(t, seconds);
    RTCScene e = build_embree(device, t, seconds);
    for (bool any : {false, true}) {
      Rays r = inside(any, 200000);
      size_t hs, he;
      double ms = any ? mrays(r, [&](vec3 o, vec3 d, float tm) { return trace_shared<true>(s, o, d, tm); }, hs)
                      : mrays(r, [&](vec3 o, vec3 d, float tm) { return trace_shared<false>(s, o, d, tm); }, hs);
      double me = any ? mrays(r, [&](vec3 o, vec3 d, float tm) { return trace_embree<true>(e, o, d, tm); }, he)
                      : mrays(r, [&](vec3 o, vec3 d, float tm) { return trace_embree<false>(e, o, d, tm); }, he);
      std::printf("| %zu | %s | %.2f | %.2f | %.2f |\n", t.corners.size() / 3, any ? "shadow (any hit)" : "closest",
                  ms, me, me / ms);
    }
    rtcReleaseScene(e);
  }
  rtcReleaseDevice(device);
}
