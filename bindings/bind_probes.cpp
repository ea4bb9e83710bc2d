// cudapt._core.probes: the shared functions the backends call, one value (or one array) at a time, for
// unit tests.
#include "bind.h"

#include <cudapt/adaptive.h>
#include <cudapt/bsdf.h>
#include <cudapt/camera.h>
#include <cudapt/shader/eval.h>
#include <cudapt/subsurface.h>

#include "convert.h"
#include "fake_device.h"
#include "multi_backend.h"
#include "renderer.h"

namespace cudapt::bindings {

namespace {

// The settings the BSDF probes evaluate under.
RenderSettings probe_settings(const std::string& fresnel, bool multiscatter) {
  RenderSettings settings;
  settings.fresnel = choice_from<FresnelModel>("fresnel", fresnel);
  settings.multiscatter_ggx = multiscatter;
  return settings;
}

// Runs a program at one shading point of a surface facing +z at the origin (object, world and render
// spaces alike; a camera at (0, 0, 1) looking down): its registers and closures.
py::dict eval_shader(py::handle program, const std::vector<float>& position, const std::vector<float>& normal,
                     const std::vector<float>& incoming, const std::vector<float>& uv, bool backfacing) {
  ShaderProgram p = to_program(program, "program");
  validate_program("program", p, 0);
  SceneView scene{};
  scene.programs = p.view();
  CameraView camera{};
  camera.origin = vec3(0.0f, 0.0f, 1.0f);
  camera.right = vec3(1.0f, 0.0f, 0.0f);
  camera.up = vec3(0.0f, 1.0f, 0.0f);
  camera.back = vec3(0.0f, 0.0f, 1.0f);
  camera.window[0] = camera.window[2] = -1.0f;
  camera.window[1] = camera.window[3] = 1.0f;
  ShaderGlobals g{};
  g.position = g.object_position = vec3(position[0], position[1], position[2]);
  g.generated = g.position;
  g.normal = g.true_normal = glm::normalize(vec3(normal[0], normal[1], normal[2]));
  g.incoming = glm::normalize(vec3(incoming[0], incoming[1], incoming[2]));
  g.uv = vec2(uv[0], uv[1]);
  g.dpdu = vec3(1.0f, 0.0f, 0.0f);
  g.dpdv = vec3(0.0f, 1.0f, 0.0f);
  g.camera = &camera;
  g.backfacing = backfacing;
  ClosureSet set;
  std::vector<vec4> regs(kShaderRegisters, vec4(0.0f));
  eval_program(scene, 0, uint32_t(p.code.size()), g, set, regs.data());
  py::array_t<float> registers({py::ssize_t(kShaderRegisters), py::ssize_t(4)});
  for (uint32_t r = 0; r < kShaderRegisters; ++r)
    for (int c = 0; c < 4; ++c) registers.mutable_at(r, c) = regs[r][c];
  py::list closures;
  const char* kinds[] = {"bsdf", "transparent", "translucent"};
  for (uint32_t i = 0; i < set.count; ++i) {
    const Closure& c = set.closures[i];
    py::dict d;
    d["kind"] = kinds[uint32_t(c.kind)];
    d["weight"] = py::make_tuple(c.weight.x, c.weight.y, c.weight.z);
    d["normal"] = py::make_tuple(c.normal.x, c.normal.y, c.normal.z);
    if (c.kind == ClosureKind::kBsdf) {
      const Material& mat = c.material;
      const char* names[] = {"diffuse", "mirror", "dielectric", "emission", "principled"};
      d["model"] = names[uint32_t(mat.kind)];
      d["base_color"] = py::make_tuple(mat.base_color.x, mat.base_color.y, mat.base_color.z);
      d["specular_color"] = py::make_tuple(mat.specular_color.x, mat.specular_color.y, mat.specular_color.z);
      d["roughness"] = mat.roughness;
      d["metallic"] = mat.metallic;
      d["transmission"] = mat.transmission;
      d["ior"] = mat.ior;
      d["multiscatter"] = !(mat.flags & kMaterialSingleScatter);
      d["aspect"] = mat.aspect;
      d["tangent"] = py::make_tuple(c.tangent.x, c.tangent.y, c.tangent.z);
      d["thin_film"] = py::make_tuple(mat.thin_film.thickness, mat.thin_film.ior);
      const Subsurface& ss = mat.subsurface;
      py::dict sss;
      sss["weight"] = ss.weight;
      sss["radius"] = py::make_tuple(ss.radius.x, ss.radius.y, ss.radius.z);
      sss["anisotropy"] = ss.anisotropy;
      sss["entry_ior"] = ss.entry_ior;
      sss["entry_alpha"] = ss.entry_alpha;
      sss["method"] = ss.method == SubsurfaceMethod::kRandomWalkSkin ? "RANDOM_WALK_SKIN" : "RANDOM_WALK";
      d["subsurface"] = sss;
    }
    closures.append(d);
  }
  py::dict out;
  out["registers"] = registers;
  out["closures"] = closures;
  out["emission"] = py::make_tuple(set.emission.x, set.emission.y, set.emission.z);
  return out;
}

}  // namespace

void bind_probes(py::module_& m) {
  // Shared-code probes for unit tests: the same functions the backends call, one value at a time.
  py::module_ probes = m.def_submodule("probes", "Direct calls into core/include for tests");
  probes.def("eval_shader", &eval_shader, py::arg("program"), py::arg("position") = std::vector<float>{0, 0, 0},
             py::arg("normal") = std::vector<float>{0, 0, 1}, py::arg("incoming") = std::vector<float>{0, 0, 1},
             py::arg("uv") = std::vector<float>{0, 0}, py::arg("backfacing") = false,
             "Runs a shader program (code, constants) at one point; its registers, closures and emission. The "
             "add-on's compiler folds constant nodes through it, so they are evaluated by the one interpreter.");
  probes.def("intersect_triangle", [](std::vector<float> o, std::vector<float> d, std::vector<float> p0,
                                      std::vector<float> p1, std::vector<float> p2) -> py::object {
    TriangleHit h;
    if (!intersect_triangle(vec3(o[0], o[1], o[2]), vec3(d[0], d[1], d[2]), kInfinity, vec3(p0[0], p0[1], p0[2]),
                            vec3(p1[0], p1[1], p1[2]), vec3(p2[0], p2[1], p2[2]), h))
      return py::none();
    return py::make_tuple(h.t, h.b0, h.b1, h.b2);
  });
  probes.def("fresnel", [](float cos_i, float eta, const std::string& model) {
    return fresnel_dielectric(cos_i, eta, choice_from<FresnelModel>("fresnel", model));
  });
  // Thin-film reflectance (RGB) over a dielectric of relative index eta, or over a metal given by its
  // F0 and F82 colours (metal_f0 non-empty).
  probes.def("thin_film", [](float cos_i, float eta, float thickness, float film_ior, std::vector<float> metal_f0,
                             std::vector<float> metal_f82) {
    ThinFilm film{thickness, film_ior};
    vec3 r = metal_f0.empty() ? thin_film_dielectric(cos_i, eta, film)
                              : thin_film_metal(cos_i, vec3(metal_f0[0], metal_f0[1], metal_f0[2]),
                                                vec3(metal_f82[0], metal_f82[1], metal_f82[2]), film);
    return py::make_tuple(r.x, r.y, r.z);
  }, py::arg("cos_i"), py::arg("eta"), py::arg("thickness"), py::arg("film_ior"),
     py::arg("metal_f0") = std::vector<float>{}, py::arg("metal_f82") = std::vector<float>{});
  // One subsurface walk from origin along direction inside the scene's first instance (white, radius 1 x
  // scale, isotropic), with the feature set the GPU's subsurface shading kernels are instantiated for:
  // (exited, exit point, throughput).
  probes.def("subsurface_walk", [](Scene& scene, std::vector<float> origin, std::vector<float> direction,
                                   float scale, uint32_t key) {
    const SceneView& view = scene.prepare();
    uint32_t leaf = 0;
    while (scene.instance_order()[leaf] != 0) ++leaf;
    Subsurface ss;
    ss.weight = 1.0f;
    ss.radius = vec3(scale);
    Ray ray;
    ray.origin = vec3(origin[0], origin[1], origin[2]);
    ray.direction = glm::normalize(vec3(direction[0], direction[1], direction[2]));
    ray.kind = kRayQuery;
    vec3 throughput(1.0f);
    Hit exit;
    constexpr uint32_t kShading = kFeatureSpecular | kFeaturePrograms | kFeatureSubsurface;
    bool exited = random_walk<kShading>(view, leaf, ss, vec3(1.0f), -ray.direction, key, ray, throughput, exit);
    return py::make_tuple(exited, py::make_tuple(ray.origin.x, ray.origin.y, ray.origin.z),
                          py::make_tuple(throughput.x, throughput.y, throughput.z));
  }, py::arg("scene"), py::arg("origin"), py::arg("direction"), py::arg("scale") = 1.0f, py::arg("key") = 1u);
  probes.def("scatter", [](const std::string& kind, std::vector<float> base, std::vector<float> spec, float ior,
                           std::vector<float> wo, std::vector<float> n, bool front_face, std::vector<float> u,
                           const std::string& fresnel) -> py::object {
    Material mat{};
    mat.kind = material_kind_from(kind);
    mat.base_color = vec3(base[0], base[1], base[2]);
    mat.specular_color = vec3(spec[0], spec[1], spec[2]);
    mat.ior = ior;
    RenderSettings settings;
    settings.fresnel = choice_from<FresnelModel>("fresnel", fresnel);
    vec3 nn(n[0], n[1], n[2]);
    BsdfSample s = scatter(mat, vec3(wo[0], wo[1], wo[2]), nn, vec3(0.0f), nn, front_face, vec3(u[0], u[1], u[2]), settings);
    if (!s.valid) return py::none();
    return py::make_tuple(py::make_tuple(s.direction.x, s.direction.y, s.direction.z),
                          py::make_tuple(s.weight.x, s.weight.y, s.weight.z), s.transmitted);
  });
  // The BSDF in a frame with normal +z and tangent +x (shading = geometric), over arrays: for the
  // chi-square, reciprocity and furnace tests. material: the keyword arguments of Scene.add_material,
  // and anisotropy (which only shader programs set in a scene).
  probes.def("bsdf_sample", [](py::dict material, std::vector<float> wo, py::handle u, bool front_face,
                               const std::string& fresnel, bool multiscatter) {
    Material mat = make_material_from(material);
    RenderSettings settings = probe_settings(fresnel, multiscatter);
    auto uu = checked_array<float>(u, "u", {-1, 3}).unchecked<2>();
    py::ssize_t n = uu.shape(0);
    py::array_t<float> dirs({n, py::ssize_t(3)}), weights({n, py::ssize_t(3)}), pdfs({n});
    py::array_t<int32_t> flags({n});  // 0 invalid, 1 sampled, 2 delta
    auto d = dirs.mutable_unchecked<2>();
    auto w = weights.mutable_unchecked<2>();
    auto p = pdfs.mutable_unchecked<1>();
    auto f = flags.mutable_unchecked<1>();
    vec3 normal(0.0f, 0.0f, 1.0f), tangent(1.0f, 0.0f, 0.0f), o(wo[0], wo[1], wo[2]);
    for (py::ssize_t k = 0; k < n; ++k) {
      BsdfSample s = scatter(mat, o, normal, tangent, normal, front_face, vec3(uu(k, 0), uu(k, 1), uu(k, 2)), settings);
      for (int c = 0; c < 3; ++c) {
        d(k, c) = s.direction[c];
        w(k, c) = s.weight[c];
      }
      p(k) = s.pdf;
      f(k) = s.valid ? (s.delta ? 2 : 1) : 0;
    }
    return py::make_tuple(dirs, weights, pdfs, flags);
  }, py::arg("material"), py::arg("wo"), py::arg("u"), py::arg("front_face") = true, py::arg("fresnel") = "exact",
     py::arg("multiscatter") = true);
  probes.def("bsdf_eval", [](py::dict material, std::vector<float> wo, py::handle wi, bool front_face,
                             const std::string& fresnel, bool multiscatter) {
    Material mat = make_material_from(material);
    RenderSettings settings = probe_settings(fresnel, multiscatter);
    auto ww = checked_array<float>(wi, "wi", {-1, 3}).unchecked<2>();
    py::ssize_t n = ww.shape(0);
    py::array_t<float> values({n, py::ssize_t(3)}), pdfs({n});
    auto v = values.mutable_unchecked<2>();
    auto p = pdfs.mutable_unchecked<1>();
    vec3 normal(0.0f, 0.0f, 1.0f), tangent(1.0f, 0.0f, 0.0f), o(wo[0], wo[1], wo[2]);
    for (py::ssize_t k = 0; k < n; ++k) {
      float pdf;
      vec3 f = eval_bsdf(mat, o, vec3(ww(k, 0), ww(k, 1), ww(k, 2)), normal, tangent, normal, front_face, settings, pdf);
      for (int c = 0; c < 3; ++c) v(k, c) = f[c];
      p(k) = pdf;
    }
    return py::make_tuple(values, pdfs);
  }, py::arg("material"), py::arg("wo"), py::arg("wi"), py::arg("front_face") = true, py::arg("fresnel") = "exact",
     py::arg("multiscatter") = true, "f |cos(wi)| of the non-delta lobes and the pdf of sampling wi.");
  // The multi-device split on stand-in devices (one CPU thread each, slowed down by the given factors).
  probes.def("render_on_fake_devices", [](std::shared_ptr<Scene> scene, const RenderSettings& settings,
                                          std::vector<double> slowdowns) {
    std::vector<std::unique_ptr<Backend>> devices;
    for (size_t i = 0; i < slowdowns.size(); ++i) devices.push_back(std::make_unique<FakeDevice>(int(i), slowdowns[i]));
    Renderer r;
    {
      py::gil_scoped_release release;
      r.start(scene, settings, std::make_unique<MultiBackend>(std::move(devices)));
      r.wait();
    }
    std::vector<float> rgba = r.image();
    py::array_t<float> image({py::ssize_t(settings.height), py::ssize_t(settings.width), py::ssize_t(4)});
    std::copy(rgba.begin(), rgba.end(), image.mutable_data());
    RenderStatistics s = r.statistics();
    return py::make_tuple(image, s.device, s.device_samples, r.message());
  }, py::arg("scene"), py::arg("settings"), py::arg("slowdowns"));
  // Adaptive sampling (adaptive.h): the schedule's threshold, min samples and the sample counts after
  // which a render of these settings checks; one pixel's test; and which pixels of a converged map stop.
  probes.def("adaptive_schedule", [](const RenderSettings& settings) {
    AdaptiveSchedule a = adaptive_schedule(settings);
    std::vector<uint32_t> checks;
    for (uint32_t done = a.use ? a.next_check(0) : settings.samples; done < settings.samples; done = a.next_check(done))
      checks.push_back(done);
    return py::make_tuple(a.use, a.threshold, a.min_samples, checks);
  });
  probes.def("pixel_converged", [](std::vector<double> sum, uint32_t n, std::vector<float> half, uint32_t a,
                                   float exposure, float threshold) {
    if (sum.size() != 3 || half.size() != 3) throw py::value_error("sum and half are RGB");
    return pixel_converged(sum.data(), n, half.data(), a, exposure, threshold);
  }, py::arg("sum"), py::arg("n"), py::arg("half"), py::arg("a"), py::arg("exposure"), py::arg("threshold"));
  probes.def("adaptive_stops", [](py::array_t<uint8_t, py::array::c_style | py::array::forcecast> converged) {
    if (converged.ndim() != 2) throw py::value_error("converged is (height, width)");
    uint32_t h = uint32_t(converged.shape(0)), w = uint32_t(converged.shape(1));
    py::array_t<bool> stops({py::ssize_t(h), py::ssize_t(w)});
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) stops.mutable_at(y, x) = neighbourhood_converged(converged.data(), w, h, x, y);
    return stops;
  });
  probes.def("camera_rays", [](std::shared_ptr<Scene> scene, const RenderSettings& settings, uint32_t x,
                               uint32_t y, uint32_t samples) {
    const SceneView& view = scene->prepare();
    py::array_t<double> out({py::ssize_t(samples), py::ssize_t(2), py::ssize_t(3)});
    auto o = out.mutable_unchecked<3>();
    glm::dvec3 origin = scene->render_origin();
    for (uint32_t s = 0; s < samples; ++s) {
      PathRng rng = PathRng::make(x, y, s, settings.seed);
      Ray r = generate_camera_ray(view.camera, settings, x, y, rng);
      for (int k = 0; k < 3; ++k) {
        o(s, 0, k) = double(r.origin[k]) + origin[k];
        o(s, 1, k) = r.direction[k];
      }
    }
    return out;
  }, "World-space (origin, direction) of camera rays through pixel (x, y) for samples 0..n-1.");
  probes.def("rng_uniform", [](uint32_t x, uint32_t y, uint32_t sample, uint32_t seed, uint32_t bounce,
                               uint32_t dim, const std::string& sampler, uint32_t width) {
    return PathRng::make(x, y, sample, seed, choice_from<Sampler>("sampler", sampler), width)
        .uniform(bounce, RngDimension(dim));
  }, py::arg("x"), py::arg("y"), py::arg("sample"), py::arg("seed"), py::arg("bounce"), py::arg("dim"),
     py::arg("sampler") = "independent", py::arg("width") = 0);
}

}  // namespace cudapt::bindings
