// Crease-recovering edge flips (see crease_flips.hpp). The crust's triangles at a sharp crease
// can be chords, edges joining samples on the two sides of the crease, so that the surface cuts
// the corner; flipping such an edge towards one that runs along the crease removes the bends the
// chord put on the faces around it, and the criterion of Dyn, Hormann, Kim & Levin ("Optimizing
// 3D triangulations using discrete curvature analysis", 2001) sees exactly that: the flip lowers
// the sum over edges of length x |dihedral angle|. Only the edge and the four sides of its quad
// change their dihedral angles, so each gain is evaluated locally; the flips are taken best
// first (a lazy priority queue, re-evaluated when popped), and every taken flip lowers the sum by
// more than min_turn_rad x |ab|, so the process ends.
//
// The faces are kept in a uniform grid of cells (one mean edge length wide, built only when some
// edge passes the gain test), so that the crossing test of the two new faces looks at the faces
// near them only, whatever the mesh's size.
#include "crease_flips.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "filtering.hpp"
#include "interrupt.hpp"

namespace crustmesh {
namespace {

using Index = std::int64_t;
using Face = std::array<Index, 3>;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Vec {
  double x, y, z;
};
inline Vec sub(const double* p, Index a, Index b) {
  return {p[3 * a] - p[3 * b], p[3 * a + 1] - p[3 * b + 1], p[3 * a + 2] - p[3 * b + 2]};
}
inline Vec cross(const Vec& u, const Vec& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
inline double dot(const Vec& u, const Vec& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
inline double norm(const Vec& u) { return std::sqrt(dot(u, u)); }

inline std::uint64_t half_edge(Index u, Index v) {
  return (static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint64_t>(v);
}

// Unit normal of f (zero when it has no area).
Vec unit_normal(const double* p, const Face& f) {
  Vec n = cross(sub(p, f[1], f[0]), sub(p, f[2], f[0]));
  const double l = norm(n);
  return l > 0 ? Vec{n.x / l, n.y / l, n.z / l} : Vec{0, 0, 0};
}

// Angle between two unit normals, in [0, pi].
inline double turn(const Vec& m, const Vec& n) { return std::atan2(norm(cross(m, n)), dot(m, n)); }

// Smallest interior angle of f, radians (0 when degenerate).
double min_angle(const double* p, const Face& f) {
  double best = filtering::kPi;
  for (int k = 0; k < 3; ++k) {
    const Vec u = sub(p, f[(k + 1) % 3], f[k]), v = sub(p, f[(k + 2) % 3], f[k]);
    best = std::min(best, std::atan2(norm(cross(u, v)), dot(u, v)));
  }
  return std::isfinite(best) ? best : 0.0;
}

class Flipper {
 public:
  Flipper(const double* points, std::vector<Face>& faces, const CreaseFlipOptions& options)
      : p_(points), faces_(faces), options_(options), normals_(faces.size()),
        changed_(faces.size(), 0), stamp_(faces.size(), 0) {
    half_edges_.reserve(3 * faces.size());
    for (std::size_t f = 0; f < faces.size(); ++f) {
      normals_[f] = unit_normal(p_, faces[f]);
      for (int k = 0; k < 3; ++k) half_edges_[half_edge(faces[f][k], faces[f][(k + 1) % 3])] = f;
    }
  }

  void run(CreaseFlipResult& out) {
    using Entry = std::pair<double, std::uint64_t>;  // (gain, half-edge a -> b with a < b)
    std::priority_queue<Entry> queue;
    for (const auto& [key, f] : half_edges_) {
      const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
      if (a > b) continue;
      const Candidate c = evaluate(a, b);
      if (c.ok) queue.emplace(c.gain, key);
    }
    if (!queue.empty()) build_grid();
    InterruptPoller poller(1u << 12);
    while (!queue.empty()) {
      poller.tick();
      const auto [gain, key] = queue.top();
      queue.pop();
      const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
      const Candidate c = evaluate(a, b);
      if (!c.ok) continue;
      if (c.gain < gain * (1 - 1e-12) - 1e-300) {  // stale: its neighbourhood changed
        queue.emplace(c.gain, key);
        continue;
      }
      if (crosses(c)) {
        ++out.n_crossing;
        continue;
      }
      apply(c);
      ++out.n_flips;
      for (const auto& [u, v] : {std::pair{b, c.c}, {c.c, a}, {a, c.d}, {c.d, b}}) {
        const Candidate next = evaluate(std::min(u, v), std::max(u, v));
        if (next.ok) queue.emplace(next.gain, half_edge(std::min(u, v), std::max(u, v)));
      }
    }
    out.changed = std::move(changed_);
  }

 private:
  struct Candidate {
    bool ok = false;
    double gain = 0;
    Index a = -1, b = -1, c = -1, d = -1, f1 = -1, f2 = -1;
    Face t0{}, t1{};
    Vec n0{}, n1{};
  };

  static constexpr Index kNone = -1;

  Index face_of(Index u, Index v) const {
    const auto it = half_edges_.find(half_edge(u, v));
    return it == half_edges_.end() ? kNone : static_cast<Index>(it->second);
  }

  static Index third(const Face& f, Index u, Index v) {
    for (Index x : f) {
      if (x != u && x != v) return x;
    }
    return kNone;
  }

  double length(Index u, Index v) const { return norm(sub(p_, u, v)); }

  // The flip of edge {a, b} and its gain, ok when it passes the gain and angle tests.
  Candidate evaluate(Index a, Index b) const {
    Candidate c;
    Index f1 = face_of(a, b), f2 = face_of(b, a);
    if (f1 == kNone || f2 == kNone) return c;  // a boundary edge
    const Index v1 = third(faces_[f1], a, b), v2 = third(faces_[f2], a, b);
    if (v1 == v2 || face_of(v1, v2) != kNone || face_of(v2, v1) != kNone) return c;
    c.a = a, c.b = b, c.c = v1, c.d = v2, c.f1 = f1, c.f2 = f2;
    c.t0 = {a, v2, v1};
    c.t1 = {v2, b, v1};
    c.n0 = unit_normal(p_, c.t0);
    c.n1 = unit_normal(p_, c.t1);
    if (dot(c.n0, c.n0) == 0 || dot(c.n1, c.n1) == 0) return c;
    const double lab = length(a, b);
    double before = lab * turn(normals_[f1], normals_[f2]);
    double after = length(v1, v2) * turn(c.n0, c.n1);
    // The quad's sides: (b, c) and (c, a) of f1, (a, d) and (d, b) of f2, and the new face each
    // side belongs to.
    const std::array<std::pair<Index, Index>, 4> sides{{{b, v1}, {v1, a}, {a, v2}, {v2, b}}};
    const std::array<const Vec*, 4> fresh{&c.n1, &c.n0, &c.n0, &c.n1};
    const std::array<Index, 4> old{f1, f1, f2, f2};
    for (int k = 0; k < 4; ++k) {
      const auto [u, v] = sides[k];
      const Index other = face_of(v, u);
      if (other == kNone) continue;
      const double l = length(u, v);
      before += l * turn(normals_[old[k]], normals_[other]);
      after += l * turn(*fresh[k], normals_[other]);
    }
    c.gain = before - after;
    if (!(c.gain > options_.min_turn_rad * lab)) return c;
    const double floor = std::min({options_.min_angle_rad, min_angle(p_, faces_[f1]),
                                   min_angle(p_, faces_[f2])});
    if (!(std::min(min_angle(p_, c.t0), min_angle(p_, c.t1)) >= floor) ||
        std::min(min_angle(p_, c.t0), min_angle(p_, c.t1)) <= 0) {
      return c;
    }
    c.ok = true;
    return c;
  }

  // ---- the grid of faces -------------------------------------------------------------------

  struct Box {
    std::array<std::int64_t, 3> lo, hi;
  };

  Box cells_of(const Face& f) const {
    Box box;
    for (int k = 0; k < 3; ++k) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (Index v : f) {
        lo = std::min(lo, p_[3 * v + k]);
        hi = std::max(hi, p_[3 * v + k]);
      }
      box.lo[k] = static_cast<std::int64_t>(std::floor((lo - origin_[k]) / cell_));
      box.hi[k] = static_cast<std::int64_t>(std::floor((hi - origin_[k]) / cell_));
    }
    return box;
  }

  static std::uint64_t cell_key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return (static_cast<std::uint64_t>(i) << 42) ^ (static_cast<std::uint64_t>(j) << 21) ^
           static_cast<std::uint64_t>(k);
  }

  template <class Visit>
  void for_cells(const Box& box, Visit visit) const {
    for (std::int64_t i = box.lo[0]; i <= box.hi[0]; ++i) {
      for (std::int64_t j = box.lo[1]; j <= box.hi[1]; ++j) {
        for (std::int64_t k = box.lo[2]; k <= box.hi[2]; ++k) visit(cell_key(i, j, k));
      }
    }
  }

  bool collinear(const Face& f) const {
    const auto q = [&](Index v) { return Kernel::Point_3(p_[3 * v], p_[3 * v + 1], p_[3 * v + 2]); };
    return CGAL::collinear(q(f[0]), q(f[1]), q(f[2]));
  }

  void insert(Index f) {
    if (collinear(faces_[f])) return;  // no interior to cross; CGAL's tests need none
    for_cells(cells_of(faces_[f]), [&](std::uint64_t key) { grid_[key].push_back(f); });
  }

  void erase(Index f) {
    for_cells(cells_of(faces_[f]), [&](std::uint64_t key) {
      const auto it = grid_.find(key);
      if (it == grid_.end()) return;
      auto& list = it->second;
      list.erase(std::remove(list.begin(), list.end(), f), list.end());
    });
  }

  void build_grid() {
    double total = 0;
    std::size_t count = 0;
    origin_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity()};
    for (const Face& f : faces_) {
      for (int k = 0; k < 3; ++k) {
        total += length(f[k], f[(k + 1) % 3]);
        ++count;
        for (int j = 0; j < 3; ++j) origin_[j] = std::min(origin_[j], p_[3 * f[k] + j]);
      }
    }
    cell_ = count && total > 0 ? total / count : 1.0;
    grid_.reserve(faces_.size());
    for (std::size_t f = 0; f < faces_.size(); ++f) insert(static_cast<Index>(f));
  }

  // Whether a new face of c crosses the other or a face of the mesh other than c's two.
  bool crosses(const Candidate& c) {
    if (filtering::faces_cross(p_, c.t0, c.t1)) return true;
    for (const Face* t : {&c.t0, &c.t1}) {
      ++round_;
      bool hit = false;
      for_cells(cells_of(*t), [&](std::uint64_t key) {
        if (hit) return;
        const auto it = grid_.find(key);
        if (it == grid_.end()) return;
        for (Index g : it->second) {
          if (g == c.f1 || g == c.f2 || stamp_[g] == round_) continue;
          stamp_[g] = round_;
          if (filtering::faces_cross(p_, *t, faces_[g])) {
            hit = true;
            return;
          }
        }
      });
      if (hit) return true;
    }
    return false;
  }

  void apply(const Candidate& c) {
    erase(c.f1);
    erase(c.f2);
    for (Index f : {c.f1, c.f2}) {
      const Face& old = faces_[f];
      for (int k = 0; k < 3; ++k) half_edges_.erase(half_edge(old[k], old[(k + 1) % 3]));
    }
    faces_[c.f1] = c.t0;
    faces_[c.f2] = c.t1;
    normals_[c.f1] = c.n0;
    normals_[c.f2] = c.n1;
    for (Index f : {c.f1, c.f2}) {
      const Face& now = faces_[f];
      for (int k = 0; k < 3; ++k) half_edges_[half_edge(now[k], now[(k + 1) % 3])] = f;
      changed_[f] = 1;
      insert(f);
    }
  }

  const double* p_;
  std::vector<Face>& faces_;
  const CreaseFlipOptions& options_;
  std::vector<Vec> normals_;
  std::vector<std::uint8_t> changed_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t round_ = 0;
  std::unordered_map<std::uint64_t, std::size_t> half_edges_;
  std::unordered_map<std::uint64_t, std::vector<Index>> grid_;
  std::array<double, 3> origin_{};
  double cell_ = 1.0;
};

}  // namespace

CreaseFlipResult recover_creases(const double* points, std::size_t n_vertices,
                                 const std::int64_t* faces, std::size_t n_faces,
                                 const CreaseFlipOptions& options) {
  if (!(options.min_turn_rad > 0) || !std::isfinite(options.min_turn_rad) ||
      !(options.min_angle_rad >= 0) || !(options.min_angle_rad < filtering::kPi / 3)) {
    throw std::invalid_argument("min_turn_rad must be finite and > 0, min_angle_rad in [0, pi/3)");
  }
  if (n_vertices >= (std::size_t{1} << 32)) {
    throw std::invalid_argument("recover_creases supports fewer than 2**32 vertices");
  }
  filtering::check_faces(faces, n_faces, n_vertices);
  std::vector<Face> rows(n_faces);
  for (std::size_t f = 0; f < n_faces; ++f) rows[f] = {faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]};
  CreaseFlipResult out;
  Flipper flipper(points, rows, options);
  flipper.run(out);
  out.faces.reserve(3 * n_faces);
  for (const Face& f : rows) out.faces.insert(out.faces.end(), f.begin(), f.end());
  return out;
}

}  // namespace crustmesh
