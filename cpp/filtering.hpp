// Sequential graph work of the crust filter (umbrellas, sharp edges, outer sheet, greedy
// manifold completion, cleanup, orientation) on raw buffers. Bound in bind_filtering.cpp.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace crustmesh {
namespace filtering {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// Wraps an angle into [0, 2 pi).
inline double wrap_positive(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  if (a >= kTwoPi) a = 0.0;
  return a;
}

using Index = std::int64_t;

// Why each input face left (or stayed): the codes of FilterOutput::state.
enum State : std::int8_t {
  kKept = 0,
  kDuplicate = 1,
  kNormal = 2,       // set by the caller through alive == 0
  kSharpEdge = 3,
  kOuterSheet = 4,
  kUmbrella = 5,     // a candidate no umbrella vote and no completion step kept
  kEdge = 6,         // cleanup: edge in more than two faces
  kVertex = 7,       // cleanup: a second fan at a vertex
  kOrientation = 8,  // cleanup: orientation conflict
};


// Vertex -> face incidences and undirected edges of a triangle set.
// Edge k of face f joins faces[3f + k] and faces[3f + (k + 1) % 3]; face_edge[3f + k] is its id.
struct Adjacency {
  std::size_t n_vertices = 0, n_faces = 0;
  const Index* faces = nullptr;
  std::vector<Index> vf_offset, vf;          // vertex -> faces (CSR)
  std::vector<Index> ef_offset, ef;          // edge -> faces (CSR)
  std::vector<Index> edge_a, edge_b;         // endpoints, edge_a < edge_b
  std::vector<Index> face_edge;              // (3 * n_faces)
};

// Throws std::invalid_argument unless every index lies in [0, n_vertices) and no face repeats a
// vertex.
void check_faces(const Index* faces, std::size_t n_faces, std::size_t n_vertices);

Adjacency build_adjacency(const Index* faces, std::size_t n_faces, std::size_t n_vertices);

// ---- face_geometry.cpp -----------------------------------------------------------------------

// Per candidate face, the filter's steps 1-2 (see crustmesh.filtering): flat[f] = 1 when f
// repeats a vertex or its area is below 1e-12 of its longest edge squared; alive[f] = 1 when
// the largest (all_vertices: smallest) |cos| between its normal and its vertices' pole vectors
// reaches cos_limit (a vertex with a NaN pole vector does not count; none left counts as 1);
// cost[f] = R / h + 2 (1 - min |cos|), R the circumradius and h the mean over its vertices of
// the shortest edge of a non-flat face there; span[f] = the longest edge of f over the largest
// spacing of its vertices, a vertex's spacing being its third shortest distinct edge of a
// non-flat face (its longest when it has fewer). Flat faces have alive 0, cost 0 and span 0.
struct FaceGeometry {
  std::vector<std::uint8_t> flat, alive;  // (n_faces)
  std::vector<double> cost, span;         // (n_faces)
};
FaceGeometry face_geometry(const double* points, std::size_t n_vertices, const Index* faces,
                           std::size_t n_faces, const double* normals, double cos_limit,
                           bool all_vertices);

// ---- folds.cpp -------------------------------------------------------------------------------

// The vertices, ascending, of the faces that face away (by more than 90 degrees) from the
// area-weighted normal at one of their corners: the seeds of the small-handle search.
std::vector<Index> fold_vertices(const double* points, std::size_t n_vertices, const Index* faces,
                                 std::size_t n_faces);

// ---- umbrella.cpp ----------------------------------------------------------------------------

// Per-corner tangent-plane wedges: for corner k of face f at vertex v = faces[3f + k], the angle
// of the next vertex (start) and the counter-clockwise span to the other one, in the plane
// perpendicular to normals[v]. span is NaN where the projection degenerates.
struct Wedges {
  std::vector<double> start, span;  // (3 * n_faces)
  std::vector<std::uint8_t> flipped;  // 1 when the ccw order is (v, next-next, next)
};
Wedges corner_wedges(const double* points, const double* normals, const Adjacency& adj);

// One umbrella per vertex from the alive faces: the cycle of corner wedges around the vertex that
// winds once and minimises the sum of cost * span. in_umbrella[3f + k] = 1 when the umbrella of
// faces[3f + k] contains f; has_umbrella[v] = 1 when v got one.
struct Umbrellas {
  std::vector<std::uint8_t> in_umbrella;  // (3 * n_faces)
  std::vector<std::uint8_t> has_umbrella; // (n_vertices)
};
Umbrellas select_umbrellas(const Adjacency& adj, const Wedges& wedges,
                           const std::uint8_t* alive, const double* cost);

// ---- manifold.cpp ----------------------------------------------------------------------------

// Removes alive, unprotected faces at sharp edges (one alive face, or all alive faces within a
// wedge narrower than wedge_rad) until none is left. Returns the number removed; updates alive.
std::size_t prune_sharp_edges(const double* points, const Adjacency& adj, std::uint8_t* alive,
                              const std::uint8_t* protect, double wedge_rad);

// Walks the outside of the alive complex from the seeds (face, side): side 0 means the face's
// stored order has the outward normal. visited[2f + side] = 1 for every reached (face, side).
std::vector<std::uint8_t> outer_walk(const double* points, const Adjacency& adj,
                                     const std::uint8_t* alive, const std::vector<Index>& seeds);

// For every vertex-connected component of the alive faces, a seed (face, side) whose side faces
// the unbounded region: the first face a line parallel to +x meets coming from +infinity.
std::vector<Index> outside_seeds(const double* points, const Adjacency& adj,
                                 const std::uint8_t* alive, const std::uint8_t* flip);

// Adds candidate faces (in the given order) to in_mesh whenever every corner keeps a valid
// partial fan: edges in at most two faces, wedges not overlapping, a fan closes only when it is
// the vertex's only fan. Returns the number added.
std::size_t greedy_complete(const Adjacency& adj, const Wedges& wedges, std::uint8_t* in_mesh,
                            const std::vector<Index>& order, int max_passes);

// Removes faces until: every edge in at most two faces, every vertex a single fan, and every
// vertex-connected component consistently orientable. flip[f] = 1 where the stored order must be
// reversed for a consistent, outward (ray-tested) orientation. Returns removal counts
// {edge, vertex, orientation}; state[f] gets kEdge / kVertex / kOrientation for each removal.
std::array<std::size_t, 3> cleanup_and_orient(const double* points, const Adjacency& adj,
                                              std::uint8_t* in_mesh, const double* cost,
                                              std::vector<std::uint8_t>& flip,
                                              std::int8_t* state);

// ---- manifold_pipeline.cpp -------------------------------------------------------------------

struct FilterOptions {
  double sharp_wedge_rad = 0.0;  // <= 0 turns the sharp-edge pruning off
  int outer_sheet = 1;  // 0 off, 1 remove the inner candidates, 2 only rank them last
  int max_passes = 4;
};

struct FilterOutput {
  std::vector<std::int8_t> state;          // (n_faces)
  std::vector<std::uint8_t> flip;          // (n_faces) reverse the stored order when 1
  std::vector<std::int8_t> votes;          // (n_faces) umbrellas containing the face
  std::vector<std::uint8_t> has_umbrella;  // (n_vertices)
  std::size_t n_completed_faces = 0, n_completion_groups = 0, n_boundary_edges = 0;
  std::vector<std::pair<std::string, double>> timings;
};

// The whole filter after the normal test: see the Python module `crustmesh.filtering`.
FilterOutput run_filter(const double* points, std::size_t n_vertices, const Index* faces,
                        std::size_t n_faces, const double* normals, const double* cost,
                        const std::uint8_t* alive_in, const FilterOptions& options);

// Cleanup only (dedupe, cleanup_and_orient) of a face set: state and flip as in run_filter.
FilterOutput run_cleanup(const double* points, std::size_t n_vertices, const Index* faces,
                         std::size_t n_faces, const double* cost);

// ---- manifold_holes.cpp ----------------------------------------------------------------------

struct HoleFill {
  std::vector<Index> faces;  // (3 * k) new faces, oriented against their loop
  std::size_t n_loops = 0;   // closed boundary loops of at most max_edges edges
  std::size_t n_filled = 0;  // loops triangulated
};

// Closes every boundary loop of at most max_edges edges of an oriented manifold face set with the
// minimum-area triangulation of the loop that adds no edge already present.
HoleFill fill_holes(const double* points, std::size_t n_vertices, const Index* faces,
                    std::size_t n_faces, std::size_t max_edges);

// Whether triangles a and b (vertex indices into row-major (n, 3) points, neither with collinear
// corners) intersect beyond what their shared vertices explain, as
// Polygon_mesh_processing::self_intersections decides (exact predicates).
bool faces_cross(const double* points, const std::array<Index, 3>& a,
                 const std::array<Index, 3>& b);

// For each query triangle (none with collinear corners), 1 when it crosses one of the faces
// (exact predicates, CGAL's notion of a self-intersection: a shared edge or vertex alone is none).
std::vector<std::uint8_t> crossing_faces(const double* points, const Index* faces,
                                         std::size_t n_faces, const Index* queries,
                                         std::size_t n_queries);

}  // namespace filtering
}  // namespace crustmesh
