// The crust filter's native pipeline: duplicates, umbrellas, sharp edges, outer sheet, greedy
// completion, cleanup and orientation, with per-step timings.
#include <algorithm>
#include <chrono>
#include <numeric>

#include "filtering.hpp"
#include "stopwatch.hpp"
#include "union_find.hpp"

namespace crustmesh {
namespace filtering {

namespace {

// Exact duplicates (same vertex set): the first copy stays.
void mark_duplicates(const Adjacency& adj, std::vector<std::int8_t>& state,
                     std::vector<std::uint8_t>& alive) {
  const Index* faces = adj.faces;
  for (std::size_t e = 0; e < adj.edge_a.size(); ++e) {
    const Index lo = adj.ef_offset[e], hi = adj.ef_offset[e + 1];
    for (Index i = lo; i < hi; ++i) {
      for (Index j = i + 1; j < hi; ++j) {
        const Index f = adj.ef[i], g = adj.ef[j];
        const Index sf = faces[3 * f] + faces[3 * f + 1] + faces[3 * f + 2];
        const Index sg = faces[3 * g] + faces[3 * g + 1] + faces[3 * g + 2];
        if (sf == sg && f != g) {
          const Index later = std::max(f, g);
          state[later] = kDuplicate;
          alive[later] = 0;
        }
      }
    }
  }
}

}  // namespace

FilterOutput run_filter(const double* points, std::size_t n_vertices, const Index* faces,
                        std::size_t n_faces, const double* normals, const double* cost,
                        const std::uint8_t* alive_in, const FilterOptions& options) {
  FilterOutput out;
  Stopwatch clock(out.timings);
  check_faces(faces, n_faces, n_vertices);
  const Adjacency adj = build_adjacency(faces, n_faces, n_vertices);
  out.state.assign(n_faces, kKept);
  std::vector<std::uint8_t> alive(n_faces);
  for (std::size_t f = 0; f < n_faces; ++f) {
    alive[f] = alive_in[f] ? 1 : 0;
    if (!alive[f]) out.state[f] = kNormal;
  }
  mark_duplicates(adj, out.state, alive);
  const Wedges wedges = corner_wedges(points, normals, adj);
  clock.lap("adjacency");

  const auto agreed_from = [&](const Umbrellas& u, std::vector<std::uint8_t>& agreed) {
    agreed.assign(n_faces, 0);
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (!alive[f]) continue;
      int votes = 0, voters = 0;
      for (int k = 0; k < 3; ++k) {
        voters += u.has_umbrella[faces[3 * f + k]];
        votes += u.in_umbrella[3 * f + k];
      }
      agreed[f] = voters >= 2 && votes == voters;
    }
  };

  std::vector<std::uint8_t> agreed;
  if (options.sharp_wedge_rad > 0) {
    const Umbrellas first = select_umbrellas(adj, wedges, alive.data(), cost);
    agreed_from(first, agreed);
    clock.lap("umbrella");
    const std::vector<std::uint8_t> before(alive);
    prune_sharp_edges(points, adj, alive.data(), agreed.data(), options.sharp_wedge_rad);
    for (std::size_t f = 0; f < n_faces; ++f) {
      if (before[f] && !alive[f]) out.state[f] = kSharpEdge;
    }
    clock.lap("sharp_edge");
  }
  // The outer sheet: removed (outer_sheet == 1) or preferred (2) over the inner candidates.
  std::vector<std::uint8_t> outer(n_faces, 1);
  if (options.outer_sheet != 0) {
    const std::vector<Index> seeds = outside_seeds(points, adj, alive.data(), nullptr);
    const std::vector<std::uint8_t> visited = outer_walk(points, adj, alive.data(), seeds);
    for (std::size_t f = 0; f < n_faces; ++f) {
      outer[f] = visited[2 * f] || visited[2 * f + 1];
      if (alive[f] && !outer[f] && options.outer_sheet == 1) {
        alive[f] = 0;
        out.state[f] = kOuterSheet;
      }
    }
    clock.lap("outer_sheet");
  }
  std::vector<std::uint8_t> voting(n_faces);
  for (std::size_t f = 0; f < n_faces; ++f) voting[f] = alive[f] && outer[f];
  const Umbrellas umbrellas = select_umbrellas(adj, wedges, voting.data(), cost);
  agreed_from(umbrellas, agreed);
  for (std::size_t f = 0; f < n_faces; ++f) agreed[f] = agreed[f] && voting[f];
  out.has_umbrella = umbrellas.has_umbrella;
  out.votes.assign(n_faces, 0);
  for (std::size_t f = 0; f < n_faces; ++f) {
    for (int k = 0; k < 3; ++k) out.votes[f] += umbrellas.in_umbrella[3 * f + k];
  }
  clock.lap("umbrella");

  // Completion: the agreed faces, then the other candidates: outer sheet first, then by votes
  // and cost.
  std::vector<std::uint8_t> in_mesh(agreed);
  std::vector<Index> order;
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (alive[f] && !in_mesh[f]) order.push_back(static_cast<Index>(f));
  }
  std::stable_sort(order.begin(), order.end(), [&](Index x, Index y) {
    if (outer[x] != outer[y]) return outer[x] > outer[y];
    if (out.votes[x] != out.votes[y]) return out.votes[x] > out.votes[y];
    return cost[x] < cost[y];
  });
  out.n_completed_faces = greedy_complete(adj, wedges, in_mesh.data(), order, options.max_passes);
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (alive[f] && !in_mesh[f]) out.state[f] = kUmbrella;
  }
  clock.lap("completion");

  cleanup_and_orient(points, adj, in_mesh.data(), cost, out.flip, out.state.data());
  for (std::size_t e = 0; e < adj.edge_a.size(); ++e) {
    int count = 0;
    for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) count += in_mesh[adj.ef[i]];
    out.n_boundary_edges += count == 1;
  }
  clock.lap("cleanup");
  // Completion groups: edge-connected groups of kept completion faces.
  UnionFind groups(n_faces);
  std::vector<std::uint8_t> filled(n_faces, 0);
  for (std::size_t f = 0; f < n_faces; ++f) filled[f] = in_mesh[f] && !agreed[f];
  for (std::size_t e = 0; e < adj.edge_a.size(); ++e) {
    Index first = -1;
    for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) {
      const Index g = adj.ef[i];
      if (!filled[g]) continue;
      if (first < 0) first = g;
      else groups.unite(g, first);
    }
  }
  for (std::size_t f = 0; f < n_faces; ++f) {
    if (filled[f] && groups.find(static_cast<Index>(f)) == static_cast<Index>(f)) {
      ++out.n_completion_groups;
    }
  }
  std::size_t kept_filled = 0;
  for (std::size_t f = 0; f < n_faces; ++f) kept_filled += filled[f];
  out.n_completed_faces = kept_filled;
  return out;
}

FilterOutput run_cleanup(const double* points, std::size_t n_vertices, const Index* faces,
                         std::size_t n_faces, const double* cost) {
  FilterOutput out;
  Stopwatch clock(out.timings);
  check_faces(faces, n_faces, n_vertices);
  const Adjacency adj = build_adjacency(faces, n_faces, n_vertices);
  out.state.assign(n_faces, kKept);
  std::vector<std::uint8_t> in_mesh(n_faces, 1);
  mark_duplicates(adj, out.state, in_mesh);
  clock.lap("adjacency");
  cleanup_and_orient(points, adj, in_mesh.data(), cost, out.flip, out.state.data());
  clock.lap("cleanup");
  return out;
}

}  // namespace filtering
}  // namespace crustmesh
