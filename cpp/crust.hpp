// The crust's second triangulation (Amenta, Bern & Kamvysselis 1998).
#pragma once

#include <cstdint>
#include <vector>

namespace crustmesh {

// Triangles (k, 3) of the Delaunay triangulation of n points (row-major (n, 3)) whose three
// vertices are among the first n_samples rows (the samples; the rest are their poles).
std::vector<std::int64_t> sample_triangles(const double* xyz, std::size_t n,
                                           std::size_t n_samples, bool parallel);

}  // namespace crustmesh
