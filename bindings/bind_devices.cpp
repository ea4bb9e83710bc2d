// cudapt._core's device functions: whether CUDA is compiled in and usable, the devices, and the
// traversal micro-benchmark.
#include "bind.h"

#include "convert.h"
#include "cpu/embree_bvh.h"
#include "cuda/cuda_backend.h"
#include "cuda/cuda_device.h"

namespace cudapt::bindings {

void bind_devices(py::module_& m) {
  m.def("cuda_compiled", &cuda_compiled, "Whether this build contains the CUDA backend.");
  m.def("embree_compiled", &host_bvh_available,
        "Whether this build traces meshes on the CPU through Intel Embree (the embree setting).");
  m.def("cuda_devices", [] {
    py::list out;
    for (const CudaDeviceInfo& d : cuda_devices()) {
      py::dict e;
      e["index"] = d.index;
      e["name"] = d.name;
      e["compute_capability"] = std::to_string(d.compute_major) + "." + std::to_string(d.compute_minor);
      e["total_memory"] = d.total_memory;
      e["free_memory"] = d.free_memory;
      e["multiprocessors"] = d.multiprocessors;
      out.append(e);
    }
    return out;
  });
  m.def("cuda_bytes_held", &cuda_bytes_held,
        "Bytes of device memory cudapt's buffers and textures hold now, over every device (0 without CUDA).");
  m.def("cuda_status", [] {
    std::string why;
    bool ok = cuda_available(why);
    return py::make_tuple(ok, why);
  }, "(available, reason it is not)");

  m.def("cuda_trace_rays", [](Scene& scene, py::handle origins, py::handle directions, py::handle tmax, bool any_hit,
                              int repeats) {
    std::vector<Ray> rays = render_space_rays(scene, origins, directions, tmax, "cuda_trace_rays");
    py::ssize_t n = py::ssize_t(rays.size());
    std::vector<float> t;
    TraceTiming timing;
    {
      py::gil_scoped_release release;
      timing = cuda_trace_rays(scene, rays, any_hit, repeats, t);
    }
    py::array_t<float> t_out(n);
    std::copy(t.begin(), t.end(), t_out.mutable_data());
    return py::make_tuple(timing.seconds, timing.hits, t_out);
  }, py::arg("scene"), py::arg("origins"), py::arg("directions"), py::arg("tmax"), py::arg("any_hit") = false,
     py::arg("repeats") = 10,
     "Traversal micro-benchmark on CUDA device 0: (median seconds per launch, hits, t per ray).");
}

}  // namespace cudapt::bindings
