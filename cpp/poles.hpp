// Poles (Amenta, Bern & Kamvysselis 1998): for each sample the farthest Voronoi vertex of its
// cell, p+, and the farthest on the other side, p-; the pole vector; and the bad-pole test's
// lower bound on the local feature size (Amenta, Choi & Kolluri 2001). One kernel for the
// crust, the cocone and the power crust. Arrays are indexed by sample rank.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "sample_triangulation.hpp"
#include "vec3.hpp"

namespace crustmesh {

struct PoleOptions {
  // Voronoi vertices farther than this from `middle` are not trusted (centres of slivers whose
  // floating-point circumcentre is meaningless); they are nobody's pole. Infinite by default.
  double far_limit = std::numeric_limits<double>::infinity();
  Vec3 middle{0.0, 0.0, 0.0};
};

// The Voronoi vertices: the circumcentre of every finite cell, indexed by cell id, computed from
// the cell's canonical vertex order (so always alike). Stored, they take 25 bytes a cell (0.4 GB
// for a million torus samples, about 16 cells a sample); not stored, each pass that reads them
// computes them again (the cocone, which reads them twice, does that; the crust and the power
// crust read them four times). Measured on a 300k torus, storing them for the cocone made the
// poles pass as much slower (it writes them to fresh memory) as the cocone pass got faster.
struct VoronoiVertices {
  std::vector<Delaunay::Cell_handle> cell;  // (n_cells) the finite cells by id
  PoleOptions options;
  std::vector<Vec3> stored_centre;           // (n_cells) or empty
  std::vector<std::uint8_t> stored_usable;   // (n_cells) or empty

  // The centre of cell `id` as `out`; false when the cell is exactly flat or its centre lies
  // beyond options.far_limit (then it is nobody's pole and inside every cocone).
  bool centre_of(std::size_t id, Vec3& out) const;
  // The centres of cells [begin, end) into centre[0, end - begin), 0 in usable[] where
  // centre_of is false; in parallel when crustmesh is built with TBB.
  void centres(std::size_t begin, std::size_t end, Vec3* centre, std::uint8_t* usable) const;
};
VoronoiVertices voronoi_vertices(const SampleTriangulation& st, const PoleOptions& options = {},
                                 bool store = true);

struct SamplePoles {
  std::vector<std::int64_t> first_cell, second_cell;  // cell id, -1 at infinity or absent
  std::vector<Vec3> first, second;                    // positions (undefined where cell < 0)
  std::vector<double> first_d2, second_d2;  // squared polar radii; inf for p+ at infinity, -1 absent
  std::vector<Vec3> vector;                 // unit pole vector (toward p+; outer hull normal)
  std::vector<std::uint8_t> on_hull;        // the sample's Voronoi cell is unbounded
  std::size_t n_unusable_centres = 0;       // cells whose centre is nobody's pole (centre_of)
};

// Poles of every sample. On the convex hull p+ lies at infinity and the pole vector is the
// normalised sum of the unit outer normals of the hull triangles around the sample.
// Equally far candidates are decided by the sorted vertex infos of their cells. Without
// `second`, only p+ and the pole vectors are computed (second_cell stays -1).
SamplePoles compute_poles(const SampleTriangulation& st, const VoronoiVertices& voronoi,
                          bool second = true);

// Per sample, the largest |sv| (sqrt(1 - cos^2 phi) - r) / r over its Voronoi vertices v with
// -cos 2r < cos phi < cos 2r (phi: angle between s->v and the pole vector), floored at 0; the
// sample is bad when its second pole is nearer than this bound. All zeros for r >= 1.
std::vector<double> lfs_lower_bounds(const SampleTriangulation& st,
                                     const VoronoiVertices& voronoi, const SamplePoles& poles,
                                     double r);

}  // namespace crustmesh
