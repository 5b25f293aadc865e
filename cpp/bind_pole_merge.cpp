#include <array>
#include <cmath>
#include <string>

#include "bindings.hpp"
#include "pole_merge.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using ValuesArray = nb::ndarray<const double, nb::shape<-1>, nb::c_contig, nb::device::cpu>;

void bind(nb::module_& m) {
  m.def(
      "merge_poles",
      [](const PointsArray& centres, const ValuesArray& squared_radii,
         const ValuesArray& merge_radii) {
        const std::size_t n = centres.shape(0);
        if (squared_radii.shape(0) != n || merge_radii.shape(0) != n) {
          throw std::invalid_argument(
              "centres, squared_radii and merge_radii must have the same length; got " +
              std::to_string(n) + ", " + std::to_string(squared_radii.shape(0)) + " and " +
              std::to_string(merge_radii.shape(0)));
        }
        std::vector<std::int64_t> keeper;
        {
          nb::gil_scoped_release release;
          std::vector<std::array<double, 3>> centre(n);
          std::vector<double> d2(squared_radii.data(), squared_radii.data() + n);
          std::vector<double> delta(merge_radii.data(), merge_radii.data() + n);
          for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) centre[i][k] = centres(i, k);
            if (std::isnan(d2[i])) {  // kept as it is, and sorted last
              d2[i] = -INFINITY;
              delta[i] = 0.0;
            }
          }
          keeper = merge_poles(centre, d2, delta);
        }
        return owned(std::move(keeper), {n});
      },
      nb::arg("centres"), nb::arg("squared_radii"), nb::arg("merge_radii"),
      "For (P, 3) ball centres, (P,) squared radii and (P,) merge radii, the (P,) index of the\n"
      "ball that replaces each: itself, or a larger ball whose centre lies within its merge\n"
      "radius (greedy, largest first). Balls with a non-positive or non-finite merge radius or\n"
      "radius are kept.");
}

const RegisterBindings registered(bind);

}  // namespace
