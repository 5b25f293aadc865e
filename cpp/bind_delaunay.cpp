#include "bindings.hpp"
#include "kernels.hpp"
#include "triangulation.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

void bind(nb::module_& m) {
  m.def(
      "delaunay_tetrahedra",
      [](const PointsArray& points, bool parallel) {
        require_rows(points, 4);
        TetrahedraResult r;
        {
          nb::gil_scoped_release release;
          r = delaunay_tetrahedra(points.data(), points.shape(0), parallel);
        }
        return nb::make_tuple(to_numpy<4>(std::move(r.tetrahedra)),
                              to_numpy<4>(std::move(r.neighbours)), r.n_vertices);
      },
      nb::arg("points"), nb::arg("parallel") = kParallel,
      "Delaunay tetrahedra of (N, 3) points: (tetrahedra (M, 4), neighbours (M, 4) with -1 on\n"
      "the hull, number of vertices kept). Raises ArithmeticError when the points are coplanar.");

  m.def(
      "sample_triangles",
      [](const PointsArray& points, std::size_t n_samples, bool parallel) {
        require_rows(points, 4);
        if (n_samples > points.shape(0)) {
          throw std::invalid_argument("n_samples exceeds the number of points");
        }
        std::vector<std::int64_t> tri;
        {
          nb::gil_scoped_release release;
          tri = sample_triangles(points.data(), points.shape(0), n_samples, parallel);
        }
        return to_numpy<3>(std::move(tri));
      },
      nb::arg("points"), nb::arg("n_samples"), nb::arg("parallel") = kParallel,
      "Triangles (K, 3) of the Delaunay triangulation of (P, 3) points whose three vertices\n"
      "are among the first n_samples rows.");
}

const RegisterBindings registered(bind);

}  // namespace
