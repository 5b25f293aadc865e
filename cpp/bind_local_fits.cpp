// Python binding of the local quadric fits (see crustmesh.analysis._noise).
#include <cmath>
#include <string>

#include "bindings.hpp"
#include "local_fits.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using NeighboursArray =
    nb::ndarray<const std::int64_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using ValuesArray = nb::ndarray<const double, nb::shape<-1>, nb::c_contig, nb::device::cpu>;

// Shapes first (the GIL held), then every index, reach and point (the GIL released).
void check_neighbourhoods(const PointsArray& points, const NeighboursArray& index,
                          const ValuesArray& reach) {
  const std::size_t n = points.shape(0), m = index.shape(0), k = index.shape(1);
  if (k < 7) {
    throw std::invalid_argument("index must have at least 7 columns (a quadric has 6 "
                                "coefficients); got " + std::to_string(k));
  }
  if (reach.shape(0) != m) {
    throw std::invalid_argument("reach must have one entry per index row; got " +
                                std::to_string(reach.shape(0)) + " for " + std::to_string(m) +
                                " rows");
  }
  nb::gil_scoped_release release;
  const std::int64_t* idx = index.data();
  for (std::size_t e = 0; e < m * k; ++e) {
    if (idx[e] < 0 || static_cast<std::uint64_t>(idx[e]) >= n) {
      throw std::invalid_argument("index row " + std::to_string(e / k) + " has index " +
                                  std::to_string(idx[e]) + " outside [0, " + std::to_string(n) +
                                  ")");
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (!(std::isfinite(reach.data()[i]) && reach.data()[i] >= 0.0)) {
      throw std::invalid_argument("reach must be finite and >= 0; row " + std::to_string(i) +
                                  " is " + std::to_string(reach.data()[i]));
    }
  }
  for (std::size_t e = 0; e < 3 * n; ++e) {
    if (!std::isfinite(points.data()[e])) {
      throw std::invalid_argument("points must be finite; row " + std::to_string(e / 3) +
                                  " is not");
    }
  }
}

void bind(nb::module_& m) {
  m.def(
      "quadric_fits",
      [](const PointsArray& points, const NeighboursArray& index, const ValuesArray& reach) {
        check_neighbourhoods(points, index, reach);
        const std::size_t rows = index.shape(0);
        std::vector<double> rms(rows), offset(3 * rows);
        {
          nb::gil_scoped_release release;
          quadric_fits(points.data(), index.data(), reach.data(), rows, index.shape(1),
                       rms.data(), offset.data());
        }
        return nb::make_tuple(owned(std::move(rms), {rows}),
                              owned(std::move(offset), {rows, 3}));
      },
      nb::arg("points"), nb::arg("index"), nb::arg("reach"),
      "For (N, 3) points, (M, k) neighbour rows (each starting with its sample, k >= 7) and\n"
      "their (M,) k-th neighbour distances: the quadric height fit's (M,) RMS residual over\n"
      "k - 6 degrees of freedom and the (M, 3) offset from the sample onto the fit, in the\n"
      "points' units (0 where the distance is 0).");

  m.def(
      "cylinder_fits",
      [](const PointsArray& points, const NeighboursArray& index, const ValuesArray& reach,
         double radius) {
        check_neighbourhoods(points, index, reach);
        if (!(std::isfinite(radius) && radius > 0.0)) {
          throw std::invalid_argument("radius must be finite and > 0; got " +
                                      std::to_string(radius));
        }
        const std::size_t rows = index.shape(0);
        std::vector<double> variance(rows), density(rows);
        {
          nb::gil_scoped_release release;
          cylinder_fits(points.data(), index.data(), reach.data(), rows, index.shape(1), radius,
                        variance.data(), density.data());
        }
        return nb::make_tuple(owned(std::move(variance), {rows}),
                              owned(std::move(density), {rows}));
      },
      nb::arg("points"), nb::arg("index"), nb::arg("reach"), nb::arg("radius"),
      "The quadric fit restricted to the neighbours within radius x the k-th distance of the\n"
      "sample laterally: its (M,) residual variance over the median of chi2(dof) (NaN with\n"
      "fewer than 4 degrees of freedom) and the (M,) samples per unit area of that disc.");
}

const RegisterBindings registered(bind);

}  // namespace
