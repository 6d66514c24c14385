// See obb_fit.h.
#include "tessera/geometry/obb_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tessera {

void symmetricEigen(const Mat3<double>& input, Vec3d& values, Mat3<double>& vectors,
                    double tolerance) {
  double a[3][3], v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[r][c] = 0.5 * (input[r][c] + input[c][r]);
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    // Off-diagonal mass below tolerance² of the diagonal's: eigenvectors to ~tolerance (an
    // OBB needs only some orthonormal frame; a closer fit just makes a tighter box).
    if (off <= tolerance * tolerance * diag || off == 0) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        // The rotation in the (p, q) plane that zeroes a[p][q]: tan 2θ = 2 a_pq / (a_qq − a_pp),
        // t = tan θ the smaller root (Golub & Van Loan 8.4.2).
        const double tau = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (tau >= 0 ? 1 : -1) / (std::abs(tau) + std::sqrt(1 + tau * tau));
        const double c = 1 / std::sqrt(1 + t * t), s = t * c;
        for (int k = 0; k < 3; ++k) {  // A ← Jᵀ A J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {  // V ← V J (columns are the eigenvectors)
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return a[i][i] > a[j][j]; });
  Vec3d rows[3];
  for (int i = 0; i < 3; ++i) {
    values[i] = a[order[i]][order[i]];
    rows[i] = normalize(Vec3d{v[0][order[i]], v[1][order[i]], v[2][order[i]]});
  }
  rows[2] = normalize(cross(rows[0], rows[1]));  // right-handed and exactly orthogonal
  rows[1] = cross(rows[2], rows[0]);
  vectors = Mat3<double>::fromRows(rows[0], rows[1], rows[2]);
}

Obbd fitObb(std::span<const Vec3d> points) {
  if (points.empty()) return {};
  Vec3d mean{0, 0, 0};
  for (const Vec3d& p : points) mean = mean + p;
  mean = mean / double(points.size());
  double c[3][3] = {};
  for (const Vec3d& p : points) {
    const Vec3d d = p - mean;
    const double e[3] = {d.x, d.y, d.z};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) c[r][k] += e[r] * e[k];
  }
  Mat3<double> cov;
  for (int r = 0; r < 3; ++r) cov[r] = Vec3d{c[r][0], c[r][1], c[r][2]};
  Vec3d values;
  Mat3<double> axes;
  symmetricEigen(cov, values, axes);
  return fitObbToAxes(axes, points);
}

Obbd fitObbToAxes(const Mat3<double>& axes, std::span<const Vec3d> points) {
  Obbd box;
  if (points.empty()) return box;
  Vec3d lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           std::numeric_limits<double>::infinity()};
  Vec3d hi = -lo;
  for (const Vec3d& p : points) {
    const Vec3d q{dot(axes[0], p), dot(axes[1], p), dot(axes[2], p)};
    lo = min(lo, q);
    hi = max(hi, q);
  }
  for (int i = 0; i < 3; ++i) box.axis[i] = axes[i];
  const Vec3d mid = (lo + hi) * 0.5;
  box.center = axes[0] * mid.x + axes[1] * mid.y + axes[2] * mid.z;
  box.extent = (hi - lo) * 0.5;
  return box;
}

}  // namespace tessera
