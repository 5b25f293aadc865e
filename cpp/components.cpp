#include "components.hpp"

#include "union_find.hpp"

namespace crustmesh {

std::vector<std::int32_t> vertex_components(const std::int64_t* faces, std::size_t n_faces,
                                            std::size_t n) {
  UnionFind uf(n);
  for (std::size_t f = 0; f < n_faces; ++f) {
    uf.unite(faces[3 * f], faces[3 * f + 1]);
    uf.unite(faces[3 * f], faces[3 * f + 2]);
  }
  // The smaller id becomes the root: each root is its component's smallest vertex, met first.
  std::vector<std::int32_t> label(n);
  std::int32_t next = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const std::int64_t root = uf.find(static_cast<std::int64_t>(v));
    label[v] = root == static_cast<std::int64_t>(v) ? next++ : label[root];
  }
  return label;
}

}  // namespace crustmesh
