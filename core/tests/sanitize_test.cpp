// A C++-only run of the core under AddressSanitizer and UndefinedBehaviorSanitizer (CI builds it with
// -DCUDAPT_SANITIZE=ON): random scenes (every shape, GGX and Principled materials, emissive surfaces,
// every kind of lamp, the world) through the BVH builder, light sampling and the CPU renderer, bad input
// rejected, a cancelled render. Prints "N passed, N failed" and exits non-zero on a failure.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "errors.h"
#include "renderer.h"
#include "scene.h"

using namespace cudapt;

namespace {

int passed = 0, failed = 0;

void check(bool ok, const std::string& what) {
  if (ok) {
    ++passed;
  } else {
    ++failed;
    std::printf("FAILED: %s\n", what.c_str());
  }
}

std::shared_ptr<Scene> random_scene(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto scene = std::make_shared<Scene>();
  Material diffuse{};
  diffuse.kind = MaterialKind::kDiffuse;
  diffuse.base_color = vec3(0.7f);
  diffuse.specular_color = vec3(1.0f);
  diffuse.ior = 1.5f;
  Material glass = diffuse;
  glass.kind = MaterialKind::kDielectric;
  glass.roughness = 0.3f;
  Material light = diffuse;
  light.kind = MaterialKind::kEmission;
  light.emission = vec3(4.0f);
  Material principled = diffuse;
  principled.kind = MaterialKind::kPrincipled;
  principled.roughness = 0.5f;
  principled.metallic = 0.5f;
  principled.transmission = 0.3f;
  scene->add_material("diffuse", diffuse);
  scene->add_material("glass", glass);
  scene->add_material("light", light);
  scene->add_material("principled", principled);
  const LightKind lamps[] = {LightKind::kPoint, LightKind::kSpot, LightKind::kSun, LightKind::kRectangle,
                             LightKind::kEllipse};
  for (LightKind kind : lamps) {
    LightData lamp;
    lamp.name = "lamp";
    lamp.kind = kind;
    lamp.to_world[3] = glm::dvec4(u(rng), u(rng), 4.0 + u(rng), 1.0);
    lamp.power = vec3(50.0f);
    lamp.radius = seed % 2 ? 0.2f : 0.0f;
    lamp.soft_falloff = seed % 3 == 0;
    lamp.spot_angle = 1.0f;
    lamp.spot_blend = 0.2f;
    lamp.sun_angle = 0.05f;
    lamp.size_x = lamp.size_y = 0.5f;
    scene->add_light(lamp);
  }
  const int triangles = 500;
  std::vector<float> positions(9 * triangles);
  for (float& p : positions) p = u(rng);
  std::vector<int32_t> indices(3 * triangles);
  for (int i = 0; i < 3 * triangles; ++i) indices[i] = i;
  uint32_t mesh = scene->add_mesh("soup", positions.data(), 3 * triangles, indices.data(), triangles, nullptr, nullptr);
  const ShapeKind shapes[] = {ShapeKind::kMesh, ShapeKind::kSphere, ShapeKind::kBox, ShapeKind::kQuad};
  for (int i = 0; i < 16; ++i) {
    Matrix4d m(1.0);
    m[3] = glm::dvec4(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng), 1.0);
    scene->add_instance("i" + std::to_string(i), shapes[i % 4], mesh, m, {uint32_t((i + i / 4) % 4)});
  }
  CameraData camera;
  camera.to_world[3] = glm::dvec4(0.0, 0.0, 8.0, 1.0);
  scene->set_camera(camera);
  WorldData world;
  world.color = vec3(0.2f);
  scene->set_world(world);
  return scene;
}

void test_render(uint32_t seed) {
  auto scene = random_scene(seed);
  RenderSettings s;
  s.width = 24;
  s.height = 16;
  s.samples = 4;
  s.device = DeviceKind::kCpu;
  s.tile_size = 7;
  Renderer r;
  r.start(scene, s);
  r.wait();
  std::vector<float> image = r.image();
  bool finite = !image.empty();
  for (float v : image) finite = finite && std::isfinite(v);
  check(finite, "random scene " + std::to_string(seed) + " renders finite");
  check(r.statistics().finished, "random scene " + std::to_string(seed) + " finishes");
}

template <typename F>
void check_scene_error(F&& f, const std::string& what) {
  try {
    f();
    check(false, what);
  } catch (const SceneError&) {
    check(true, what);
  }
}

void test_bad_input() {
  Scene scene;
  float p[9] = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
  int32_t idx[3] = {0, 1, 2};
  check_scene_error([&] { scene.add_mesh("nan", p, 3, idx, 1, nullptr, nullptr); }, "NaN vertex rejected");
  p[7] = 1.0f;
  int32_t bad[3] = {0, 1, 7};
  check_scene_error([&] { scene.add_mesh("index", p, 3, bad, 1, nullptr, nullptr); }, "out-of-range index rejected");
}

void test_cancel() {
  auto scene = random_scene(99);
  RenderSettings s;
  s.width = 256;
  s.height = 256;
  s.samples = 100000;
  s.device = DeviceKind::kCpu;
  Renderer r;
  r.start(scene, s);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  r.cancel();
  r.wait();
  check(r.statistics().cancelled, "render cancels");
}

}  // namespace

int main() {
  for (uint32_t seed = 0; seed < 4; ++seed) test_render(seed);
  test_bad_input();
  test_cancel();
  std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
