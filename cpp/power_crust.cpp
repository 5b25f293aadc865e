// The Power Crust (Amenta, Choi, Kolluri 2001) on CGAL: Delaunay poles of the samples bounded by
// eight box corners, the regular triangulation of the poles weighted by their squared polar
// radii, the greedy inside/outside labelling of the poles, then the power crust (power-diagram
// faces between inner and outer poles) and the power shape (simplices joining inner poles).
#include "power_crust.hpp"

#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>
#include <stdexcept>

#include "pole_merge.hpp"
#include "triangulation.hpp"

namespace crustmesh {
namespace {

using WeightedPoint = Kernel::Weighted_point_3;
using RegularVb = CGAL::Triangulation_vertex_base_with_info_3<
    std::int64_t, Kernel, CGAL::Regular_triangulation_vertex_base_3<Kernel>>;
using RegularCb = CGAL::Triangulation_cell_base_with_info_3<
    std::int64_t, Kernel,
    CGAL::Regular_triangulation_cell_base_3<Kernel, CGAL::Triangulation_cell_base_3<Kernel>,
                                            CGAL::Discard_hidden_points>>;
using RegularTds = CGAL::Triangulation_data_structure_3<RegularVb, RegularCb, Concurrency>;
using Regular = CGAL::Regular_triangulation_3<Kernel, RegularTds>;

using Vec3 = std::array<double, 3>;
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;

// Cell info values of the Delaunay triangulation before poles get their ids.
constexpr std::int64_t kNotPole = -1;
constexpr std::int64_t kNoCentre = -2;

class Stopwatch {
 public:
  explicit Stopwatch(std::vector<std::pair<std::string, double>>& out) : out_(out) {}
  void lap(const char* name) {
    const auto now = std::chrono::steady_clock::now();
    out_.emplace_back(name, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }

 private:
  std::vector<std::pair<std::string, double>>& out_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 xyz_of(const Point& p) { return {p.x(), p.y(), p.z()}; }

// Circumcentre of the tetrahedron (a, b, c, d), computed relative to a so that the cancellation
// error of a sliver stays proportional to its size. False for a tetrahedron whose floating-point
// determinant is zero (no Voronoi vertex) or whose centre is not finite.
bool circumcentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Vec3& out) {
  const Vec3 u = sub(b, a), v = sub(c, a), w = sub(d, a);
  const Vec3 vw = cross(v, w), wu = cross(w, u), uv = cross(u, v);
  const double det = dot(u, vw);
  if (det == 0.0) return false;
  const double uu = dot(u, u), vv = dot(v, v), ww = dot(w, w);
  const double scale = 0.5 / det;
  for (int k = 0; k < 3; ++k) {
    out[k] = a[k] + (uu * vw[k] + vv * wu[k] + ww * uv[k]) * scale;
  }
  return std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
}

// Throws std::domain_error unless the points span 3D (exact predicates).
void require_three_dimensions(const IndexedPoints& pts) {
  const std::size_t n = pts.size();
  std::size_t i1 = 1;
  while (i1 < n && pts[i1].first == pts[0].first) ++i1;
  if (i1 == n) throw std::domain_error("the points span 0 dimensions: all points coincide");
  std::size_t i2 = i1 + 1;
  while (i2 < n && CGAL::collinear(pts[0].first, pts[i1].first, pts[i2].first)) ++i2;
  if (i2 == n) {
    throw std::domain_error("the points span only 1 dimension: all points are collinear");
  }
  std::size_t i3 = i2 + 1;
  while (i3 < n &&
         CGAL::orientation(pts[0].first, pts[i1].first, pts[i2].first, pts[i3].first) ==
             CGAL::COPLANAR) {
    ++i3;
  }
  if (i3 == n) {
    throw std::domain_error("the points span only 2 dimensions: all points are coplanar");
  }
}

inline Vec3 pole_at(const std::vector<double>& points, std::int64_t i) {
  return {points[3 * i], points[3 * i + 1], points[3 * i + 2]};
}

// The power-diagram vertex dual to a regular-triangulation cell: the point of equal power with
// respect to its four weighted points. Computed in floating point; when the four powers disagree
// by more than a rounding-level tolerance, recomputed exactly and rounded. False for a cell so
// flat (|det[p1-p0, p2-p0, p3-p0]| below kFlatCell times the product of the edge lengths) that
// its vertex is hypersensitive to the last bits of the input and can land anywhere on a line
// through the cell; the caller places such vertices itself.
constexpr double kFlatCell = 1e-10;

template <class Construct>
bool power_vertex(const Regular::Cell_handle& cell, const Construct& construct, Point& out,
                  std::size_t& n_exact) {
  // In the order of the pole ids, so that rounding does not depend on CGAL's vertex order.
  int order[4] = {0, 1, 2, 3};
  std::sort(order, order + 4,
            [&](int a, int b) { return cell->vertex(a)->info() < cell->vertex(b)->info(); });
  const WeightedPoint* w[4];
  for (int k = 0; k < 4; ++k) w[k] = &cell->vertex(order[k])->point();
  const Vec3 p0 = xyz_of(w[0]->point());
  Vec3 q[3];
  for (int k = 0; k < 3; ++k) q[k] = sub(xyz_of(w[k + 1]->point()), p0);
  const double det = dot(q[0], cross(q[1], q[2]));
  const double lengths = std::sqrt(dot(q[0], q[0]) * dot(q[1], q[1]) * dot(q[2], q[2]));
  if (!(std::abs(det) > kFlatCell * lengths)) return false;
  out = construct(*w[0], *w[1], *w[2], *w[3]);
  double power[4], scale = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double d2 = CGAL::squared_distance(out, w[k]->point());
    power[k] = d2 - w[k]->weight();
    scale = std::max(scale, d2 + std::abs(w[k]->weight()));
  }
  double spread = 0.0;
  for (int k = 1; k < 4; ++k) spread = std::max(spread, std::abs(power[k] - power[0]));
  if (std::isfinite(spread) && spread <= 1e-9 * scale) return true;
  ++n_exact;
  const CGAL::Cartesian_converter<Kernel, ExactKernel> to_exact;
  const ExactKernel::Point_3 e = ExactKernel().construct_weighted_circumcenter_3_object()(
      to_exact(*w[0]), to_exact(*w[1]), to_exact(*w[2]), to_exact(*w[3]));
  out = Point(CGAL::to_double(e.x()), CGAL::to_double(e.y()), CGAL::to_double(e.z()));
  return std::isfinite(out.x()) && std::isfinite(out.y()) && std::isfinite(out.z());
}

// The pole ids of a regular-triangulation cell, sorted: a name for the cell that does not depend
// on memory addresses.
inline std::array<std::int64_t, 4> cell_key(const Regular::Cell_handle& c) {
  std::array<std::int64_t, 4> key{c->vertex(0)->info(), c->vertex(1)->info(),
                                  c->vertex(2)->info(), c->vertex(3)->info()};
  std::sort(key.begin(), key.end());
  return key;
}

// Sorts a row-major (m, Cols) array's rows lexicographically.
template <std::size_t Cols>
void sort_rows(std::vector<std::int64_t>& rows) {
  std::vector<std::array<std::int64_t, Cols>> tmp(rows.size() / Cols);
  for (std::size_t i = 0; i < tmp.size(); ++i) {
    std::copy(rows.begin() + Cols * i, rows.begin() + Cols * (i + 1), tmp[i].begin());
  }
  std::sort(tmp.begin(), tmp.end());
  for (std::size_t i = 0; i < tmp.size(); ++i) {
    std::copy(tmp[i].begin(), tmp[i].end(), rows.begin() + Cols * i);
  }
}

// Places each flagged vertex at the mean of its unflagged neighbours in the mesh, repeating so
// that clusters fill in from their rims. Vertices with no placed neighbour at all keep their
// position. Returns the number placed.
std::size_t place_flagged(std::vector<double>& xyz, const std::vector<std::int64_t>& faces,
                          std::vector<std::uint8_t>& flagged) {
  const std::size_t nv = flagged.size();
  std::size_t placed = 0;
  std::vector<double> sum(3 * nv);
  std::vector<std::uint32_t> count(nv);
  for (int round = 0; round < 64; ++round) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(count.begin(), count.end(), 0u);
    for (std::size_t f = 0; f < faces.size(); f += 3) {
      for (int a = 0; a < 3; ++a) {
        const std::int64_t u = faces[f + a];
        if (!flagged[u]) continue;
        for (int b = 0; b < 3; ++b) {
          const std::int64_t v = faces[f + b];
          if (flagged[v]) continue;
          for (int k = 0; k < 3; ++k) sum[3 * u + k] += xyz[3 * v + k];
          ++count[u];
        }
      }
    }
    std::size_t now = 0;
    for (std::size_t u = 0; u < nv; ++u) {
      if (!flagged[u] || count[u] == 0) continue;
      for (int k = 0; k < 3; ++k) xyz[3 * u + k] = sum[3 * u + k] / count[u];
      flagged[u] = 0;
      ++now;
    }
    placed += now;
    if (now == 0) break;
  }
  return placed;
}

// The vertex rows of a Delaunay cell, sorted: breaks ties between equally far Voronoi vertices
// independently of memory addresses.
inline std::array<std::int64_t, 4> dt_key(const Delaunay::Cell_handle& c) {
  std::array<std::int64_t, 4> key{c->vertex(0)->info(), c->vertex(1)->info(),
                                  c->vertex(2)->info(), c->vertex(3)->info()};
  std::sort(key.begin(), key.end());
  return key;
}

// The vertices of a Delaunay cell (coordinates and rows) in decreasing row order, so that the
// computed circumcentre does not depend on which vertex CGAL stores first (rounding would).
// Decreasing, not increasing: measured, centres computed from the lowest-ranked vertex made the
// regular triangulation of the poles 1.3 to 8 times slower (far more exact-arithmetic fallbacks
// in its power tests) on the torus, knot, sphere and armadillo; from the highest it is as fast
// as CGAL's own vertex order.
inline void canonical_vertices(const Delaunay::Cell_handle& c, Vec3 (&v)[4],
                               std::int64_t (&id)[4]) {
  int order[4] = {0, 1, 2, 3};
  for (int k = 0; k < 4; ++k) id[k] = c->vertex(k)->info();
  std::sort(order, order + 4, [&](int a, int b) { return id[a] > id[b]; });
  std::int64_t sorted[4];
  for (int k = 0; k < 4; ++k) {
    v[k] = xyz_of(c->vertex(order[k])->point());
    sorted[k] = id[order[k]];
  }
  std::copy(sorted, sorted + 4, id);
}

struct Candidate {
  double d2 = -1.0;  // squared distance from the sample
  Delaunay::Cell_handle cell;
  Vec3 centre{};
};

// Compressed adjacency lists (neighbour ids and a weight per entry).
struct Adjacency {
  std::vector<std::int64_t> offset;
  std::vector<std::int32_t> target;
  std::vector<float> weight;

  Adjacency(std::size_t n_nodes, const std::vector<std::int32_t>& a,
            const std::vector<std::int32_t>& b, const std::vector<float>& w)
      : offset(n_nodes + 1, 0), target(2 * a.size()), weight(2 * a.size()) {
    for (std::size_t e = 0; e < a.size(); ++e) {
      ++offset[a[e] + 1];
      ++offset[b[e] + 1];
    }
    for (std::size_t i = 0; i < n_nodes; ++i) offset[i + 1] += offset[i];
    std::vector<std::int64_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t e = 0; e < a.size(); ++e) {
      target[fill[a[e]]] = b[e];
      weight[fill[a[e]]++] = w[e];
      target[fill[b[e]]] = a[e];
      weight[fill[b[e]]++] = w[e];
    }
    // Rows sorted by neighbour id, so that the labelling does not depend on CGAL's order.
    std::vector<std::pair<std::int32_t, float>> row;
    for (std::size_t i = 0; i < n_nodes; ++i) {
      row.clear();
      for (std::int64_t k = offset[i]; k < offset[i + 1]; ++k) {
        row.emplace_back(target[k], weight[k]);
      }
      std::sort(row.begin(), row.end());
      for (std::size_t k = 0; k < row.size(); ++k) {
        target[offset[i] + k] = row[k].first;
        weight[offset[i] + k] = row[k].second;
      }
    }
  }
};

// Cosine of the angle at which two spheres meet, (r1^2 + r2^2 - d^2) / (2 r1 r2): 1 for
// coincident balls, -1 for balls touching from outside, below -1 for disjoint ones.
inline float intersection_cos(double w1, double w2, double d2) {
  const double value = (w1 + w2 - d2) / (2.0 * std::sqrt(w1) * std::sqrt(w2));
  if (!(value == value)) return -2.0f;  // NaN (a zero-radius ball): no intersection
  return static_cast<float>(std::max(-2.0, std::min(1.0, value)));
}

}  // namespace

PowerCrustResult power_crust(const double* xyz, std::size_t n, const std::uint8_t* exclude,
                             const double* min_radius, const PowerCrustOptions& options) {
  if (!(options.deep_cos >= 0.0 && options.deep_cos <= 1.0)) {
    throw std::invalid_argument("deep_cos must lie in [0, 1]; got " +
                                std::to_string(options.deep_cos));
  }
  if (!(options.second_pass_deep_cos >= -1.0 && options.second_pass_deep_cos <= 1.0)) {
    throw std::invalid_argument("second_pass_deep_cos must lie in [-1, 1]; got " +
                                std::to_string(options.second_pass_deep_cos));
  }
  if (!(options.bad_pole_threshold > 0.0) || !std::isfinite(options.bad_pole_threshold)) {
    throw std::invalid_argument("bad_pole_threshold must be a finite number > 0; got " +
                                std::to_string(options.bad_pole_threshold));
  }
  if (n < 4) {
    throw std::invalid_argument("points must have at least 4 rows; got " + std::to_string(n));
  }
  PowerCrustResult out;
  Stopwatch watch(out.timings);

  // --- Delaunay triangulation of the samples and eight far box corners -------------------------
  IndexedPoints pts = indexed_points(xyz, n);
  require_three_dimensions(pts);
  // Samples are numbered along a space-filling curve (rank), so that the per-sample arrays are
  // read in roughly the order the cells are visited: the pole passes are memory-bound.
  std::vector<std::int64_t> rank(n);
  {
    std::vector<Point> bare(n);
    for (std::size_t i = 0; i < n; ++i) bare[i] = pts[i].first;
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    using Map = CGAL::Pointer_property_map<Point>::type;
    const CGAL::Spatial_sort_traits_adapter_3<Kernel, Map> traits(CGAL::make_property_map(bare));
    CGAL::spatial_sort(order.begin(), order.end(), traits);
    for (std::size_t r = 0; r < n; ++r) rank[order[r]] = static_cast<std::int64_t>(r);
    for (std::size_t i = 0; i < n; ++i) pts[i].second = rank[i];
  }
  Vec3 lo = xyz_of(pts[0].first), hi = lo;
  for (const auto& p : pts) {
    const Vec3 q = xyz_of(p.first);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], q[k]);
      hi[k] = std::max(hi[k], q[k]);
    }
  }
  Vec3 middle{};
  double extent = 0.0;
  for (int k = 0; k < 3; ++k) {
    middle[k] = 0.5 * (lo[k] + hi[k]);
    extent = std::max(extent, hi[k] - lo[k]);
  }
  const double half_width = 4.0 * extent;
  for (int corner = 0; corner < 8; ++corner) {
    pts.emplace_back(Point(middle[0] + ((corner & 1) ? half_width : -half_width),
                           middle[1] + ((corner & 2) ? half_width : -half_width),
                           middle[2] + ((corner & 4) ? half_width : -half_width)),
                     static_cast<std::int64_t>(n + corner));
  }
  std::unique_ptr<Delaunay> dt;
  if (kParallel && options.parallel) {
    dt = build_delaunay(pts);
  } else {
    dt = std::make_unique<Delaunay>();
    dt->insert(pts.begin(), pts.end());
  }
  IndexedPoints().swap(pts);
  watch.lap("delaunay");

  // --- Poles: farthest Voronoi vertex of each (bounded) cell, then the farthest on the other side
  // A true Voronoi vertex of a sample's cell is the centre of a ball through the sample that holds
  // no corner, so it lies within a few box widths; a centre much farther off comes from a sliver
  // whose floating-point circumcentre cannot be trusted.
  const double far2 = std::pow(16.0 * half_width, 2);
  std::vector<Candidate> first(n), second(n);
  for (auto c = dt->finite_cells_begin(); c != dt->finite_cells_end(); ++c) {
    ++out.n_delaunay_cells;
    Vec3 v[4];
    std::int64_t id[4];
    canonical_vertices(c, v, id);
    Vec3 centre;
    if (!circumcentre(v[0], v[1], v[2], v[3], centre)) {
      c->info() = kNoCentre;
      ++out.n_unreliable_centres;
      continue;
    }
    const Vec3 off = sub(centre, middle);
    if (dot(off, off) > far2) {
      c->info() = kNoCentre;
      ++out.n_unreliable_centres;
      continue;
    }
    c->info() = kNotPole;
    for (int k = 0; k < 4; ++k) {
      const std::int64_t s = id[k];
      if (s >= static_cast<std::int64_t>(n)) continue;
      const Vec3 d = sub(centre, v[k]);
      const double d2 = dot(d, d);
      if (d2 > first[s].d2 || (d2 == first[s].d2 && dt_key(c) < dt_key(first[s].cell))) {
        first[s] = Candidate{d2, c, centre};
      }
    }
  }
  // The second pass also takes the bad-pole test's lfs lower bound over the near-tangent
  // Voronoi vertices (angle phi to the first pole vector with |cos phi| < cos 2r, strictly).
  const double threshold = options.bad_pole_threshold;
  const bool test_bad = threshold < 1.0;
  const double band = std::cos(2.0 * threshold);
  std::vector<double> lfs_bound(test_bad ? n : 0, 0.0);
  for (auto c = dt->finite_cells_begin(); c != dt->finite_cells_end(); ++c) {
    if (c->info() == kNoCentre) continue;
    Vec3 v[4];
    std::int64_t id[4];
    canonical_vertices(c, v, id);
    Vec3 centre;
    circumcentre(v[0], v[1], v[2], v[3], centre);
    for (int k = 0; k < 4; ++k) {
      const std::int64_t s = id[k];
      if (s >= static_cast<std::int64_t>(n)) continue;
      const Vec3 d = sub(centre, v[k]);
      const double d2 = dot(d, d);
      const Vec3 axis = sub(first[s].centre, v[k]);
      const double along = dot(d, axis);
      if (test_bad && d2 > 0.0) {
        const double cos_phi = along / std::sqrt(d2 * dot(axis, axis));
        if (std::abs(cos_phi) < band) {
          const double bound =
              std::sqrt(d2) / threshold *
              (std::sqrt(std::max(0.0, 1.0 - cos_phi * cos_phi)) - threshold);
          lfs_bound[s] = std::max(lfs_bound[s], bound);
        }
      }
      if (along > 0.0) continue;
      if (d2 > second[s].d2 || (d2 == second[s].d2 && dt_key(c) < dt_key(second[s].cell))) {
        second[s] = Candidate{d2, c, centre};
      }
    }
  }

  // Number the kept poles in sample order; a pole shared by several samples is kept once.
  std::vector<double> raw_d2, raw_delta;
  std::vector<Vec3> raw_centre;
  std::vector<std::int64_t> raw_of(2 * n, -1);
  out.bad_samples.assign(n, 0);
  for (std::size_t s = 0; s < n; ++s) {
    const std::int64_t r = rank[s];
    const bool bad = test_bad && second[r].cell != Delaunay::Cell_handle() &&
                     second[r].d2 < lfs_bound[r] * lfs_bound[r];
    out.bad_samples[s] = bad ? 1 : 0;
    for (int k = 0; k < 2; ++k) {
      Candidate& cand = k == 0 ? first[r] : second[r];
      if (cand.cell == Delaunay::Cell_handle()) continue;
      if (exclude[2 * s + k]) {
        ++out.n_excluded;
        continue;
      }
      if (bad && (k == 1 || options.drop_both_bad_poles)) {
        ++out.n_bad_poles;
        continue;
      }
      if (min_radius != nullptr && cand.d2 < min_radius[s] * min_radius[s]) {
        ++out.n_small_poles;
        continue;
      }
      std::int64_t id = cand.cell->info();
      if (id < 0) {
        id = static_cast<std::int64_t>(raw_d2.size());
        cand.cell->info() = id;
        raw_d2.push_back(cand.d2);
        raw_centre.push_back(cand.centre);
        // Merge radius: merge_tolerance times the smaller polar radius of the claiming sample,
        // an estimate of its local feature size.
        const double other = (k == 0 ? second[r] : first[r]).d2;
        const double lfs2 = other > 0.0 ? std::min(cand.d2, other) : cand.d2;
        raw_delta.push_back(options.merge_tolerance * std::sqrt(lfs2));
      }
      raw_of[2 * s + k] = id;
    }
  }
  dt.reset();
  std::vector<Candidate>().swap(first);
  std::vector<Candidate>().swap(second);
  out.n_raw_poles = raw_d2.size();

  // Merge nearly coincident balls (see PowerCrustOptions::merge_tolerance), then number the
  // surviving poles in the same order.
  const std::vector<std::int64_t> keeper = merge_poles(raw_centre, raw_d2, raw_delta);
  std::vector<double>().swap(raw_delta);
  std::vector<std::int64_t> final_id(raw_d2.size(), -1);
  std::vector<double> weight;  // squared polar radius per pole
  for (std::size_t i = 0; i < raw_d2.size(); ++i) {
    if (keeper[i] != static_cast<std::int64_t>(i)) continue;
    final_id[i] = static_cast<std::int64_t>(weight.size());
    weight.push_back(raw_d2[i]);
    out.pole_points.insert(out.pole_points.end(), raw_centre[i].begin(), raw_centre[i].end());
  }
  const std::size_t n_poles = weight.size();
  if (n_poles > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) - 8) {
    throw std::invalid_argument("too many poles for the labelling graph: " +
                                std::to_string(n_poles));
  }
  std::vector<Vec3>().swap(raw_centre);
  std::vector<double>().swap(raw_d2);
  out.pole_radii.resize(n_poles);
  for (std::size_t i = 0; i < n_poles; ++i) out.pole_radii[i] = std::sqrt(weight[i]);

  // Each sample's two poles should get opposite labels, the more surely the more opposite the
  // pole vectors are: weight -cos of the angle between s->p1 and s->p2.
  out.sample_poles.assign(2 * n, -1);
  std::vector<std::int32_t> opp_a, opp_b;
  std::vector<float> opp_w;
  for (std::size_t s = 0; s < n; ++s) {
    for (int k = 0; k < 2; ++k) {
      const std::int64_t raw = raw_of[2 * s + k];
      if (raw >= 0) out.sample_poles[2 * s + k] = final_id[keeper[raw]];
    }
    const std::int64_t p1 = out.sample_poles[2 * s], p2 = out.sample_poles[2 * s + 1];
    if (p1 < 0 || p2 < 0 || p1 == p2) continue;
    const Vec3 sample{xyz[3 * s], xyz[3 * s + 1], xyz[3 * s + 2]};
    const Vec3 a = sub(pole_at(out.pole_points, p1), sample);
    const Vec3 b = sub(pole_at(out.pole_points, p2), sample);
    const double denominator = std::sqrt(dot(a, a) * dot(b, b));
    opp_a.push_back(static_cast<std::int32_t>(p1));
    opp_b.push_back(static_cast<std::int32_t>(p2));
    opp_w.push_back(denominator > 0 ? static_cast<float>(-dot(a, b) / denominator) : 0.0f);
  }
  std::vector<std::int64_t>().swap(raw_of);
  watch.lap("poles");

  // --- Regular triangulation of the weighted poles ----------------------------------------------
  // Eight zero-weight sites outside every polar ball and around all poles make every pole's power
  // cell bounded; they count as outer and take no part in the labelling.
  double reach = extent;
  for (std::size_t i = 0; i < n_poles; ++i) {
    const Vec3 p{out.pole_points[3 * i], out.pole_points[3 * i + 1], out.pole_points[3 * i + 2]};
    const Vec3 off = sub(p, middle);
    reach = std::max(reach, std::sqrt(dot(off, off)) + out.pole_radii[i]);
  }
  std::vector<std::pair<WeightedPoint, std::int64_t>> wpts;
  wpts.reserve(n_poles + 8);
  for (std::size_t i = 0; i < n_poles; ++i) {
    wpts.emplace_back(WeightedPoint(Point(out.pole_points[3 * i], out.pole_points[3 * i + 1],
                                          out.pole_points[3 * i + 2]),
                                    weight[i]),
                      static_cast<std::int64_t>(i));
  }
  for (int corner = 0; corner < 8; ++corner) {
    const double h = 2.0 * reach;
    wpts.emplace_back(WeightedPoint(Point(middle[0] + ((corner & 1) ? h : -h),
                                          middle[1] + ((corner & 2) ? h : -h),
                                          middle[2] + ((corner & 4) ? h : -h)),
                                    0.0),
                      static_cast<std::int64_t>(n_poles + corner));
  }
  Regular rt;
#ifdef CRUSTMESH_WITH_TBB
  if (options.parallel) {
    CGAL::Bbox_3 box;
    for (const auto& p : wpts) box += p.first.point().bbox();
    Regular::Lock_data_structure lock(box, 50);
    rt.set_lock_data_structure(&lock);
    rt.insert(wpts.begin(), wpts.end());
    rt.set_lock_data_structure(nullptr);
  } else {
    rt.insert(wpts.begin(), wpts.end());
  }
#else
  rt.insert(wpts.begin(), wpts.end());
#endif
  decltype(wpts)().swap(wpts);
  if (rt.dimension() < 3) {
    throw std::domain_error("the regular triangulation of the poles is not 3-dimensional");
  }
  out.n_regular_cells = rt.number_of_finite_cells();
  out.pole_hidden.assign(n_poles, 1);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    if (v->info() < static_cast<std::int64_t>(n_poles)) out.pole_hidden[v->info()] = 0;
  }
  watch.lap("regular_triangulation");

  // --- Labelling ---------------------------------------------------------------------------------
  const auto is_pole = [n_poles](const Regular::Vertex_handle& v) {
    return v->info() < static_cast<std::int64_t>(n_poles);
  };
  std::vector<std::int32_t> edge_a, edge_b;
  std::vector<float> edge_w;
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const auto va = e->first->vertex(e->second), vb = e->first->vertex(e->third);
    if (!is_pole(va) || !is_pole(vb)) continue;
    const std::int64_t a = va->info(), b = vb->info();
    const double d2 = CGAL::squared_distance(va->point().point(), vb->point().point());
    edge_a.push_back(static_cast<std::int32_t>(a));
    edge_b.push_back(static_cast<std::int32_t>(b));
    edge_w.push_back(intersection_cos(weight[a], weight[b], d2));
  }
  const Adjacency balls(n_poles, edge_a, edge_b, edge_w);
  const Adjacency opposite(n_poles, opp_a, opp_b, opp_w);
  std::vector<std::int32_t>().swap(edge_a);
  std::vector<std::int32_t>().swap(edge_b);
  std::vector<float>().swap(edge_w);

  std::vector<double> conf_in(n_poles, 0.0), conf_out(n_poles, 0.0);
  std::vector<std::int8_t>& label = out.pole_labels;
  std::vector<std::int8_t>& stage = out.pole_stage;
  label.assign(n_poles, -1);
  stage.assign(n_poles, kDefault);
  std::vector<std::uint8_t> done(n_poles, 0);
  // Priority of a pole: its confidence, pushed behind every uncontested pole when both labels
  // have some support.
  const auto priority = [&](std::size_t i) {
    const double a = conf_in[i], b = conf_out[i];
    return (a > 0.0 && b > 0.0) ? std::abs(a - b) - 1.0 : a + b;
  };
  std::priority_queue<std::pair<double, std::int32_t>> heap;
  const auto support = [&](std::int32_t i, bool inner, double value) {
    double& slot = inner ? conf_in[i] : conf_out[i];
    if (value > slot) {
      slot = value;
      heap.emplace(priority(i), i);
    }
  };
  for (std::size_t i = 0; i < n_poles; ++i) {
    const double* p = &out.pole_points[3 * i];
    bool outside = false;
    for (int k = 0; k < 3; ++k) outside = outside || p[k] < lo[k] || p[k] > hi[k];
    if (outside) {
      label[i] = kOuter;
      stage[i] = kSeed;
      conf_out[i] = 1.0;
      heap.emplace(1.0, static_cast<std::int32_t>(i));
    }
  }
  while (!heap.empty()) {
    const auto [pri, i] = heap.top();
    heap.pop();
    if (done[i] || pri != priority(i)) continue;
    done[i] = 1;
    if (label[i] < 0) {
      label[i] = conf_in[i] > conf_out[i] ? kInner : kOuter;
      stage[i] = kQueue;
    }
    const bool inner = label[i] == kInner;
    const double confidence = inner ? conf_in[i] : conf_out[i];
    for (std::int64_t k = opposite.offset[i]; k < opposite.offset[i + 1]; ++k) {
      const std::int32_t q = opposite.target[k];
      if (label[q] < 0) support(q, !inner, confidence * opposite.weight[k]);
    }
    for (std::int64_t k = balls.offset[i]; k < balls.offset[i + 1]; ++k) {
      const std::int32_t q = balls.target[k];
      if (label[q] < 0 && balls.weight[k] > options.deep_cos) {
        support(q, inner, confidence * balls.weight[k]);
      }
    }
  }
  decltype(heap)().swap(heap);

  // Second pass: an unlabelled pole takes the label of its most deeply intersecting labelled
  // neighbour when that intersection is deeper than the looser threshold (the opposite pole's
  // side decides a tie between deep inner and deep outer neighbours), else the side opposite its
  // labelled opposite poles. Poles labelled here wake their unlabelled neighbours up.
  const auto decide = [&](std::size_t i) -> std::int8_t {
    std::int8_t opp = -1;
    bool conflict = false;
    for (std::int64_t k = opposite.offset[i]; k < opposite.offset[i + 1]; ++k) {
      const std::int8_t l = label[opposite.target[k]];
      if (l < 0) continue;
      const std::int8_t implied = l == kInner ? kOuter : kInner;
      if (opp >= 0 && opp != implied) conflict = true;
      opp = implied;
    }
    if (conflict) opp = -1;
    double best_in = -3.0, best_out = -3.0;
    for (std::int64_t k = balls.offset[i]; k < balls.offset[i + 1]; ++k) {
      const std::int8_t l = label[balls.target[k]];
      if (l == kInner) best_in = std::max(best_in, static_cast<double>(balls.weight[k]));
      if (l == kOuter) best_out = std::max(best_out, static_cast<double>(balls.weight[k]));
    }
    const double deep = options.second_pass_deep_cos;
    if (best_in > deep && best_out > deep) {
      if (opp >= 0) return opp;
      return best_in > best_out ? kInner : kOuter;
    }
    if (best_in > deep) return kInner;
    if (best_out > deep) return kOuter;
    return opp;
  };
  std::deque<std::int32_t> work;
  std::vector<std::uint8_t> queued(n_poles, 0);
  for (std::size_t i = 0; i < n_poles; ++i) {
    if (label[i] < 0) {
      work.push_back(static_cast<std::int32_t>(i));
      queued[i] = 1;
    }
  }
  const auto wake = [&](const Adjacency& adj, std::size_t i) {
    for (std::int64_t k = adj.offset[i]; k < adj.offset[i + 1]; ++k) {
      const std::int32_t q = adj.target[k];
      if (label[q] < 0 && !queued[q]) {
        work.push_back(q);
        queued[q] = 1;
      }
    }
  };
  while (!work.empty()) {
    const std::int32_t i = work.front();
    work.pop_front();
    queued[i] = 0;
    if (label[i] >= 0) continue;
    const std::int8_t l = decide(i);
    if (l < 0) continue;
    label[i] = l;
    stage[i] = kSecondPass;
    wake(balls, i);
    wake(opposite, i);
  }
  for (std::size_t i = 0; i < n_poles; ++i) {
    if (label[i] < 0) label[i] = kOuter;  // stage stays kDefault
  }
  watch.lap("labelling");

  // --- Power crust: the dual polygon of every inner/outer edge, fanned, oriented outward ---------
  const auto label_of = [&](const Regular::Vertex_handle& v) {
    return is_pole(v) ? label[v->info()] : kOuter;
  };
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) c->info() = -1;
  const auto construct = rt.geom_traits().construct_weighted_circumcenter_3_object();
  // CGAL's iteration order depends on memory addresses, so the faces are first collected, then
  // emitted in the order of their (inner, outer) pole ids, each ring starting at its cell of
  // smallest pole ids: the output is the same on every run.
  struct Face {
    std::int64_t inner, outer;
    std::size_t begin, end;  // range in `rings`
  };
  std::vector<Face> power_faces;
  std::vector<Regular::Cell_handle> rings;
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const auto va = e->first->vertex(e->second), vb = e->first->vertex(e->third);
    const std::int8_t la = label_of(va), lb = label_of(vb);
    if (la == lb) continue;
    // Around the oriented edge (inner, outer) CGAL visits the cells counterclockwise seen from
    // the outer pole, so the dual polygon's normal points from the inner to the outer pole.
    const Regular::Edge oriented =
        la == kInner ? Regular::Edge(e->first, e->second, e->third)
                     : Regular::Edge(e->first, e->third, e->second);
    const std::size_t begin = rings.size();
    bool bounded = true;
    auto cell = rt.incident_cells(oriented), start = cell;
    do {
      if (rt.is_infinite(cell)) {
        bounded = false;
        break;
      }
      rings.push_back(cell);
    } while (++cell != start);
    if (!bounded) {
      rings.resize(begin);
      ++out.n_unbounded_faces;
      continue;
    }
    const auto inner_v = la == kInner ? va : vb, outer_v = la == kInner ? vb : va;
    // A bounding site sorts after every pole.
    power_faces.push_back(Face{inner_v->info(), outer_v->info(), begin, rings.size()});
  }
  std::sort(power_faces.begin(), power_faces.end(), [](const Face& a, const Face& b) {
    return a.inner != b.inner ? a.inner < b.inner : a.outer < b.outer;
  });
  std::vector<std::uint8_t> flat;  // per crust vertex: from a cell too flat to place it
  std::vector<Regular::Cell_handle> ring;
  for (const Face& face : power_faces) {
    const std::int64_t polygon = static_cast<std::int64_t>(out.polygon_poles.size() / 2);
    out.polygon_poles.push_back(face.inner);
    out.polygon_poles.push_back(face.outer < static_cast<std::int64_t>(n_poles) ? face.outer : -1);
    ring.assign(rings.begin() + face.begin, rings.begin() + face.end);
    std::size_t first_cell = 0;
    for (std::size_t k = 1; k < ring.size(); ++k) {
      if (cell_key(ring[k]) < cell_key(ring[first_cell])) first_cell = k;
    }
    std::rotate(ring.begin(), ring.begin() + first_cell, ring.end());
    for (const auto& rc : ring) {
      if (rc->info() >= 0) continue;
      rc->info() = static_cast<std::int64_t>(out.vertices.size() / 3);
      Point o;
      const bool good = power_vertex(rc, construct, o, out.n_exact_vertices);
      if (good) {
        out.vertices.insert(out.vertices.end(), {o.x(), o.y(), o.z()});
      } else {
        // Provisional: the centroid of the cell's poles, until place_flagged moves it.
        Vec3 c{0.0, 0.0, 0.0};
        for (int k = 0; k < 4; ++k) {
          const Vec3 p = xyz_of(rc->vertex(k)->point().point());
          for (int j = 0; j < 3; ++j) c[j] += 0.25 * p[j];
        }
        out.vertices.insert(out.vertices.end(), c.begin(), c.end());
      }
      flat.push_back(good ? 0 : 1);
      out.n_flat_vertices += good ? 0 : 1;
    }
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
      out.faces.insert(out.faces.end(),
                       {ring[0]->info(), ring[k]->info(), ring[k + 1]->info()});
      out.face_polygon.push_back(polygon);
    }
  }
  std::vector<Face>().swap(power_faces);
  std::vector<Regular::Cell_handle>().swap(rings);
  if (out.n_flat_vertices > 0) place_flagged(out.vertices, out.faces, flat);
  watch.lap("power_crust");

  // --- Power shape: triangles and otherwise unused edges whose vertices are all inner poles ----
  const auto inner_pole = [&](const Regular::Vertex_handle& v) {
    return !rt.is_infinite(v) && is_pole(v) && label[v->info()] == kInner;
  };
  for (auto f = rt.finite_facets_begin(); f != rt.finite_facets_end(); ++f) {
    std::int64_t tri[3];
    int m = 0;
    bool all_inner = true;
    for (int k = 0; k < 4 && all_inner; ++k) {
      if (k == f->second) continue;
      const auto v = f->first->vertex(k);
      all_inner = inner_pole(v);
      if (all_inner) tri[m++] = v->info();
    }
    if (all_inner) {
      std::sort(tri, tri + 3);
      out.shape_triangles.insert(out.shape_triangles.end(), tri, tri + 3);
    }
  }
  sort_rows<3>(out.shape_triangles);
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const auto va = e->first->vertex(e->second), vb = e->first->vertex(e->third);
    if (!inner_pole(va) || !inner_pole(vb)) continue;
    bool in_triangle = false;
    auto cell = rt.incident_cells(*e), start = cell;
    do {
      for (int k = 0; k < 4 && !in_triangle; ++k) {
        const auto v = cell->vertex(k);
        in_triangle = v != va && v != vb && inner_pole(v);
      }
    } while (!in_triangle && ++cell != start);
    if (!in_triangle) {
      out.shape_edges.insert(out.shape_edges.end(), {std::min(va->info(), vb->info()),
                                                     std::max(va->info(), vb->info())});
    }
  }
  sort_rows<2>(out.shape_edges);
  watch.lap("power_shape");
  return out;
}

}  // namespace crustmesh
