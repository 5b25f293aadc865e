// Hole filling: the boundary loops of an oriented, manifold triangle set, each closed by the
// minimum-area triangulation of its polygon (dynamic programming, Barequet & Sharir 1995;
// Liepa 2003) that adds no edge already in the mesh.
#include <algorithm>
#include <limits>
#include <unordered_set>

#include "filtering.hpp"

namespace crustmesh {
namespace filtering {

namespace {

inline std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
}

double triangle_area(const double* p, Index a, Index b, Index c) {
  const double u[3] = {p[3 * b] - p[3 * a], p[3 * b + 1] - p[3 * a + 1], p[3 * b + 2] - p[3 * a + 2]};
  const double v[3] = {p[3 * c] - p[3 * a], p[3 * c + 1] - p[3 * a + 1], p[3 * c + 2] - p[3 * a + 2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
               z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

}  // namespace

HoleFill fill_holes(const double* points, std::size_t n_vertices, const Index* faces,
                    std::size_t n_faces, std::size_t max_edges) {
  HoleFill out;
  if (n_vertices >= (std::size_t{1} << 31)) {
    throw std::invalid_argument("fill_holes supports fewer than 2**31 vertices");
  }
  // Directed edges of the faces; a boundary half-edge has no reverse.
  std::unordered_set<std::uint64_t> directed, undirected;
  directed.reserve(3 * n_faces);
  undirected.reserve(3 * n_faces);
  const auto key = [](Index a, Index b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
  };
  for (std::size_t f = 0; f < n_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Index a = faces[3 * f + k], b = faces[3 * f + (k + 1) % 3];
      directed.insert(key(a, b));
      undirected.insert(edge_key(a, b));
    }
  }
  std::vector<Index> next(n_vertices, -1);
  std::vector<Index> starts;
  for (std::size_t f = 0; f < n_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Index a = faces[3 * f + k], b = faces[3 * f + (k + 1) % 3];
      if (!directed.count(key(b, a))) {
        if (next[a] >= 0) {
          next[a] = -2;  // two outgoing boundary edges: not a single fan; leave it alone
        } else if (next[a] == -1) {
          next[a] = b;
          starts.push_back(a);
        }
      }
    }
  }
  std::vector<std::uint8_t> done(n_vertices, 0);
  std::vector<Index> loop;
  std::vector<double> best;
  std::vector<int> split;
  for (Index s : starts) {
    if (done[s] || next[s] < 0) continue;
    loop.clear();
    Index v = s;
    bool closed = false;
    while (loop.size() <= max_edges) {
      if (next[v] < 0) break;
      loop.push_back(v);
      done[v] = 1;
      v = next[v];
      if (v == s) {
        closed = true;
        break;
      }
      if (done[v]) break;
    }
    if (!closed) {
      // Mark the rest of the chain so it is not walked again.
      while (next[v] >= 0 && !done[v]) {
        done[v] = 1;
        v = next[v];
      }
      continue;
    }
    ++out.n_loops;
    const int L = static_cast<int>(loop.size());
    if (L < 3) continue;
    // best[i][j]: cheapest triangulation of the polygon loop[i..j] (j > i + 1).
    const double inf = std::numeric_limits<double>::infinity();
    best.assign(static_cast<std::size_t>(L) * L, inf);
    split.assign(static_cast<std::size_t>(L) * L, -1);
    for (int i = 0; i + 1 < L; ++i) best[i * L + i + 1] = 0;
    for (int len = 2; len < L; ++len) {
      for (int i = 0; i + len < L; ++i) {
        const int j = i + len;
        // The chord (i, j) must be new, except the closing pair (0, L - 1) which is a loop edge.
        if (!(i == 0 && j == L - 1) && undirected.count(edge_key(loop[i], loop[j]))) continue;
        for (int k = i + 1; k < j; ++k) {
          const double sub = best[i * L + k] + best[k * L + j];
          if (!(sub < inf)) continue;
          const double area = triangle_area(points, loop[i], loop[k], loop[j]);
          if (!(area > 0)) continue;
          if (sub + area < best[i * L + j]) {
            best[i * L + j] = sub + area;
            split[i * L + j] = k;
          }
        }
      }
    }
    if (!(best[L - 1] < inf)) continue;
    ++out.n_filled;
    std::vector<std::pair<int, int>> stack{{0, L - 1}};
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      if (j - i < 2) continue;
      const int k = split[i * L + j];
      // The loop runs as the faces traverse it; the fill traverses it backwards.
      out.faces.push_back(loop[j]);
      out.faces.push_back(loop[k]);
      out.faces.push_back(loop[i]);
      stack.emplace_back(i, k);
      stack.emplace_back(k, j);
    }
  }
  return out;
}

}  // namespace filtering
}  // namespace crustmesh
