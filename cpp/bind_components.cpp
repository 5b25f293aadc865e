// Python binding of the mesh's vertex components (see crustmesh._components).
#include <string>

#include "bindings.hpp"
#include "components.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using FacesArray = nb::ndarray<const std::int64_t, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;

void bind(nb::module_& m) {
  m.def(
      "vertex_components",
      [](const FacesArray& faces, std::int64_t n) {
        if (n < 0 || n > INT32_MAX) {
          throw std::invalid_argument("n must lie in [0, 2^31); got " + std::to_string(n));
        }
        const std::int64_t* f = faces.data();
        for (std::size_t k = 0; k < 3 * faces.shape(0); ++k) {
          if (f[k] < 0 || f[k] >= n) {
            throw std::invalid_argument("faces row " + std::to_string(k / 3) + " has index " +
                                        std::to_string(f[k]) + " outside [0, " +
                                        std::to_string(n) + ")");
          }
        }
        std::vector<std::int32_t> label;
        {
          nb::gil_scoped_release release;
          label = vertex_components(f, faces.shape(0), static_cast<std::size_t>(n));
        }
        return owned(std::move(label), {static_cast<std::size_t>(n)});
      },
      nb::arg("faces"), nb::arg("n"),
      "(n,) int32 component label of each vertex of (K, 3) faces of indices in [0, n), vertices\n"
      "sharing a face connected, a vertex in no face alone; labels in the order of each\n"
      "component's smallest vertex (SciPy's connected_components numbering).");
}

const RegisterBindings registered(bind);

}  // namespace
