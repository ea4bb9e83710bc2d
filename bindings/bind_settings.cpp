// RenderSettings: every speed/accuracy switch, enums by name.
#include "bind.h"

#include "convert.h"
#include "renderer.h"

namespace cudapt::bindings {

void bind_settings(py::module_& m) {
  py::class_<RenderSettings>(m, "RenderSettings", "Every speed/accuracy switch (see the README's table).")
      .def(py::init<>())
      .def_readwrite("width", &RenderSettings::width)
      .def_readwrite("height", &RenderSettings::height)
      .def_readwrite("samples", &RenderSettings::samples)
      .def_readwrite("max_depth", &RenderSettings::max_depth)
      .def_readwrite("max_diffuse_bounces", &RenderSettings::max_diffuse_bounces)
      .def_readwrite("max_glossy_bounces", &RenderSettings::max_glossy_bounces)
      .def_readwrite("max_transmission_bounces", &RenderSettings::max_transmission_bounces)
      .def_readwrite("seed", &RenderSettings::seed)
      .def_readwrite("anti_aliasing", &RenderSettings::anti_aliasing)
      .def_readwrite("depth_of_field", &RenderSettings::depth_of_field)
      .def_readwrite("russian_roulette", &RenderSettings::russian_roulette)
      .def_readwrite("rr_start_depth", &RenderSettings::rr_start_depth)
      .def_readwrite("rr_survival", &RenderSettings::rr_survival)
      .def_property("fresnel", [](const RenderSettings& s) { return fresnel_name(s.fresnel); },
                    [](RenderSettings& s, const std::string& v) { s.fresnel = fresnel_from(v); })
      .def_property("sampler", [](const RenderSettings& s) { return sampler_name(s.sampler); },
                    [](RenderSettings& s, const std::string& v) { s.sampler = sampler_from(v); })
      .def_readwrite("sample_clamp", &RenderSettings::sample_clamp)
      .def_readwrite("multiscatter_ggx", &RenderSettings::multiscatter_ggx)
      .def_readwrite("next_event_estimation", &RenderSettings::next_event_estimation)
      .def_readwrite("environment_sampling", &RenderSettings::environment_sampling)
      .def_readwrite("stream_compaction", &RenderSettings::stream_compaction)
      .def_readwrite("compaction_threshold", &RenderSettings::compaction_threshold)
      .def_readwrite("sort_by_material", &RenderSettings::sort_by_material)
      .def_readwrite("sort_window", &RenderSettings::sort_window)
      .def_readwrite("material_queues", &RenderSettings::material_queues)
      .def_readwrite("path_refill", &RenderSettings::path_refill)
      .def_readwrite("kernel_specialization", &RenderSettings::kernel_specialization)
      .def_readwrite("progressive", &RenderSettings::progressive)
      .def_readwrite("render_passes", &RenderSettings::render_passes)
      .def_readwrite("film_transparent", &RenderSettings::film_transparent)
      .def_readwrite("tile_size", &RenderSettings::tile_size)
      .def_readwrite("threads", &RenderSettings::threads)
      .def_property("device", &device_name, &set_device)
      .def("validate", &validate_settings);
}

}  // namespace cudapt::bindings
