// The Power Crust (Amenta, Choi, Kolluri 2001) on CGAL, in stages: the samples' Delaunay poles
// bounded by eight box corners (the shared pole kernel), the selection and merging of the polar
// balls, their regular triangulation (weights: squared polar radii), the greedy inside/outside
// labelling, then the power crust (power-diagram faces between inner and outer poles) and the
// power shape (simplices joining inner poles).
#include "power_crust.hpp"

#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>
#include <stdexcept>

#include "interrupt.hpp"
#include "pole_merge.hpp"
#include "poles.hpp"
#include "sample_triangulation.hpp"
#include "stopwatch.hpp"
#include "vec3.hpp"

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

using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;


// Throws std::domain_error unless the n points (row-major) span 3D (exact predicates).
void require_three_dimensions(const double* xyz, std::size_t n) {
  const auto at = [xyz](std::size_t i) { return Point(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
  std::size_t i1 = 1;
  while (i1 < n && at(i1) == at(0)) ++i1;
  if (i1 == n) throw std::domain_error("the points span 0 dimensions: all points coincide");
  std::size_t i2 = i1 + 1;
  while (i2 < n && CGAL::collinear(at(0), at(i1), at(i2))) ++i2;
  if (i2 == n) {
    throw std::domain_error("the points span only 1 dimension: all points are collinear");
  }
  std::size_t i3 = i2 + 1;
  while (i3 < n && CGAL::orientation(at(0), at(i1), at(i2), at(i3)) == CGAL::COPLANAR) ++i3;
  if (i3 == n) {
    throw std::domain_error("the points span only 2 dimensions: all points are coplanar");
  }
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




// The samples' bounding box: its corners, centre and largest extent.
struct Box {
  Vec3 lo, hi, middle;
  double extent = 0.0;
};

Box bounding_box(const double* xyz, std::size_t n) {
  Box b;
  b.lo = b.hi = row_of(xyz, 0);
  for (std::size_t i = 1; i < n; ++i) {
    const Vec3 q = row_of(xyz, i);
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], q[k]);
      b.hi[k] = std::max(b.hi[k], q[k]);
    }
  }
  for (int k = 0; k < 3; ++k) {
    b.middle[k] = 0.5 * (b.lo[k] + b.hi[k]);
    b.extent = std::max(b.extent, b.hi[k] - b.lo[k]);
  }
  return b;
}

// The eight corners of the cube of half-width h around `middle`, row-major (8, 3).
std::vector<double> cube_corners(const Vec3& middle, double h) {
  std::vector<double> out;
  for (int corner = 0; corner < 8; ++corner) {
    out.push_back(middle[0] + ((corner & 1) ? h : -h));
    out.push_back(middle[1] + ((corner & 2) ? h : -h));
    out.push_back(middle[2] + ((corner & 4) ? h : -h));
  }
  return out;
}

// The polar balls that take part in the power diagram, and how the samples claim them.
struct PoleSet {
  std::vector<double> weight;                // (p,) squared polar radius
  std::vector<std::int32_t> opp_a, opp_b;    // the two poles of a sample ...
  std::vector<float> opp_w;                  // ... and -cos of the angle between them
};

// Numbers the poles the samples keep (in sample order, a shared pole once), after the caller's
// exclusions, the bad-pole test and the minimum radius, then merges nearly coincident balls.
// Fills out.sample_poles, pole_points, pole_radii, bad_samples and the counts.
PoleSet select_poles(const SampleTriangulation& st, const SamplePoles& poles,
                     const std::vector<double>& lfs_bound, const double* xyz,
                     const std::uint8_t* exclude, const double* min_radius,
                     const PowerCrustOptions& options, PowerCrustResult& out) {
  const std::size_t n = st.n_samples();
  std::vector<std::int64_t> rank_of(n);
  for (std::size_t r = 0; r < n; ++r) rank_of[st.row_of_rank()[r]] = static_cast<std::int64_t>(r);
  const bool test_bad = options.bad_pole_threshold < 1.0;
  std::vector<std::int64_t> pole_of_cell(st.n_cells(), -1);
  std::vector<double> raw_d2, raw_delta;
  std::vector<Vec3> raw_centre;
  std::vector<std::int64_t> raw_of(2 * n, -1);
  out.bad_samples.assign(n, 0);
  for (std::size_t s = 0; s < n; ++s) {
    const std::int64_t r = rank_of[s];
    const bool bad = test_bad && poles.second_cell[r] >= 0 &&
                     poles.second_d2[r] < lfs_bound[r] * lfs_bound[r];
    out.bad_samples[s] = bad ? 1 : 0;
    for (int k = 0; k < 2; ++k) {
      const std::int64_t cell = k == 0 ? poles.first_cell[r] : poles.second_cell[r];
      if (cell < 0) continue;
      const double d2 = k == 0 ? poles.first_d2[r] : poles.second_d2[r];
      if (exclude[2 * s + k]) {
        ++out.n_excluded;
        continue;
      }
      if (bad && (k == 1 || options.drop_both_bad_poles)) {
        ++out.n_bad_poles;
        continue;
      }
      if (min_radius != nullptr && d2 < min_radius[s] * min_radius[s]) {
        ++out.n_small_poles;
        continue;
      }
      std::int64_t id = pole_of_cell[cell];
      if (id < 0) {
        id = static_cast<std::int64_t>(raw_d2.size());
        pole_of_cell[cell] = id;
        raw_d2.push_back(d2);
        raw_centre.push_back(k == 0 ? poles.first[r] : poles.second[r]);
        // Merge radius: merge_tolerance times the smaller polar radius of the claiming sample,
        // an estimate of its local feature size.
        const double other = k == 0 ? poles.second_d2[r] : poles.first_d2[r];
        const double lfs2 = other > 0.0 ? std::min(d2, other) : d2;
        raw_delta.push_back(options.merge_tolerance * std::sqrt(lfs2));
      }
      raw_of[2 * s + k] = id;
    }
  }
  out.n_raw_poles = raw_d2.size();

  // Merge nearly coincident balls (see PowerCrustOptions::merge_tolerance), then number the
  // surviving poles in the same order.
  const std::vector<std::int64_t> keeper = merge_poles(raw_centre, raw_d2, raw_delta);
  std::vector<std::int64_t> final_id(raw_d2.size(), -1);
  PoleSet set;
  for (std::size_t i = 0; i < raw_d2.size(); ++i) {
    if (keeper[i] != static_cast<std::int64_t>(i)) continue;
    final_id[i] = static_cast<std::int64_t>(set.weight.size());
    set.weight.push_back(raw_d2[i]);
    out.pole_points.insert(out.pole_points.end(), raw_centre[i].begin(), raw_centre[i].end());
  }
  const std::size_t n_poles = set.weight.size();
  if (n_poles > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) - 8) {
    throw std::invalid_argument("too many poles for the labelling graph: " +
                                std::to_string(n_poles));
  }
  out.pole_radii.resize(n_poles);
  for (std::size_t i = 0; i < n_poles; ++i) out.pole_radii[i] = std::sqrt(set.weight[i]);

  // Each sample's two poles should get opposite labels, the more surely the more opposite the
  // pole vectors are: weight -cos of the angle between s->p1 and s->p2.
  out.sample_poles.assign(2 * n, -1);
  for (std::size_t s = 0; s < n; ++s) {
    for (int k = 0; k < 2; ++k) {
      const std::int64_t raw = raw_of[2 * s + k];
      if (raw >= 0) out.sample_poles[2 * s + k] = final_id[keeper[raw]];
    }
    const std::int64_t p1 = out.sample_poles[2 * s], p2 = out.sample_poles[2 * s + 1];
    if (p1 < 0 || p2 < 0 || p1 == p2) continue;
    const Vec3 sample = row_of(xyz, s);
    const Vec3 a = sub(row_of(out.pole_points.data(), p1), sample);
    const Vec3 b = sub(row_of(out.pole_points.data(), p2), sample);
    const double denominator = std::sqrt(dot(a, a) * dot(b, b));
    set.opp_a.push_back(static_cast<std::int32_t>(p1));
    set.opp_b.push_back(static_cast<std::int32_t>(p2));
    set.opp_w.push_back(denominator > 0 ? static_cast<float>(-dot(a, b) / denominator) : 0.0f);
  }
  return set;
}

// The regular triangulation of the weighted poles plus eight zero-weight sites outside every
// polar ball and around all poles, which make every pole's power cell bounded (they count as
// outer and take no part in the labelling; their ids follow the poles').
std::unique_ptr<Regular> regular_triangulation(const PoleSet& set, const PowerCrustResult& out,
                                               const Box& box, bool parallel) {
  const std::size_t n_poles = set.weight.size();
  double reach = box.extent;
  for (std::size_t i = 0; i < n_poles; ++i) {
    const Vec3 off = sub(row_of(out.pole_points.data(), i), box.middle);
    reach = std::max(reach, std::sqrt(dot(off, off)) + out.pole_radii[i]);
  }
  std::vector<std::pair<WeightedPoint, std::int64_t>> wpts;
  wpts.reserve(n_poles + 8);
  for (std::size_t i = 0; i < n_poles; ++i) {
    const Vec3 p = row_of(out.pole_points.data(), i);
    wpts.emplace_back(WeightedPoint(Point(p[0], p[1], p[2]), set.weight[i]),
                      static_cast<std::int64_t>(i));
  }
  const std::vector<double> corners = cube_corners(box.middle, 2.0 * reach);
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 c = row_of(corners.data(), corner);
    wpts.emplace_back(WeightedPoint(Point(c[0], c[1], c[2]), 0.0),
                      static_cast<std::int64_t>(n_poles + corner));
  }
  auto rt = std::make_unique<Regular>();
#ifdef CRUSTMESH_PARALLEL_DELAUNAY
  if (parallel) {
    CGAL::Bbox_3 bbox;
    for (const auto& p : wpts) bbox += p.first.point().bbox();
    Regular::Lock_data_structure lock(bbox, 50);
    rt->set_lock_data_structure(&lock);
    rt->insert(wpts.begin(), wpts.end());
    rt->set_lock_data_structure(nullptr);
  } else {
    rt->insert(wpts.begin(), wpts.end());
  }
#else
  (void)parallel;
  rt->insert(wpts.begin(), wpts.end());
#endif
  if (rt->dimension() < 3) {
    throw std::domain_error("the regular triangulation of the poles is not 3-dimensional");
  }
  return rt;
}

// Labels every pole inner or outer: the priority-queue propagation from the poles outside the
// box, then a second pass over what the queue left. Fills out.pole_labels and pole_stage.
void label_poles(const Regular& rt, const PoleSet& set, const Box& box,
                 const PowerCrustOptions& options, PowerCrustResult& out) {
  const std::size_t n_poles = set.weight.size();
  const std::vector<double>& weight = set.weight;
  const Vec3& lo = box.lo;
  const Vec3& hi = box.hi;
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
  const Adjacency opposite(n_poles, set.opp_a, set.opp_b, set.opp_w);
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

}

// The power crust: the dual polygon of every inner/outer edge, fanned, oriented outward. Fills
// out.vertices, faces, face_polygon, polygon_poles and their counts.
void extract_power_crust(Regular& rt, PowerCrustResult& out) {
  const std::size_t n_poles = out.pole_radii.size();
  const std::vector<std::int8_t>& label = out.pole_labels;
  const auto is_pole = [n_poles](const Regular::Vertex_handle& v) {
    return v->info() < static_cast<std::int64_t>(n_poles);
  };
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
    for (const auto& rc : ring) out.polygon_vertices.push_back(rc->info());
    out.polygon_offsets.push_back(static_cast<std::int64_t>(out.polygon_vertices.size()));
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
      out.faces.insert(out.faces.end(),
                       {ring[0]->info(), ring[k]->info(), ring[k + 1]->info()});
      out.face_polygon.push_back(polygon);
    }
  }
  std::vector<Face>().swap(power_faces);
  std::vector<Regular::Cell_handle>().swap(rings);
  if (out.n_flat_vertices > 0) place_flagged(out.vertices, out.faces, flat);

}

// The power shape: regular-triangulation triangles, and edges in no such triangle, whose
// vertices are all inner poles. Fills out.shape_triangles and shape_edges.
void extract_power_shape(const Regular& rt, PowerCrustResult& out) {
  const std::size_t n_poles = out.pole_radii.size();
  const std::vector<std::int8_t>& label = out.pole_labels;
  const auto is_pole = [n_poles](const Regular::Vertex_handle& v) {
    return v->info() < static_cast<std::int64_t>(n_poles);
  };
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
  require_three_dimensions(xyz, n);

  // The samples and eight far box corners: every sample's Voronoi cell is bounded.
  const Box box = bounding_box(xyz, n);
  const double half_width = 4.0 * box.extent;
  const std::vector<double> corners = cube_corners(box.middle, half_width);
  std::vector<std::int64_t> rows(n);
  for (std::size_t i = 0; i < n; ++i) rows[i] = static_cast<std::int64_t>(i);
  SampleTriangulation st(xyz, n, rows.data(), n, corners.data(), 8, options.parallel);
  out.n_delaunay_cells = st.n_cells();
  watch.lap("delaunay");

  // A true Voronoi vertex of a sample's cell is the centre of a ball through the sample that
  // holds no corner, so it lies within a few box widths; a centre much farther off comes from a
  // sliver whose floating-point circumcentre cannot be trusted.
  PoleOptions pole_options;
  pole_options.far_limit = 16.0 * half_width;
  pole_options.middle = box.middle;
  std::vector<double> lfs;
  SamplePoles poles;
  {
    const VoronoiVertices voronoi = voronoi_vertices(st, pole_options);
    poles = compute_poles(st, voronoi);
    out.n_unreliable_centres = poles.n_unusable_centres;
    lfs = lfs_lower_bounds(st, voronoi, poles, options.bad_pole_threshold);
  }
  st.release();
  const PoleSet set = select_poles(st, poles, lfs, xyz, exclude, min_radius, options, out);
  watch.lap("poles");

  const std::unique_ptr<Regular> rt = regular_triangulation(set, out, box, options.parallel);
  out.n_regular_cells = rt->number_of_finite_cells();
  out.pole_hidden.assign(set.weight.size(), 1);
  for (auto v = rt->finite_vertices_begin(); v != rt->finite_vertices_end(); ++v) {
    if (v->info() < static_cast<std::int64_t>(set.weight.size())) out.pole_hidden[v->info()] = 0;
  }
  watch.lap("regular_triangulation");
  poll_interrupt();
  label_poles(*rt, set, box, options, out);
  watch.lap("labelling");
  poll_interrupt();
  extract_power_crust(*rt, out);
  watch.lap("power_crust");
  poll_interrupt();
  extract_power_shape(*rt, out);
  watch.lap("power_shape");
  return out;
}

}  // namespace crustmesh
