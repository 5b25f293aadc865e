// Merging nearly coincident polar balls: a greedy cover that keeps the larger balls and maps
// every other ball to a kept one nearby. Shared by the crust and the power crust, whose inputs
// (uniform tubes and spheres) give thousands of almost equal poles along a medial curve.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace crustmesh {

// For each ball (centre, squared radius d2, merge radius delta), the ball that replaces it:
// itself or a larger ball whose centre is within its merge radius, so that the replaced ball lies
// inside its replacement grown by the merge radius. A ball whose delta is not positive is kept.
std::vector<std::int64_t> merge_poles(const std::vector<std::array<double, 3>>& centre,
                                      const std::vector<double>& d2,
                                      const std::vector<double>& delta);

}  // namespace crustmesh
