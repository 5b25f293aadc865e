// The Delaunay triangulation of the samples, kept native between the stages that read it
// (poles, cocone, export to NumPy). Samples are ranked along CGAL's spatial sort (the order they
// are inserted in), so per-sample arrays indexed by rank are read roughly in the order the cells
// are visited; vertex info is the rank, or n_samples + k for the k-th extra site. Finite cells
// carry their id 0..n_cells-1 (iteration order) in their info, infinite cells -1.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "triangulation.hpp"
#include "vec3.hpp"

namespace crustmesh {

class SampleTriangulation {
 public:
  // Triangulates the rows `rows` (distinct points) of the row-major buffer `xyz` with
  // `n_rows` rows, plus `extra` sites (row-major, `n_extra` of them) that are not samples.
  // Throws std::invalid_argument on a non-finite coordinate or a row outside [0, n_rows), and
  // std::domain_error when the points span less than 3D.
  SampleTriangulation(const double* xyz, std::size_t n_rows, const std::int64_t* rows,
                      std::size_t n_samples, const double* extra, std::size_t n_extra,
                      bool parallel);

  std::size_t n_rows() const { return n_rows_; }
  std::size_t n_samples() const { return row_of_rank_.size(); }
  std::size_t n_cells() const { return n_cells_; }
  bool released() const { return dt_ == nullptr; }
  // Input row of each sample rank.
  const std::vector<std::int64_t>& row_of_rank() const { return row_of_rank_; }
  // The triangulation; throws std::logic_error after release().
  const Delaunay& dt() const;
  // Whether vertex handle v is a sample (not infinite, not an extra site).
  bool is_sample(const Delaunay::Vertex_handle& v) const {
    return !dt_->is_infinite(v) && v->info() < static_cast<std::int64_t>(n_samples());
  }
  // Finite cells as input rows (m, 4), positively oriented, and the neighbour across the face
  // opposite each vertex (m, 4), -1 for the infinite side. Extra sites are rows n_rows + k.
  std::vector<std::int64_t> tetrahedra() const;
  std::vector<std::int64_t> neighbours() const;
  // Frees the triangulation (the rank order stays).
  void release() { dt_.reset(); }

 private:
  std::size_t n_rows_ = 0, n_cells_ = 0;
  std::vector<std::int64_t> row_of_rank_;
  std::unique_ptr<Delaunay> dt_;
};

inline Vec3 xyz_of(const Point& p) { return {p.x(), p.y(), p.z()}; }

// Asks the memory for a cell's record (its neighbour and vertex handles and its info, on two
// cache lines) that a pass will read soon. Passes over the cells in storage order wait on
// memory more than they compute: measured with perf on a 300k torus, the cocone's facet pass
// spent a third of its samples on reading the handles of the cell it was about to prefetch for.
inline void prefetch_cell(const Delaunay::Cell_handle& c) {
  const char* at = reinterpret_cast<const char*>(&*c);
  __builtin_prefetch(at);
  __builtin_prefetch(at + sizeof(Delaunay::Cell) - 1);
}

// Asks the memory for the four vertices of a cell a pass will read soon (the cell's own record
// should be in cache by then: prefetch_cell, further ahead).
inline void prefetch_vertices(const Delaunay::Cell_handle& c) {
  for (int k = 0; k < 4; ++k) __builtin_prefetch(&*c->vertex(k));
}

// A cell's four vertices in decreasing info order, with their positions: the circumcentre
// computed from them does not depend on which vertex CGAL stores first. (Decreasing, not
// increasing: measured, centres computed from the lowest-ranked vertex made the regular
// triangulation of the poles 1.3 to 8 times slower, with far more exact fallbacks.)
struct CanonicalCell {
  std::array<std::int64_t, 4> info;
  std::array<Vec3, 4> point;
};
// Inline, with a sorting network of the four (distinct) infos: branch-free compare-exchanges
// where std::sort's insertion sort mispredicted, in a function every centre goes through.
inline CanonicalCell canonical_cell(const Delaunay::Cell_handle& c) {
  std::int64_t info[4];
  int order[4] = {0, 1, 2, 3};
  for (int k = 0; k < 4; ++k) info[k] = c->vertex(k)->info();
  const auto exchange = [&](int a, int b) {  // slot a gets the larger info
    const bool swap = info[order[a]] < info[order[b]];
    const int x = order[a], y = order[b];
    order[a] = swap ? y : x;
    order[b] = swap ? x : y;
  };
  exchange(0, 1);
  exchange(2, 3);
  exchange(0, 2);
  exchange(1, 3);
  exchange(1, 2);
  CanonicalCell out;
  for (int k = 0; k < 4; ++k) {
    const Point& p = c->vertex(order[k])->point();
    out.info[k] = info[order[k]];
    out.point[k] = {p.x(), p.y(), p.z()};
  }
  return out;
}

// The circumcentre of a finite cell from its canonical vertex order; false as `circumcentre`.
inline bool cell_centre(const CanonicalCell& cell, Vec3& out) {
  return circumcentre(cell.point[0], cell.point[1], cell.point[2], cell.point[3], out);
}

// The sorted vertex infos of a cell: a name for it that does not depend on memory addresses.
std::array<std::int64_t, 4> cell_key(const Delaunay::Cell_handle& c);

}  // namespace crustmesh
