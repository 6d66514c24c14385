// Property tests for the core math: random inputs with fixed seeds, each checked against an
// independent formulation (matrix vs quaternion, explicit formula vs composed transform).
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "tessera/core/mat.h"
#include "tessera/core/quat.h"
#include "tessera/core/transform.h"

namespace tessera {
namespace {

std::mt19937 makeRng() {
  return std::mt19937(12111);
}

Vec3d randomVec(std::mt19937& rng, double scale = 1) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}
Quatd randomQuat(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Quatd{n(rng), n(rng), n(rng), n(rng)}.normalized();
}
void expectNear(const Vec3d& a, const Vec3d& b, double eps) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}
// q and −q are the same rotation.
void expectSameRotation(const Quatd& a, const Quatd& b, double eps) {
  double s = dot(a, b) < 0 ? -1 : 1;
  EXPECT_NEAR(a.w, s * b.w, eps);
  EXPECT_NEAR(a.x, s * b.x, eps);
  EXPECT_NEAR(a.y, s * b.y, eps);
  EXPECT_NEAR(a.z, s * b.z, eps);
}

TEST(Mat3, InverseTimesMatrixIsIdentity) {
  auto rng = makeRng();
  for (int i = 0; i < 200; ++i) {
    Mat3d a = Mat3d::fromRows(randomVec(rng), randomVec(rng), randomVec(rng));
    auto inv = inverse(a, 1e-6);
    if (!inv) continue;
    Mat3d p = a * *inv;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[r][c], r == c ? 1 : 0, 1e-8);
  }
}

TEST(Mat3, SingularMatrixHasNoInverse) {
  Mat3d a = Mat3d::fromRows({1, 2, 3}, {2, 4, 6}, {0, 1, 0});
  EXPECT_FALSE(inverse(a).has_value());
}

TEST(Mat4, InverseTimesMatrixIsIdentity) {
  auto rng = makeRng();
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 200; ++i) {
    Mat4d a;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) a[r][c] = u(rng);
    auto inv = inverse(a);
    ASSERT_TRUE(inv.has_value());
    Mat4d p = a * *inv;
    Mat4d q = *inv * a;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(p[r][c], r == c ? 1 : 0, 1e-7);
        EXPECT_NEAR(q[r][c], r == c ? 1 : 0, 1e-7);
      }
  }
}

TEST(Quat, RotateMatchesMatrix) {
  auto rng = makeRng();
  for (int i = 0; i < 500; ++i) {
    Quatd q = randomQuat(rng);
    Vec3d v = randomVec(rng, 10);
    expectNear(q.rotate(v), q.toMatrix() * v, 1e-12);
  }
}

TEST(Quat, AxisAngleRotatesAboutAxis) {
  // A quarter turn about z takes x to y (right-handed).
  Quatd q = Quatd::fromAxisAngle({0, 0, 1}, std::numbers::pi / 2);
  expectNear(q.rotate({1, 0, 0}), {0, 1, 0}, 1e-15);
  auto rng = makeRng();
  for (int i = 0; i < 200; ++i) {
    Vec3d axis = normalize(randomVec(rng));
    double angle = std::uniform_real_distribution<double>(0.01, 3.1)(rng);
    Quatd r = Quatd::fromAxisAngle(axis, angle);
    expectNear(r.rotate(axis), axis, 1e-12);  // the axis is fixed
    Vec3d a2;
    double ang2;
    r.toAxisAngle(a2, ang2);
    EXPECT_NEAR(ang2, angle, 1e-12);
    expectNear(a2, axis, 1e-12);
    // Rodrigues' formula as the independent reference.
    Vec3d v = randomVec(rng);
    Vec3d rod = v * std::cos(angle) + cross(axis, v) * std::sin(angle) +
                axis * (dot(axis, v) * (1 - std::cos(angle)));
    expectNear(r.rotate(v), rod, 1e-12);
  }
}

TEST(Quat, MatrixRoundTrip) {
  auto rng = makeRng();
  for (int i = 0; i < 500; ++i) {
    Quatd q = randomQuat(rng);
    expectSameRotation(Quatd::fromMatrix(q.toMatrix()), q, 1e-12);
  }
  // The branches of Shepperd's method: rotations by π about each axis (trace = −1).
  for (Vec3d axis : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}}) {
    Quatd q = Quatd::fromAxisAngle(axis, std::numbers::pi);
    expectSameRotation(Quatd::fromMatrix(q.toMatrix()), q, 1e-12);
  }
}

TEST(Quat, ProductComposesRotations) {
  auto rng = makeRng();
  for (int i = 0; i < 300; ++i) {
    Quatd a = randomQuat(rng), b = randomQuat(rng);
    Vec3d v = randomVec(rng);
    expectNear((a * b).rotate(v), a.rotate(b.rotate(v)), 1e-12);
    Mat3d m = a.toMatrix() * b.toMatrix();
    expectNear((a * b).toMatrix() * v, m * v, 1e-12);
  }
}

TEST(Quat, ConjugateIsInverseRotation) {
  auto rng = makeRng();
  for (int i = 0; i < 200; ++i) {
    Quatd q = randomQuat(rng);
    Vec3d v = randomVec(rng);
    expectNear(q.conjugate().rotate(q.rotate(v)), v, 1e-12);
    expectSameRotation(q * q.conjugate(), Quatd::identity(), 1e-12);
  }
}

TEST(Quat, LogExpRoundTrip) {
  auto rng = makeRng();
  for (int i = 0; i < 300; ++i) {
    Quatd q = randomQuat(rng);
    Quatd l = log(q);
    EXPECT_EQ(l.w, 0);
    expectSameRotation(exp(l), q, 1e-12);
  }
  expectSameRotation(exp(log(Quatd::identity())), Quatd::identity(), 0);
}

TEST(Quat, SlerpFollowsTheGreatArcAtConstantSpeed) {
  auto rng = makeRng();
  for (int i = 0; i < 100; ++i) {
    Vec3d axis = normalize(randomVec(rng));
    double angle = std::uniform_real_distribution<double>(0.1, 3.0)(rng);
    Quatd a = randomQuat(rng);
    Quatd b = a * Quatd::fromAxisAngle(axis, angle);
    for (double t : {0.0, 0.25, 0.5, 0.8, 1.0}) {
      // Independent reference: a rotated by t·angle about the relative axis.
      Quatd ref = a * Quatd::fromAxisAngle(axis, t * angle);
      expectSameRotation(slerp(a, b, t), ref, 1e-10);
      // Taking −b (same rotation) gives the same path: the shorter arc.
      expectSameRotation(slerp(a, b * -1.0, t), ref, 1e-10);
    }
  }
}

TEST(Quat, SquadInterpolatesEndpointsAndIsSmoothAtKeys) {
  auto rng = makeRng();
  std::vector<Quatd> keys;
  for (int i = 0; i < 4; ++i) keys.push_back(randomQuat(rng));
  for (size_t i = 1; i < keys.size(); ++i)
    if (dot(keys[i], keys[i - 1]) < 0) keys[i] = keys[i] * -1.0;
  Quatd s1 = squadControl(keys[0], keys[1], keys[2]);
  Quatd s2 = squadControl(keys[1], keys[2], keys[3]);
  expectSameRotation(squad(keys[1], s1, s2, keys[2], 0.0), keys[1], 1e-12);
  expectSameRotation(squad(keys[1], s1, s2, keys[2], 1.0), keys[2], 1e-12);
  // With all four keys equal to one rotation, squad stays there.
  Quatd q = keys[0];
  Quatd c = squadControl(q, q, q);
  for (double t : {0.1, 0.5, 0.9}) expectSameRotation(squad(q, c, c, q, t), q, 1e-12);
  // Result stays a unit quaternion.
  for (double t = 0; t <= 1; t += 0.1)
    EXPECT_NEAR(squad(keys[1], s1, s2, keys[2], t).norm2(), 1, 1e-9);
  // C¹ at the key: the one-sided derivatives at keys[2] from segment 1→2 and 2→3 agree.
  Quatd s3 = squadControl(keys[2], keys[3], keys[3]);
  double h = 1e-5;
  Quatd left = squad(keys[1], s1, s2, keys[2], 1 - h);
  Quatd right = squad(keys[2], s2, s3, keys[3], h);
  Quatd dl = log(left.conjugate() * keys[2]), dr = log(keys[2].conjugate() * right);
  // Angular velocities (log of the step / h) on both sides, O(1) in size, must agree to O(h).
  EXPECT_GT(std::abs(dl.x) + std::abs(dl.y) + std::abs(dl.z), 10 * h * 1e-3);
  EXPECT_NEAR(dl.x / h, dr.x / h, 1e-3);
  EXPECT_NEAR(dl.y / h, dr.y / h, 1e-3);
  EXPECT_NEAR(dl.z / h, dr.z / h, 1e-3);
}

TEST(Transform, CompositionMatchesMatrixProduct) {
  auto rng = makeRng();
  std::uniform_real_distribution<double> s(0.2, 3);
  for (int i = 0; i < 300; ++i) {
    Transformd a = Transformd::fromParts(randomQuat(rng), s(rng), randomVec(rng, 5));
    Transformd b = Transformd::fromParts(randomQuat(rng), s(rng), randomVec(rng, 5));
    Vec3d p = randomVec(rng, 4);
    // ⟨M1M2 ∣ M1T2 + T1⟩ applied once equals applying b then a.
    expectNear((a * b).applyPoint(p), a.applyPoint(b.applyPoint(p)), 1e-10);
    Mat4d m = a.toMatrix() * b.toMatrix();
    expectNear((a * b).applyPoint(p), transformPoint(m, p), 1e-10);
  }
}

TEST(Transform, CheapInverseMatchesGeneralInverse) {
  auto rng = makeRng();
  std::uniform_real_distribution<double> s(0.2, 3);
  for (int i = 0; i < 300; ++i) {
    Transformd a = Transformd::fromParts(randomQuat(rng), s(rng), randomVec(rng, 5));
    Transformd inv = a.inverse();
    auto general = inverse(a.toMatrix());
    ASSERT_TRUE(general);
    Vec3d p = randomVec(rng, 4);
    expectNear(inv.applyPoint(a.applyPoint(p)), p, 1e-10);
    expectNear(inv.applyPoint(p), transformPoint(*general, p), 1e-10);
    // ⟨R^T/s ∣ −R^T T/s⟩ term by term.
    EXPECT_NEAR(inv.scale, 1 / a.scale, 1e-15);
    expectNear(inv.translation, -(transpose(a.rotation) * a.translation) / a.scale, 1e-12);
  }
}

TEST(Transform, NormalsStayPerpendicularToSurfaces) {
  auto rng = makeRng();
  for (int i = 0; i < 100; ++i) {
    Transformd a = Transformd::fromParts(randomQuat(rng), 2.5, randomVec(rng, 5));
    Vec3d t0 = randomVec(rng), t1 = randomVec(rng);
    Vec3d n = cross(t0, t1);
    EXPECT_NEAR(dot(a.applyNormal(n), a.applyVector(t0)), 0, 1e-9);
    EXPECT_NEAR(dot(a.applyNormal(n), a.applyVector(t1)), 0, 1e-9);
  }
}

}  // namespace
}  // namespace tessera
