#include "sample_triangulation.hpp"

#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "interrupt.hpp"

namespace crustmesh {

SampleTriangulation::SampleTriangulation(const double* xyz, std::size_t n_rows,
                                         const std::int64_t* rows, std::size_t n_samples,
                                         const double* extra, std::size_t n_extra,
                                         bool parallel)
    : n_rows_(n_rows) {
  std::vector<Point> points;
  points.reserve(n_samples + n_extra);
  for (std::size_t i = 0; i < n_samples; ++i) {
    const std::int64_t r = rows[i];
    if (r < 0 || static_cast<std::size_t>(r) >= n_rows) {
      throw std::invalid_argument("rows[" + std::to_string(i) + "] = " + std::to_string(r) +
                                  " lies outside [0, " + std::to_string(n_rows) + ")");
    }
    const double x = xyz[3 * r], y = xyz[3 * r + 1], z = xyz[3 * r + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      throw std::invalid_argument("points row " + std::to_string(r) +
                                  " has a non-finite coordinate");
    }
    points.emplace_back(x, y, z);
  }
  for (std::size_t k = 0; k < n_extra; ++k) {
    const double x = extra[3 * k], y = extra[3 * k + 1], z = extra[3 * k + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      throw std::invalid_argument("extra site " + std::to_string(k) +
                                  " has a non-finite coordinate");
    }
    points.emplace_back(x, y, z);
  }
  // Insert samples and extra sites together in CGAL's spatial-sort order (deterministic: its
  // shuffle has a fixed seed) and rank the samples in that order. Measured on a 300k torus with
  // its 3.4k merged poles: 2.4 s together, against 7 s for the samples and 10 s more for the
  // poles inserted after them (each pole's conflict region is a slab of interior slivers).
  const std::size_t n_points = n_samples + n_extra;
  std::vector<std::size_t> order(n_points);
  for (std::size_t i = 0; i < n_points; ++i) order[i] = i;
  using Map = CGAL::Pointer_property_map<Point>::type;
  const CGAL::Spatial_sort_traits_adapter_3<Kernel, Map> traits(CGAL::make_property_map(points));
  CGAL::spatial_sort(order.begin(), order.end(), traits);
  row_of_rank_.reserve(n_samples);
  IndexedPoints ranked;
  ranked.reserve(n_points);
  for (const std::size_t i : order) {
    if (i < n_samples) {
      ranked.emplace_back(points[i], static_cast<std::int64_t>(row_of_rank_.size()));
      row_of_rank_.push_back(rows[i]);
    } else {
      ranked.emplace_back(points[i], static_cast<std::int64_t>(i));
    }
  }
  std::vector<Point>().swap(points);
  poll_interrupt();
  if (parallel && kParallel) {
    dt_ = build_delaunay_in_parallel(ranked);
  } else {
    // Already in spatial order: insert one by one, each from the last vertex (what CGAL's range
    // insertion does after sorting), polling for interruption. A site on a sample leaves the
    // sample's vertex as it is.
    dt_ = std::make_unique<Delaunay>();
    Delaunay::Vertex_handle hint;
    InterruptPoller poller(1u << 14);
    const auto ns = static_cast<std::int64_t>(n_samples);
    for (const auto& [p, info] : ranked) {
      const std::size_t before = dt_->number_of_vertices();
      hint = dt_->insert(p, hint);
      if (dt_->number_of_vertices() > before || info < ns) hint->info() = info;
      poller.tick();
    }
  }
  IndexedPoints().swap(ranked);
  require_full_dimension(*dt_);
  std::int64_t next = 0;
  for (auto c = dt_->all_cells_begin(); c != dt_->all_cells_end(); ++c) {
    c->info() = dt_->is_infinite(c) ? -1 : next++;
  }
  n_cells_ = static_cast<std::size_t>(next);
}

const Delaunay& SampleTriangulation::dt() const {
  if (!dt_) throw std::logic_error("the triangulation was released");
  return *dt_;
}

std::vector<std::int64_t> SampleTriangulation::tetrahedra() const {
  const Delaunay& t = dt();
  std::vector<std::int64_t> out;
  out.reserve(4 * n_cells_);
  const std::int64_t n = static_cast<std::int64_t>(n_samples());
  for (auto c = t.finite_cells_begin(); c != t.finite_cells_end(); ++c) {
    for (int k = 0; k < 4; ++k) {
      const std::int64_t info = c->vertex(k)->info();
      out.push_back(info < n ? row_of_rank_[info] : static_cast<std::int64_t>(n_rows_) + info - n);
    }
  }
  return out;
}

std::vector<std::int64_t> SampleTriangulation::neighbours() const {
  const Delaunay& t = dt();
  std::vector<std::int64_t> out;
  out.reserve(4 * n_cells_);
  for (auto c = t.finite_cells_begin(); c != t.finite_cells_end(); ++c) {
    for (int k = 0; k < 4; ++k) out.push_back(c->neighbor(k)->info());
  }
  return out;
}

std::array<std::int64_t, 4> cell_key(const Delaunay::Cell_handle& c) {
  std::array<std::int64_t, 4> key{c->vertex(0)->info(), c->vertex(1)->info(),
                                  c->vertex(2)->info(), c->vertex(3)->info()};
  std::sort(key.begin(), key.end());
  return key;
}

}  // namespace crustmesh
