#include <array>
#include <vector>

#include "filtering.hpp"

namespace crustmesh {
namespace filtering {
namespace {

// The cross product (b - a) x (c - a), in NumPy's np.cross order of operations.
std::array<double, 3> face_normal(const double* points, const Index* face) {
  const double* a = points + 3 * face[0];
  const double* b = points + 3 * face[1];
  const double* c = points + 3 * face[2];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
}

}  // namespace

std::vector<Index> fold_vertices(const double* points, std::size_t n_vertices, const Index* faces,
                                 std::size_t n_faces) {
  // Per corner slot k, the sum over the faces with the vertex in that slot, in face order, then
  // the three slots in order: the additions of the NumPy version, so the same bits.
  std::vector<double> slot(9 * n_vertices, 0.0);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const std::array<double, 3> normal = face_normal(points, faces + 3 * f);
    for (std::size_t k = 0; k < 3; ++k) {
      double* sum = slot.data() + 3 * (k * n_vertices + static_cast<std::size_t>(faces[3 * f + k]));
      for (int j = 0; j < 3; ++j) sum[j] += normal[j];
    }
  }
  std::vector<double> vertex_normal(3 * n_vertices);
  for (std::size_t v = 0; v < 3 * n_vertices; ++v) {
    vertex_normal[v] = (slot[v] + slot[3 * n_vertices + v]) + slot[6 * n_vertices + v];
  }
  std::vector<std::uint8_t> folded(n_vertices, 0);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const Index* face = faces + 3 * f;
    const std::array<double, 3> normal = face_normal(points, face);
    for (int k = 0; k < 3; ++k) {
      const double* m = vertex_normal.data() + 3 * face[k];
      if (normal[0] * m[0] + normal[1] * m[1] + normal[2] * m[2] < 0) {
        folded[face[0]] = folded[face[1]] = folded[face[2]] = 1;
        break;
      }
    }
  }
  std::vector<Index> out;
  for (std::size_t v = 0; v < n_vertices; ++v) {
    if (folded[v]) out.push_back(static_cast<Index>(v));
  }
  return out;
}

}  // namespace filtering
}  // namespace crustmesh
