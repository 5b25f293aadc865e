// Sharp-edge pruning, the outer-sheet walk (Amenta, Choi, Dey & Leekha), greedy manifold
// completion, and the final cleanup that makes every edge and vertex manifold and orients
// each component outward.
#include <algorithm>
#include <deque>
#include <limits>
#include <numeric>

#include "filtering.hpp"
#include "parallel.hpp"
#include "union_find.hpp"

namespace crustmesh {
namespace filtering {

namespace {

struct Vec {
  double x, y, z;
};
inline Vec pt(const double* p, Index i) { return {p[3 * i], p[3 * i + 1], p[3 * i + 2]}; }
inline Vec sub(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec cross(Vec a, Vec b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec scale(Vec a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double norm(Vec a) { return std::sqrt(dot(a, a)); }

inline Index third_vertex(const Index* faces, Index f, Index a, Index b) {
  for (int k = 0; k < 3; ++k) {
    const Index v = faces[3 * f + k];
    if (v != a && v != b) return v;
  }
  return -1;
}

// Angular frame around an edge a -> b.
struct EdgeFrame {
  Vec origin, u, w;
  bool ok;
  EdgeFrame(const double* points, Index a, Index b) {
    origin = pt(points, a);
    Vec d = sub(pt(points, b), origin);
    const double len = norm(d);
    ok = len > 0;
    if (!ok) return;
    d = scale(d, 1.0 / len);
    Vec e{1, 0, 0};
    if (std::fabs(d.y) < std::fabs(d.x) && std::fabs(d.y) <= std::fabs(d.z)) e = {0, 1, 0};
    else if (std::fabs(d.z) < std::fabs(d.x)) e = {0, 0, 1};
    u = cross(d, e);
    u = scale(u, 1.0 / norm(u));
    w = cross(d, u);
  }
  double angle(const double* points, Index c) const {
    const Vec r = sub(pt(points, c), origin);
    return std::atan2(dot(r, w), dot(r, u));
  }
  // Whether angle(points, c) is a number (atan2 is, unless an argument is NaN).
  bool measures(const double* points, Index c) const {
    const Vec r = sub(pt(points, c), origin);
    return !std::isnan(dot(r, w)) && !std::isnan(dot(r, u));
  }
};

// The local edge index k of face f joining {x, y}, or -1.
inline int edge_slot(const Index* faces, Index f, Index x, Index y) {
  for (int k = 0; k < 3; ++k) {
    const Index p = faces[3 * f + k], q = faces[3 * f + (k + 1) % 3];
    if ((p == x && q == y) || (p == y && q == x)) return k;
  }
  return -1;
}

// True when face f's stored order traverses x -> y.
inline bool traverses(const Index* faces, Index f, Index x, Index y) {
  for (int k = 0; k < 3; ++k) {
    if (faces[3 * f + k] == x && faces[3 * f + (k + 1) % 3] == y) return true;
  }
  return false;
}

// The alive face next to f about edge e = (a, b), a < b, turning from f's third vertex z
// toward increasing angle when `forward` (else decreasing); f when there is none.
Index next_around_edge(const double* points, const Adjacency& adj, const std::uint8_t* alive,
                       Index f, Index e, Index a, Index b, Index z, bool forward) {
  Index only = -1;
  int n_other = 0;
  for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) {
    const Index g = adj.ef[i];
    if (g == f || !alive[g]) continue;
    only = g;
    ++n_other;
  }
  if (n_other == 0) return f;
  const EdgeFrame frame(points, a, b);
  if (!frame.ok) return f;
  if (n_other == 1) {  // the one turn is the smallest unless it is NaN
    return frame.measures(points, z) && frame.measures(points, third_vertex(adj.faces, only, a, b))
               ? only
               : f;
  }
  const double theta = frame.angle(points, z);
  double best = std::numeric_limits<double>::infinity();
  Index next = f;
  for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) {
    const Index g = adj.ef[i];
    if (g == f || !alive[g]) continue;
    const double phi = frame.angle(points, third_vertex(adj.faces, g, a, b));
    const double turn = forward ? wrap_positive(phi - theta) : wrap_positive(theta - phi);
    if (turn < best) {
      best = turn;
      next = g;
    }
  }
  return next;
}


}  // namespace

std::size_t prune_sharp_edges(const double* points, const Adjacency& adj, std::uint8_t* alive,
                              const std::uint8_t* protect, double wedge_rad) {
  const std::size_t n_edges = adj.edge_a.size();
  std::deque<Index> queue;
  std::vector<std::uint8_t> queued(n_edges, 1);
  for (std::size_t e = 0; e < n_edges; ++e) queue.push_back(static_cast<Index>(e));
  std::size_t removed = 0;
  std::vector<Index> faces;
  std::vector<double> angles;
  const auto remove = [&](Index f) {
    alive[f] = 0;
    ++removed;
    for (int k = 0; k < 3; ++k) {
      const Index e = adj.face_edge[3 * f + k];
      if (!queued[e]) {
        queued[e] = 1;
        queue.push_back(e);
      }
    }
  };
  while (!queue.empty()) {
    const Index e = queue.front();
    queue.pop_front();
    queued[e] = 0;
    faces.clear();
    for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) {
      if (alive[adj.ef[i]]) faces.push_back(adj.ef[i]);
    }
    if (faces.empty()) continue;
    bool sharp = faces.size() == 1;
    if (!sharp) {
      const EdgeFrame frame(points, adj.edge_a[e], adj.edge_b[e]);
      if (!frame.ok) continue;
      angles.clear();
      for (Index f : faces) {
        angles.push_back(wrap_positive(
            frame.angle(points, third_vertex(adj.faces, f, adj.edge_a[e], adj.edge_b[e]))));
      }
      std::sort(angles.begin(), angles.end());
      double gap = angles.front() + kTwoPi - angles.back();
      for (std::size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
      sharp = gap > kTwoPi - wedge_rad;
    }
    if (!sharp) continue;
    for (Index f : faces) {
      if (!protect[f]) remove(f);
    }
  }
  return removed;
}

std::vector<std::uint8_t> outer_walk(const double* points, const Adjacency& adj,
                                     const std::uint8_t* alive, const std::vector<Index>& seeds) {
  std::vector<std::uint8_t> visited(2 * adj.n_faces, 0);
  // The states (2f + side) reached from the seeds: a closure, the same in any visiting order.
  // Depth first, the walk stays near where it is (the faces are numbered spatially); breadth
  // first, its front is a ring around the whole surface.
  std::vector<Index> stack;
  for (std::size_t i = 0; i + 1 < seeds.size(); i += 2) {
    const Index state = 2 * seeds[i] + seeds[i + 1];
    if (alive[seeds[i]] && !visited[state]) {
      visited[state] = 1;
      stack.push_back(state);
    }
  }
  while (!stack.empty()) {
    const Index state = stack.back();
    stack.pop_back();
    const Index f = state / 2;
    const int side = static_cast<int>(state % 2);
    const Index* F = adj.faces + 3 * f;
    const Index oriented[3] = {F[0], side ? F[2] : F[1], side ? F[1] : F[2]};
    for (int k = 0; k < 3; ++k) {
      const Index x = oriented[k], y = oriented[(k + 1) % 3], z = oriented[(k + 2) % 3];
      const Index e = adj.face_edge[3 * f + edge_slot(adj.faces, f, x, y)];
      const Index a = std::min(x, y), b = std::max(x, y);  // edge_a[e], edge_b[e]
      // The outside lies toward increasing angle when f runs a -> b.
      const Index next = next_around_edge(points, adj, alive, f, e, a, b, z, x == a);
      // The next face traverses y -> x.
      const int next_side = traverses(adj.faces, next, y, x) ? 0 : 1;
      const Index next_state = 2 * next + next_side;
      if (!visited[next_state]) {
        visited[next_state] = 1;
        stack.push_back(next_state);
      }
    }
  }
  return visited;
}

std::vector<Index> outside_seeds(const double* points, const Adjacency& adj,
                                 const std::uint8_t* alive, const std::uint8_t* flip) {
  const std::size_t nf = adj.n_faces;
  UnionFind uf(adj.n_vertices);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!alive[f]) continue;
    uf.unite(adj.faces[3 * f], adj.faces[3 * f + 1]);
    uf.unite(adj.faces[3 * f], adj.faces[3 * f + 2]);
  }
  // Faces grouped by component root.
  std::vector<Index> root_of(nf, -1), comp_id(adj.n_vertices, -1);
  std::vector<Index> comp_offset;
  Index n_comp = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    if (!alive[f]) continue;
    const Index r = uf.find(adj.faces[3 * f]);
    if (comp_id[r] < 0) comp_id[r] = n_comp++;
    root_of[f] = comp_id[r];
  }
  comp_offset.assign(n_comp + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (root_of[f] >= 0) ++comp_offset[root_of[f] + 1];
  }
  for (Index c = 0; c < n_comp; ++c) comp_offset[c + 1] += comp_offset[c];
  std::vector<Index> comp_faces(comp_offset[n_comp]);
  {
    std::vector<Index> fill(comp_offset.begin(), comp_offset.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      if (root_of[f] >= 0) comp_faces[fill[root_of[f]]++] = static_cast<Index>(f);
    }
  }
  const auto normal_of = [&](Index f) {
    const Index* F = adj.faces + 3 * f;
    Vec n = cross(sub(pt(points, F[1]), pt(points, F[0])), sub(pt(points, F[2]), pt(points, F[0])));
    return (flip != nullptr && flip[f]) ? scale(n, -1.0) : n;
  };
  std::vector<Index> seeds;
  for (Index c = 0; c < n_comp; ++c) {
    // The vertex of largest x, and its face most facing the x axis.
    Index top = -1;
    for (Index i = comp_offset[c]; i < comp_offset[c + 1]; ++i) {
      const Index f = comp_faces[i];
      for (int k = 0; k < 3; ++k) {
        const Index v = adj.faces[3 * f + k];
        if (top < 0 || points[3 * v] > points[3 * top]) top = v;
      }
    }
    Index start = -1;
    double best = -1;
    for (Index i = adj.vf_offset[top]; i < adj.vf_offset[top + 1]; ++i) {
      const Index f = adj.vf[i];
      if (!alive[f]) continue;
      const Vec n = normal_of(f);
      const double len = norm(n);
      const double score = len > 0 ? std::fabs(n.x) / len : 0;
      if (score > best) {
        best = score;
        start = f;
      }
    }
    const Index* S = adj.faces + 3 * start;
    const double cy = (points[3 * S[0] + 1] + points[3 * S[1] + 1] + points[3 * S[2] + 1]) / 3;
    const double cz = (points[3 * S[0] + 2] + points[3 * S[1] + 2] + points[3 * S[2] + 2]) / 3;
    // First face met by the line {(t, cy, cz)} coming from x = +infinity.
    Index hit = start;
    double hit_x = -std::numeric_limits<double>::infinity();
    for (Index i = comp_offset[c]; i < comp_offset[c + 1]; ++i) {
      const Index f = comp_faces[i];
      const Index* F = adj.faces + 3 * f;
      const double y0 = points[3 * F[0] + 1], z0 = points[3 * F[0] + 2];
      const double y1 = points[3 * F[1] + 1], z1 = points[3 * F[1] + 2];
      const double y2 = points[3 * F[2] + 1], z2 = points[3 * F[2] + 2];
      const double det = (y1 - y0) * (z2 - z0) - (y2 - y0) * (z1 - z0);
      if (det == 0) continue;
      const double l1 = ((cy - y0) * (z2 - z0) - (y2 - y0) * (cz - z0)) / det;
      const double l2 = ((y1 - y0) * (cz - z0) - (cy - y0) * (z1 - z0)) / det;
      const double l0 = 1 - l1 - l2;
      const double tol = -1e-12;
      if (l0 < tol || l1 < tol || l2 < tol) continue;
      const double x = l0 * points[3 * F[0]] + l1 * points[3 * F[1]] + l2 * points[3 * F[2]];
      if (x > hit_x) {
        hit_x = x;
        hit = f;
      }
    }
    seeds.push_back(hit);
    seeds.push_back(normal_of(hit).x > 0 ? 0 : 1);
  }
  return seeds;
}

namespace {

// Oriented link of vertex v: (s, t) with the corner wedge running ccw from s to t, and the
// wedge itself; s == t == -1 never happens (faces have distinct vertices).
struct LinkEdge {
  Index s, t;
  double start, span;  // span NaN when the wedge is unknown
};

void vertex_link(const Adjacency& adj, const Wedges& wedges, const std::uint8_t* in_mesh,
                 Index v, std::vector<LinkEdge>& link) {
  link.clear();
  for (Index i = adj.vf_offset[v]; i < adj.vf_offset[v + 1]; ++i) {
    const Index g = adj.vf[i];
    if (!in_mesh[g]) continue;
    int k = 0;
    while (adj.faces[3 * g + k] != v) ++k;
    Index s = adj.faces[3 * g + (k + 1) % 3], t = adj.faces[3 * g + (k + 2) % 3];
    if (wedges.flipped[3 * g + k]) std::swap(s, t);
    link.push_back({s, t, wedges.start[3 * g + k], wedges.span[3 * g + k]});
  }
}

// Whether face f may join the fan of its corner k.
bool corner_accepts(const Adjacency& adj, const Wedges& wedges, const std::uint8_t* in_mesh,
                    Index f, int k, std::vector<LinkEdge>& link) {
  const Index v = adj.faces[3 * f + k];
  const double span = wedges.span[3 * f + k];
  if (!std::isfinite(span)) return false;
  const double start = wedges.start[3 * f + k];
  Index s = adj.faces[3 * f + (k + 1) % 3], t = adj.faces[3 * f + (k + 2) % 3];
  if (wedges.flipped[3 * f + k]) std::swap(s, t);
  vertex_link(adj, wedges, in_mesh, v, link);
  if (link.empty()) return true;
  int deg_s = 0, deg_t = 0;
  const double tol = 1e-7;
  for (const LinkEdge& g : link) {
    deg_s += (g.s == s) + (g.t == s);
    deg_t += (g.s == t) + (g.t == t);
    if (std::isfinite(g.span)) {
      if (g.s == s || g.t == t) return false;  // would reverse the fan's orientation
      if (wrap_positive(g.start - start) < span - tol) return false;  // overlapping wedges
      if (wrap_positive(start - g.start) < g.span - tol) return false;
    }
  }
  if (deg_s > 1 || deg_t > 1) return false;
  // Link graph: closed already? Does the new edge join the two ends of one chain?
  std::vector<Index> nodes;
  for (const LinkEdge& g : link) {
    nodes.push_back(g.s);
    nodes.push_back(g.t);
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  const auto id = [&](Index x) {
    return static_cast<Index>(std::lower_bound(nodes.begin(), nodes.end(), x) - nodes.begin());
  };
  std::vector<int> deg(nodes.size(), 0);
  UnionFind uf(nodes.size());
  for (const LinkEdge& g : link) {
    ++deg[id(g.s)];
    ++deg[id(g.t)];
    uf.unite(id(g.s), id(g.t));
  }
  std::size_t n_components = 0;
  bool all_two = true;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    n_components += uf.find(static_cast<Index>(i)) == static_cast<Index>(i);
    all_two = all_two && deg[i] == 2;
  }
  if (all_two) return false;  // already a closed disk (or worse)
  const bool has_s = std::binary_search(nodes.begin(), nodes.end(), s);
  const bool has_t = std::binary_search(nodes.begin(), nodes.end(), t);
  if (has_s && has_t && uf.find(id(s)) == uf.find(id(t))) return n_components == 1;
  return true;
}

}  // namespace

std::size_t greedy_complete(const Adjacency& adj, const Wedges& wedges, std::uint8_t* in_mesh,
                            const std::vector<Index>& order, int max_passes) {
  std::size_t added = 0;
  std::vector<LinkEdge> link;
  // Faces on each edge so far: a face with an edge that has two already is refused by the
  // corners at that edge's ends (their links meet the edge's other end twice), so it is skipped
  // without building the links.
  std::vector<std::uint8_t> edge_faces(adj.edge_a.size(), 0);
  for (std::size_t f = 0; f < adj.n_faces; ++f) {
    if (!in_mesh[f]) continue;
    for (int k = 0; k < 3; ++k) {
      std::uint8_t& count = edge_faces[adj.face_edge[3 * f + k]];
      count = static_cast<std::uint8_t>(std::min(2, count + 1));
    }
  }
  const auto edge_full = [&](Index f) {
    for (int k = 0; k < 3; ++k) {
      if (edge_faces[adj.face_edge[3 * f + k]] >= 2) return true;
    }
    return false;
  };
  for (int pass = 0; pass < max_passes; ++pass) {
    std::size_t added_now = 0;
    for (Index f : order) {
      if (in_mesh[f] || edge_full(f)) continue;
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) ok = corner_accepts(adj, wedges, in_mesh, f, k, link);
      if (ok) {
        in_mesh[f] = 1;
        for (int k = 0; k < 3; ++k) {
          std::uint8_t& count = edge_faces[adj.face_edge[3 * f + k]];
          count = static_cast<std::uint8_t>(std::min(2, count + 1));
        }
        ++added_now;
      }
    }
    added += added_now;
    if (added_now == 0) break;
  }
  return added;
}

namespace {

// The fans (components of the link) of a vertex's in-mesh faces, with reusable storage.
struct VertexFans {
  std::vector<Index> faces;  // the in-mesh faces at the vertex
  std::vector<Index> nodes;  // their other vertices, sorted, unique
  UnionFind link{0};         // over `nodes`

  Index node(Index x) const {
    return static_cast<Index>(std::lower_bound(nodes.begin(), nodes.end(), x) - nodes.begin());
  }
  // The number of fans at v (0 without faces); `link` then holds them.
  std::size_t count(const Adjacency& adj, const std::uint8_t* in_mesh, Index v) {
    faces.clear();
    nodes.clear();
    for (Index i = adj.vf_offset[v]; i < adj.vf_offset[v + 1]; ++i) {
      const Index g = adj.vf[i];
      if (!in_mesh[g]) continue;
      faces.push_back(g);
      for (int k = 0; k < 3; ++k) {
        if (adj.faces[3 * g + k] != v) nodes.push_back(adj.faces[3 * g + k]);
      }
    }
    if (faces.size() <= 1) return faces.size();
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    link.reset(nodes.size());
    for (Index g : faces) {
      Index o[2];
      int j = 0;
      for (int k = 0; k < 3; ++k) {
        if (adj.faces[3 * g + k] != v) o[j++] = adj.faces[3 * g + k];
      }
      link.unite(node(o[0]), node(o[1]));
    }
    std::size_t n_fans = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      n_fans += link.find(static_cast<Index>(i)) == static_cast<Index>(i);
    }
    return n_fans;
  }
  // The fan of each of `faces` (a root of `link`), after count.
  Index fan_of(const Adjacency& adj, Index v, Index g) {
    const Index o = adj.faces[3 * g] != v ? adj.faces[3 * g] : adj.faces[3 * g + 1];
    return link.find(node(o));
  }
};

// The in-mesh faces at edge e.
inline std::size_t in_mesh_faces(const Adjacency& adj, const std::uint8_t* in_mesh, Index e) {
  std::size_t count = 0;
  for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) count += in_mesh[adj.ef[i]];
  return count;
}

}  // namespace

std::array<std::size_t, 3> cleanup_and_orient(const double* points, const Adjacency& adj,
                                              std::uint8_t* in_mesh, const double* cost,
                                              std::vector<std::uint8_t>& flip,
                                              std::int8_t* state) {
  const std::size_t nf = adj.n_faces, n_edges = adj.edge_a.size(), nv = adj.n_vertices;
  constexpr std::size_t kChunk = 1u << 13;
  std::array<std::size_t, 3> removed{0, 0, 0};
  flip.assign(nf, 0);
  std::vector<Index> faces;
  VertexFans fans;
  std::vector<std::uint8_t> seen(nf, 0);
  // Steps 1 and 2 remove faces one element at a time, in element order, each decision seeing
  // the removals before it. Only removals shrink an element's faces, and an element none of
  // whose faces went since the round's check found at most two faces (an edge) or one fan (a
  // vertex) has nothing to do, so those checks run first in parallel over all elements, and
  // the ordered passes visit only the elements they flagged or whose faces changed since.
  std::vector<std::uint8_t> pending(std::max(n_edges, nv));
  std::vector<std::uint8_t> touched(nv);
  for (int round = 0;; ++round) {
    std::size_t removed_round = 0;
    // 1. Edges in more than two faces keep their two cheapest.
    for_each_chunk(n_edges, kChunk, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t e = begin; e < end; ++e) {
        pending[e] = in_mesh_faces(adj, in_mesh, static_cast<Index>(e)) > 2;
      }
    });
    for (std::size_t e = 0; e < n_edges; ++e) {
      if (!pending[e]) continue;
      faces.clear();
      for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) {
        if (in_mesh[adj.ef[i]]) faces.push_back(adj.ef[i]);
      }
      if (faces.size() <= 2) continue;
      std::sort(faces.begin(), faces.end(), [&](Index x, Index y) {
        return cost[x] < cost[y] || (cost[x] == cost[y] && x < y);
      });
      for (std::size_t i = 2; i < faces.size(); ++i) {
        in_mesh[faces[i]] = 0;
        state[faces[i]] = kEdge;
        ++removed[0];
        ++removed_round;
      }
    }
    // 2. Vertices whose faces form several fans keep the fan with most faces.
    for_each_chunk(nv, kChunk, [&](std::size_t, std::size_t begin, std::size_t end) {
      VertexFans local;
      for (std::size_t v = begin; v < end; ++v) {
        pending[v] = local.count(adj, in_mesh, static_cast<Index>(v)) > 1;
      }
    });
    std::fill(touched.begin(), touched.end(), 0);
    for (std::size_t vi = 0; vi < nv; ++vi) {
      if (!pending[vi] && !touched[vi]) continue;
      const auto v = static_cast<Index>(vi);
      const std::size_t n_fans = fans.count(adj, in_mesh, v);
      if (n_fans <= 1) continue;
      std::vector<Index> comp_faces(fans.nodes.size(), 0);
      std::vector<double> comp_cost(fans.nodes.size(), 0);
      std::vector<Index> face_comp(fans.faces.size());
      for (std::size_t i = 0; i < fans.faces.size(); ++i) {
        const Index g = fans.faces[i];
        face_comp[i] = fans.fan_of(adj, v, g);
        ++comp_faces[face_comp[i]];
        comp_cost[face_comp[i]] += cost[g];
      }
      Index keep = -1;
      for (std::size_t c = 0; c < fans.nodes.size(); ++c) {
        if (comp_faces[c] == 0) continue;
        if (keep < 0 || comp_faces[c] > comp_faces[keep] ||
            (comp_faces[c] == comp_faces[keep] && comp_cost[c] < comp_cost[keep])) {
          keep = static_cast<Index>(c);
        }
      }
      for (std::size_t i = 0; i < fans.faces.size(); ++i) {
        if (face_comp[i] == keep) continue;
        const Index g = fans.faces[i];
        in_mesh[g] = 0;
        state[g] = kVertex;
        for (int k = 0; k < 3; ++k) touched[adj.faces[3 * g + k]] = 1;
        ++removed[1];
        ++removed_round;
      }
    }
    // 3. Orientation by breadth-first search over the (now manifold) edges.
    std::fill(seen.begin(), seen.end(), 0);
    std::vector<Index> queue;  // first in, first out from `head`
    for (std::size_t root = 0; root < nf; ++root) {
      if (!in_mesh[root] || seen[root]) continue;
      seen[root] = 1;
      flip[root] = 0;
      queue.assign(1, static_cast<Index>(root));
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const Index f = queue[head];
        if (!in_mesh[f]) continue;
        for (int k = 0; k < 3; ++k) {
          Index x = adj.faces[3 * f + k], y = adj.faces[3 * f + (k + 1) % 3];
          if (flip[f]) std::swap(x, y);  // f traverses x -> y
          const Index e = adj.face_edge[3 * f + k];
          for (Index i = adj.ef_offset[e]; i < adj.ef_offset[e + 1]; ++i) {
            const Index g = adj.ef[i];
            if (g == f || !in_mesh[g]) continue;
            // g must traverse y -> x.
            const std::uint8_t want = traverses(adj.faces, g, y, x) ? 0 : 1;
            if (!seen[g]) {
              seen[g] = 1;
              flip[g] = want;
              queue.push_back(g);
            } else if (flip[g] != want) {
              in_mesh[g] = 0;
              state[g] = kOrientation;
              ++removed[2];
              ++removed_round;
            }
          }
        }
      }
    }
    if (removed_round == 0) break;
  }
  // Outward: per component, the face first met from +x must face +x.
  const std::vector<Index> seeds = outside_seeds(points, adj, in_mesh, flip.data());
  UnionFind uf(adj.n_vertices);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!in_mesh[f]) continue;
    uf.unite(adj.faces[3 * f], adj.faces[3 * f + 1]);
    uf.unite(adj.faces[3 * f], adj.faces[3 * f + 2]);
  }
  std::vector<std::uint8_t> reverse(adj.n_vertices, 0);
  for (std::size_t i = 0; i + 1 < seeds.size(); i += 2) {
    if (seeds[i + 1] == 1) reverse[uf.find(adj.faces[3 * seeds[i]])] = 1;
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (in_mesh[f] && reverse[uf.find(adj.faces[3 * f])]) flip[f] ^= 1;
  }
  return removed;
}

}  // namespace filtering
}  // namespace crustmesh
