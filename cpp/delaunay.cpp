#include "kernels.hpp"
#include "triangulation.hpp"

namespace crustmesh {

TetrahedraResult delaunay_tetrahedra(const double* xyz, std::size_t n, bool parallel) {
  const IndexedPoints pts = indexed_points(xyz, n);
  const auto dt = build_delaunay(pts, parallel);
  require_full_dimension(*dt);

  TetrahedraResult out;
  out.n_vertices = dt->number_of_vertices();
  std::int64_t next = 0;
  for (auto c = dt->all_cells_begin(); c != dt->all_cells_end(); ++c) {
    c->info() = dt->is_infinite(c) ? -1 : next++;
  }
  out.tetrahedra.reserve(4 * static_cast<std::size_t>(next));
  out.neighbours.reserve(4 * static_cast<std::size_t>(next));
  for (auto c = dt->finite_cells_begin(); c != dt->finite_cells_end(); ++c) {
    for (int k = 0; k < 4; ++k) {
      out.tetrahedra.push_back(c->vertex(k)->info());
      out.neighbours.push_back(c->neighbor(k)->info());
    }
  }
  return out;
}

}  // namespace crustmesh
