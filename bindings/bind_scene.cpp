// Scene: geometry, materials, lamps, camera and world from numpy arrays, and the queries tests use
// (statistics, features, batch ray tracing).
#include "bind.h"

#include <cudapt/shader/noise.h>
#include <cudapt/traversal.h>

#include "convert.h"
#include "cpu/cpu_backend.h"

namespace cudapt::bindings {

namespace {

py::dict bvh_dict(const BvhStatistics& s) {
  py::dict d;
  d["seconds"] = s.seconds;
  d["primitives"] = s.primitives;
  d["nodes"] = s.nodes;
  d["leaves"] = s.leaves;
  d["max_depth"] = s.max_depth;
  d["sah_cost"] = s.sah_cost;
  return d;
}


#define MATERIAL_ARGS                                                                                      \
  py::arg("name"), py::arg("kind"), py::arg("base_color") = std::vector<double>{0.8, 0.8, 0.8},            \
      py::arg("specular_color") = std::vector<double>{1, 1, 1},                                            \
      py::arg("emission") = std::vector<double>{0, 0, 0}, py::arg("ior") = 1.5f, py::arg("roughness") = 0.0f, \
      py::arg("metallic") = 0.0f, py::arg("transmission") = 0.0f, py::arg("one_sided_emission") = false,     \
      py::arg("multiscatter") = true, py::arg("textures") = py::dict(), py::arg("normal_strength") = 1.0f,  \
      py::arg("program") = py::none()

}  // namespace

void bind_scene(py::module_& m) {
  m.def("hash_words", [](const std::vector<uint32_t>& words) {
          if (words.empty() || words.size() > 4) throw SceneError("hash_words: 1 to 4 words");
          return hash_words(words.data(), int(words.size()));
        },
        "Blender's lookup3 hash of 1 to 4 32-bit words (shader/noise.h), for what the exporter hashes as Cycles does.");
  m.def("shader_tables", &shader_tables,
        "The shader instructions (name -> (op, inputs, outputs)), mode names, flags and limits of shader programs.");
  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene")
      .def(py::init<>())
      .def("add_mesh", [](Scene& s, const std::string& name, py::handle positions, py::handle indices,
                          py::handle normals, py::handle material_ids, py::handle uvs, py::handle texspace) {
             auto p = checked_array<float>(positions, "mesh '" + name + "': positions", {-1, 3});
             auto i = checked_array<int32_t>(indices, "mesh '" + name + "': indices", {-1, 3});
             py::ssize_t t = i.shape(0);
             py::array_t<float, py::array::c_style> n;
             py::array_t<int32_t, py::array::c_style> mid;
             if (!normals.is_none()) n = checked_array<float>(normals, "mesh '" + name + "': normals", {t, 3, 3});
             if (!material_ids.is_none())
               mid = checked_array<int32_t>(material_ids, "mesh '" + name + "': material_ids", {t});
             py::array_t<float, py::array::c_style> uv;
             if (!uvs.is_none()) uv = checked_array<float>(uvs, "mesh '" + name + "': uvs", {t, 3, 2});
             const float* np = normals.is_none() ? nullptr : n.data();
             const int32_t* mp = material_ids.is_none() ? nullptr : mid.data();
             const float* up = uvs.is_none() ? nullptr : uv.data();
             py::array_t<float, py::array::c_style> space;
             if (!texspace.is_none()) space = checked_array<float>(texspace, "mesh '" + name + "': texspace", {2, 3});
             const float* sp = texspace.is_none() ? nullptr : space.data();
             py::gil_scoped_release release;
             return s.add_mesh(name, p.data(), size_t(p.shape(0)), i.data(), size_t(t), np, mp, up, sp);
           },
           py::arg("name"), py::arg("positions"), py::arg("indices"), py::arg("normals") = py::none(),
           py::arg("material_ids") = py::none(), py::arg("uvs") = py::none(), py::arg("texspace") = py::none(),
           "Adds a triangle mesh (object space) and builds its BVH; returns its index.")
      .def("add_material", [](Scene& s, const std::string& name, const std::string& kind, py::handle base_color,
                              py::handle specular_color, py::handle emission, float ior, float roughness,
                              float metallic, float transmission, bool one_sided_emission, bool multiscatter,
                              py::dict textures, float normal_strength, py::handle program) {
             return s.add_material(name,
                                   make_material(name, kind, base_color, specular_color, emission, ior, roughness,
                                                 metallic, transmission, one_sided_emission, multiscatter, textures,
                                                 normal_strength),
                                   to_program(program, "material '" + name + "': program"));
           },
           MATERIAL_ARGS,
           "program: a shader program as (code uint32, constants float32 (K, 4)) (cudapt.shader_program "
           "encodes them); its closures then shade the surface, and emission is what light sampling knows.")
      .def("set_material", [](Scene& s, uint32_t index, const std::string& name, const std::string& kind,
                              py::handle base_color, py::handle specular_color, py::handle emission, float ior,
                              float roughness, float metallic, float transmission, bool one_sided_emission,
                              bool multiscatter, py::dict textures, float normal_strength, py::handle program) {
             s.set_material(index,
                            make_material(name, kind, base_color, specular_color, emission, ior, roughness, metallic,
                                          transmission, one_sided_emission, multiscatter, textures, normal_strength),
                            to_program(program, "material '" + name + "': program"));
           },
           py::arg("index"), MATERIAL_ARGS, "Replaces material `index` (geometry and BVHs are untouched).")
      .def("add_instance", [](Scene& s, const std::string& name, const std::string& shape, py::handle to_world,
                              const std::vector<uint32_t>& materials, uint32_t mesh, bool visible_camera,
                              bool visible_shadow, bool visible_indirect, const std::vector<float>& color,
                              float random, float pass_index) {
             Matrix4d m = to_matrix(to_world, "instance '" + name + "': to_world");
             uint32_t visibility = (visible_camera ? kRayCamera : 0u) | (visible_shadow ? kRayShadow : 0u) |
                                   (visible_indirect ? kRayIndirect : 0u);
             if (color.size() != 4) throw SceneError("instance '" + name + "': color must be 4 numbers (RGBA)");
             InstanceInfo info;
             info.color = vec4(color[0], color[1], color[2], color[3]);
             info.random = random;
             info.pass_index = pass_index;
             return s.add_instance(name, shape_from(shape), mesh, m, materials, visibility, info);
           },
           py::arg("name"), py::arg("shape"), py::arg("to_world"), py::arg("materials"), py::arg("mesh") = 0,
           py::arg("visible_camera") = true, py::arg("visible_shadow") = true, py::arg("visible_indirect") = true,
           py::arg("color") = std::vector<float>{1, 1, 1, 1}, py::arg("random") = 0.0f, py::arg("pass_index") = 0.0f,
           "Places a shape. visible_*: whether camera rays, shadow rays and the rays a surface scatters "
           "(Blender's diffuse, glossy and transmission rays) see it; hidden ones pass through it.")
      .def("add_mesh_attribute", [](Scene& s, uint32_t mesh, uint32_t id, py::handle corners) {
             if (mesh >= s.meshes().size()) throw SceneError("mesh index " + std::to_string(mesh) + " out of range");
             py::ssize_t t = py::ssize_t(s.meshes()[mesh].triangle_index.size());
             auto c = checked_array<float>(corners, "mesh '" + s.meshes()[mesh].name + "': attribute", {t, 3, 4});
             s.add_mesh_attribute(mesh, id, c.data());
           },
           py::arg("mesh"), py::arg("id"), py::arg("corners"),
           "Attribute `id` of a mesh, float32 (T, 3, 4) per triangle corner, for programs' attribute instruction.")
      .def("set_instance_transform", [](Scene& s, uint32_t i, py::handle to_world) {
             s.set_instance_transform(i, to_matrix(to_world, "instance " + std::to_string(i) + ": to_world"));
           })
      .def("set_camera", [](Scene& s, py::handle to_world, const std::vector<float>& window, float lens_radius,
                            float focus_distance, float clip_near, float clip_far, bool orthographic) {
             CameraData c;
             c.to_world = to_matrix(to_world, "camera: to_world");
             if (window.size() != 4) throw SceneError("camera: window must be (l, r, b, t)");
             for (int i = 0; i < 4; ++i) c.window[i] = window[i];
             c.lens_radius = lens_radius;
             c.focus_distance = focus_distance;
             c.clip_near = clip_near;
             c.clip_far = clip_far;
             c.orthographic = orthographic;
             s.set_camera(c);
           },
           py::arg("to_world"), py::arg("window"), py::arg("lens_radius") = 0.0f,
           py::arg("focus_distance") = 1.0f, py::arg("clip_near") = 0.0f, py::arg("clip_far") = 0.0f,
           py::arg("orthographic") = false,
           "window: (l, r, b, t) of the image at distance 1, or in scene units on the camera's plane when "
           "orthographic (parallel rays down the camera's -Z).")
      .def("set_world_program", [](Scene& s, py::handle program, uint32_t width, uint32_t height) {
             ShaderProgram p = to_program(program, "world: program");
             py::gil_scoped_release release;
             s.set_world_program(p, width, height);
           },
           py::arg("program"), py::arg("width"), py::arg("height"),
           "The world as a shader program (code, constants) baked into a width x height equirectangular map.")
      .def("set_world", [](Scene& s, py::handle color, float strength, py::handle image, py::handle rotation) {
             WorldData w;
             w.color = to_vec3(color, "world: color");
             w.strength = strength;
             if (!image.is_none()) {
               auto img = checked_array<float>(image, "world: image", {-1, -1, 3});
               w.height = uint32_t(img.shape(0));
               w.width = uint32_t(img.shape(1));
               if (w.width == 0 || w.height == 0) throw SceneError("world: image is empty");
               w.pixels.resize(size_t(w.width) * w.height);
               const float* src = img.data();
               for (size_t i = 0; i < w.pixels.size(); ++i)
                 w.pixels[i] = vec4(src[3 * i], src[3 * i + 1], src[3 * i + 2], 1.0f);
             }
             if (!rotation.is_none()) {
               auto r = checked_array<double>(rotation, "world: rotation", {3, 3}).unchecked<2>();
               for (int row = 0; row < 3; ++row)
                 for (int col = 0; col < 3; ++col) w.rotation[col][row] = r(row, col);
             }
             s.set_world(w);
           },
           py::arg("color"), py::arg("strength") = 1.0f, py::arg("image") = py::none(),
           py::arg("rotation") = py::none())
      .def("add_light", [](Scene& s, const std::string& name, const std::string& kind, py::handle to_world,
                           py::handle power, float radius, bool soft_falloff, float spot_angle, float spot_blend,
                           float sun_angle, float size_x, float size_y, bool visible_camera, bool cast_shadow) {
             LightData l;
             l.name = name;
             l.kind = light_kind_from(name, kind);
             l.to_world = to_matrix(to_world, "light '" + name + "': to_world");
             l.power = to_vec3(power, "light '" + name + "': power");
             l.radius = radius;
             l.soft_falloff = soft_falloff;
             l.spot_angle = spot_angle;
             l.spot_blend = spot_blend;
             l.sun_angle = sun_angle;
             l.size_x = size_x;
             l.size_y = size_y;
             l.visible_camera = visible_camera;
             l.cast_shadow = cast_shadow;
             return s.add_light(l);
           },
           py::arg("name"), py::arg("kind"), py::arg("to_world"), py::arg("power"), py::arg("radius") = 0.0f,
           py::arg("soft_falloff") = false, py::arg("spot_angle") = 0.0f, py::arg("spot_blend") = 0.0f,
           py::arg("sun_angle") = 0.0f, py::arg("size_x") = 0.0f, py::arg("size_y") = 0.0f,
           py::arg("visible_camera") = false, py::arg("cast_shadow") = true,
           "Adds a lamp. power: colour x watts (sun: colour x irradiance W/m^2); angles in radians, sizes "
           "full lengths; the lamp shines down the -Z axis of to_world. A lamp with a size is found by BSDF "
           "rays too (it blocks nothing); camera rays see it only when visible_camera; cast_shadow false: "
           "nothing blocks its light.")
      .def("add_texture", [](Scene& s, const std::string& name, py::handle image, const std::string& wrap) {
             TextureData t;
             t.name = name;
             auto img = checked_array<float>(image, "texture '" + name + "': image", {-1, -1, 4});
             t.height = uint32_t(img.shape(0));
             t.width = uint32_t(img.shape(1));
             const float* src = img.data();
             t.pixels.resize(size_t(t.width) * t.height);
             for (size_t i = 0; i < t.pixels.size(); ++i)
               t.pixels[i] = vec4(src[4 * i], src[4 * i + 1], src[4 * i + 2], src[4 * i + 3]);
             if (wrap == "repeat") t.wrap = TextureWrap::kRepeat;
             else if (wrap == "extend") t.wrap = TextureWrap::kExtend;
             else if (wrap == "clip") t.wrap = TextureWrap::kClip;
             else if (wrap == "mirror") t.wrap = TextureWrap::kMirror;
             else throw SceneError("texture '" + name + "': unknown wrap '" + wrap + "' (expected repeat, extend, clip or mirror)");
             return s.add_texture(std::move(t));
           },
           py::arg("name"), py::arg("image"), py::arg("wrap") = "repeat",
           "Adds an image texture: float32 (H, W, 4) linear RGBA, row 0 at the top; returns its index.")
      .def("used_textures", &Scene::used_textures, "Per texture: whether a material of some instance uses it "
           "(only those are uploaded to a device).")
      .def("clear_lights", &Scene::clear_lights, "Removes every lamp (emissive surfaces and the world stay).")
      .def("light_statistics", [](Scene& s) {
        s.prepare(s.in_use() ? 0 : kAllMeshes);  // (a render using the scene keeps its view)
        static const char* names[kLightKindCount] = {"point", "spot", "sun", "rectangle", "ellipse",
                                                      "triangle", "shape", "environment"};
        py::dict counts;
        for (const char* n : names) counts[n] = 0;
        for (const Light& l : s.lights()) counts[names[uint32_t(l.kind)]] = counts[names[uint32_t(l.kind)]].cast<int>() + 1;
        py::dict d;
        d["count"] = s.lights().size();
        d["kinds"] = counts;
        return d;
      }, "The lights next-event estimation samples, by kind (emissive triangles and shapes included).")
      .def("features", [](const Scene& s) {
        SceneFeatures f = s.features();
        py::dict d;
        d["triangles"] = f.triangles;
        d["spheres"] = f.spheres;
        d["boxes"] = f.boxes;
        d["quads"] = f.quads;
        d["smooth_normals"] = f.smooth_normals;
        d["mirror"] = f.mirror;
        d["dielectric"] = f.dielectric;
        d["principled"] = f.principled;
        d["emission"] = f.emission;
        d["environment_map"] = f.environment_map;
        d["depth_of_field"] = f.depth_of_field;
        d["programs"] = f.programs;
        d["subsurface"] = f.subsurface;
        d["lamps"] = f.lamps;
        return d;
      })
      .def("bvh_statistics", [](Scene& s) {
        s.prepare(s.in_use() ? 0 : kAllMeshes);  // the shared BVHs, unless a render using the scene traces Embree's
        py::dict d;
        py::list meshes;
        for (const MeshData& mesh : s.meshes()) {
          py::dict e = bvh_dict(mesh.bvh);
          e["name"] = mesh.name;
          meshes.append(e);
        }
        d["meshes"] = meshes;
        d["top_level"] = bvh_dict(s.top_level_statistics());
        d["mesh_bvh_builds"] = s.build_counters().mesh_bvh_builds;
        d["host_bvh_builds"] = s.build_counters().host_bvh_builds;
        d["top_level_builds"] = s.build_counters().top_level_builds;
        return d;
      }, "Build statistics of every mesh BVH and of the top level (rebuilt first if stale).")
      .def_property_readonly("instance_count", &Scene::instance_count)
      .def_property_readonly("render_origin", [](const Scene& s) {
        glm::dvec3 o = s.render_origin();
        return py::make_tuple(o.x, o.y, o.z);
      })
      .def("trace", [](Scene& s, py::handle origins, py::handle directions, bool any_hit, bool embree) {
             // Batch ray queries in world space, for tests and benchmarks of traversal.
             std::vector<Ray> rays = render_space_rays(s, origins, directions, py::none(), "trace");
             std::vector<MeshView> meshes;
             const SceneView view = embree ? with_host_bvhs(s, s.prepare(), meshes) : s.prepare();
             py::ssize_t n = py::ssize_t(rays.size());
             py::array_t<float> t({n});
             py::array_t<int32_t> inst({n});
             auto tv = t.mutable_unchecked<1>();
             auto iv = inst.mutable_unchecked<1>();
             {
               py::gil_scoped_release release;
               for (py::ssize_t k = 0; k < n; ++k) {
                 Hit hit;
                 bool found = any_hit ? trace<true>(view, rays[k], hit) : trace<false>(view, rays[k], hit);
                 tv(k) = found ? hit.t : kInfinity;
                 iv(k) = found ? int32_t(hit.instance) : -1;
               }
             }
             // Report instances by the index add_instance returned, not their leaf slot.
             const std::vector<uint32_t>& order = s.instance_order();
             for (py::ssize_t k = 0; k < n; ++k)
               if (iv(k) >= 0) iv(k) = int32_t(order[size_t(iv(k))]);
             return py::make_tuple(t, inst);
           },
           py::arg("origins"), py::arg("directions"), py::arg("any_hit") = false, py::arg("embree") = false,
           "Closest (or any) hit distance per ray and the hit instance (-1 for a miss); embree: through the CPU "
           "backend's Embree BVHs (where the build has Embree), else the shared BVH the GPU traces.");
}

}  // namespace cudapt::bindings
