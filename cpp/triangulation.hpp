// CGAL types shared by the native kernels and the input checks every entry point runs.
#pragma once

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace crustmesh {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

// CGAL's concurrent data structure only when the build asks for parallel insertion
// (CRUSTMESH_PARALLEL_DELAUNAY, which needs TBB): sequentially it is slower than the plain one.
#ifdef CRUSTMESH_PARALLEL_DELAUNAY
using Concurrency = CGAL::Parallel_tag;
constexpr bool kParallel = true;
#else
using Concurrency = CGAL::Sequential_tag;
constexpr bool kParallel = false;
#endif
// Whether the chunked loops of parallel.hpp run on TBB threads.
#ifdef CRUSTMESH_WITH_TBB
constexpr bool kTbb = true;
#else
constexpr bool kTbb = false;
#endif

using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<std::int64_t, Kernel>;
using CellBase = CGAL::Triangulation_cell_base_with_info_3<
    std::int64_t, Kernel, CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase, Concurrency>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

using IndexedPoints = std::vector<std::pair<Point, std::int64_t>>;

// Delaunay triangulation of the points inserted with TBB threads (CGAL's range insertion with a
// lock grid); built without CRUSTMESH_PARALLEL_DELAUNAY, sequentially. Exact duplicates keep the
// first vertex CGAL meets.
inline std::unique_ptr<Delaunay> build_delaunay_in_parallel(const IndexedPoints& pts) {
#ifdef CRUSTMESH_PARALLEL_DELAUNAY
  CGAL::Bbox_3 box;
  for (const auto& p : pts) box += p.first.bbox();
  Delaunay::Lock_data_structure lock(box, 50);
  auto dt = std::make_unique<Delaunay>(Kernel(), &lock);
  dt->insert(pts.begin(), pts.end());
  dt->set_lock_data_structure(nullptr);
#else
  auto dt = std::make_unique<Delaunay>();
  dt->insert(pts.begin(), pts.end());
#endif
  return dt;
}

// Throws unless the triangulation spans 3D (the points are not all coplanar).
inline void require_full_dimension(const Delaunay& dt) {
  if (dt.dimension() < 3) {
    throw std::domain_error("the points span only " + std::to_string(dt.dimension()) +
                            " dimension(s): all points are " +
                            (dt.dimension() == 2 ? "coplanar" : "collinear or coincident"));
  }
}

}  // namespace crustmesh
