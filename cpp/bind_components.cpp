// Python binding of the mesh's vertex components (see crustmesh._components).
#include <string>

#include "bindings.hpp"
#include "components.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

void bind(nb::module_& m) {
  m.def(
      "vertex_components",
      [](const FacesArray& faces, std::int64_t n) {
        if (n < 0 || n > INT32_MAX) {
          throw std::invalid_argument("n must lie in [0, 2^31); got " + std::to_string(n));
        }
        check_face_indices(faces, n);
        std::vector<std::int32_t> label;
        {
          nb::gil_scoped_release release;
          label = vertex_components(faces.data(), faces.shape(0), static_cast<std::size_t>(n));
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
