// Pairs of intersecting faces of a triangle mesh, by CGAL's Polygon_mesh_processing::
// self_intersections on a Surface_mesh (CGAL 5.5 has no triangle-soup variant): faces sharing an
// edge intersect only when they are coplanar and overlap, faces sharing a vertex only when one
// meets the other's opposite edge, and a face with collinear corners is reported with itself.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include "bindings.hpp"

namespace nb = nanobind;
using namespace crustmesh;

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;

std::string row_text(const std::int64_t* f) {
  return "(" + std::to_string(f[0]) + ", " + std::to_string(f[1]) + ", " + std::to_string(f[2]) +
         ")";
}

// Throws std::invalid_argument naming the first non-finite vertex, out-of-range index or face
// that repeats a vertex.
void validate(const double* vertices, std::size_t n_vertices, const std::int64_t* faces,
              std::size_t n_faces) {
  for (std::size_t v = 0; v < n_vertices; ++v) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(vertices[3 * v + k])) {
        throw std::invalid_argument("vertices must be finite; row " + std::to_string(v) +
                                    " is not");
      }
    }
  }
  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::int64_t* row = faces + 3 * f;
    for (int k = 0; k < 3; ++k) {
      if (row[k] < 0 || static_cast<std::size_t>(row[k]) >= n_vertices) {
        throw std::invalid_argument("faces row " + std::to_string(f) + " " + row_text(row) +
                                    " has index " + std::to_string(row[k]) +
                                    ", out of range for " + std::to_string(n_vertices) +
                                    " vertices");
      }
    }
    if (row[0] == row[1] || row[1] == row[2] || row[2] == row[0]) {
      throw std::invalid_argument("faces row " + std::to_string(f) + " " + row_text(row) +
                                  " repeats a vertex");
    }
  }
}

// The faces as a Surface_mesh whose face i is row i; throws std::invalid_argument at the first
// row that cannot join an oriented 2-manifold (an edge already in two faces or traversed the same
// way twice, or a vertex whose faces would form several fans that cannot be linked).
Mesh build_mesh(const double* vertices, std::size_t n_vertices, const std::int64_t* faces,
                std::size_t n_faces) {
  Mesh mesh;
  mesh.reserve(n_vertices, 3 * n_faces / 2, n_faces);
  for (std::size_t v = 0; v < n_vertices; ++v) {
    mesh.add_vertex(Kernel::Point_3(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]));
  }
  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::int64_t* row = faces + 3 * f;
    const Mesh::Face_index added =
        mesh.add_face(Mesh::Vertex_index(static_cast<Mesh::size_type>(row[0])),
                      Mesh::Vertex_index(static_cast<Mesh::size_type>(row[1])),
                      Mesh::Vertex_index(static_cast<Mesh::size_type>(row[2])));
    if (added == Mesh::null_face()) {
      throw std::invalid_argument(
          "faces must form an oriented 2-manifold for self_intersections; row " +
          std::to_string(f) + " " + row_text(row) +
          " cannot be added (an edge already in two faces or traversed the same way by another "
          "face, or a non-manifold vertex)");
    }
  }
  return mesh;
}

void bind(nb::module_& m) {
  m.def(
      "self_intersections",
      [](const PointsArray& vertices, const FacesArray& faces) {
        const std::size_t n = vertices.shape(0), nf = faces.shape(0);
        if (n >= (std::size_t{1} << 31) || nf >= (std::size_t{1} << 31)) {
          throw std::invalid_argument("self_intersections supports fewer than 2**31 vertices "
                                      "and faces");
        }
        std::vector<std::int64_t> pairs;
        {
          nb::gil_scoped_release release;
          validate(vertices.data(), n, faces.data(), nf);
          const Mesh mesh = build_mesh(vertices.data(), n, faces.data(), nf);
          std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> found;
          CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(found));
          std::vector<std::pair<std::int64_t, std::int64_t>> ordered;
          ordered.reserve(found.size());
          for (const auto& [a, b] : found) {
            const std::int64_t i = a.idx(), j = b.idx();
            ordered.emplace_back(std::min(i, j), std::max(i, j));
          }
          std::sort(ordered.begin(), ordered.end());
          ordered.erase(std::unique(ordered.begin(), ordered.end()), ordered.end());
          pairs.reserve(2 * ordered.size());
          for (const auto& [i, j] : ordered) {
            pairs.push_back(i);
            pairs.push_back(j);
          }
        }
        return to_numpy<2>(std::move(pairs));
      },
      nb::arg("vertices"), nb::arg("faces"),
      "Pairs (K, 2) of intersecting faces (row indices, i <= j, sorted) of the oriented\n"
      "2-manifold (F, 3) faces over (V, 3) vertices, by CGAL's\n"
      "Polygon_mesh_processing::self_intersections; a face with collinear corners appears as\n"
      "(f, f). Raises ValueError on a non-finite vertex, an index out of range, a face\n"
      "repeating a vertex, or faces that do not form an oriented 2-manifold.");
}

const RegisterBindings registered(bind);

}  // namespace
