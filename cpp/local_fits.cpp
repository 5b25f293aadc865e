// Row by row, in chunks on TBB's threads: the frame from a cyclic Jacobi eigen-decomposition of
// the 3x3 covariance, the 6x6 normal equations accumulated in one pass over the neighbours and
// solved by Cholesky (they are positive definite: the regularisation bounds their smallest
// eigenvalue by 1e-9, far above the rounding of sums of at most a few thousand terms <= 1), the
// residual in a second pass.
#include "local_fits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "parallel.hpp"

namespace crustmesh {

namespace {

constexpr double kRegularisation = 1e-9;
constexpr double kPi = 3.14159265358979323846;

// Unit eigenvectors of the symmetric matrix a (overwritten) as the columns of v, ordered by
// increasing eigenvalue. Rotations are skipped once an off-diagonal entry no longer changes the
// diagonal's rounding, so the decomposition ends with an exactly diagonal matrix.
void symmetric_eigenvectors(double a[3][3], double v[3][3]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) v[r][c] = r == c ? 1.0 : 0.0;
  }
  constexpr int kPairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int sweep = 0; sweep < 50; ++sweep) {
    if (a[0][1] == 0.0 && a[0][2] == 0.0 && a[1][2] == 0.0) break;
    for (const auto& pair : kPairs) {
      const int p = pair[0], q = pair[1];
      const double apq = a[p][q];
      if (apq == 0.0) continue;
      const double g = 100.0 * std::abs(apq);
      if (std::abs(a[p][p]) + g == std::abs(a[p][p]) &&
          std::abs(a[q][q]) + g == std::abs(a[q][q])) {
        a[p][q] = a[q][p] = 0.0;
        continue;
      }
      const double theta = (a[q][q] - a[p][p]) / (2.0 * apq);
      const double t = std::abs(theta) > 1e150
                           ? 0.5 / theta
                           : std::copysign(1.0, theta) /
                                 (std::abs(theta) + std::sqrt(theta * theta + 1.0));
      const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c, tau = s / (1.0 + c);
      a[p][p] -= t * apq;
      a[q][q] += t * apq;
      a[p][q] = a[q][p] = 0.0;
      const int r = 3 - p - q;
      const double arp = a[r][p], arq = a[r][q];
      a[r][p] = a[p][r] = arp - s * (arq + arp * tau);
      a[r][q] = a[q][r] = arq + s * (arp - arq * tau);
      for (int i = 0; i < 3; ++i) {
        const double vp = v[i][p], vq = v[i][q];
        v[i][p] = vp - s * (vq + vp * tau);
        v[i][q] = vq + s * (vp - vq * tau);
      }
    }
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return a[i][i] < a[j][j]; });
  double sorted[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 3; ++c) sorted[i][c] = v[i][order[c]];
  }
  std::copy(&sorted[0][0], &sorted[0][0] + 9, &v[0][0]);
}

// Solves the symmetric positive definite 6x6 system a x = b in place (x in b) by Cholesky.
void cholesky_solve(double a[6][6], double b[6]) {
  for (int j = 0; j < 6; ++j) {
    double d = a[j][j];
    for (int p = 0; p < j; ++p) d -= a[j][p] * a[j][p];
    d = std::sqrt(d);
    a[j][j] = d;
    for (int i = j + 1; i < 6; ++i) {
      double s = a[i][j];
      for (int p = 0; p < j; ++p) s -= a[i][p] * a[j][p];
      a[i][j] = s / d;
    }
  }
  for (int i = 0; i < 6; ++i) {
    double s = b[i];
    for (int p = 0; p < i; ++p) s -= a[i][p] * b[p];
    b[i] = s / a[i][i];
  }
  for (int i = 5; i >= 0; --i) {
    double s = b[i];
    for (int p = i + 1; p < 6; ++p) s -= a[p][i] * b[p];
    b[i] = s / a[i][i];
  }
}

struct RowFit {
  double residual_squares;  // in reach units squared
  double height;            // the fit's height at the sample, in reach units
  double normal[3];         // the frame's smallest axis
  std::size_t inside;       // neighbours fitted
};

// The fit of one row's neighbours nearer than sqrt(radius2) to the sample laterally; `uvw` holds
// 3 k doubles of scratch.
RowFit fit_row(const double* points, const std::int64_t* row, std::size_t k, double scale,
               double radius2, double* uvw) {
  const double* origin = points + 3 * row[0];
  double mean[3] = {0.0, 0.0, 0.0};
  for (std::size_t j = 0; j < k; ++j) {
    const double* p = points + 3 * row[j];
    for (int c = 0; c < 3; ++c) {
      uvw[3 * j + c] = (p[c] - origin[c]) / scale;
      mean[c] += uvw[3 * j + c];
    }
  }
  for (double& c : mean) c /= static_cast<double>(k);
  double cov[3][3] = {};
  for (std::size_t j = 0; j < k; ++j) {
    const double d0 = uvw[3 * j] - mean[0], d1 = uvw[3 * j + 1] - mean[1],
                 d2 = uvw[3 * j + 2] - mean[2];
    cov[0][0] += d0 * d0;
    cov[0][1] += d0 * d1;
    cov[0][2] += d0 * d2;
    cov[1][1] += d1 * d1;
    cov[1][2] += d1 * d2;
    cov[2][2] += d2 * d2;
  }
  cov[1][0] = cov[0][1];
  cov[2][0] = cov[0][2];
  cov[2][1] = cov[1][2];
  double frame[3][3];
  symmetric_eigenvectors(cov, frame);
  double normal[6][6] = {}, rhs[6] = {};
  std::size_t inside = 0;
  for (std::size_t j = 0; j < k; ++j) {
    const double l0 = uvw[3 * j], l1 = uvw[3 * j + 1], l2 = uvw[3 * j + 2];
    const double h = l0 * frame[0][0] + l1 * frame[1][0] + l2 * frame[2][0];
    const double x = l0 * frame[0][1] + l1 * frame[1][1] + l2 * frame[2][1];
    const double y = l0 * frame[0][2] + l1 * frame[1][2] + l2 * frame[2][2];
    const bool in = x * x + y * y < radius2;
    uvw[3 * j] = in ? h : 0.0;
    uvw[3 * j + 1] = x;
    uvw[3 * j + 2] = y;
    if (!in) continue;
    ++inside;
    const double d[6] = {x * x, x * y, y * y, x, y, 1.0};
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c <= r; ++c) normal[r][c] += d[r] * d[c];
      rhs[r] += d[r] * h;
    }
  }
  for (int r = 0; r < 6; ++r) {
    normal[r][r] += kRegularisation;
    for (int c = 0; c < r; ++c) normal[c][r] = normal[r][c];
  }
  cholesky_solve(normal, rhs);
  double squares = 0.0;
  for (std::size_t j = 0; j < k; ++j) {
    const double x = uvw[3 * j + 1], y = uvw[3 * j + 2];
    if (!(x * x + y * y < radius2)) continue;
    const double r = uvw[3 * j] - (rhs[0] * x * x + rhs[1] * x * y + rhs[2] * y * y +
                                   rhs[3] * x + rhs[4] * y + rhs[5]);
    squares += r * r;
  }
  return RowFit{squares, rhs[5], {frame[0][0], frame[1][0], frame[2][0]}, inside};
}

// Calls body(i, fit, scale) for every row, in chunks of about 65,536 neighbours.
template <class Body>
void for_each_fit(const double* points, const std::int64_t* index, const double* reach,
                  std::size_t m, std::size_t k, double radius2, const Body& body) {
  const std::size_t chunk = std::max<std::size_t>(1, (std::size_t{1} << 16) / k);
  for_each_chunk(m, chunk, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<double> uvw(3 * k);
    for (std::size_t i = begin; i < end; ++i) {
      const double scale = reach[i] > 0.0 ? reach[i] : 1.0;
      body(i, fit_row(points, index + i * k, k, scale, radius2, uvw.data()), scale);
    }
  });
}

}  // namespace

void quadric_fits(const double* points, const std::int64_t* index, const double* reach,
                  std::size_t m, std::size_t k, double* rms, double* offset) {
  const double dof = static_cast<double>(k) - 6.0;
  for_each_fit(points, index, reach, m, k, std::numeric_limits<double>::infinity(),
               [&](std::size_t i, const RowFit& fit, double scale) {
                 const bool ok = reach[i] > 0.0;
                 rms[i] = ok ? std::sqrt(fit.residual_squares / dof) * scale : 0.0;
                 for (int c = 0; c < 3; ++c) {
                   offset[3 * i + c] = ok ? fit.height * scale * fit.normal[c] : 0.0;
                 }
               });
}

void cylinder_fits(const double* points, const std::int64_t* index, const double* reach,
                   std::size_t m, std::size_t k, double radius, double* variance,
                   double* density) {
  for_each_fit(points, index, reach, m, k, radius * radius,
               [&](std::size_t i, const RowFit& fit, double scale) {
                 const double dof = static_cast<double>(fit.inside) - 6.0;
                 const double median_chi2 = std::pow(1.0 - 2.0 / (9.0 * dof), 3);
                 variance[i] = dof >= 4.0 && reach[i] > 0.0
                                   ? fit.residual_squares / (dof * median_chi2) * scale * scale
                                   : std::numeric_limits<double>::quiet_NaN();
                 density[i] = static_cast<double>(fit.inside) /
                              (kPi * (radius * scale) * (radius * scale));
               });
}

}  // namespace crustmesh
