// Plain 3-vectors and the circumcentre of a tetrahedron, shared by the pole, cocone, crust,
// power-crust and filtering kernels.
#pragma once

#include <array>
#include <cmath>

namespace crustmesh {

using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 scaled(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 row_of(const double* xyz, std::size_t i) {
  return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
}

// Circumcentre of the tetrahedron (a, b, c, d), computed relative to a so that the cancellation
// error of a sliver stays proportional to its size. False when the floating-point determinant is
// zero (no Voronoi vertex) or the centre is not finite.
inline bool circumcentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Vec3& out) {
  const Vec3 u = sub(b, a), v = sub(c, a), w = sub(d, a);
  const Vec3 vw = cross(v, w), wu = cross(w, u), uv = cross(u, v);
  const double det = dot(u, vw);
  if (det == 0.0) return false;
  const double uu = dot(u, u), vv = dot(v, v), ww = dot(w, w);
  const double scale = 0.5 / det;
  for (int k = 0; k < 3; ++k) out[k] = a[k] + (uu * vw[k] + vv * wu[k] + ww * uv[k]) * scale;
  return std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
}

}  // namespace crustmesh
