// Clean-up of the power crust's polygon mesh into triangles that other tools accept: nearly
// coincident power vertices merged, each power face triangulated for its smallest angle, needles
// and caps removed by edge collapses and flips that keep the topology and never fold or cross the
// surface locally; optionally decimated to a vertex count; crossing faces left resolved by moves
// checked against the whole mesh. Bound in bind_power_crust_cleanup.cpp.
#pragma once

#include <cstdint>
#include <vector>

#include "stopwatch.hpp"

namespace crustmesh {

struct CleanupOptions {
  // Polygon edges shorter than this (absolute length) are contracted: the power vertices of
  // nearly degenerate regular cells that coincide up to rounding.
  double merge_length = 0.0;
  // Faces with an angle below this (degrees) are repaired.
  double min_angle_deg = 1.0;
  // The longest edge a repair may collapse, and the farthest a flip may move the surface
  // (absolute length): bounds the distance between the cleaned and the raw surface.
  double max_move = 0.0;
  // Decimate to about this many vertices first (0: keep every vertex).
  std::size_t target_vertices = 0;
};

struct CleanupResult {
  std::vector<double> vertices;           // (v, 3)
  std::vector<std::int64_t> faces;        // (f, 3), oriented as the polygons
  std::vector<std::int64_t> face_polygon; // (f,) input polygon each triangle lies in (or came from)
  std::size_t n_merged = 0;           // vertices removed by merging
  std::size_t n_dropped_polygons = 0; // polygons that merged into an edge or a point
  std::size_t n_kept_apart = 0;       // short-edge clusters left unmerged (merging broke topology)
  std::size_t n_centre_fans = 0;      // polygons fanned from an added centre vertex
  std::size_t n_collapses = 0;        // repair edge collapses
  std::size_t n_flips = 0;            // repair edge flips
  std::size_t n_decimated = 0;        // vertices removed by decimation
  std::size_t n_bad_left = 0;         // faces still below min_angle_deg
  std::size_t n_untangled = 0;        // flips, collapses, vertex moves that resolved crossings
  std::size_t n_crossings_left = 0;   // pairs of crossing faces left (self_intersections)
  Timings timings;
};

// Cleans the closed, oriented polygon mesh of nv vertices (row-major (nv, 3)) and n_polygons
// polygons: polygon i is corners[offsets[i] .. offsets[i + 1]), counterclockwise seen from
// outside, convex and planar up to rounding (power faces are). The result has the same Euler
// characteristic and is a closed oriented 2-manifold when the input is. Throws
// std::invalid_argument on indices out of range or non-finite values.
CleanupResult clean_power_crust(const double* xyz, std::size_t nv, const std::int64_t* offsets,
                                std::size_t n_polygons, const std::int64_t* corners,
                                const CleanupOptions& options);

}  // namespace crustmesh
