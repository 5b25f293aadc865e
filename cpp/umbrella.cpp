// Adjacency of a triangle set, tangent-plane corner wedges and per-vertex umbrella selection
// (Adamy, Giesen & John: one disk of candidate triangles per sample, cheapest first).
#include <algorithm>
#include <limits>
#include <numeric>

#include "filtering.hpp"

#ifdef CRUSTMESH_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#endif

namespace crustmesh {
namespace filtering {

namespace {

template <class Body>
void for_each_index(std::size_t n, const Body& body) {
#ifdef CRUSTMESH_WITH_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2048),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
#else
  for (std::size_t i = 0; i < n; ++i) body(i);
#endif
}

}  // namespace

void check_faces(const Index* faces, std::size_t n_faces, std::size_t n_vertices) {
  const auto nv = static_cast<Index>(n_vertices);
  for (std::size_t f = 0; f < n_faces; ++f) {
    const Index a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
    if (a < 0 || b < 0 || c < 0 || a >= nv || b >= nv || c >= nv) {
      throw std::invalid_argument("faces row " + std::to_string(f) +
                                  " has an index outside [0, " + std::to_string(n_vertices) +
                                  ")");
    }
    if (a == b || b == c || a == c) {
      throw std::invalid_argument("faces row " + std::to_string(f) + " repeats a vertex");
    }
  }
}

Adjacency build_adjacency(const Index* faces, std::size_t n_faces, std::size_t n_vertices) {
  Adjacency adj;
  adj.n_vertices = n_vertices;
  adj.n_faces = n_faces;
  adj.faces = faces;
  adj.vf_offset.assign(n_vertices + 1, 0);
  for (std::size_t i = 0; i < 3 * n_faces; ++i) ++adj.vf_offset[faces[i] + 1];
  for (std::size_t v = 0; v < n_vertices; ++v) adj.vf_offset[v + 1] += adj.vf_offset[v];
  adj.vf.resize(3 * n_faces);
  {
    std::vector<Index> fill(adj.vf_offset.begin(), adj.vf_offset.end() - 1);
    for (std::size_t i = 0; i < 3 * n_faces; ++i) {
      adj.vf[fill[faces[i]]++] = static_cast<Index>(i / 3);
    }
  }
  // Edges: for every vertex a, the (b, corner) pairs with b > a, grouped by b.
  adj.face_edge.assign(3 * n_faces, -1);
  std::vector<std::pair<Index, Index>> local;  // (other endpoint, 3f + k)
  std::vector<Index> edge_count;
  edge_count.reserve(3 * n_faces / 2 + 1);
  for (std::size_t a = 0; a < n_vertices; ++a) {
    local.clear();
    for (Index i = adj.vf_offset[a]; i < adj.vf_offset[a + 1]; ++i) {
      const Index f = adj.vf[i];
      for (int k = 0; k < 3; ++k) {
        const Index p = faces[3 * f + k], q = faces[3 * f + (k + 1) % 3];
        if (p == static_cast<Index>(a) && q > p) local.emplace_back(q, 3 * f + k);
        if (q == static_cast<Index>(a) && p > q) local.emplace_back(p, 3 * f + k);
      }
    }
    std::sort(local.begin(), local.end());
    for (std::size_t i = 0; i < local.size();) {
      std::size_t j = i;
      const auto id = static_cast<Index>(adj.edge_a.size());
      adj.edge_a.push_back(static_cast<Index>(a));
      adj.edge_b.push_back(local[i].first);
      while (j < local.size() && local[j].first == local[i].first) {
        adj.face_edge[local[j].second] = id;
        ++j;
      }
      edge_count.push_back(static_cast<Index>(j - i));
      i = j;
    }
  }
  const std::size_t n_edges = adj.edge_a.size();
  adj.ef_offset.assign(n_edges + 1, 0);
  for (std::size_t e = 0; e < n_edges; ++e) adj.ef_offset[e + 1] = adj.ef_offset[e] + edge_count[e];
  adj.ef.resize(adj.ef_offset[n_edges]);
  std::vector<Index> fill(adj.ef_offset.begin(), adj.ef_offset.end() - 1);
  for (std::size_t i = 0; i < 3 * n_faces; ++i) adj.ef[fill[adj.face_edge[i]]++] = static_cast<Index>(i / 3);
  return adj;
}

namespace {

// The tangent plane of a sample: an orthonormal (u1, u2) perpendicular to its normal.
struct TangentFrame {
  double u1[3], u2[3];
  bool ok;
  explicit TangentFrame(const double* normal) {
    double n[3] = {normal[0], normal[1], normal[2]};
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    ok = nn > 0 && std::isfinite(nn);
    if (!ok) return;
    for (double& x : n) x /= nn;
    // u1 = normalised n x (axis least aligned with n); u2 = n x u1.
    int axis = 0;
    if (std::fabs(n[1]) < std::fabs(n[axis])) axis = 1;
    if (std::fabs(n[2]) < std::fabs(n[axis])) axis = 2;
    double e[3] = {0, 0, 0};
    e[axis] = 1;
    u1[0] = n[1] * e[2] - n[2] * e[1];
    u1[1] = n[2] * e[0] - n[0] * e[2];
    u1[2] = n[0] * e[1] - n[1] * e[0];
    const double l1 = std::sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
    for (double& x : u1) x /= l1;
    u2[0] = n[1] * u1[2] - n[2] * u1[1];
    u2[1] = n[2] * u1[0] - n[0] * u1[2];
    u2[2] = n[0] * u1[1] - n[1] * u1[0];
  }
};

// The direction of a neighbour o of sample v in v's tangent plane.
struct Bearing {
  Index o;
  double phi;  // angle from u1 toward u2
  bool ok;     // false when o projects (almost) onto v
};

Bearing bearing(const double* points, Index v, Index o, const TangentFrame& frame) {
  const double d[3] = {points[3 * o] - points[3 * v], points[3 * o + 1] - points[3 * v + 1],
                       points[3 * o + 2] - points[3 * v + 2]};
  const double x = d[0] * frame.u1[0] + d[1] * frame.u1[1] + d[2] * frame.u1[2];
  const double y = d[0] * frame.u2[0] + d[1] * frame.u2[1] + d[2] * frame.u2[2];
  const double len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  return {o, std::atan2(y, x), x * x + y * y > 1e-6 * len2};
}

// The wedge of corner c (at v, from a to b) from the bearings of a and b.
void set_wedge(Wedges& w, std::size_t c, const Bearing& a, const Bearing& b) {
  if (!a.ok || !b.ok) return;
  double delta = b.phi - a.phi;
  if (delta > kPi) delta -= kTwoPi;
  if (delta <= -kPi) delta += kTwoPi;
  if (std::fabs(delta) < 1e-9 || std::fabs(delta) > kPi - 1e-9) return;
  if (delta > 0) {
    w.start[c] = wrap_positive(a.phi);
    w.span[c] = delta;
  } else {
    w.start[c] = wrap_positive(b.phi);
    w.span[c] = -delta;
    w.flipped[c] = 1;
  }
}

}  // namespace

Wedges corner_wedges(const double* points, const double* normals, const Adjacency& adj) {
  const std::size_t nf = adj.n_faces;
  Wedges w;
  w.start.assign(3 * nf, std::numeric_limits<double>::quiet_NaN());
  w.span.assign(3 * nf, std::numeric_limits<double>::quiet_NaN());
  w.flipped.assign(3 * nf, 0);
  // Per sample: one tangent frame, one bearing per neighbour, shared by the corners there.
  for_each_index(adj.n_vertices, [&](std::size_t vertex) {
    const auto v = static_cast<Index>(vertex);
    const TangentFrame frame(normals + 3 * v);
    if (!frame.ok) return;
    thread_local std::vector<Bearing> seen;
    seen.clear();
    const auto bearing_of = [&](Index o) -> const Bearing& {
      for (const Bearing& b : seen) {
        if (b.o == o) return b;
      }
      seen.push_back(bearing(points, v, o, frame));
      return seen.back();
    };
    for (Index i = adj.vf_offset[v]; i < adj.vf_offset[v + 1]; ++i) {
      const Index f = adj.vf[i];
      int k = 0;
      while (adj.faces[3 * f + k] != v) ++k;
      const Bearing a = bearing_of(adj.faces[3 * f + (k + 1) % 3]);
      const Bearing b = bearing_of(adj.faces[3 * f + (k + 2) % 3]);
      set_wedge(w, 3 * f + k, a, b);
    }
  });
  return w;
}

namespace {

struct Corner {
  Index face;
  int k;
  int s, t;  // local node ids: the wedge runs ccw from s to t
  double weight;
  bool crossing;
};

// The umbrella of one vertex: indices (into corners) of the cheapest once-winding cycle.
bool vertex_umbrella(std::vector<Corner>& corners, const std::vector<double>& node_angle,
                     std::vector<int>& best_cycle) {
  const int n_nodes = static_cast<int>(node_angle.size());
  if (n_nodes < 3 || corners.size() < 3) return false;
  // The buffers are thread_local: reused from vertex to vertex instead of allocated each time.
  thread_local std::vector<double> sorted, rho, dist;
  thread_local std::vector<int> crossing, out_offset, out, fill, pred, order;
  // Reference ray: the middle of the widest angular gap between neighbours.
  sorted.assign(node_angle.begin(), node_angle.end());
  std::sort(sorted.begin(), sorted.end());
  double gap = -1, psi = 0;
  for (int i = 0; i < n_nodes; ++i) {
    const double lo = sorted[i];
    const double hi = (i + 1 < n_nodes) ? sorted[i + 1] : sorted[0] + kTwoPi;
    if (hi - lo > gap) {
      gap = hi - lo;
      psi = wrap_positive(lo + gap / 2);
    }
  }
  if (gap >= kPi) return false;  // an empty half-plane: no disk around this vertex
  crossing.clear();
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const double from = node_angle[corners[c].s];
    double span = wrap_positive(node_angle[corners[c].t] - from);
    corners[c].crossing = wrap_positive(psi - from) < span;
    if (corners[c].crossing) crossing.push_back(static_cast<int>(c));
  }
  if (crossing.empty()) return false;
  if (crossing.size() > 16) {
    std::partial_sort(crossing.begin(), crossing.begin() + 16, crossing.end(),
                      [&](int x, int y) { return corners[x].weight < corners[y].weight; });
    crossing.resize(16);
  }
  // Out-lists by start node.
  out_offset.assign(n_nodes + 1, 0);
  for (const auto& c : corners) {
    if (!c.crossing) ++out_offset[c.s + 1];
  }
  for (int i = 0; i < n_nodes; ++i) out_offset[i + 1] += out_offset[i];
  out.resize(out_offset[n_nodes]);
  fill.assign(out_offset.begin(), out_offset.end() - 1);
  for (std::size_t c = 0; c < corners.size(); ++c) {
    if (!corners[c].crossing) out[fill[corners[c].s]++] = static_cast<int>(c);
  }
  double best = std::numeric_limits<double>::infinity();
  rho.resize(n_nodes);
  dist.resize(n_nodes);
  pred.resize(n_nodes);
  order.resize(n_nodes);
  for (int c0 : crossing) {
    const int start = corners[c0].t, target = corners[c0].s;
    for (int i = 0; i < n_nodes; ++i) rho[i] = wrap_positive(node_angle[i] - node_angle[start]);
    const double limit = rho[target] + 1e-12;
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int x, int y) { return rho[x] < rho[y]; });
    std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
    std::fill(pred.begin(), pred.end(), -1);
    dist[start] = 0;
    for (int x : order) {
      if (rho[x] > limit) break;
      if (!std::isfinite(dist[x]) || x == target) continue;
      for (int j = out_offset[x]; j < out_offset[x + 1]; ++j) {
        const Corner& c = corners[out[j]];
        if (!(rho[c.t] > rho[x]) || rho[c.t] > limit) continue;
        const double d = dist[x] + c.weight;
        if (d < dist[c.t]) {
          dist[c.t] = d;
          pred[c.t] = out[j];
        }
      }
    }
    const double total = dist[target] + corners[c0].weight;
    if (std::isfinite(total) && total < best) {
      best = total;
      best_cycle.clear();
      best_cycle.push_back(c0);
      for (int x = target; x != start; x = corners[pred[x]].s) best_cycle.push_back(pred[x]);
    }
  }
  return std::isfinite(best);
}

}  // namespace

Umbrellas select_umbrellas(const Adjacency& adj, const Wedges& wedges,
                           const std::uint8_t* alive, const double* cost) {
  Umbrellas u;
  u.in_umbrella.assign(3 * adj.n_faces, 0);
  u.has_umbrella.assign(adj.n_vertices, 0);
#ifdef CRUSTMESH_WITH_TBB
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, adj.n_vertices, 1024),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      const std::size_t lo = range.begin(), hi = range.end();
#else
  {
    const std::size_t lo = 0, hi = adj.n_vertices;
#endif
    std::vector<Corner> corners;
    std::vector<Index> node_vertex;
    std::vector<double> node_angle;
    std::vector<int> cycle;
    for (std::size_t v = lo; v < hi; ++v) {
      corners.clear();
      node_vertex.clear();
      node_angle.clear();
      const auto node_of = [&](Index vertex, double angle) {
        for (std::size_t i = 0; i < node_vertex.size(); ++i) {
          if (node_vertex[i] == vertex) return static_cast<int>(i);
        }
        node_vertex.push_back(vertex);
        node_angle.push_back(angle);
        return static_cast<int>(node_vertex.size() - 1);
      };
      for (Index i = adj.vf_offset[v]; i < adj.vf_offset[v + 1]; ++i) {
        const Index f = adj.vf[i];
        if (!alive[f]) continue;
        int k = 0;
        while (adj.faces[3 * f + k] != static_cast<Index>(v)) ++k;
        const double span = wedges.span[3 * f + k];
        if (!std::isfinite(span)) continue;
        const double start = wedges.start[3 * f + k];
        Index s = adj.faces[3 * f + (k + 1) % 3], t = adj.faces[3 * f + (k + 2) % 3];
        if (wedges.flipped[3 * f + k]) std::swap(s, t);
        Corner c;
        c.face = f;
        c.k = k;
        c.s = node_of(s, start);
        c.t = node_of(t, wrap_positive(start + span));
        c.weight = cost[f] * span;
        c.crossing = false;
        corners.push_back(c);
      }
      cycle.clear();
      if (vertex_umbrella(corners, node_angle, cycle)) {
        u.has_umbrella[v] = 1;
        for (int c : cycle) u.in_umbrella[3 * corners[c].face + corners[c].k] = 1;
      }
    }
#ifdef CRUSTMESH_WITH_TBB
                    });
#else
  }
#endif
  return u;
}

}  // namespace filtering
}  // namespace crustmesh
