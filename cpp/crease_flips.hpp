// Crease recovery by edge flips on an oriented triangle mesh: an interior edge (a, b) of the faces
// (a, b, c), (b, a, d) becomes (c, d) when that lowers the mesh's total absolute mean curvature
// (the sum over edges of length x |dihedral angle|; Dyn, Hormann, Kim & Levin 2001) by enough.
// Bound in bind_crease_flips.cpp.
#pragma once

#include <cstdint>
#include <vector>

namespace crustmesh {

struct CreaseFlipOptions {
  // A flip of the edge (a, b) is taken only when it lowers the total absolute mean curvature by
  // more than min_turn_rad * |ab|: the curvature of a bend of min_turn_rad along the edge.
  double min_turn_rad = 0.1;
  // The new faces' smallest angle must reach min(min_angle_rad, the old faces' smallest angle).
  double min_angle_rad = 0.0;
};

struct CreaseFlipResult {
  std::vector<std::int64_t> faces;     // (f, 3), the input's rows with the flipped ones rewritten
  std::vector<std::uint8_t> changed;   // (f,) 1 where a row was rewritten by a flip
  std::size_t n_flips = 0;             // flips taken
  std::size_t n_crossing = 0;          // flips refused because a new face would cross a face
};

// Flips the edges of the oriented manifold face set (n_faces rows over n_vertices row-major
// points), best gain first, until no flip passes the options' tests. A flip is taken only when
// the edge (c, d) is not in the mesh yet, both new faces pass the angle test, and neither new
// face crosses the other or any face of the mesh (exact predicates, CGAL's definition of a
// self-intersection). Orientation, manifoldness and the boundary are kept.
CreaseFlipResult recover_creases(const double* points, std::size_t n_vertices,
                                 const std::int64_t* faces, std::size_t n_faces,
                                 const CreaseFlipOptions& options);

}  // namespace crustmesh
