// Renderer: start, poll the streamed updates, cancel, and read the image, passes and statistics.
#include "bind.h"

#include <algorithm>

#include "convert.h"
#include "renderer.h"

namespace cudapt::bindings {

namespace {

// One value a pixel of an ended render as a (height, width) array; (0, 0) before a render.
template <typename T>
py::array_t<T> per_pixel(const std::vector<T>& values, const RenderSettings& s) {
  bool empty = values.empty();
  py::array_t<T> a({py::ssize_t(empty ? 0 : s.height), py::ssize_t(empty ? 0 : s.width)});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

}  // namespace

void bind_renderer(py::module_& m) {
  py::class_<Renderer>(m, "Renderer")
      .def(py::init<>())
      .def("start", [](Renderer& r, std::shared_ptr<Scene> scene, const RenderSettings& settings) {
             py::gil_scoped_release release;
             r.start(std::move(scene), settings);
           }, py::arg("scene"), py::arg("settings"))
      .def("poll", [](Renderer& r, double timeout_s) {
             std::vector<TileUpdate> updates;
             {
               py::gil_scoped_release release;
               updates = r.poll(timeout_s);
             }
             py::list out;
             for (TileUpdate& u : updates)
               out.append(py::make_tuple(u.rect.x, u.rect.y, u.rect.w, u.rect.h,
                                         rgba_array(std::move(u.rgba), u.rect.w, u.rect.h), u.samples));
             return out;
           }, py::arg("timeout_s") = 0.1,
           "Finished passes/tiles since the last poll: (x, y, w, h, rgba (h, w, 4) float32, spp).")
      .def("cancel", &Renderer::cancel)
      .def("wait", &Renderer::wait, py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("running", &Renderer::running)
      .def_property_readonly("message", &Renderer::message)
      .def("image", [](const Renderer& r) {
        std::vector<float> img = r.image();
        const RenderSettings& s = r.settings();
        if (img.empty()) return rgba_array({}, 0, 0);
        return rgba_array(std::move(img), s.width, s.height);
      })
      .def("sample_counts", [](const Renderer& r) { return per_pixel(r.sample_counts(), r.settings()); },
           "Samples per pixel, uint32 (height, width), row 0 at the top: fewer where adaptive sampling stopped.")
      .def("noise", [](const Renderer& r) { return per_pixel(r.noise(), r.settings()); },
           "Each pixel's estimated relative MSE, float32 (height, width), row 0 at the top.")
      .def("passes", [](const Renderer& r) {
        // Cycles' pass names -> float32 (height, width, channels), row 0 at the top; empty without passes.
        std::vector<float> all = r.passes();
        const RenderSettings& s = r.settings();
        py::dict out;
        if (all.empty()) return out;
        uint32_t offset = 0;
        for (const auto& [name, channels] : kPassLayout) {
          py::array_t<float> a({py::ssize_t(s.height), py::ssize_t(s.width), py::ssize_t(channels)});
          float* dst = a.mutable_data();
          for (size_t p = 0; p < size_t(s.width) * s.height; ++p)
            for (uint32_t c = 0; c < channels; ++c) dst[p * channels + c] = all[p * kPassFloats + offset + c];
          out[name] = a;
          offset += channels;
        }
        return out;
      }, "The render passes beside Combined (Depth, Normal, Denoising Albedo, Denoising Normal), when "
         "settings.render_passes.")
      .def("statistics", [](const Renderer& r) {
        RenderStatistics s = r.statistics();
        py::dict d;
        d["device"] = s.device;
        d["samples_done"] = s.samples_done;
        d["samples_total"] = s.samples_total;
        d["progress"] = s.samples_total ? double(s.samples_done) / double(s.samples_total) : 0.0;
        d["segments"] = s.segments;
        d["dropped_samples"] = s.dropped_samples;
        d["passes_done"] = s.passes_done;
        d["pixels_sampling"] = s.pixels_sampling;  // pixels adaptive sampling has not stopped (its last check)
        d["seconds_prepare"] = s.seconds_prepare;
        d["seconds_upload"] = s.seconds_upload;
        d["seconds_render"] = s.seconds_render;
        d["seconds_first_update"] = s.seconds_first_update;
        d["elapsed"] = s.elapsed;
        d["error_estimate"] = s.error_estimate;  // estimated relMSE of the finished image
        double secs = s.elapsed > 0.0 ? s.elapsed : 1e-9;
        d["samples_per_second"] = double(s.samples_done) / secs;
        d["paths_per_second"] = double(s.samples_done) / secs;  // one camera path per sample
        d["segments_per_second"] = double(s.segments) / secs;
        py::dict stages;
        for (int k = 0; k < kStageCount; ++k) stages[kStageNames[k]] = s.stage_seconds[k];
        d["stage_seconds"] = stages;
        d["device_samples"] = s.device_samples;
        d["finished"] = s.finished;
        d["cancelled"] = s.cancelled;
        return d;
      });
}

}  // namespace cudapt::bindings
