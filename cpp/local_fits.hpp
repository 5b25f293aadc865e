// Local quadric fits to each sample's nearest neighbours (crustmesh.analysis's noise estimate
// and moving-least-squares projection). Per row: the neighbourhood, shifted to its first sample
// and divided by its reach, is rotated into the principal frame of its centred covariance (the
// smallest axis the height h), and h = a x^2 + b xy + c y^2 + d x + e y + f is fitted by least
// squares through the normal equations regularised by 1e-9 I.
#pragma once

#include <cstddef>
#include <cstdint>

namespace crustmesh {

// Row i's neighbours are index[i * k .. i * k + k), the first the sample itself, every index in
// [0, n_points); reach[i] >= 0 is the distance to its farthest neighbour (its unit of length, 1
// when 0). Writes rms[i], the fit's RMS residual over k - 6 degrees of freedom, and offset[3 i ..
// 3 i + 3), from the sample to the fit along the frame's normal, both in the points' units and
// 0 where reach[i] is 0. Needs k >= 7.
void quadric_fits(const double* points, const std::int64_t* index, const double* reach,
                  std::size_t m, std::size_t k, double* rms, double* offset);

// The same fit restricted to the neighbours within `radius` (in reach units) of the sample
// laterally (x^2 + y^2 < radius^2). Writes variance[i], the residual sum of squares over dof x
// (1 - 2 / (9 dof))^3 (dof = inside - 6; Wilson-Hilferty's median of chi2(dof) / dof), in squared
// units, NaN when dof < 4 or reach[i] is 0; and density[i], the inside count over the disc's
// area pi (radius reach[i])^2 (the reach taken as 1 when 0).
void cylinder_fits(const double* points, const std::int64_t* index, const double* reach,
                   std::size_t m, std::size_t k, double radius, double* variance,
                   double* density);

}  // namespace crustmesh
