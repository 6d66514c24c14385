// Fitting an oriented box to points — seed 002 §10 (OBB trees: the box axes are the
// eigenvectors of the covariance matrix of the points, the extents the range of their
// projections). Used by the OBB trees of the collision module.
#pragma once

#include <span>

#include "tessera/core/mat.h"
#include "tessera/geometry/obb.h"

namespace tessera {

// Eigenvalues (descending) and unit eigenvectors (rows of `vectors`, right-handed) of a
// symmetric 3 × 3 matrix, by cyclic Jacobi rotations (converges quadratically; stops when
// the off-diagonal part is `tolerance` of the diagonal in norm, or after 50 sweeps).
void symmetricEigen(const Mat3<double>& a, Vec3d& values, Mat3<double>& vectors,
                    double tolerance = 1e-10);

// The box whose axes are the eigenvectors of the covariance of `points` (about their mean)
// and whose extents just hold them. Empty for no points; a degenerate point set (collinear,
// coplanar, one point) gives zero extents along the missing directions.
Obbd fitObb(std::span<const Vec3d> points);

// The smallest box with the given axes (rows of `axes`, orthonormal) that holds `points`;
// empty for no points.
Obbd fitObbToAxes(const Mat3<double>& axes, std::span<const Vec3d> points);

}  // namespace tessera
