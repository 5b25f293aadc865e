// The Power Crust (Amenta, Choi, Kolluri 2001): poles of the samples, their power diagram, the
// inside/outside labelling of the poles, the power crust and the power shape. Plain C++ on raw
// buffers; bound in bind_power_crust.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace crustmesh {

// Pole labels.
constexpr std::int8_t kOuter = 0;
constexpr std::int8_t kInner = 1;

// How a pole got its label (PowerCrustResult::pole_stage).
constexpr std::int8_t kSeed = 0;        // outside the samples' bounding box: outer, confidence 1
constexpr std::int8_t kQueue = 1;       // the priority-queue propagation
constexpr std::int8_t kSecondPass = 2;  // the second pass over what the queue left
constexpr std::int8_t kDefault = 3;     // nothing reached it: outer by default

struct PowerCrustOptions {
  // Two pole balls with cos of intersection angle (r1^2 + r2^2 - d^2) / (2 r1 r2) above this
  // intersect "deeply" and propagate the same label in the priority queue.
  double deep_cos = 0.0;
  // The same threshold for the second pass, which labels what the queue left.
  double second_pass_deep_cos = -0.5;
  // A pole is merged into a larger pole whose centre is nearer than merge_tolerance * lfs, lfs
  // the smaller polar radius of the sample that claims the pole (see merge_poles); 0 keeps all.
  double merge_tolerance = 0.25;
  // Bad-pole test (Power Crust's -R r): a sample whose cell is not long and skinny under r, its
  // second pole nearer than the largest lfs lower bound |sv| (sin phi - r) / r over the Voronoi
  // vertices v with |cos phi| < cos 2r, loses its second pole (both with drop_both_bad_poles).
  // r >= 1 turns the test off.
  double bad_pole_threshold = 1.0;
  bool drop_both_bad_poles = false;
  // Insert points with TBB threads (when built with TBB). Parallel insertion only pays off with
  // enough idle cores: on two cores it was several times slower than sequential insertion.
  bool parallel = false;
};

struct PowerCrustResult {
  // Poles (p of them), numbered in the order the samples first claim them.
  std::vector<std::int64_t> sample_poles;  // (n, 2) first/second pole of each sample, -1 none
  std::vector<double> pole_points;         // (p, 3) centres of the polar balls
  std::vector<double> pole_radii;          // (p,) polar radii
  std::vector<std::int8_t> pole_labels;    // (p,) kInner or kOuter
  std::vector<std::int8_t> pole_stage;     // (p,) kSeed, kQueue, kSecondPass or kDefault
  std::vector<std::uint8_t> pole_hidden;   // (p,) 1 when the pole has an empty power cell
  // Power crust: vertices are power-diagram vertices (one per regular-triangulation cell).
  std::vector<double> vertices;               // (v, 3)
  std::vector<std::int64_t> faces;            // (f, 3) fan triangles, normal toward the outside
  std::vector<std::int64_t> face_polygon;     // (f,) power face each triangle comes from
  std::vector<std::int64_t> polygon_poles;    // (q, 2) inner pole, outer pole of each power face
  // The power faces as polygons: polygon i is polygon_vertices[polygon_offsets[i] ..
  // polygon_offsets[i + 1]), counterclockwise seen from outside (faces fans them from its first).
  std::vector<std::int64_t> polygon_offsets{0};  // (q + 1,)
  std::vector<std::int64_t> polygon_vertices;    // (sum of polygon sizes,)
  // Power shape: regular-triangulation simplices whose vertices are all inner poles.
  std::vector<std::int64_t> shape_triangles;  // (t, 3) pole ids
  std::vector<std::int64_t> shape_edges;      // (e, 2) pole ids, edges in no such triangle
  // Counts.
  std::size_t n_delaunay_cells = 0;
  std::size_t n_unreliable_centres = 0;  // Voronoi vertices skipped (flat or far-off cells)
  std::vector<std::uint8_t> bad_samples;  // (n,) 1 where the bad-pole test failed
  std::size_t n_excluded = 0;            // (sample, pole) slots left out by the caller
  std::size_t n_bad_poles = 0;           // slots left out by the bad-pole test (and not above)
  std::size_t n_small_poles = 0;         // slots left out below min_radius (and not above)
  std::size_t n_raw_poles = 0;           // distinct poles before merging
  std::size_t n_regular_cells = 0;
  std::size_t n_unbounded_faces = 0;     // inner/outer faces skipped (never expected)
  std::size_t n_exact_vertices = 0;      // power vertices recomputed exactly (near-degenerate)
  std::size_t n_flat_vertices = 0;       // vertices of flat cells, placed between neighbours
  std::vector<std::pair<std::string, double>> timings;  // seconds per native stage
};

// Power crust of n distinct points (row-major (n, 3)). `exclude` is a row-major (n, 2) array of
// flags: a set flag leaves that sample's first (column 0) or second (column 1) pole out; a pole
// shared by several samples is kept when one of them keeps it. `min_radius` (n values, or null)
// leaves out each pole of a sample whose polar radius is below the sample's value. Throws
// std::invalid_argument on non-finite input or thresholds, std::domain_error when the points span
// less than 3D.
PowerCrustResult power_crust(const double* xyz, std::size_t n, const std::uint8_t* exclude,
                             const double* min_radius, const PowerCrustOptions& options);

}  // namespace crustmesh
