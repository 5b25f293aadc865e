// Python binding of the crust filter's native pipeline (see crustmesh.filtering).
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>

#include "bindings.hpp"
#include "filtering.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using VectorArray = nb::ndarray<const double, nb::shape<-1>, nb::c_contig, nb::device::cpu>;
using MaskArray = nb::ndarray<const std::uint8_t, nb::shape<-1>, nb::c_contig, nb::device::cpu>;

void bind(nb::module_& m) {
  m.def(
      "filter_crust",
      [](const PointsArray& points, const FacesArray& faces, const PointsArray& normals,
         const VectorArray& cost, const MaskArray& alive, double sharp_wedge_rad,
         int outer_sheet, int max_passes) {
        const std::size_t n = points.shape(0), nf = faces.shape(0);
        if (normals.shape(0) != n) {
          throw std::invalid_argument("normals must have one row per point; got " +
                                      std::to_string(normals.shape(0)) + " rows for " +
                                      std::to_string(n) + " points");
        }
        if (cost.shape(0) != nf || alive.shape(0) != nf) {
          throw std::invalid_argument("cost and alive must have one entry per face (" +
                                      std::to_string(nf) + ")");
        }
        for (std::size_t f = 0; f < nf; ++f) {
          if (!std::isfinite(cost.data()[f])) {
            throw std::invalid_argument("cost must be finite; row " + std::to_string(f) +
                                        " is not");
          }
        }
        if (!(sharp_wedge_rad < 6.3) || max_passes < 0) {
          throw std::invalid_argument("sharp_wedge_rad must be < 2 pi and max_passes >= 0");
        }
        filtering::FilterOptions options;
        options.sharp_wedge_rad = sharp_wedge_rad;
        options.outer_sheet = outer_sheet;
        options.max_passes = max_passes;
        filtering::FilterOutput out;
        {
          nb::gil_scoped_release release;
          out = filtering::run_filter(points.data(), n, faces.data(), nf, normals.data(),
                                      cost.data(), alive.data(), options);
        }
        nb::dict result;
        result["state"] = owned(std::move(out.state), {out.state.size()});
        result["flip"] = owned(std::move(out.flip), {out.flip.size()});
        result["votes"] = owned(std::move(out.votes), {out.votes.size()});
        result["has_umbrella"] = owned(std::move(out.has_umbrella), {out.has_umbrella.size()});
        result["n_completed_faces"] = out.n_completed_faces;
        result["n_completion_groups"] = out.n_completion_groups;
        result["n_boundary_edges"] = out.n_boundary_edges;
        result["timings"] = out.timings;
        return result;
      },
      nb::arg("points"), nb::arg("faces"), nb::arg("normals"), nb::arg("cost"),
      nb::arg("alive"), nb::arg("sharp_wedge_rad"), nb::arg("outer_sheet"),
      nb::arg("max_passes"),
      "Native crust filter after the normal test. Returns a dict: state (F,) int8 codes\n"
      "(0 kept, 1 duplicate, 2 normal, 3 sharp_edge, 4 outer_sheet, 5 umbrella, 6 edge,\n"
      "7 vertex, 8 orientation), flip (F,) uint8, votes (F,) int8, has_umbrella (N,) uint8,\n"
      "n_completed_faces, n_completion_groups, timings [(step, seconds)].");

  m.def(
      "face_geometry",
      [](const PointsArray& points, const FacesArray& faces, const PointsArray& normals,
         double cos_limit, bool all_vertices) {
        const std::size_t n = points.shape(0), nf = faces.shape(0);
        if (normals.shape(0) != n) {
          throw std::invalid_argument("normals must have one row per point");
        }
        check_face_indices(faces, static_cast<std::int64_t>(n));
        filtering::FaceGeometry out;
        {
          nb::gil_scoped_release release;
          out = filtering::face_geometry(points.data(), n, faces.data(), nf, normals.data(),
                                         cos_limit, all_vertices);
        }
        nb::dict result;
        result["flat"] = owned(std::move(out.flat), {nf});
        result["alive"] = owned(std::move(out.alive), {nf});
        result["cost"] = owned(std::move(out.cost), {nf});
        result["span"] = owned(std::move(out.span), {nf});
        return result;
      },
      nb::arg("points"), nb::arg("faces"), nb::arg("normals"), nb::arg("cos_limit"),
      nb::arg("all_vertices"),
      "The filter's per-face steps: flat (F,) uint8 (repeated vertex or no area), alive (F,)\n"
      "uint8 (normal test), cost (F,) float64 (circumradius over spacing plus alignment), span\n"
      "(F,) float64 (longest edge over its vertices' largest local spacing).");

  m.def(
      "fill_holes",
      [](const PointsArray& points, const FacesArray& faces, std::size_t max_edges) {
        const std::size_t n = points.shape(0), nf = faces.shape(0);
        filtering::check_faces(faces.data(), nf, n);
        filtering::HoleFill out;
        {
          nb::gil_scoped_release release;
          out = filtering::fill_holes(points.data(), n, faces.data(), nf, max_edges);
        }
        return nb::make_tuple(to_numpy<3>(std::move(out.faces)), out.n_loops, out.n_filled);
      },
      nb::arg("points"), nb::arg("faces"), nb::arg("max_edges"),
      "Minimum-area triangulations (k, 3) of the boundary loops of at most max_edges edges of\n"
      "an oriented manifold (F, 3) face set, adding no existing edge; returns (faces, loops\n"
      "seen, loops filled).");

  m.def(
      "fold_vertices",
      [](const PointsArray& points, const FacesArray& faces) {
        const std::size_t n = points.shape(0), nf = faces.shape(0);
        check_face_indices(faces, static_cast<std::int64_t>(n));
        std::vector<filtering::Index> out;
        {
          nb::gil_scoped_release release;
          out = filtering::fold_vertices(points.data(), n, faces.data(), nf);
        }
        const std::size_t size = out.size();
        return owned(std::move(out), {size});
      },
      nb::arg("points"), nb::arg("faces"),
      "(K,) int64, ascending: the vertices of the (F, 3) faces that face away from the\n"
      "area-weighted normal at one of their corners (folded back over their neighbours).");

  m.def(
      "crossing_faces",
      [](const PointsArray& points, const FacesArray& faces, const FacesArray& queries) {
        const std::size_t n = points.shape(0), nf = faces.shape(0), nq = queries.shape(0);
        filtering::check_faces(faces.data(), nf, n);
        filtering::check_faces(queries.data(), nq, n);
        std::vector<std::uint8_t> out;
        {
          nb::gil_scoped_release release;
          out = filtering::crossing_faces(points.data(), faces.data(), nf, queries.data(), nq);
        }
        return owned(std::move(out), {nq});
      },
      nb::arg("points"), nb::arg("faces"), nb::arg("queries"),
      "(Q,) uint8: 1 where a query triangle of (Q, 3) crosses one of the (F, 3) faces (exact\n"
      "predicates; a shared edge or vertex alone is no crossing).");

  m.def(
      "cleanup_faces",
      [](const PointsArray& points, const FacesArray& faces, const VectorArray& cost) {
        const std::size_t n = points.shape(0), nf = faces.shape(0);
        if (cost.shape(0) != nf) {
          throw std::invalid_argument("cost must have one entry per face (" +
                                      std::to_string(nf) + ")");
        }
        filtering::FilterOutput out;
        {
          nb::gil_scoped_release release;
          out = filtering::run_cleanup(points.data(), n, faces.data(), nf, cost.data());
        }
        nb::dict result;
        result["state"] = owned(std::move(out.state), {out.state.size()});
        result["flip"] = owned(std::move(out.flip), {out.flip.size()});
        result["timings"] = out.timings;
        return result;
      },
      nb::arg("points"), nb::arg("faces"), nb::arg("cost"),
      "The final cleanup and outward orientation alone, on (F, 3) faces with (F,) costs (lower\n"
      "is kept first); returns a dict with state and flip as filter_crust does.");
}

const RegisterBindings registered(bind);

}  // namespace
