// Python binding of the crease-recovering edge flips (see crustmesh.filtering._crease_flips).
#include <cmath>

#include "bindings.hpp"
#include "crease_flips.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

void bind(nb::module_& m) {
  m.def(
      "recover_creases",
      [](const PointsArray& points, const FacesArray& faces, double min_turn_rad,
         double min_angle_rad) {
        CreaseFlipOptions options;
        options.min_turn_rad = min_turn_rad;
        options.min_angle_rad = min_angle_rad;
        CreaseFlipResult out;
        {
          nb::gil_scoped_release release;
          out = recover_creases(points.data(), points.shape(0), faces.data(), faces.shape(0),
                                options);
        }
        const std::size_t nf = out.changed.size();
        return nb::make_tuple(to_numpy<3>(std::move(out.faces)),
                              owned(std::move(out.changed), {nf}), out.n_flips, out.n_crossing);
      },
      nb::arg("points"), nb::arg("faces"), nb::arg("min_turn_rad"), nb::arg("min_angle_rad"),
      "Edge flips lowering the total absolute mean curvature of the oriented manifold (F, 3)\n"
      "faces by more than min_turn_rad x the flipped edge's length each; returns (faces (F, 3),\n"
      "changed (F,) uint8, flips taken, flips refused for a crossing).");
}

const RegisterBindings registered(bind);

}  // namespace
