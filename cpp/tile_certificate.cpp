// The per-facet loops of a tile's cocone certificate; the maths is in the docstring of
// crustmesh/tiles/_certify.py. Every expression is evaluated in the order the NumPy version
// evaluated it, with NumPy's NaN-propagating minimum and maximum, so the decisions are the same
// bit for bit.
#include "tile_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crustmesh {

namespace {

using V3 = std::array<double, 3>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Face opposite vertex k, counter-clockwise seen from outside (delaunay.opposite_faces).
constexpr int kOutward[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// np.einsum("ij,ij->i") sums a row as (x0 + x2) + x1; np.linalg.norm as (x0 + x1) + x2.
inline double dot(const V3& a, const V3& b) { return (a[0] * b[0] + a[2] * b[2]) + a[1] * b[1]; }
inline double norm(const V3& a) { return std::sqrt((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2]); }
inline V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline V3 row(const double* data, std::int64_t i) {
  return {data[3 * i], data[3 * i + 1], data[3 * i + 2]};
}
inline bool finite(const V3& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}
// np.minimum / np.maximum: NaN when either is NaN.
inline double np_min(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN()
                                        : (a < b ? a : b);
}
inline double np_max(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN()
                                        : (a > b ? a : b);
}

// One Delaunay facet and its dual Voronoi edge p + l d (l in [0, 1], or l >= 0 along the unit
// outer normal d of a ray).
struct Facet {
  std::array<std::int64_t, 3> v;
  V3 p, d;
  bool ray, broken;
};

Facet facet(const CertificateInput& in, std::size_t i) {
  const std::int64_t t = in.tet[i], k = in.face[i];
  Facet f;
  for (int j = 0; j < 3; ++j) f.v[j] = in.tetrahedra[4 * t + kOutward[k][j]];
  const std::int64_t other = in.neighbours[4 * t + k];
  f.ray = other < 0;
  f.p = row(in.centres, t);
  if (f.ray) {
    const V3 a = row(in.points, f.v[0]);
    const V3 u = sub(row(in.points, f.v[1]), a), w = sub(row(in.points, f.v[2]), a);
    V3 normal = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double length = norm(normal);
    for (double& x : normal) x /= length;
    f.d = normal;
  } else {
    f.d = sub(row(in.centres, other), f.p);
  }
  f.broken = !(finite(f.p) && finite(f.d));
  return f;
}

// +1 / -1 where `offset` lies in the open cone around +axis / -axis, else 0.
int cone_side(const V3& offset, const V3& axis, double sin_psi) {
  const double along = dot(offset, axis);
  const double limit = sin_psi * norm(offset);
  return along > limit ? 1 : (along < -limit ? -1 : 0);
}

// min of A l^2 + 2 B l + C over [a, b] (b may be inf); +inf where a > b.
double quad_min(double A, double B, double C, double a, double b) {
  const double at_a = (A * a + 2 * B) * a + C;
  const double at_b = std::isfinite(b) ? (A * b + 2 * B) * b + C
                                       : ((A < 0 || (A == 0 && B < 0)) ? -kInf : kInf);
  double best = np_min(at_a, at_b);
  const double vertex = -B / A;
  if (A > 0 && vertex > a && vertex < b) best = np_min(best, C - B * B / A);
  return a <= b ? best : kInf;
}

struct Quadratic {
  double A, B, C;
};

// A l^2 + 2 B l + C <= 0 where w + l d is in the cocone of axis a (half-angle asin(sin_psi)).
Quadratic cocone_quadratic(const V3& w, const V3& d, const V3& a, double sin_psi) {
  const double wa = dot(w, a), da = dot(d, a), s2 = sin_psi * sin_psi;
  return {da * da - s2 * dot(d, d), wa * da - s2 * dot(w, d), wa * wa - s2 * dot(w, w)};
}

// Where on the edge p + l d (l in [0, end]) the balls through v lie inside [lo, hi]; empty when
// the first end exceeds the second.
std::array<double, 2> known_interval(const V3& p, const V3& d, const V3& v, double end,
                                     const double* lo, const double* hi) {
  const V3 w = sub(p, v);
  const double ww = dot(w, w), wd = dot(w, d);
  double k0 = 0.0, k1 = end;
  for (int i = 0; i < 3; ++i) {
    const double d1 = d[(i + 1) % 3], d2 = d[(i + 2) % 3];
    const double A = d1 * d1 + d2 * d2;
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? lo[i] : hi[i];
      if (!std::isfinite(bound)) continue;
      const double e = side == 0 ? p[i] - bound : -(p[i] - bound);
      const double s = side == 0 ? d[i] : -d[i];
      const double B = wd - e * s, C = ww - e * e;
      const double disc = B * B - A * C;
      const double q = -(B + std::copysign(std::sqrt(np_max(disc, 0.0)), B));
      const double r1 = q / A, r2 = C / q;
      const double low = np_max(np_min(r1, r2), s > 0 ? -e / s : -kInf);
      const double high = np_min(np_max(r1, r2), s < 0 ? -e / s : kInf);
      const bool empty = disc < 0 || q == 0 || (s == 0 && e < 0) || std::isnan(low) ||
                         std::isnan(high);
      k0 = np_max(k0, low);
      k1 = empty ? -kInf : np_min(k1, high);
    }
  }
  return {k0, k1};
}

void push_sorted(std::vector<std::int64_t>& out, std::array<std::int64_t, 3> v) {
  std::sort(v.begin(), v.end());
  out.insert(out.end(), v.begin(), v.end());
}

}  // namespace

PoleSpread pole_spread(const CertificateInput& in, std::size_t n, const double* reach) {
  PoleSpread out{std::vector<double>(n, 0.0), std::vector<std::uint8_t>(2 * n, 0),
                 std::vector<std::uint8_t>(n, 0)};
  for (std::size_t i = 0; i < in.n_facets; ++i) {
    const Facet f = facet(in, i);
    if (f.broken) {
      for (std::int64_t v : f.v) out.bad[v] = 1;
      continue;
    }
    const double dd = dot(f.d, f.d);
    for (std::int64_t v : f.v) {
      const V3 w = sub(f.p, row(in.points, v));
      const V3 a = row(in.axis, v);
      const double wa = dot(w, a), da = dot(f.d, a), r = reach[v];
      double l0, l1;
      if (da == 0) {
        l0 = std::abs(wa) <= r ? -kInf : kInf;
        l1 = std::abs(wa) <= r ? kInf : -kInf;
      } else {
        const double x = (-r - wa) / da, y = (r - wa) / da;
        // np.sort: NaN last
        l0 = std::isnan(x) ? y : (std::isnan(y) ? x : std::min(x, y));
        l1 = std::isnan(x) ? x : (std::isnan(y) ? y : std::max(x, y));
      }
      l0 = np_max(l0, 0.0);
      l1 = np_min(l1, f.ray ? kInf : 1.0);
      if (f.ray) out.rays[2 * v + (da > 0 ? 0 : 1)] = 1;
      if (!(l0 <= l1)) continue;
      double side;
      if (!std::isfinite(l1)) {
        side = kInf;
      } else {
        const double ww = dot(w, w), wd = dot(w, f.d);
        side = -kInf;
        for (double e : {l0, l1}) {
          const double along = wa + e * da;
          const double s = std::sqrt(np_max(ww + 2 * e * wd + e * e * dd - along * along, 0.0));
          side = np_max(side, s);
        }
      }
      out.lateral[v] = np_max(out.lateral[v], side);
    }
  }
  return out;
}

Decisions decide_facets(const CertificateInput& in, std::size_t n, const DecisionInput& dec) {
  Decisions out;
  out.incomplete.assign(n, 0);
  const bool has_box = !(std::isnan(dec.lo[0]) || std::isnan(dec.lo[1]) ||
                         std::isnan(dec.lo[2]));
  for (std::size_t i = 0; i < in.n_facets; ++i) {
    const Facet f = facet(in, i);
    const bool owned = dec.core[*std::min_element(f.v.begin(), f.v.end())] != 0;
    if (f.broken) {
      out.n_flat += owned;
      continue;
    }
    // An edge misses the widened cocone exactly when both ends lie in one of its cones.
    std::array<bool, 3> touch, checking;
    bool all_touch = true, any_checking = false;
    for (int j = 0; j < 3; ++j) {
      const std::int64_t v = f.v[j];
      const V3 w = sub(f.p, row(in.points, v)), a = row(in.axis, v);
      const V3 far = f.ray ? f.d : V3{w[0] + f.d[0], w[1] + f.d[1], w[2] + f.d[2]};
      const int first = cone_side(w, a, dec.wide[v]);
      touch[j] = !(first != 0 && first == cone_side(far, a, dec.wide[v]));
      all_touch &= touch[j];
      checking[j] = touch[j] && dec.check[v] != 0;
      any_checking |= checking[j];
    }
    const bool deciding = owned && all_touch;
    if (owned && !all_touch) push_sorted(out.rejected, f.v);
    if (!deciding && !any_checking) continue;
    const double end = f.ray ? kInf : 1.0;
    const V3 first_vertex = row(in.points, f.v[0]);
    std::array<double, 2> k = {1.0, 0.0};
    if (has_box) k = known_interval(f.p, f.d, first_vertex, end, dec.lo.data(), dec.hi.data());
    for (std::int64_t v : f.v) {  // the hull of what each known box shows is on the whole edge
      if (!dec.has_extra[v]) continue;
      const auto e = known_interval(f.p, f.d, first_vertex, end, dec.extra_lo + 3 * v,
                                    dec.extra_hi + 3 * v);
      if (!(e[0] <= e[1])) continue;
      if (k[0] > k[1]) {
        k = e;
      } else {
        k = {np_min(k[0], e[0]), np_max(k[1], e[1])};
      }
    }
    const bool has_known = k[0] <= k[1];
    bool inside = deciding && has_known;
    const double before = has_known ? k[0] : end, after = has_known ? k[1] : end;
    for (int j = 0; j < 3; ++j) {
      const std::int64_t v = f.v[j];
      const V3 w = sub(f.p, row(in.points, v)), a = row(in.axis, v);
      if (inside) {
        const Quadratic small = cocone_quadratic(w, f.d, a, dec.narrow[v]);
        inside = dec.narrow[v] > 0 && quad_min(small.A, small.B, small.C, k[0], k[1]) <= 0;
      }
      if (checking[j]) {
        const Quadratic big = cocone_quadratic(w, f.d, a, dec.wide[v]);
        const bool ok = (before <= 0 || quad_min(big.A, big.B, big.C, 0.0, before) > 0) &&
                        (after >= end || quad_min(big.A, big.B, big.C, after, end) > 0);
        if (!ok) out.incomplete[v] = 1;
      }
    }
    if (deciding) push_sorted(inside ? out.accepted : out.uncertain, f.v);
  }
  return out;
}

}  // namespace crustmesh
