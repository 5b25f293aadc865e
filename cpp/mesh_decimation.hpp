// Decimation of a closed triangle mesh to a vertex count by CGAL's Surface_mesh_simplification
// (Lindstrom-Turk cost and placement: volume- and boundary-preserving quadric-type errors with no
// stored quadrics; placements that would flip a face normal are refused; every collapse satisfies
// the link condition, so the topology is kept).
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cstddef>

namespace crustmesh {

using MeshKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using TriangleMesh = CGAL::Surface_mesh<MeshKernel::Point_3>;

// Collapses edges of the closed triangle mesh, cheapest first, until it has at most
// about target_vertices vertices (or no collapse is allowed). Returns the number of vertices
// removed; removed elements stay marked until the caller collects the garbage.
std::size_t decimate_mesh(TriangleMesh& mesh, std::size_t target_vertices);

}  // namespace crustmesh
