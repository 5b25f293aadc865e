#include "mesh_decimation.hpp"

#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

namespace crustmesh {

std::size_t decimate_mesh(TriangleMesh& mesh, std::size_t target_vertices) {
  namespace SMS = CGAL::Surface_mesh_simplification;
  const std::size_t before = mesh.number_of_vertices();
  if (target_vertices >= before) return 0;
  // On a closed mesh E = 3 (V - chi), chi = V - E + F: stop at the edge count of the target.
  const long chi = static_cast<long>(mesh.number_of_vertices()) -
                   static_cast<long>(mesh.number_of_edges()) +
                   static_cast<long>(mesh.number_of_faces());
  const long target_edges = std::max(6L, 3 * (static_cast<long>(target_vertices) - chi));
  SMS::Count_stop_predicate<TriangleMesh> stop(static_cast<std::size_t>(target_edges));
  SMS::Bounded_normal_change_placement<SMS::LindstromTurk_placement<TriangleMesh>> placement;
  SMS::edge_collapse(mesh, stop,
                     CGAL::parameters::get_cost(SMS::LindstromTurk_cost<TriangleMesh>())
                         .get_placement(placement));
  return before - mesh.number_of_vertices();
}

}  // namespace crustmesh
