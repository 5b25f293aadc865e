// Python bindings of the sample triangulation (held native between stages), its poles, the
// cocone candidates and the crust's second triangulation.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/unique_ptr.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "bindings.hpp"
#include "cocone.hpp"
#include "crust.hpp"
#include "poles.hpp"
#include "sample_triangulation.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using RowsArray = nb::ndarray<const std::int64_t, nb::shape<-1>, nb::c_contig, nb::device::cpu>;

// A SampleTriangulation and, once computed, its poles.
struct NativeTriangulation {
  std::unique_ptr<SampleTriangulation> st;
  std::optional<VoronoiVertices> voronoi;
  std::optional<SamplePoles> poles;

  const SamplePoles& require_poles() const {
    if (!poles) throw std::logic_error("compute the poles first");
    return *poles;
  }
  const VoronoiVertices& require_voronoi() const {
    if (!voronoi) throw std::logic_error("compute the poles first, before release()");
    return *voronoi;
  }
};

// Scatters per-rank values to per-row arrays of n_rows rows (fill elsewhere).
template <class T, class Get>
std::vector<T> per_row(const SampleTriangulation& st, std::size_t width, T fill, Get get) {
  std::vector<T> out(st.n_rows() * width, fill);
  const auto& row = st.row_of_rank();
  for (std::size_t r = 0; r < row.size(); ++r) {
    for (std::size_t k = 0; k < width; ++k) out[width * row[r] + k] = get(r, k);
  }
  return out;
}

nb::dict poles_dict(const SampleTriangulation& st, const SamplePoles& p) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = st.n_rows();
  nb::dict out;
  out["positive_index"] = owned(per_row<std::int64_t>(st, 1, -1, [&](std::size_t r, std::size_t) {
                                  return p.first_cell[r];
                                }),
                                {n});
  out["negative_index"] = owned(per_row<std::int64_t>(st, 1, -1, [&](std::size_t r, std::size_t) {
                                  return p.second_cell[r];
                                }),
                                {n});
  out["positive"] = owned(per_row<double>(st, 3, nan, [&](std::size_t r, std::size_t k) {
                            return p.first_cell[r] >= 0 ? p.first[r][k] : nan;
                          }),
                          {n, 3});
  out["negative"] = owned(per_row<double>(st, 3, nan, [&](std::size_t r, std::size_t k) {
                            return p.second_cell[r] >= 0 ? p.second[r][k] : nan;
                          }),
                          {n, 3});
  out["radii"] = owned(per_row<double>(st, 2, nan, [&](std::size_t r, std::size_t k) {
                         const double d2 = k == 0 ? p.first_d2[r] : p.second_d2[r];
                         return d2 < 0.0 ? nan : std::sqrt(d2);
                       }),
                       {n, 2});
  out["vectors"] = owned(per_row<double>(st, 3, nan, [&](std::size_t r, std::size_t k) {
                           const Vec3& v = p.vector[r];
                           return v == Vec3{0.0, 0.0, 0.0} ? nan : v[k];
                         }),
                         {n, 3});
  out["on_hull"] = owned(per_row<std::uint8_t>(st, 1, 0, [&](std::size_t r, std::size_t) {
                           return p.on_hull[r];
                         }),
                         {n});
  return out;
}

void bind(nb::module_& m) {
  nb::class_<NativeTriangulation>(m, "SampleTriangulation",
                                  "Delaunay triangulation of samples held in native memory.")
      .def(
          "__init__",
          [](NativeTriangulation* self, const PointsArray& points, const RowsArray& rows,
             std::optional<PointsArray> extra, bool parallel) {
            const double* extra_xyz = extra ? extra->data() : nullptr;
            const std::size_t n_extra = extra ? extra->shape(0) : 0;
            if (rows.shape(0) + n_extra < 4) {
              throw std::invalid_argument("at least 4 points are needed; got " +
                                          std::to_string(rows.shape(0) + n_extra));
            }
            auto st = [&] {
              nb::gil_scoped_release release;
              return std::make_unique<SampleTriangulation>(points.data(), points.shape(0),
                                                           rows.data(), rows.shape(0),
                                                           extra_xyz, n_extra, parallel);
            }();
            new (self) NativeTriangulation{std::move(st), std::nullopt, std::nullopt};
          },
          nb::arg("points"), nb::arg("rows"), nb::arg("extra") = nb::none(),
          nb::arg("parallel") = false,
          "Triangulate points[rows] (distinct rows) and the extra sites. Raises ValueError on\n"
          "bad input, ArithmeticError when the points span less than 3D.")
      .def_prop_ro("n_cells", [](const NativeTriangulation& t) { return t.st->n_cells(); })
      .def_prop_ro("n_samples", [](const NativeTriangulation& t) { return t.st->n_samples(); })
      .def_prop_ro("released", [](const NativeTriangulation& t) { return t.st->released(); })
      .def(
          "tetrahedra",
          [](const NativeTriangulation& t) {
            std::vector<std::int64_t> out;
            {
              nb::gil_scoped_release release;
              out = t.st->tetrahedra();
            }
            return to_numpy<4>(std::move(out));
          },
          "(M, 4) int64 finite cells as input rows (extra site k is row n_rows + k).")
      .def(
          "neighbours",
          [](const NativeTriangulation& t) {
            std::vector<std::int64_t> out;
            {
              nb::gil_scoped_release release;
              out = t.st->neighbours();
            }
            return to_numpy<4>(std::move(out));
          },
          "(M, 4) int64 cell across the face opposite each vertex, -1 outside.")
      .def(
          "poles",
          [](NativeTriangulation& t, double far_limit, std::optional<std::array<double, 3>> middle,
             bool second) {
            if (!(far_limit > 0.0)) throw std::invalid_argument("far_limit must be > 0");
            PoleOptions options;
            options.far_limit = far_limit;
            if (middle) options.middle = *middle;
            {
              nb::gil_scoped_release release;
              t.voronoi = voronoi_vertices(*t.st, options, second);
              t.poles = compute_poles(*t.st, *t.voronoi, second);
            }
            return poles_dict(*t.st, *t.poles);
          },
          nb::arg("far_limit") = std::numeric_limits<double>::infinity(),
          nb::arg("middle") = nb::none(), nb::arg("second") = true,
          "Poles of every sample, as per-row arrays in a dict (see crustmesh.poles.Poles);\n"
          "second=False skips p- (the cocone reads only the pole vectors) and does not keep the\n"
          "Voronoi vertices (the cocone computes them again).")
      .def(
          "lfs_bounds",
          [](const NativeTriangulation& t, double r) {
            if (!(r > 0.0) || !std::isfinite(r)) {
              throw std::invalid_argument("threshold must be a finite number > 0");
            }
            std::vector<double> bound;
            {
              nb::gil_scoped_release release;
              bound = lfs_lower_bounds(*t.st, t.require_voronoi(), t.require_poles(), r);
            }
            return owned(per_row<double>(*t.st, 1, 0.0,
                                         [&](std::size_t k, std::size_t) { return bound[k]; }),
                         {t.st->n_rows()});
          },
          nb::arg("threshold"), "(N,) lfs lower bound of the bad-pole test at threshold r.")
      .def(
          "cocone_candidates",
          [](const NativeTriangulation& t, double theta) {
            if (!(theta > 0.0 && theta < 1.5707963267948966)) {
              throw std::invalid_argument("theta must lie in (0, pi/2)");
            }
            std::vector<std::int64_t> out;
            {
              nb::gil_scoped_release release;
              out = cocone_candidates(*t.st, t.require_voronoi(), t.require_poles(), theta);
              const auto& row = t.st->row_of_rank();
              for (auto& v : out) v = row[v];
            }
            return to_numpy<3>(std::move(out));
          },
          nb::arg("theta"), "(K, 3) int64 cocone candidate triangles as input rows.")
      .def(
          "release",
          [](NativeTriangulation& t) {
            t.st->release();
            t.voronoi.reset();
          },
          "Free the triangulation and its Voronoi vertices (the poles stay).");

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
      nb::arg("points"), nb::arg("n_samples"), nb::arg("parallel") = false,
      "Triangles (K, 3) of the Delaunay triangulation of (P, 3) points whose three vertices\n"
      "are among the first n_samples rows.");
}

const RegisterBindings registered(bind);

}  // namespace
