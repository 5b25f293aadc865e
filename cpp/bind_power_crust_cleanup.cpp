#include <string>

#include "bindings.hpp"
#include "power_crust_cleanup.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using IndexVector = nb::ndarray<const std::int64_t, nb::shape<-1>, nb::c_contig, nb::device::cpu>;

nb::dict run(const PointsArray& vertices, const IndexVector& offsets, const IndexVector& corners,
             double merge_length, double min_angle_deg, double max_move,
             std::size_t target_vertices) {
  if (offsets.shape(0) < 1) throw std::invalid_argument("polygon_offsets must not be empty");
  const std::size_t n_polygons = offsets.shape(0) - 1;
  const std::int64_t* off = offsets.data();
  for (std::size_t p = 0; p < n_polygons; ++p) {
    if (off[p + 1] < off[p]) {
      throw std::invalid_argument("polygon_offsets must not decrease; row " +
                                  std::to_string(p + 1) + " does");
    }
  }
  if (off[n_polygons] != static_cast<std::int64_t>(corners.shape(0))) {
    throw std::invalid_argument("polygon_offsets must end at len(polygon_vertices) = " +
                                std::to_string(corners.shape(0)) + "; got " +
                                std::to_string(off[n_polygons]));
  }
  CleanupOptions options;
  options.merge_length = merge_length;
  options.min_angle_deg = min_angle_deg;
  options.max_move = max_move;
  options.target_vertices = target_vertices;
  CleanupResult r;
  {
    nb::gil_scoped_release release;
    r = clean_power_crust(vertices.data(), vertices.shape(0), off, n_polygons, corners.data(),
                          options);
  }
  const std::size_t nv = r.vertices.size() / 3, nf = r.faces.size() / 3;
  nb::dict out;
  out["vertices"] = owned(std::move(r.vertices), {nv, 3});
  out["faces"] = owned(std::move(r.faces), {nf, 3});
  out["face_polygon"] = owned(std::move(r.face_polygon), {nf});
  nb::dict counts;
  counts["merged"] = r.n_merged;
  counts["dropped_polygons"] = r.n_dropped_polygons;
  counts["kept_apart"] = r.n_kept_apart;
  counts["centre_fans"] = r.n_centre_fans;
  counts["collapses"] = r.n_collapses;
  counts["flips"] = r.n_flips;
  counts["decimated"] = r.n_decimated;
  counts["bad_left"] = r.n_bad_left;
  counts["untangled"] = r.n_untangled;
  counts["crossings_left"] = r.n_crossings_left;
  out["counts"] = counts;
  nb::dict timings;
  for (const auto& [name, seconds] : r.timings) timings[name.c_str()] = seconds;
  out["timings"] = timings;
  return out;
}

void bind(nb::module_& m) {
  m.def("clean_power_crust", &run, nb::arg("vertices"), nb::arg("polygon_offsets"),
        nb::arg("polygon_vertices"), nb::arg("merge_length"), nb::arg("min_angle_deg"),
        nb::arg("max_move"), nb::arg("target_vertices") = 0,
        "Triangle mesh of the closed polygon mesh (vertices (V, 3); polygon i is\n"
        "polygon_vertices[polygon_offsets[i]:polygon_offsets[i + 1]]): polygon edges shorter\n"
        "than merge_length contracted, polygons triangulated for their smallest angle, faces\n"
        "with an angle below min_angle_deg repaired by collapses (edges up to max_move long)\n"
        "and flips that keep the topology; decimated to about target_vertices vertices when\n"
        "> 0. Returns a dict: vertices (V', 3), faces (F', 3), face_polygon (F',), counts,\n"
        "timings. Raises ValueError on bad input.");
}

const RegisterBindings registered(bind);

}  // namespace
