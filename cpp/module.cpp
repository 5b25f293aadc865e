// Python bindings: NumPy arrays in and out, the GIL released while CGAL works.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <CGAL/version.h>

#include <cstdint>
#include <vector>

#include "kernels.hpp"
#include "triangulation.hpp"

namespace nb = nanobind;
using Points = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
template <std::size_t Cols>
using IndexArray = nb::ndarray<nb::numpy, std::int64_t, nb::shape<-1, Cols>>;

namespace {

// Moves a vector into a NumPy array of shape (size / Cols, Cols) that owns it.
template <std::size_t Cols>
IndexArray<Cols> to_numpy(std::vector<std::int64_t>&& data) {
  auto* heap = new std::vector<std::int64_t>(std::move(data));
  nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<std::int64_t>*>(p); });
  return IndexArray<Cols>(heap->data(), {heap->size() / Cols, Cols}, owner);
}

void require_rows(const Points& points, std::size_t minimum) {
  if (points.shape(0) < minimum) {
    throw std::invalid_argument("points must have at least " + std::to_string(minimum) +
                                " rows; got " + std::to_string(points.shape(0)));
  }
}

}  // namespace

NB_MODULE(_native, m) {
  m.doc() = "CGAL-backed kernels of crustmesh (Delaunay triangulation, crust extraction).";
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const std::domain_error& e) {
      PyErr_SetString(PyExc_ArithmeticError, e.what());
    }
  });

  m.attr("cgal_version") = CGAL_VERSION_STR;
  m.attr("parallel") = crustmesh::kParallel;

  m.def(
      "delaunay_tetrahedra",
      [](const Points& points) {
        require_rows(points, 4);
        crustmesh::TetrahedraResult r;
        {
          nb::gil_scoped_release release;
          r = crustmesh::delaunay_tetrahedra(points.data(), points.shape(0));
        }
        return nb::make_tuple(to_numpy<4>(std::move(r.tetrahedra)),
                              to_numpy<4>(std::move(r.neighbours)), r.n_vertices);
      },
      nb::arg("points"),
      "Delaunay tetrahedra of (N, 3) points: (tetrahedra (M, 4), neighbours (M, 4) with -1 on\n"
      "the hull, number of vertices kept). Raises ArithmeticError when the points are coplanar.");

  m.def(
      "sample_triangles",
      [](const Points& points, std::size_t n_samples) {
        require_rows(points, 4);
        if (n_samples > points.shape(0)) {
          throw std::invalid_argument("n_samples exceeds the number of points");
        }
        std::vector<std::int64_t> tri;
        {
          nb::gil_scoped_release release;
          tri = crustmesh::sample_triangles(points.data(), points.shape(0), n_samples);
        }
        return to_numpy<3>(std::move(tri));
      },
      nb::arg("points"), nb::arg("n_samples"),
      "Triangles (K, 3) of the Delaunay triangulation of (P, 3) points whose three vertices\n"
      "are among the first n_samples rows.");
}
