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

struct SamplePoles {
  std::vector<std::int64_t> first_cell, second_cell;  // cell id, -1 at infinity or absent
  std::vector<Vec3> first, second;                    // positions (undefined where cell < 0)
  std::vector<double> first_d2, second_d2;  // squared polar radii; inf for p+ at infinity, -1 absent
  std::vector<Vec3> vector;                 // unit pole vector (toward p+; outer hull normal)
  std::vector<std::uint8_t> on_hull;        // the sample's Voronoi cell is unbounded
  std::size_t n_unreliable_centres = 0;     // cells with no usable Voronoi vertex
};

// Poles of every sample. On the convex hull p+ lies at infinity and the pole vector is the
// normalised sum of the unit outer normals of the hull triangles around the sample.
// Equally far candidates are decided by the sorted vertex infos of their cells.
SamplePoles compute_poles(const SampleTriangulation& st, const PoleOptions& options = {});

// Per sample, the largest |sv| (sqrt(1 - cos^2 phi) - r) / r over its Voronoi vertices v with
// -cos 2r < cos phi < cos 2r (phi: angle between s->v and the pole vector), floored at 0; the
// sample is bad when its second pole is nearer than this bound. All zeros for r >= 1.
std::vector<double> lfs_lower_bounds(const SampleTriangulation& st, const SamplePoles& poles,
                                     double r, const PoleOptions& options = {});

}  // namespace crustmesh
