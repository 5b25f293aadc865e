// The edges of a triangle mesh from its half-edges, and the fans around its vertices: the
// combinatorial core of crustmesh.quality.mesh_topology.
#pragma once

#include <cstdint>
#include <vector>

namespace crustmesh {

// Half-edge h = 3 f + j of face f runs faces[f][j] -> faces[f][(j + 1) % 3].
struct EdgeTable {
  std::vector<std::int64_t> edge_of_half;  // (3K,) edge id of each half-edge
  std::vector<std::int64_t> edges;         // (E, 2) lo < hi, in lexicographic order
  std::vector<std::int64_t> count;         // (E,) half-edges on the edge
  std::vector<std::int64_t> first_half;    // (E,) its smallest half-edge
  std::vector<std::int64_t> twin;          // (3K,) the other half-edge of a 2-face edge, else -1
  std::int64_t n_misoriented = 0;      // 2-face edges whose two faces traverse them the same way
  std::int64_t n_duplicate_faces = 0;  // faces whose vertex set repeats an earlier face's
};

// `faces` holds K rows of 3 distinct indices in [0, n) (the caller checks).
EdgeTable edge_table(const std::int64_t* faces, std::size_t n_faces, std::size_t n);

// Per vertex: 0 if no face uses it, 1 if its corners form one fan (a disk or a half-disk),
// 2 if more than one. Valid for a mesh whose 2-face edges are traversed in opposite directions
// and that has no edge in more than two faces; `twin` (3K,) as in EdgeTable, entries in
// [-1, 3K).
std::vector<std::int64_t> oriented_fans(const std::int64_t* faces, std::size_t n_faces,
                                        const std::int64_t* twin, std::size_t n);

}  // namespace crustmesh
