// The Cocone's candidate triangles (Amenta, Choi, Dey & Leekha 2000): a Delaunay triangle whose
// dual Voronoi edge meets the cocones of its three vertices. The cocone of a sample s is the
// part of its Voronoi cell within angle theta of the plane through s perpendicular to its pole
// vector.
#pragma once

#include <cstdint>
#include <vector>

#include "poles.hpp"
#include "sample_triangulation.hpp"

namespace crustmesh {

// Candidate triangles as row-major (k, 3) sample ranks. The dual edge of a hull triangle is the
// ray from the circumcentre of its finite cell along the triangle's outer normal. An endpoint
// whose cell has no circumcentre (exactly flat) counts as inside every cocone.
std::vector<std::int64_t> cocone_candidates(const SampleTriangulation& st,
                                            const VoronoiVertices& voronoi,
                                            const SamplePoles& poles, double theta);

}  // namespace crustmesh
