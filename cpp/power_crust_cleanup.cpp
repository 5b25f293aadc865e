// The power crust's polygons, cleaned in three steps:
// 1. Merge: polygon edges shorter than merge_length are contracted (union-find). A cluster whose
//    contraction would pinch a polygon, leave an edge outside exactly two opposite polygons or a
//    vertex with more than one fan is kept apart; the Euler characteristic is checked at the end.
// 2. Triangulate: each polygon by the triangulation of largest smallest angle (dynamic
//    programming over the convex polygon), using no diagonal that is already an edge of the
//    mesh; when every triangulation would, a fan from an added centre vertex.
// 3. Repair: faces with an angle below min_angle_deg, worst first, by collapsing their shortest
//    edge (at most max_move long) or flipping their longest edge. A move is taken only when it
//    keeps the link condition (topology), makes no face worse than the threshold or than it was,
//    turns no good face's normal by more than 30 degrees, and makes no new face cross a face of
//    its neighbourhood (exact predicates, the tests CGAL's self_intersections uses).
// 4. Untangle: the pairs of crossing faces the steps above leave (CGAL's self_intersections over
//    the whole mesh; a merge can fold polygons onto each other, and a polygon whose power vertex
//    was placed by hand is not planar, so its triangles can cross its neighbours') are resolved
//    by flips and collapses of their edges, or moves of their corners, whose new faces cross no
//    face anywhere in the mesh.
#include "power_crust_cleanup.hpp"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "interrupt.hpp"
#include "mesh_decimation.hpp"
#include "union_find.hpp"

namespace crustmesh {
namespace {

using Point = MeshKernel::Point_3;
using VertexIndex = TriangleMesh::Vertex_index;
using FaceIndex = TriangleMesh::Face_index;
using HalfedgeIndex = TriangleMesh::Halfedge_index;

constexpr double kPi = 3.14159265358979323846;

inline std::uint64_t edge_key(std::int64_t a, std::int64_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

// Smallest interior angle of the triangle (a, b, c) in radians, the one opposite its shortest
// edge; 0 when it is degenerate.
double min_angle(const Point& a, const Point& b, const Point& c) {
  const double ab = CGAL::squared_distance(a, b), bc = CGAL::squared_distance(b, c),
               ca = CGAL::squared_distance(c, a);
  const Point& o = bc <= ab && bc <= ca ? a : (ca <= ab ? b : c);
  const Point& p = &o == &a ? b : (&o == &b ? c : a);
  const Point& q = &o == &a ? c : (&o == &b ? a : b);
  const auto u = p - o, v = q - o;
  const double m = std::atan2(std::sqrt(CGAL::cross_product(u, v).squared_length()), u * v);
  return std::isfinite(m) ? m : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Step 1: merging short polygon edges.

struct Rings {
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int64_t> corners;
  std::vector<std::int64_t> polygon;  // input polygon of each ring
};

// The polygons with every vertex replaced by rep[] and repeated neighbours dropped; rings of
// fewer than 3 vertices are left out. Polygons that would repeat a vertex flag it in `bad`.
Rings contract(const std::int64_t* offsets, std::size_t n_polygons, const std::int64_t* corners,
               const std::vector<std::int64_t>& rep, std::vector<std::uint8_t>& bad) {
  Rings out;
  std::vector<std::int64_t> ring;
  for (std::size_t p = 0; p < n_polygons; ++p) {
    ring.clear();
    for (std::int64_t k = offsets[p]; k < offsets[p + 1]; ++k) {
      const std::int64_t v = rep[corners[k]];
      if (ring.empty() || ring.back() != v) ring.push_back(v);
    }
    while (ring.size() > 1 && ring.back() == ring.front()) ring.pop_back();
    if (ring.size() < 3) continue;
    bool pinched = false;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      for (std::size_t j = i + 1; j < ring.size(); ++j) {
        if (ring[i] == ring[j]) bad[ring[i]] = 1, pinched = true;
      }
    }
    if (pinched) continue;
    out.corners.insert(out.corners.end(), ring.begin(), ring.end());
    out.offsets.push_back(static_cast<std::int64_t>(out.corners.size()));
    out.polygon.push_back(static_cast<std::int64_t>(p));
  }
  return out;
}

// Flags in `bad` the vertices of every directed edge that is not matched by exactly one opposite
// edge, and every vertex whose corners do not form one fan. Returns the number of edges.
std::size_t check_manifold(const Rings& rings, std::vector<std::uint8_t>& bad) {
  struct Corner {
    std::int64_t v, prev, next;
  };
  std::vector<std::pair<std::int64_t, std::int64_t>> directed;
  std::vector<Corner> fan;
  const std::size_t n_rings = rings.polygon.size();
  for (std::size_t r = 0; r < n_rings; ++r) {
    const std::int64_t b = rings.offsets[r], e = rings.offsets[r + 1], k = e - b;
    for (std::int64_t i = 0; i < k; ++i) {
      const std::int64_t u = rings.corners[b + i], w = rings.corners[b + (i + 1) % k];
      const std::int64_t p = rings.corners[b + (i + k - 1) % k];
      directed.emplace_back(u, w);
      fan.push_back(Corner{u, p, w});
    }
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i < directed.size(); ++i) {
    const auto [u, w] = directed[i];
    const bool repeated = (i + 1 < directed.size() && directed[i + 1] == directed[i]) ||
                          (i > 0 && directed[i - 1] == directed[i]);
    const bool matched =
        std::binary_search(directed.begin(), directed.end(), std::make_pair(w, u));
    if (repeated || !matched) bad[u] = bad[w] = 1;
  }
  std::sort(fan.begin(), fan.end(), [](const Corner& a, const Corner& b) {
    return a.v != b.v ? a.v < b.v : a.prev < b.prev;
  });
  for (std::size_t i = 0; i < fan.size();) {
    std::size_t j = i;
    while (j < fan.size() && fan[j].v == fan[i].v) ++j;
    // Around v, the corner after (prev, next) is the one whose prev is this next.
    std::size_t steps = 0, at = i;
    do {
      const std::int64_t want = fan[at].next;
      const auto it = std::lower_bound(
          fan.begin() + i, fan.begin() + j, want,
          [](const Corner& c, std::int64_t value) { return c.prev < value; });
      if (it == fan.begin() + j || it->prev != want) break;
      at = static_cast<std::size_t>(it - fan.begin());
      ++steps;
    } while (at != i && steps <= j - i);
    if (at != i || steps != j - i) bad[fan[i].v] = 1;
    i = j;
  }
  return directed.size() / 2;
}

struct Merged {
  std::vector<Point> points;  // compacted vertices
  Rings rings;                // over the compacted vertices
};

Merged merge_vertices(const double* xyz, std::size_t nv, const std::int64_t* offsets,
                      std::size_t n_polygons, const std::int64_t* corners,
                      const CleanupOptions& options, CleanupResult& out) {
  const double limit2 = options.merge_length * options.merge_length;
  const auto d2 = [xyz](std::int64_t a, std::int64_t b) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double t = xyz[3 * a + k] - xyz[3 * b + k];
      s += t * t;
    }
    return s;
  };
  std::size_t n_input_edges = 0;
  for (std::size_t p = 0; p < n_polygons; ++p) n_input_edges += offsets[p + 1] - offsets[p];
  n_input_edges /= 2;
  const long chi_input = static_cast<long>(nv) - static_cast<long>(n_input_edges) +
                         static_cast<long>(n_polygons);

  std::vector<std::uint8_t> apart(nv, 0);  // vertices of clusters kept apart
  std::vector<std::int64_t> rep(nv);
  Rings rings;
  for (int round = 0;; ++round) {
    UnionFind uf(nv);
    if (round < 32) {
      for (std::size_t p = 0; p < n_polygons; ++p) {
        const std::int64_t b = offsets[p], k = offsets[p + 1] - b;
        for (std::int64_t i = 0; i < k; ++i) {
          const std::int64_t u = corners[b + i], w = corners[b + (i + 1) % k];
          if (!apart[u] && !apart[w] && d2(u, w) < limit2) uf.unite(u, w);
        }
      }
    }
    for (std::size_t v = 0; v < nv; ++v) rep[v] = uf.find(static_cast<std::int64_t>(v));
    std::vector<std::uint8_t> bad(nv, 0);
    rings = contract(offsets, n_polygons, corners, rep, bad);
    const std::size_t n_edges = check_manifold(rings, bad);
    std::size_t n_vertices = 0;
    for (std::size_t v = 0; v < nv; ++v) n_vertices += rep[v] == static_cast<std::int64_t>(v);
    const long chi = static_cast<long>(n_vertices) - static_cast<long>(n_edges) +
                     static_cast<long>(rings.polygon.size());
    bool any_bad = false;
    for (std::size_t v = 0; v < nv; ++v) {
      if (bad[rep[v]] && rep[v] != static_cast<std::int64_t>(v)) any_bad = true;
    }
    if (round >= 32) break;  // nothing merged: the input as it is
    if (!any_bad && chi == chi_input) break;
    if (!any_bad) {  // the Euler characteristic moved without a local cause: merge nothing
      std::fill(apart.begin(), apart.end(), 1);
      continue;
    }
    std::vector<std::uint8_t> bad_root(nv, 0);
    for (std::size_t v = 0; v < nv; ++v) {
      if (bad[v]) bad_root[rep[v]] = 1;
    }
    for (std::size_t v = 0; v < nv; ++v) {
      if (bad_root[rep[v]] && rep[v] != static_cast<std::int64_t>(v)) {
        out.n_kept_apart += 1 - apart[v];
        apart[v] = apart[rep[v]] = 1;
      }
    }
  }

  // Compact: each root at the mean of its cluster.
  Merged merged;
  std::vector<std::int64_t> index(nv, -1);
  std::vector<std::array<double, 4>> sum(nv, {0.0, 0.0, 0.0, 0.0});
  for (std::size_t v = 0; v < nv; ++v) {
    auto& s = sum[rep[v]];
    for (int k = 0; k < 3; ++k) s[k] += xyz[3 * v + k];
    s[3] += 1.0;
  }
  for (std::int64_t& c : rings.corners) {
    if (index[c] < 0) {
      index[c] = static_cast<std::int64_t>(merged.points.size());
      const auto& s = sum[c];
      merged.points.emplace_back(s[0] / s[3], s[1] / s[3], s[2] / s[3]);
    }
    c = index[c];
  }
  for (std::size_t v = 0; v < nv; ++v) out.n_merged += rep[v] != static_cast<std::int64_t>(v);
  out.n_dropped_polygons = n_polygons - rings.polygon.size();
  merged.rings = std::move(rings);
  return merged;
}

// ---------------------------------------------------------------------------------------------
// Step 2: triangulating the polygons.

// Appends to `faces` a triangulation of the convex polygon ring[0..k) of largest smallest angle
// that uses no diagonal in `edges` (and adds its diagonals there). False when there is none.
bool triangulate_polygon(const std::vector<Point>& points, const std::int64_t* ring,
                         std::size_t k, std::unordered_set<std::uint64_t>& edges,
                         std::vector<std::int64_t>& faces) {
  if (k == 3) {
    faces.insert(faces.end(), {ring[0], ring[1], ring[2]});
    return true;
  }
  const double none = -1.0;
  thread_local std::vector<double> best;
  thread_local std::vector<std::int32_t> apex;
  best.assign(k * k, none);
  apex.assign(k * k, -1);
  const auto at = [k](std::size_t i, std::size_t j) { return i * k + j; };
  for (std::size_t i = 0; i + 1 < k; ++i) best[at(i, i + 1)] = 4.0;  // polygon edges: no limit
  for (std::size_t len = 2; len < k; ++len) {
    for (std::size_t i = 0; i + len < k; ++i) {
      const std::size_t j = i + len;
      const bool outer = i == 0 && j == k - 1;
      if (!outer && edges.count(edge_key(ring[i], ring[j]))) continue;
      double value = none;
      std::int32_t m_best = -1;
      for (std::size_t m = i + 1; m < j; ++m) {
        const double left = best[at(i, m)], right = best[at(m, j)];
        if (left < 0.0 || right < 0.0) continue;
        const double here = std::min(
            {left, right, min_angle(points[ring[i]], points[ring[m]], points[ring[j]])});
        if (here > value) {
          value = here;
          m_best = static_cast<std::int32_t>(m);
        }
      }
      best[at(i, j)] = value;
      apex[at(i, j)] = m_best;
    }
  }
  if (apex[at(0, k - 1)] < 0) return false;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, k - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2) continue;
    const std::size_t m = static_cast<std::size_t>(apex[at(i, j)]);
    faces.insert(faces.end(), {ring[i], ring[m], ring[j]});
    if (m - i >= 2) edges.insert(edge_key(ring[i], ring[m]));
    if (j - m >= 2) edges.insert(edge_key(ring[m], ring[j]));
    stack.emplace_back(i, m);
    stack.emplace_back(m, j);
  }
  return true;
}

TriangleMesh triangulate(Merged& merged, CleanupResult& out,
                         TriangleMesh::Property_map<FaceIndex, std::int64_t>& polygon_of) {
  const Rings& rings = merged.rings;
  std::unordered_set<std::uint64_t> edges;
  edges.reserve(2 * rings.corners.size());
  const std::size_t n_rings = rings.polygon.size();
  for (std::size_t r = 0; r < n_rings; ++r) {
    const std::int64_t b = rings.offsets[r], k = rings.offsets[r + 1] - b;
    for (std::int64_t i = 0; i < k; ++i) {
      edges.insert(edge_key(rings.corners[b + i], rings.corners[b + (i + 1) % k]));
    }
  }
  std::vector<std::int64_t> faces, face_polygon;
  for (std::size_t r = 0; r < n_rings; ++r) {
    const std::int64_t b = rings.offsets[r], k = rings.offsets[r + 1] - b;
    const std::int64_t* ring = rings.corners.data() + b;
    const std::size_t before = faces.size();
    if (!triangulate_polygon(merged.points, ring, static_cast<std::size_t>(k), edges, faces)) {
      // A new vertex at the centre: its spokes are new edges.
      double c[3] = {0.0, 0.0, 0.0};
      for (std::int64_t i = 0; i < k; ++i) {
        const Point& p = merged.points[ring[i]];
        c[0] += p.x() / k;
        c[1] += p.y() / k;
        c[2] += p.z() / k;
      }
      const std::int64_t centre = static_cast<std::int64_t>(merged.points.size());
      merged.points.emplace_back(c[0], c[1], c[2]);
      for (std::int64_t i = 0; i < k; ++i) {
        faces.insert(faces.end(), {centre, ring[i], ring[(i + 1) % k]});
      }
      ++out.n_centre_fans;
    }
    face_polygon.insert(face_polygon.end(), (faces.size() - before) / 3, rings.polygon[r]);
  }
  TriangleMesh mesh;
  mesh.reserve(merged.points.size(), faces.size() / 2, faces.size() / 3);
  for (const Point& p : merged.points) mesh.add_vertex(p);
  polygon_of = mesh.add_property_map<FaceIndex, std::int64_t>("f:polygon", -1).first;
  for (std::size_t f = 0; f < face_polygon.size(); ++f) {
    const FaceIndex added = mesh.add_face(VertexIndex(static_cast<std::uint32_t>(faces[3 * f])),
                                          VertexIndex(static_cast<std::uint32_t>(faces[3 * f + 1])),
                                          VertexIndex(static_cast<std::uint32_t>(faces[3 * f + 2])));
    if (added == TriangleMesh::null_face()) {
      throw std::logic_error("power crust clean-up: triangle " + std::to_string(f) +
                             " of polygon " + std::to_string(face_polygon[f]) +
                             " does not fit an oriented 2-manifold");
    }
    polygon_of[added] = face_polygon[f];
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Step 3: repairing needles and caps.

struct Triangle {
  std::array<VertexIndex, 3> v;
  std::array<Point, 3> p;
};

// Whether two faces of the mesh (vertex ids say which corners they share) intersect beyond their
// shared corners, as CGAL's self_intersections decides it. Both must be non-degenerate.
bool faces_intersect(const Triangle& a, const Triangle& b) {
  int shared = 0, ia[3], ib[3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (a.v[i] == b.v[j]) {
        ia[shared] = i;
        ib[shared] = j;
        ++shared;
      }
    }
  }
  if (shared == 0) {
    return CGAL::do_intersect(MeshKernel::Triangle_3(a.p[0], a.p[1], a.p[2]),
                              MeshKernel::Triangle_3(b.p[0], b.p[1], b.p[2]));
  }
  if (shared == 1) {
    const int i = ia[0], j = ib[0];
    const MeshKernel::Segment_3 ea(a.p[(i + 1) % 3], a.p[(i + 2) % 3]);
    const MeshKernel::Segment_3 eb(b.p[(j + 1) % 3], b.p[(j + 2) % 3]);
    return CGAL::do_intersect(ea, MeshKernel::Triangle_3(b.p[0], b.p[1], b.p[2])) ||
           CGAL::do_intersect(eb, MeshKernel::Triangle_3(a.p[0], a.p[1], a.p[2]));
  }
  if (shared == 2) {
    const Point& p = a.p[ia[0]];
    const Point& q = a.p[ia[1]];
    const Point& r = a.p[3 - ia[0] - ia[1]];
    const Point& s = b.p[3 - ib[0] - ib[1]];
    return CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
  }
  return true;  // the same three vertices twice
}

bool degenerate(const Triangle& t) { return CGAL::collinear(t.p[0], t.p[1], t.p[2]); }

class Repair {
 public:
  Repair(TriangleMesh& mesh, const CleanupOptions& options)
      : mesh_(mesh),
        threshold_(options.min_angle_deg * kPi / 180.0),
        max_move2_(options.max_move * options.max_move),
        max_move_(options.max_move) {}

  double face_angle(FaceIndex f) const {
    const Triangle t = triangle(f);
    return min_angle(t.p[0], t.p[1], t.p[2]);
  }

  // Repairs the bad faces, worst first, in passes until none changes. Returns faces left bad.
  std::size_t run(CleanupResult& out) {
    // A collapse makes no face bad that was not, and face indices survive both moves, so each
    // pass looks only at the faces the last one left bad and those a flip rebuilt.
    std::vector<std::pair<double, FaceIndex>> bad;
    for (FaceIndex f : mesh_.faces()) {
      const double a = face_angle(f);
      if (a < threshold_) bad.emplace_back(a, f);
    }
    for (int pass = 0; pass < 16 && !bad.empty(); ++pass) {
      std::sort(bad.begin(), bad.end());
      std::size_t changed = 0;
      std::size_t visited = 0;
      for (const auto& [angle, f] : bad) {
        if ((++visited & 0xFFF) == 0) poll_interrupt();
        if (mesh_.is_removed(f) || face_angle(f) >= threshold_) continue;
        if (fix(f, out)) ++changed;
      }
      for (const auto& [angle, f] : bad) flipped_.push_back(f);
      std::sort(flipped_.begin(), flipped_.end());
      flipped_.erase(std::unique(flipped_.begin(), flipped_.end()), flipped_.end());
      std::vector<std::pair<double, FaceIndex>> left;
      for (FaceIndex f : flipped_) {
        if (mesh_.is_removed(f)) continue;
        const double a = face_angle(f);
        if (a < threshold_) left.emplace_back(a, f);
      }
      flipped_.clear();
      bad.swap(left);
      if (changed == 0) break;
    }
    return bad.size();
  }

  // Step 4: resolves the pairs of crossing faces, each by a move on an edge of one of its two
  // faces whose new faces cross no face of the mesh. Every move so removes a pair and adds none,
  // and a pair another move resolved is skipped. Returns the pairs left.
  std::size_t untangle(CleanupResult& out) {
    std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(mesh_, std::back_inserter(pairs));
    if (pairs.empty()) return 0;
    boxes_ = mesh_.add_property_map<FaceIndex, CGAL::Bbox_3>("f:box").first;
    for (FaceIndex f : mesh_.faces()) boxes_[f] = box_of(triangle(f));
    untangling_ = true;
    for (int round = 0; round < 16 && !pairs.empty(); ++round) {
      std::vector<std::pair<FaceIndex, FaceIndex>> left;
      std::size_t changed = 0;
      for (const auto& [f, g] : pairs) {
        if (!crossing(f, g)) continue;
        if (faces_scanned_ <= kUntangleScans && resolve(f, g)) {
          ++changed;
        } else {
          left.emplace_back(f, g);
        }
      }
      out.n_untangled += changed;
      pairs.clear();
      for (const auto& [f, g] : left) {
        if (crossing(f, g)) pairs.emplace_back(f, g);
      }
      if (changed == 0) break;
    }
    untangling_ = false;
    flipped_.clear();
    mesh_.remove_property_map(boxes_);
    return pairs.size();
  }

  // Faces below the angle threshold.
  std::size_t count_bad() const {
    std::size_t n = 0;
    for (FaceIndex f : mesh_.faces()) n += face_angle(f) < threshold_;
    return n;
  }

 private:
  Triangle triangle(FaceIndex f) const {
    Triangle t;
    int k = 0;
    for (VertexIndex v : CGAL::vertices_around_face(mesh_.halfedge(f), mesh_)) {
      t.v[k] = v;
      t.p[k] = mesh_.point(v);
      ++k;
    }
    return t;
  }

  // Whether the pair still crosses as self_intersections decides it: (f, f) is a face with
  // collinear corners. Moves make no face degenerate, so (f, g) faces stay testable.
  bool crossing(FaceIndex f, FaceIndex g) const {
    if (mesh_.is_removed(f) || mesh_.is_removed(g)) return false;
    const Triangle a = triangle(f);
    if (f == g) return degenerate(a);
    const Triangle b = triangle(g);
    return !degenerate(a) && !degenerate(b) && faces_intersect(a, b);
  }

  // A flip or a collapse (of an edge up to max_move long) on an edge of f or g, or a move of
  // one of their corners toward its neighbours; first keeping the faces' angles as the repair
  // does, then (collapses and corner moves) only keeping every face from turning over.
  bool resolve(FaceIndex f, FaceIndex g) {
    for (const bool relaxed : {false, true}) {
      relaxed_ = relaxed;
      for (FaceIndex x : {f, g}) {
        for (HalfedgeIndex h : CGAL::halfedges_around_face(mesh_.halfedge(x), mesh_)) {
          if (try_flip(h) || (length2(h) <= max_move2_ && try_collapse(h)) ||
              try_smooth(mesh_.target(h))) {
            relaxed_ = false;
            return true;
          }
        }
      }
    }
    relaxed_ = false;
    return false;
  }

  double length2(HalfedgeIndex h) const {
    return CGAL::squared_distance(mesh_.point(mesh_.source(h)), mesh_.point(mesh_.target(h)));
  }

  bool fix(FaceIndex f, CleanupResult& out) {
    HalfedgeIndex shortest = mesh_.halfedge(f), longest = shortest;
    for (HalfedgeIndex h : CGAL::halfedges_around_face(mesh_.halfedge(f), mesh_)) {
      if (length2(h) < length2(shortest)) shortest = h;
      if (length2(h) > length2(longest)) longest = h;
    }
    // A cap (an angle near 180 degrees) is flipped first, a needle collapsed first.
    const double cap_ratio2 = length2(shortest) / std::max(length2(longest), 1e-300);
    const bool cap = cap_ratio2 > 0.04;
    if (cap && try_flip(longest)) {
      ++out.n_flips;
      return true;
    }
    if (length2(shortest) <= max_move2_ && try_collapse(shortest)) {
      ++out.n_collapses;
      return true;
    }
    if (!cap && try_flip(longest)) {
      ++out.n_flips;
      return true;
    }
    return false;
  }

  // Faces incident to the vertices adjacent to any of `centre` (the neighbourhood a local move
  // can reach), without those in `skip`.
  std::vector<FaceIndex> neighbourhood(const std::vector<VertexIndex>& centre,
                                       const std::vector<FaceIndex>& skip) const {
    std::vector<VertexIndex> ring;
    for (VertexIndex c : centre) {
      for (VertexIndex w : CGAL::vertices_around_target(mesh_.halfedge(c), mesh_)) {
        ring.push_back(w);
      }
      ring.push_back(c);
    }
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    std::vector<FaceIndex> faces;
    for (VertexIndex w : ring) {
      for (FaceIndex g : CGAL::faces_around_target(mesh_.halfedge(w), mesh_)) {
        if (g != TriangleMesh::null_face()) faces.push_back(g);
      }
    }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    std::vector<FaceIndex> kept;
    for (FaceIndex g : faces) {
      if (!std::binary_search(skip.begin(), skip.end(), g)) kept.push_back(g);
    }
    return kept;
  }

  // The faces a move around `centre` must not cross, without `skip`: its neighbourhood while
  // repairing; while untangling, every face whose box meets the box of `centre` and its
  // neighbours (a crossing face can be far away in the mesh).
  std::vector<std::pair<Triangle, CGAL::Bbox_3>> around(const std::vector<VertexIndex>& centre,
                                                        const std::vector<FaceIndex>& skip) const {
    if (!untangling_) return testable(neighbourhood(centre, skip));
    faces_scanned_ += mesh_.number_of_faces();
    CGAL::Bbox_3 reach;
    for (VertexIndex c : centre) {
      reach += mesh_.point(c).bbox();
      for (VertexIndex w : CGAL::vertices_around_target(mesh_.halfedge(c), mesh_)) {
        reach += mesh_.point(w).bbox();
      }
    }
    std::vector<FaceIndex> near;
    for (FaceIndex g : mesh_.faces()) {
      if (CGAL::do_overlap(reach, boxes_[g]) && !std::binary_search(skip.begin(), skip.end(), g)) {
        near.push_back(g);
      }
    }
    return testable(near);
  }

  // While untangling, the boxes of the faces around v after a move.
  void moved(VertexIndex v) {
    if (!untangling_) return;
    for (FaceIndex g : CGAL::faces_around_target(mesh_.halfedge(v), mesh_)) {
      if (g != TriangleMesh::null_face()) boxes_[g] = box_of(triangle(g));
    }
  }

  // The faces of `faces` as triangles with their boxes; degenerate ones cannot be tested for
  // crossings and are left out.
  std::vector<std::pair<Triangle, CGAL::Bbox_3>> testable(const std::vector<FaceIndex>& faces) const {
    std::vector<std::pair<Triangle, CGAL::Bbox_3>> out;
    for (FaceIndex g : faces) {
      const Triangle t = triangle(g);
      if (!degenerate(t)) out.emplace_back(t, box_of(t));
    }
    return out;
  }

  static CGAL::Bbox_3 box_of(const Triangle& t) {
    return t.p[0].bbox() + t.p[1].bbox() + t.p[2].bbox();
  }

  // Whether the new triangles cross each other or a face of `around`.
  static bool crosses(const std::vector<Triangle>& fresh,
                      const std::vector<std::pair<Triangle, CGAL::Bbox_3>>& around) {
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      const CGAL::Bbox_3 box = box_of(fresh[i]);
      for (std::size_t j = i + 1; j < fresh.size(); ++j) {
        if (faces_intersect(fresh[i], fresh[j])) return true;
      }
      for (const auto& [t, other] : around) {
        if (CGAL::do_overlap(box, other) && faces_intersect(fresh[i], t)) return true;
      }
    }
    return false;
  }

  static MeshKernel::Vector_3 normal(const Triangle& t) {
    return CGAL::cross_product(t.p[1] - t.p[0], t.p[2] - t.p[0]);
  }

  // Whether a face moved from `before` to `after` is acceptable: non-degenerate, no worse than
  // the threshold or than before, its normal turned by at most 30 degrees when it was a good
  // face, else still on the side of `reference` (the good faces' summed normal).
  bool acceptable(const Triangle& before, const Triangle& after,
                  const MeshKernel::Vector_3& reference, double& worst) const {
    if (degenerate(after)) return false;
    const double old_angle = min_angle(before.p[0], before.p[1], before.p[2]);
    const double new_angle = min_angle(after.p[0], after.p[1], after.p[2]);
    if (relaxed_) {  // untangling, second try: any shape that does not turn over
      worst = std::min(worst, new_angle);
      return normal(before) * normal(after) > 0.0;
    }
    if (new_angle < std::min(threshold_, old_angle)) return false;
    const auto n1 = normal(after);
    if (old_angle >= threshold_) {
      const auto n0 = normal(before);
      const double c = n0 * n1;
      if (!(c > 0.0) || c * c < 0.75 * n0.squared_length() * n1.squared_length()) return false;
    } else if (!(n1 * reference > 0.0)) {
      return false;
    }
    worst = std::min(worst, new_angle);
    return true;
  }

  bool try_collapse(HalfedgeIndex h) {
    const auto e = mesh_.edge(h);
    if (!CGAL::Euler::does_satisfy_link_condition(e, mesh_)) return false;
    const VertexIndex u = mesh_.source(h), v = mesh_.target(h);
    const FaceIndex f0 = mesh_.face(h), f1 = mesh_.face(mesh_.opposite(h));
    std::vector<FaceIndex> star;
    for (VertexIndex c : {u, v}) {
      for (FaceIndex g : CGAL::faces_around_target(mesh_.halfedge(c), mesh_)) {
        if (g != f0 && g != f1) star.push_back(g);
      }
    }
    std::sort(star.begin(), star.end());
    star.erase(std::unique(star.begin(), star.end()), star.end());
    std::vector<Triangle> before;
    MeshKernel::Vector_3 reference = CGAL::NULL_VECTOR;
    for (FaceIndex g : star) {
      before.push_back(triangle(g));
      const Triangle& t = before.back();
      if (min_angle(t.p[0], t.p[1], t.p[2]) >= threshold_) reference = reference + normal(t);
    }
    const Point pu = mesh_.point(u), pv = mesh_.point(v);
    const Point candidates[3] = {pv, pu, CGAL::midpoint(pu, pv)};
    std::vector<FaceIndex> skip(star);
    skip.push_back(f0);
    skip.push_back(f1);
    std::sort(skip.begin(), skip.end());
    const auto near = around({u, v}, skip);
    double best = -1.0;
    int chosen = -1;
    std::vector<Triangle> after(before.size());
    for (int c = 0; c < 3; ++c) {
      double worst = 4.0;
      bool ok = true;
      for (std::size_t i = 0; i < before.size() && ok; ++i) {
        after[i] = before[i];
        for (int k = 0; k < 3; ++k) {
          if (after[i].v[k] == u || after[i].v[k] == v) {
            after[i].v[k] = v;
            after[i].p[k] = candidates[c];
          }
        }
        ok = acceptable(before[i], after[i], reference, worst);
      }
      if (ok && worst > best && !crosses(after, near)) {
        best = worst;
        chosen = c;
      }
    }
    if (chosen < 0) return false;
    const VertexIndex kept = CGAL::Euler::collapse_edge(e, mesh_);
    mesh_.point(kept) = candidates[chosen];
    moved(kept);
    return true;
  }

  // Moves v a quarter, half or all of the way to the centroid of its neighbours, by at most
  // max_move.
  bool try_smooth(VertexIndex v) {
    MeshKernel::Vector_3 sum = CGAL::NULL_VECTOR;
    int n = 0;
    for (VertexIndex w : CGAL::vertices_around_target(mesh_.halfedge(v), mesh_)) {
      sum = sum + (mesh_.point(w) - CGAL::ORIGIN);
      ++n;
    }
    const Point pv = mesh_.point(v), centroid = CGAL::ORIGIN + sum / n;
    std::vector<FaceIndex> star;
    std::vector<Triangle> before;
    MeshKernel::Vector_3 reference = CGAL::NULL_VECTOR;
    for (FaceIndex g : CGAL::faces_around_target(mesh_.halfedge(v), mesh_)) {
      star.push_back(g);
      before.push_back(triangle(g));
      const Triangle& t = before.back();
      if (min_angle(t.p[0], t.p[1], t.p[2]) >= threshold_) reference = reference + normal(t);
    }
    std::sort(star.begin(), star.end());
    const auto near = around({v}, star);
    std::vector<Triangle> after(before.size());
    for (const double t : {0.25, 0.5, 1.0}) {
      const Point p = pv + t * (centroid - pv);
      if (CGAL::squared_distance(p, pv) > max_move2_) break;
      double worst = 4.0;
      bool ok = true;
      for (std::size_t i = 0; i < before.size() && ok; ++i) {
        after[i] = before[i];
        for (int k = 0; k < 3; ++k) {
          if (after[i].v[k] == v) after[i].p[k] = p;
        }
        ok = acceptable(before[i], after[i], reference, worst);
      }
      if (ok && !crosses(after, near)) {
        mesh_.point(v) = p;
        moved(v);
        return true;
      }
    }
    return false;
  }

  bool try_flip(HalfedgeIndex h) {
    const HalfedgeIndex o = mesh_.opposite(h);
    const VertexIndex a = mesh_.source(h), b = mesh_.target(h);
    const VertexIndex c = mesh_.target(mesh_.next(h)), d = mesh_.target(mesh_.next(o));
    if (c == d || mesh_.degree(a) <= 3 || mesh_.degree(b) <= 3) return false;
    if (mesh_.halfedge(c, d) != TriangleMesh::null_halfedge()) return false;
    const Point &pa = mesh_.point(a), &pb = mesh_.point(b), &pc = mesh_.point(c),
                &pd = mesh_.point(d);
    const double old_worst = std::min(min_angle(pa, pb, pc), min_angle(pb, pa, pd));
    const Triangle t0{{a, d, c}, {pa, pd, pc}}, t1{{d, b, c}, {pd, pb, pc}};
    if (degenerate(t0) || degenerate(t1)) return false;
    const double new_worst = std::min(min_angle(pa, pd, pc), min_angle(pd, pb, pc));
    // Repairing, a flip must raise the worst angle; untangling, keep it above the threshold or
    // no lower than it was.
    if (untangling_ ? new_worst < std::min(threshold_, old_worst) : !(new_worst > old_worst)) {
      return false;
    }
    // The surface moves by the height of the tetrahedron abcd over its largest face.
    const auto n_old = CGAL::cross_product(pb - pa, pc - pa) + CGAL::cross_product(pa - pb, pd - pb);
    const auto n0 = CGAL::cross_product(pd - pa, pc - pa), n1 = CGAL::cross_product(pb - pd, pc - pd);
    if (!(n0 * n_old > 0.0) || !(n1 * n_old > 0.0)) return false;
    const double volume6 = std::abs(CGAL::cross_product(pb - pa, pc - pa) * (pd - pa));
    const double area2 = std::sqrt(std::max({CGAL::cross_product(pb - pa, pc - pa).squared_length(),
                                             CGAL::cross_product(pb - pa, pd - pa).squared_length(),
                                             n0.squared_length(), n1.squared_length()}));
    if (!(volume6 <= max_move_ * area2)) return false;
    std::vector<FaceIndex> skip{mesh_.face(h), mesh_.face(o)};
    std::sort(skip.begin(), skip.end());
    if (crosses({t0, t1}, around({a, b, c, d}, skip))) return false;
    flipped_.push_back(mesh_.face(h));
    flipped_.push_back(mesh_.face(o));
    CGAL::Euler::flip_edge(h, mesh_);
    moved(c);  // both new faces have c
    return true;
  }

  TriangleMesh& mesh_;
  double threshold_, max_move2_, max_move_;
  std::vector<FaceIndex> flipped_;  // faces rebuilt by flips in this pass
  bool untangling_ = false;         // step 4: moves are checked against the whole mesh
  // Step 4 scans every face per move tried; past this many face boxes in all it gives up on
  // the pairs left (a few seconds: on an open scan's power crust thousands of pairs cross).
  static constexpr std::size_t kUntangleScans = 400'000'000;
  mutable std::size_t faces_scanned_ = 0;  // counted by the const around()
  bool relaxed_ = false;            // step 4's second try: face shapes are not checked
  TriangleMesh::Property_map<FaceIndex, CGAL::Bbox_3> boxes_;  // while untangling
};

}  // namespace

CleanupResult clean_power_crust(const double* xyz, std::size_t nv, const std::int64_t* offsets,
                                std::size_t n_polygons, const std::int64_t* corners,
                                const CleanupOptions& options) {
  if (!(options.merge_length >= 0.0) || !std::isfinite(options.merge_length) ||
      !(options.max_move >= 0.0) || !std::isfinite(options.max_move)) {
    throw std::invalid_argument("merge_length and max_move must be finite and >= 0");
  }
  if (!(options.min_angle_deg >= 0.0 && options.min_angle_deg < 60.0)) {
    throw std::invalid_argument("min_angle_deg must lie in [0, 60); got " +
                                std::to_string(options.min_angle_deg));
  }
  if (nv >= (std::size_t{1} << 31)) {
    throw std::invalid_argument("the clean-up supports fewer than 2**31 vertices");
  }
  for (std::size_t i = 0; i < 3 * nv; ++i) {
    if (!std::isfinite(xyz[i])) {
      throw std::invalid_argument("vertices must be finite; row " + std::to_string(i / 3) +
                                  " is not");
    }
  }
  if (offsets[0] != 0) throw std::invalid_argument("polygon offsets must start at 0");
  for (std::size_t p = 0; p < n_polygons; ++p) {
    if (offsets[p + 1] - offsets[p] < 3) {
      throw std::invalid_argument("polygon " + std::to_string(p) + " has fewer than 3 corners");
    }
    for (std::int64_t k = offsets[p]; k < offsets[p + 1]; ++k) {
      if (corners[k] < 0 || corners[k] >= static_cast<std::int64_t>(nv)) {
        throw std::invalid_argument("polygon " + std::to_string(p) + " has vertex index " +
                                    std::to_string(corners[k]) + ", out of range for " +
                                    std::to_string(nv) + " vertices");
      }
    }
  }
  CleanupResult out;
  Stopwatch watch(out.timings);
  Merged merged = merge_vertices(xyz, nv, offsets, n_polygons, corners, options, out);
  watch.lap("cleanup_merge");
  poll_interrupt();
  TriangleMesh::Property_map<FaceIndex, std::int64_t> polygon_of;
  TriangleMesh mesh = triangulate(merged, out, polygon_of);
  watch.lap("cleanup_triangulate");
  poll_interrupt();
  Repair repair(mesh, options);
  out.n_bad_left = repair.run(out);
  watch.lap("cleanup_repair");
  if (options.target_vertices > 0) {
    out.n_decimated = decimate_mesh(mesh, options.target_vertices);
    out.n_bad_left = repair.run(out);
    watch.lap("decimate");
  }
  out.n_crossings_left = repair.untangle(out);
  if (out.n_untangled > 0) out.n_bad_left = repair.count_bad();
  watch.lap("cleanup_untangle");
  mesh.collect_garbage();
  out.vertices.reserve(3 * mesh.number_of_vertices());
  for (VertexIndex v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    out.vertices.insert(out.vertices.end(), {p.x(), p.y(), p.z()});
  }
  out.faces.reserve(3 * mesh.number_of_faces());
  for (FaceIndex f : mesh.faces()) {
    for (VertexIndex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      out.faces.push_back(static_cast<std::int64_t>(v.idx()));
    }
    out.face_polygon.push_back(polygon_of[f]);
  }
  return out;
}

}  // namespace crustmesh
