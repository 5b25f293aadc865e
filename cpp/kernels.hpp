// Entry points of the native module: plain C++ on raw buffers, bound in module.cpp.
#pragma once

#include <cstdint>
#include <vector>

namespace crustmesh {

struct TetrahedraResult {
  std::vector<std::int64_t> tetrahedra;  // (m, 4) vertex rows, positively oriented
  std::vector<std::int64_t> neighbours;  // (m, 4) tetrahedron opposite vertex k, -1 on the hull
  std::size_t n_vertices = 0;            // vertices CGAL kept (duplicates dropped)
};

// Delaunay tetrahedra of n points given as a row-major (n, 3) buffer; `parallel` uses TBB.
TetrahedraResult delaunay_tetrahedra(const double* xyz, std::size_t n, bool parallel);

// Triangles of Delaunay(points) whose three vertices are rows < n_samples, as (k, 3) rows.
std::vector<std::int64_t> sample_triangles(const double* xyz, std::size_t n,
                                           std::size_t n_samples, bool parallel);

}  // namespace crustmesh
