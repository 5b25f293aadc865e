#include "crust.hpp"
#include "sample_triangulation.hpp"

namespace crustmesh {

std::vector<std::int64_t> sample_triangles(const double* xyz, std::size_t n,
                                           std::size_t n_samples, bool parallel) {
  std::vector<std::int64_t> rows(n_samples);
  for (std::size_t i = 0; i < n_samples; ++i) rows[i] = static_cast<std::int64_t>(i);
  const SampleTriangulation st(xyz, n_samples, rows.data(), n_samples, xyz + 3 * n_samples,
                               n - n_samples, parallel);
  const Delaunay& dt = st.dt();
  const auto& row = st.row_of_rank();
  std::vector<std::int64_t> out;
  for (auto f = dt.finite_facets_begin(); f != dt.finite_facets_end(); ++f) {
    std::int64_t v[3];
    int k = 0;
    bool samples = true;
    for (int i = 0; i < 4 && samples; ++i) {
      if (i == f->second) continue;
      const auto vh = f->first->vertex(i);
      samples = st.is_sample(vh);
      if (samples) v[k++] = row[vh->info()];
    }
    if (samples) out.insert(out.end(), v, v + 3);
  }
  return out;
}

}  // namespace crustmesh
