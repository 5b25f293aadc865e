#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "filtering.hpp"

namespace crustmesh {
namespace filtering {
namespace {

// Inserts length into the ascending three shortest distinct lengths seen (the same edge comes
// from each face on it, with bit-identical lengths).
void insert_distinct(std::array<double, 3>& shortest, double length) {
  if (length >= shortest[2] || length == shortest[0] || length == shortest[1]) return;
  shortest[2] = length;
  if (shortest[2] < shortest[1]) std::swap(shortest[1], shortest[2]);
  if (shortest[1] < shortest[0]) std::swap(shortest[0], shortest[1]);
}

// The third shortest distinct edge, or the longest one when the vertex has fewer.
double third_shortest(const std::array<double, 3>& shortest) {
  for (int k = 2; k > 0; --k) {
    if (std::isfinite(shortest[k])) return shortest[k];
  }
  return shortest[0];
}

}  // namespace

FaceGeometry face_geometry(const double* points, std::size_t n_vertices, const Index* faces,
                           std::size_t n_faces, const double* normals, double cos_limit,
                           bool all_vertices) {
  FaceGeometry out;
  out.flat.assign(n_faces, 0);
  out.alive.assign(n_faces, 0);
  out.cost.assign(n_faces, 0.0);
  out.span.assign(n_faces, 0.0);
  // The three shortest distinct edges of non-flat faces at each vertex, ascending.
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::vector<std::array<double, 3>> shortest(n_vertices, {kNone, kNone, kNone});
  std::vector<double> radius(n_faces, 0.0), cos_min(n_faces, 1.0), longest_edge(n_faces, 0.0);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const Index* v = faces + 3 * f;
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      out.flat[f] = 1;
      continue;
    }
    const double* a = points + 3 * v[0];
    const double* b = points + 3 * v[1];
    const double* c = points + 3 * v[2];
    const double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double bc[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
    const double ac[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double cr[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
                          ab[0] * ac[1] - ab[1] * ac[0]};
    const double double_area = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    const double lab = std::sqrt(ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]);
    const double lbc = std::sqrt(bc[0] * bc[0] + bc[1] * bc[1] + bc[2] * bc[2]);
    const double lca = std::sqrt(ac[0] * ac[0] + ac[1] * ac[1] + ac[2] * ac[2]);
    const double longest = std::max(std::max(lab, lbc), lca);
    if (!(double_area > 1e-12 * longest * longest)) {
      out.flat[f] = 1;
      continue;
    }
    double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo;
    for (int k = 0; k < 3; ++k) {
      const double* n = normals + 3 * v[k];
      const double cosine =
          std::abs((n[0] * cr[0] + n[1] * cr[1] + n[2] * cr[2]) / double_area);
      lo = std::fmin(lo, cosine);
      hi = std::fmax(hi, cosine);
    }
    cos_min[f] = std::isnan(lo) ? 1.0 : lo;
    const double tested = std::isnan(hi) ? 1.0 : (all_vertices ? cos_min[f] : hi);
    out.alive[f] = tested >= cos_limit - 1e-12;
    radius[f] = lab * lbc * lca / (2.0 * double_area);
    longest_edge[f] = longest;
    const double length[3] = {lab, lbc, lca};
    for (int k = 0; k < 3; ++k) {
      insert_distinct(shortest[v[k]], length[k]);
      insert_distinct(shortest[v[(k + 1) % 3]], length[k]);
    }
  }
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (out.flat[f]) continue;
    const Index* v = faces + 3 * f;
    const double h = (shortest[v[0]][0] + shortest[v[1]][0] + shortest[v[2]][0]) / 3.0;
    out.cost[f] = radius[f] / h + 2.0 * (1.0 - cos_min[f]);
    out.span[f] = longest_edge[f] / std::max({third_shortest(shortest[v[0]]),
                                              third_shortest(shortest[v[1]]),
                                              third_shortest(shortest[v[2]])});
  }
  return out;
}

}  // namespace filtering
}  // namespace crustmesh
