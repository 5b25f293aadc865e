#include <nanobind/stl/optional.h>

#include <cmath>
#include <optional>

#include "bindings.hpp"
#include "power_crust.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using FlagsArray =
    nb::ndarray<const bool, nb::shape<-1, 2>, nb::c_contig, nb::device::cpu>;

using RadiiArray = nb::ndarray<const double, nb::shape<-1>, nb::c_contig, nb::device::cpu>;

nb::dict run(const PointsArray& points, const FlagsArray& exclude,
             std::optional<RadiiArray> min_radius, double bad_pole_threshold,
             bool drop_both_bad_poles, double deep_cos, double second_pass_deep_cos,
             double merge_tolerance, bool parallel) {
  require_rows(points, 4);
  const std::size_t n = points.shape(0);
  if (exclude.shape(0) != n) {
    throw std::invalid_argument("exclude must have shape (" + std::to_string(n) +
                                ", 2); got (" + std::to_string(exclude.shape(0)) + ", 2)");
  }
  const double* radii = nullptr;
  if (min_radius.has_value()) {
    if (min_radius->shape(0) != n) {
      throw std::invalid_argument("min_radius must have shape (" + std::to_string(n) +
                                  ",); got (" + std::to_string(min_radius->shape(0)) + ",)");
    }
    radii = min_radius->data();
    for (std::size_t i = 0; i < n; ++i) {
      if (!(radii[i] >= 0.0) || !std::isfinite(radii[i])) {
        throw std::invalid_argument("min_radius must be finite and >= 0; row " +
                                    std::to_string(i) + " is " + std::to_string(radii[i]));
      }
    }
  }
  if (!std::isfinite(deep_cos) || !std::isfinite(second_pass_deep_cos)) {
    throw std::invalid_argument("the deep-intersection thresholds must be finite");
  }
  if (!(merge_tolerance >= 0.0 && merge_tolerance <= 1.0)) {
    throw std::invalid_argument("merge_tolerance must lie in [0, 1]; got " +
                                std::to_string(merge_tolerance));
  }
  PowerCrustOptions options;
  options.deep_cos = deep_cos;
  options.second_pass_deep_cos = second_pass_deep_cos;
  options.merge_tolerance = merge_tolerance;
  options.bad_pole_threshold = bad_pole_threshold;
  options.drop_both_bad_poles = drop_both_bad_poles;
  options.parallel = parallel;
  PowerCrustResult r;
  {
    nb::gil_scoped_release release;
    static_assert(sizeof(bool) == sizeof(std::uint8_t), "bool flags are read as bytes");
    r = power_crust(points.data(), n, reinterpret_cast<const std::uint8_t*>(exclude.data()),
                    radii, options);
  }
  const std::size_t n_poles = r.pole_radii.size();
  const std::size_t n_vertices = r.vertices.size() / 3;
  const std::size_t n_faces = r.faces.size() / 3;
  const std::size_t n_polygons = r.polygon_poles.size() / 2;
  const std::size_t n_triangles = r.shape_triangles.size() / 3;
  const std::size_t n_edges = r.shape_edges.size() / 2;
  nb::dict out;
  out["sample_poles"] = owned(std::move(r.sample_poles), {n, 2});
  out["bad_samples"] = owned(std::move(r.bad_samples), {n});
  out["pole_points"] = owned(std::move(r.pole_points), {n_poles, 3});
  out["pole_radii"] = owned(std::move(r.pole_radii), {n_poles});
  out["pole_labels"] = owned(std::move(r.pole_labels), {n_poles});
  out["pole_stage"] = owned(std::move(r.pole_stage), {n_poles});
  out["pole_hidden"] = owned(std::move(r.pole_hidden), {n_poles});
  out["vertices"] = owned(std::move(r.vertices), {n_vertices, 3});
  out["faces"] = owned(std::move(r.faces), {n_faces, 3});
  out["face_polygon"] = owned(std::move(r.face_polygon), {n_faces});
  out["polygon_poles"] = owned(std::move(r.polygon_poles), {n_polygons, 2});
  const std::size_t n_corners = r.polygon_vertices.size();
  out["polygon_offsets"] = owned(std::move(r.polygon_offsets), {n_polygons + 1});
  out["polygon_vertices"] = owned(std::move(r.polygon_vertices), {n_corners});
  out["shape_triangles"] = owned(std::move(r.shape_triangles), {n_triangles, 3});
  out["shape_edges"] = owned(std::move(r.shape_edges), {n_edges, 2});
  out["n_delaunay_cells"] = r.n_delaunay_cells;
  out["n_unreliable_centres"] = r.n_unreliable_centres;
  out["n_excluded"] = r.n_excluded;
  out["n_bad_poles"] = r.n_bad_poles;
  out["n_small_poles"] = r.n_small_poles;
  out["n_raw_poles"] = r.n_raw_poles;
  out["n_regular_cells"] = r.n_regular_cells;
  out["n_unbounded_faces"] = r.n_unbounded_faces;
  out["n_exact_vertices"] = r.n_exact_vertices;
  out["n_flat_vertices"] = r.n_flat_vertices;
  nb::dict timings;
  for (const auto& [name, seconds] : r.timings) timings[name.c_str()] = seconds;
  out["timings"] = timings;
  return out;
}

void bind(nb::module_& m) {
  m.def("power_crust", &run, nb::arg("points"), nb::arg("exclude"),
        nb::arg("min_radius").none(), nb::arg("bad_pole_threshold"),
        nb::arg("drop_both_bad_poles"), nb::arg("deep_cos"), nb::arg("second_pass_deep_cos"),
        nb::arg("merge_tolerance"), nb::arg("parallel") = false,
        "Power crust of (N, 3) distinct points; exclude is an (N, 2) bool array of (first,\n"
        "second) poles to leave out; min_radius (N,) or None leaves out the poles of a sample\n"
        "smaller than its value; bad_pole_threshold r < 1 runs the bad-pole test (second pole\n"
        "dropped, both with drop_both_bad_poles); a pole is merged into a larger one whose centre is nearer\n"
        "than merge_tolerance times its sample's smaller polar radius; parallel inserts with TBB.\n"
        "Returns a dict of NumPy"
        " arrays: sample_poles (N, 2), bad_samples (N,), pole_points (P, 3), pole_radii, pole_labels (1 inner,\n"
        "0 outer), pole_stage, pole_hidden (P,), vertices (V, 3), faces (F, 3), face_polygon\n"
        "(F,), polygon_poles (Q, 2) (inner, outer; -1 for a bounding site), the power faces as\n"
        "polygons (polygon_offsets (Q + 1,) into polygon_vertices), shape_triangles\n"
        "(T, 3), shape_edges (E, 2), counts and timings. Raises ValueError on bad input,\n"
        "ArithmeticError when the points span less than 3D.");
}

const RegisterBindings registered(bind);

}  // namespace
