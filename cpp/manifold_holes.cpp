// Hole filling: the boundary loops of an oriented, manifold triangle set, each closed by the
// minimum-area triangulation of its polygon (dynamic programming, Barequet & Sharir 1995;
// Liepa 2003) that adds no edge already in the mesh and crosses nothing: a candidate triangle
// that intersects a mesh face or an earlier loop's patch (exact predicates; CGAL's definition of
// a self-intersection, where a shared edge or vertex alone is no crossing) is not used, and a
// triangulation whose own triangles cross is rejected: that loop stays open.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <iterator>
#include <limits>
#include <memory>
#include <utility>

#include "filtering.hpp"

namespace crustmesh {
namespace filtering {

namespace {

inline std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b);
}

// Whether `sorted` (ascending) holds `key`: sorted keys build faster than a hash set of as many.
inline bool holds(const std::vector<std::uint64_t>& sorted, std::uint64_t key) {
  return std::binary_search(sorted.begin(), sorted.end(), key);
}

double triangle_area(const double* p, Index a, Index b, Index c) {
  const double u[3] = {p[3 * b] - p[3 * a], p[3 * b + 1] - p[3 * a + 1], p[3 * b + 2] - p[3 * a + 2]};
  const double v[3] = {p[3 * c] - p[3 * a], p[3 * c + 1] - p[3 * a + 1], p[3 * c + 2] - p[3 * a + 2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
               z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

// A triangle whose area is at most this times its longest edge squared has zero area, as
// crustmesh.quality.face_quality counts it (ZERO_AREA_RTOL): nearly collinear loop vertices
// (samples along a straight line) would otherwise give the cheapest patch.
constexpr double kZeroAreaRtol = 1e-12;

double longest_edge2(const double* p, Index a, Index b, Index c) {
  const auto d2 = [p](Index u, Index v) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) s += (p[3 * u + k] - p[3 * v + k]) * (p[3 * u + k] - p[3 * v + k]);
    return s;
  };
  return std::max({d2(a, b), d2(b, c), d2(c, a)});
}

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Segment = Kernel::Segment_3;
using TriangleIter = std::vector<Triangle>::const_iterator;
using Tree = CGAL::AABB_tree<
    CGAL::AABB_traits<Kernel, CGAL::AABB_triangle_primitive<Kernel, TriangleIter>>>;

Point point(const double* p, Index v) { return Point(p[3 * v], p[3 * v + 1], p[3 * v + 2]); }

}  // namespace

bool faces_cross(const double* p, const std::array<Index, 3>& a, const std::array<Index, 3>& b) {
  int shared = 0, ia = -1, ib = -1;  // ia, ib: a corner of a and of b that is shared
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (a[i] == b[j]) {
        ++shared;
        ia = i;
        ib = j;
      }
    }
  }
  const Triangle ta(point(p, a[0]), point(p, a[1]), point(p, a[2]));
  const Triangle tb(point(p, b[0]), point(p, b[1]), point(p, b[2]));
  if (shared == 3) return true;
  if (shared == 2) {
    // The corners off the common edge: the faces overlap only when coplanar and on one side.
    Index u = -1, v = -1, pa = -1, pb = -1;
    for (int i = 0; i < 3; ++i) {
      if (std::find(b.begin(), b.end(), a[i]) == b.end()) pa = a[i];
      else (u < 0 ? u : v) = a[i];
      if (std::find(a.begin(), a.end(), b[i]) == a.end()) pb = b[i];
    }
    const Point pu = point(p, u), pv = point(p, v), qa = point(p, pa), qb = point(p, pb);
    return CGAL::coplanar(pu, pv, qa, qb) &&
           CGAL::coplanar_orientation(pu, pv, qa, qb) == CGAL::POSITIVE;
  }
  if (shared == 1) {
    // Each face against the other's edge opposite the common vertex.
    const Segment sa(point(p, a[(ia + 1) % 3]), point(p, a[(ia + 2) % 3]));
    const Segment sb(point(p, b[(ib + 1) % 3]), point(p, b[(ib + 2) % 3]));
    return CGAL::do_intersect(ta, sb) || CGAL::do_intersect(tb, sa);
  }
  return CGAL::do_intersect(ta, tb);
}

namespace {

// The box grown on each side by a millionth of its largest extent (of 1e-294 at least).
CGAL::Bbox_3 widened(const CGAL::Bbox_3& b) {
  const double e = 1e-6 * std::max({b.xmax() - b.xmin(), b.ymax() - b.ymin(),
                                    b.zmax() - b.zmin(), 1e-294});
  return CGAL::Bbox_3(b.xmin() - e, b.ymin() - e, b.zmin() - e, b.xmax() + e, b.ymax() + e,
                      b.zmax() + e);
}

// The mesh's faces in an AABB tree, built on first use (most calls find no loop to fill).
class CrossingTest {
 public:
  CrossingTest(const double* points, const Index* faces, std::size_t n_faces)
      : points_(points), faces_(faces), n_faces_(n_faces) {}

  // Whether triangle t crosses a mesh face or a patch triangle accepted before.
  bool crosses(const std::array<Index, 3>& t) {
    if (!tree_) build();
    // The faces that meet the triangle's box, widened a little: the faces sharing its corners
    // meet it anyway, and only touch the unwidened box there, which the tree's filtered test
    // then decides with exact arithmetic. faces_cross tells which of them cross it.
    const CGAL::Bbox_3 box = widened(
        Triangle(point(points_, t[0]), point(points_, t[1]), point(points_, t[2])).bbox());
    hits_.clear();
    tree_->all_intersected_primitives(box, std::back_inserter(hits_));
    for (const TriangleIter& hit : hits_) {
      const Index f = ids_[hit - triangles_.begin()];
      const std::array<Index, 3> face{faces_[3 * f], faces_[3 * f + 1], faces_[3 * f + 2]};
      if (faces_cross(points_, t, face)) return true;
    }
    for (std::size_t i = 0; i < patches_.size(); ++i) {
      if (CGAL::do_overlap(box, patch_boxes_[i]) && faces_cross(points_, t, patches_[i])) {
        return true;
      }
    }
    return false;
  }

  void accept(const std::array<Index, 3>& t) {
    patches_.push_back(t);
    patch_boxes_.push_back(
        Triangle(point(points_, t[0]), point(points_, t[1]), point(points_, t[2])).bbox());
  }

 private:
  void build() {
    triangles_.reserve(n_faces_);
    for (std::size_t f = 0; f < n_faces_; ++f) {
      const Triangle t(point(points_, faces_[3 * f]), point(points_, faces_[3 * f + 1]),
                       point(points_, faces_[3 * f + 2]));
      if (t.is_degenerate()) continue;  // no interior to cross; CGAL's tests need none
      triangles_.push_back(t);
      ids_.push_back(static_cast<Index>(f));
    }
    tree_ = std::make_unique<Tree>(triangles_.cbegin(), triangles_.cend());
  }

  const double* points_;
  const Index* faces_;
  std::size_t n_faces_;
  std::vector<Triangle> triangles_;
  std::vector<Index> ids_;
  std::unique_ptr<Tree> tree_;
  std::vector<TriangleIter> hits_;
  std::vector<std::array<Index, 3>> patches_;
  std::vector<CGAL::Bbox_3> patch_boxes_;
};

// The minimum-area triangulation of the polygon `loop` into `patch` (triangles oriented against
// the loop) that adds no edge in `undirected` (sorted edge keys) and uses no triangle of zero area (collinear
// corners, or nearly: kZeroAreaRtol) nor, given `crossing`, one that crosses the mesh or an
// earlier patch. False when there is none. best, split and options are scratch space.
bool triangulate_loop(const double* points, const std::vector<Index>& loop,
                      const std::vector<std::uint64_t>& undirected,
                      CrossingTest* crossing, std::vector<double>& best, std::vector<int>& split,
                      std::vector<std::pair<double, int>>& options,
                      std::vector<std::array<Index, 3>>& patch) {
  const int L = static_cast<int>(loop.size());
  // best[i][j]: cheapest triangulation of the polygon loop[i..j] (j > i + 1).
  const double inf = std::numeric_limits<double>::infinity();
  best.assign(static_cast<std::size_t>(L) * L, inf);
  split.assign(static_cast<std::size_t>(L) * L, -1);
  for (int i = 0; i + 1 < L; ++i) best[i * L + i + 1] = 0;
  for (int len = 2; len < L; ++len) {
    for (int i = 0; i + len < L; ++i) {
      const int j = i + len;
      // The chord (i, j) must be new, except the closing pair (0, L - 1) which is a loop edge.
      if (!(i == 0 && j == L - 1) && holds(undirected, edge_key(loop[i], loop[j]))) continue;
      options.clear();  // (cost, k) of every apex k with a finite, non-flat triangle
      for (int k = i + 1; k < j; ++k) {
        const double sub = best[i * L + k] + best[k * L + j];
        if (!(sub < inf)) continue;
        const double area = triangle_area(points, loop[i], loop[k], loop[j]);
        if (area > kZeroAreaRtol * longest_edge2(points, loop[i], loop[k], loop[j])) {
          options.emplace_back(sub + area, k);
        }
      }
      // The cheapest apex (the first of equal costs) that passes the exact tests, which are
      // tried cheapest first: most of the time the first one passes.
      std::sort(options.begin(), options.end());
      for (const auto& [cost, k] : options) {
        const std::array<Index, 3> t{loop[j], loop[k], loop[i]};
        if (CGAL::collinear(point(points, t[0]), point(points, t[1]), point(points, t[2])) ||
            (crossing && crossing->crosses(t))) {
          continue;
        }
        best[i * L + j] = cost;
        split[i * L + j] = k;
        break;
      }
    }
  }
  if (!(best[L - 1] < inf)) return false;
  patch.clear();
  std::vector<std::pair<int, int>> stack{{0, L - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2) continue;
    const int k = split[i * L + j];
    // The loop runs as the faces traverse it; the fill traverses it backwards.
    patch.push_back({loop[j], loop[k], loop[i]});
    stack.emplace_back(i, k);
    stack.emplace_back(k, j);
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> crossing_faces(const double* points, const Index* faces,
                                         std::size_t n_faces, const Index* queries,
                                         std::size_t n_queries) {
  CrossingTest crossing(points, faces, n_faces);
  std::vector<std::uint8_t> out(n_queries, 0);
  for (std::size_t q = 0; q < n_queries; ++q) {
    const std::array<Index, 3> t{queries[3 * q], queries[3 * q + 1], queries[3 * q + 2]};
    out[q] = crossing.crosses(t) ? 1 : 0;
  }
  return out;
}

HoleFill fill_holes(const double* points, std::size_t n_vertices, const Index* faces,
                    std::size_t n_faces, std::size_t max_edges) {
  HoleFill out;
  if (n_vertices >= (std::size_t{1} << 31)) {
    throw std::invalid_argument("fill_holes supports fewer than 2**31 vertices");
  }
  // Directed edges of the faces; a boundary half-edge has no reverse.
  std::vector<std::uint64_t> directed, undirected;
  directed.reserve(3 * n_faces);
  undirected.reserve(3 * n_faces);
  const auto key = [](Index a, Index b) {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
  };
  for (std::size_t f = 0; f < n_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Index a = faces[3 * f + k], b = faces[3 * f + (k + 1) % 3];
      directed.push_back(key(a, b));
      undirected.push_back(edge_key(a, b));
    }
  }
  std::sort(directed.begin(), directed.end());
  std::sort(undirected.begin(), undirected.end());
  undirected.erase(std::unique(undirected.begin(), undirected.end()), undirected.end());
  CrossingTest crossing(points, faces, n_faces);
  std::vector<Index> next(n_vertices, -1);
  std::vector<Index> starts;
  for (std::size_t f = 0; f < n_faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Index a = faces[3 * f + k], b = faces[3 * f + (k + 1) % 3];
      if (!holds(directed, key(b, a))) {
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
  std::vector<std::pair<double, int>> options;
  std::vector<std::array<Index, 3>> patch;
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
    if (loop.size() < 3) continue;
    if (!triangulate_loop(points, loop, undirected, nullptr, best, split, options, patch)) {
      continue;
    }
    // Most minimum-area patches miss the mesh and the earlier patches; where one does not, the
    // dynamic programme runs again without the triangles that cross them.
    const bool crosses_mesh = std::any_of(patch.begin(), patch.end(),
                                          [&](const auto& t) { return crossing.crosses(t); });
    if (crosses_mesh &&
        !triangulate_loop(points, loop, undirected, &crossing, best, split, options, patch)) {
      continue;
    }
    // Each triangle misses the mesh and the earlier patches; the patch must also miss itself (a
    // twisted loop can make its triangles cross).
    bool clean = true;
    for (std::size_t a = 0; a < patch.size() && clean; ++a) {
      for (std::size_t b = a + 1; b < patch.size() && clean; ++b) {
        clean = !faces_cross(points, patch[a], patch[b]);
      }
    }
    if (!clean) continue;
    ++out.n_filled;
    for (const auto& t : patch) {
      crossing.accept(t);
      out.faces.insert(out.faces.end(), t.begin(), t.end());
    }
  }
  return out;
}

}  // namespace filtering
}  // namespace crustmesh
