// Connected pieces of a triangle mesh, vertices sharing a face being connected: the native core
// of crustmesh._components.vertex_components.
#pragma once

#include <cstdint>
#include <vector>

namespace crustmesh {

// (n,) component label of each vertex of K faces (rows of 3 indices in [0, n), repeats allowed;
// the caller checks the range), a vertex in no face being a component of its own. Labels are
// numbered in the order of each component's smallest vertex, as SciPy's connected_components
// numbers them.
std::vector<std::int32_t> vertex_components(const std::int64_t* faces, std::size_t n_faces,
                                            std::size_t n);

}  // namespace crustmesh
