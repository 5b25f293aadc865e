// Python bindings of a tile certificate's per-facet passes (see crustmesh.tiles._certify).
#include <nanobind/stl/string.h>

#include <cmath>
#include <string>

#include "bindings.hpp"
#include "tile_certificate.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

template <int Cols>
using Int64Array =
    nb::ndarray<const std::int64_t, nb::shape<-1, Cols>, nb::c_contig, nb::device::cpu>;
using IndexVector = nb::ndarray<const std::int64_t, nb::shape<-1>, nb::c_contig, nb::device::cpu>;
using ValuesArray = nb::ndarray<const double, nb::shape<-1>, nb::c_contig, nb::device::cpu>;
using MaskArray = nb::ndarray<const std::uint8_t, nb::shape<-1>, nb::c_contig, nb::device::cpu>;
using CornerArray = nb::ndarray<const double, nb::shape<3>, nb::c_contig, nb::device::cpu>;

void require_length(const char* name, std::size_t got, std::size_t want, const char* per) {
  if (got != want) {
    throw std::invalid_argument(std::string(name) + " must have one row per " + per + " (" +
                                std::to_string(want) + "); got " + std::to_string(got));
  }
}

// Checks the shared inputs of both passes and returns the view the kernels read.
CertificateInput checked(const PointsArray& points, const Int64Array<4>& tetrahedra,
                         const Int64Array<4>& neighbours, const PointsArray& centres,
                         const IndexVector& tet, const IndexVector& face,
                         const PointsArray& axis) {
  const std::size_t n = points.shape(0), m = tetrahedra.shape(0), f = tet.shape(0);
  require_length("neighbours", neighbours.shape(0), m, "tetrahedron");
  require_length("centres", centres.shape(0), m, "tetrahedron");
  require_length("face", face.shape(0), f, "facet (entry of tet)");
  require_length("axis", axis.shape(0), n, "point");
  for (std::size_t i = 0; i < 4 * m; ++i) {
    const std::int64_t v = tetrahedra.data()[i], t = neighbours.data()[i];
    if (v < 0 || v >= static_cast<std::int64_t>(n)) {
      throw std::invalid_argument("tetrahedra row " + std::to_string(i / 4) + " has vertex " +
                                  std::to_string(v) + ", outside [0, " + std::to_string(n) +
                                  ")");
    }
    if (t < -1 || t >= static_cast<std::int64_t>(m)) {
      throw std::invalid_argument("neighbours row " + std::to_string(i / 4) + " has " +
                                  std::to_string(t) + ", outside [-1, " + std::to_string(m) +
                                  ")");
    }
  }
  for (std::size_t i = 0; i < f; ++i) {
    const std::int64_t t = tet.data()[i], k = face.data()[i];
    if (t < 0 || t >= static_cast<std::int64_t>(m) || k < 0 || k > 3) {
      throw std::invalid_argument("facet " + std::to_string(i) + " is (tet " +
                                  std::to_string(t) + ", face " + std::to_string(k) +
                                  "); tet must be in [0, " + std::to_string(m) +
                                  ") and face in [0, 3]");
    }
  }
  return {points.data(), tetrahedra.data(), neighbours.data(), centres.data(),
          tet.data(),    face.data(),       f,                 axis.data()};
}

void bind(nb::module_& m) {
  m.def(
      "certificate_pole_spread",
      [](const PointsArray& points, const Int64Array<4>& tetrahedra,
         const Int64Array<4>& neighbours, const PointsArray& centres, const IndexVector& tet,
         const IndexVector& face, const PointsArray& axis, const ValuesArray& reach) {
        const CertificateInput in =
            checked(points, tetrahedra, neighbours, centres, tet, face, axis);
        const std::size_t n = points.shape(0);
        require_length("reach", reach.shape(0), n, "point");
        PoleSpread out;
        {
          nb::gil_scoped_release release;
          out = pole_spread(in, n, reach.data());
        }
        return nb::make_tuple(owned(std::move(out.lateral), {n}),
                              owned(std::move(out.rays), {n, 2}),
                              owned(std::move(out.bad), {n}));
      },
      nb::arg("points"), nb::arg("tetrahedra"), nb::arg("neighbours"), nb::arg("centres"),
      nb::arg("tet"), nb::arg("face"), nb::arg("axis"), nb::arg("reach"),
      "Pass 1 of a tile's cocone certificate over the facets (tet[i], face[i]): for each of\n"
      "the (N,) points, how far its Voronoi cell strays from its pole line `axis` within\n"
      "`reach` of it ((N,) float64), whether a ray of the cell leaves along +axis / -axis\n"
      "((N, 2) uint8) and whether it is next to a facet with no finite dual edge ((N,) uint8).\n"
      "centres are the (M, 3) circumcentres, NaN where flat or not computed.");
  m.def(
      "certificate_decisions",
      [](const PointsArray& points, const Int64Array<4>& tetrahedra,
         const Int64Array<4>& neighbours, const PointsArray& centres, const IndexVector& tet,
         const IndexVector& face, const PointsArray& axis, const ValuesArray& wide,
         const ValuesArray& narrow, const MaskArray& core, const MaskArray& check,
         const CornerArray& lo, const CornerArray& hi, const MaskArray& has_extra,
         const PointsArray& extra_lo, const PointsArray& extra_hi) {
        const CertificateInput in =
            checked(points, tetrahedra, neighbours, centres, tet, face, axis);
        const std::size_t n = points.shape(0);
        require_length("wide", wide.shape(0), n, "point");
        require_length("narrow", narrow.shape(0), n, "point");
        require_length("core", core.shape(0), n, "point");
        require_length("check", check.shape(0), n, "point");
        require_length("has_extra", has_extra.shape(0), n, "point");
        require_length("extra_lo", extra_lo.shape(0), n, "point");
        require_length("extra_hi", extra_hi.shape(0), n, "point");
        DecisionInput dec{wide.data(),
                          narrow.data(),
                          core.data(),
                          check.data(),
                          {lo(0), lo(1), lo(2)},
                          {hi(0), hi(1), hi(2)},
                          has_extra.data(),
                          extra_lo.data(),
                          extra_hi.data()};
        Decisions out;
        {
          nb::gil_scoped_release release;
          out = decide_facets(in, n, dec);
        }
        const std::size_t nu = out.uncertain.size() / 3, na = out.accepted.size() / 3,
                          nr = out.rejected.size() / 3;
        return nb::make_tuple(owned(std::move(out.incomplete), {n}), out.n_flat,
                              owned(std::move(out.uncertain), {nu, 3}),
                              owned(std::move(out.accepted), {na, 3}),
                              owned(std::move(out.rejected), {nr, 3}));
      },
      nb::arg("points"), nb::arg("tetrahedra"), nb::arg("neighbours"), nb::arg("centres"),
      nb::arg("tet"), nb::arg("face"), nb::arg("axis"), nb::arg("wide"), nb::arg("narrow"),
      nb::arg("core"), nb::arg("check"), nb::arg("lo"), nb::arg("hi"), nb::arg("has_extra"),
      nb::arg("extra_lo"), nb::arg("extra_hi"),
      "Pass 2 of a tile's cocone certificate over the facets (tet[i], face[i]): the (N,) uint8\n"
      "core samples whose cocone might miss a whole-run facet (among those in `check`), the\n"
      "count of owned facets next to a flat tetrahedron, and the owned facets (k, 3) int64\n"
      "(ascending per row, in facet order) left uncertain, accepted and rejected. wide and\n"
      "narrow are the sines of each point's cocone angle widened / narrowed by its pole bound;\n"
      "lo, hi the known box B' (NaN: none); extra_lo, extra_hi a second known box per point\n"
      "where has_extra.");
}

const RegisterBindings registered(bind);

}  // namespace
