#include "kernels.hpp"
#include "triangulation.hpp"

namespace crustmesh {

std::vector<std::int64_t> sample_triangles(const double* xyz, std::size_t n,
                                           std::size_t n_samples, bool parallel) {
  const IndexedPoints pts = indexed_points(xyz, n);
  const auto dt = build_delaunay(pts, parallel);
  require_full_dimension(*dt);

  const auto is_sample = [n_samples](const Delaunay::Vertex_handle& v) {
    return v->info() < static_cast<std::int64_t>(n_samples);
  };
  std::vector<std::int64_t> out;
  for (auto f = dt->finite_facets_begin(); f != dt->finite_facets_end(); ++f) {
    const auto& cell = f->first;
    const int skip = f->second;
    Delaunay::Vertex_handle v[3];
    int k = 0;
    for (int i = 0; i < 4; ++i) {
      if (i != skip) v[k++] = cell->vertex(i);
    }
    if (is_sample(v[0]) && is_sample(v[1]) && is_sample(v[2])) {
      for (const auto& vh : v) out.push_back(vh->info());
    }
  }
  return out;
}

}  // namespace crustmesh
