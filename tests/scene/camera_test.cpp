// Camera models against the seed's formulas — seed 002 §1.
#include "tessera/scene/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tessera {
namespace {

constexpr float kPi = 3.14159265358979f;

// A random camera: random eye, random orthonormal right-handed frame (or left-handed), random
// asymmetric viewport.
Camera randomCamera(std::mt19937& rng, ProjectionKind kind, FrameHandedness h) {
  std::uniform_real_distribution<float> u(-1, 1), pos(-20, 20);
  float n = 0.5f + 2 * (u(rng) + 1), f = n + 10 + 40 * (u(rng) + 1);
  float l = -1 - (u(rng) + 1), r = 0.5f + (u(rng) + 1), b = -0.8f - (u(rng) + 1) * 0.5f,
        t = 0.6f + (u(rng) + 1) * 0.7f;
  Camera cam = kind == ProjectionKind::kPerspective
                   ? Camera::perspective(l, r, b, t, n, f)
                   : Camera::orthographic(l * 5, r * 5, b * 5, t * 5, n, f);
  Vec3f eye{pos(rng), pos(rng), pos(rng)};
  Vec3f target = eye + Vec3f{u(rng), u(rng), u(rng)};
  cam.lookAt(eye, target, Vec3f{u(rng), u(rng), u(rng)}, h);
  cam.setImageSize(320 + static_cast<int>(100 * (u(rng) + 1)),
                   200 + static_cast<int>(50 * (u(rng) + 1)));
  return cam;
}

// A point with camera coordinates inside (mostly) a slightly enlarged frustum.
Vec3f randomPointNearFrustum(std::mt19937& rng, const Camera& c) {
  std::uniform_real_distribution<float> s(-0.3f, 1.3f);
  float z = c.nearDistance() + s(rng) * (c.farDistance() - c.nearDistance());
  z = std::max(z, 0.1f);
  float w = c.projection() == ProjectionKind::kPerspective ? z / c.nearDistance() : 1.0f;
  float x = (c.viewportLeft() + s(rng) * (c.viewportRight() - c.viewportLeft())) * w;
  float y = (c.viewportBottom() + s(rng) * (c.viewportTop() - c.viewportBottom())) * w;
  return c.cameraToWorld({x, y, z});
}

TEST(Camera, StandardCameraIsTheSeedsSpecialCase) {
  Camera c;
  EXPECT_EQ(c.eye(), (Vec3f{0, 0, 0}));
  EXPECT_EQ(c.left(), (Vec3f{1, 0, 0}));
  EXPECT_EQ(c.up(), (Vec3f{0, 1, 0}));
  EXPECT_EQ(c.direction(), (Vec3f{0, 0, 1}));
  EXPECT_EQ(c.handedness(), FrameHandedness::kRightHanded);
  EXPECT_EQ(c.viewMatrix(), Mat4f::identity());
  // lookAt along +z with y up reproduces the standard frame.
  Camera d;
  d.lookAt({0, 0, 0}, {0, 0, 5}, {0, 1, 0});
  EXPECT_NEAR(length(d.left() - Vec3f{1, 0, 0}), 0, 1e-6);
  EXPECT_NEAR(length(d.up() - Vec3f{0, 1, 0}), 0, 1e-6);
}

TEST(Camera, FovConstructorGivesSymmetricViewport) {
  Camera c = Camera::perspective(kPi / 2, 2.0f, 1.0f, 100.0f);
  EXPECT_NEAR(c.viewportTop(), 1.0f, 1e-6);
  EXPECT_NEAR(c.viewportBottom(), -1.0f, 1e-6);
  EXPECT_NEAR(c.viewportRight(), 2.0f, 1e-6);
  EXPECT_NEAR(c.viewportLeft(), -2.0f, 1e-6);
}

TEST(Camera, ViewMatrixIsRTransposeOfXMinusE) {
  std::mt19937 rng(12111);
  std::uniform_real_distribution<float> u(-30, 30);
  for (FrameHandedness h : {FrameHandedness::kRightHanded, FrameHandedness::kLeftHanded}) {
    Camera c = randomCamera(rng, ProjectionKind::kPerspective, h);
    EXPECT_EQ(c.handedness(), h);
    for (int i = 0; i < 200; ++i) {
      Vec3f x{u(rng), u(rng), u(rng)};
      Vec3f y = c.worldToCamera(x);
      // Seed: y_i = U_i · (X − E).
      EXPECT_NEAR(y.x, dot(c.left(), x - c.eye()), 1e-3);
      EXPECT_NEAR(y.y, dot(c.up(), x - c.eye()), 1e-3);
      EXPECT_NEAR(y.z, dot(c.direction(), x - c.eye()), 1e-3);
      Vec3f ym = transformPoint(c.viewMatrix(), x);
      EXPECT_NEAR(length(ym - y), 0, 1e-3);
      EXPECT_NEAR(length(c.cameraToWorld(y) - x), 0, 1e-3);
    }
  }
}

TEST(Camera, ProjectionMatrixEqualsSeedFormulasOnRandomPoints) {
  std::mt19937 rng(2024);
  for (ProjectionKind kind : {ProjectionKind::kPerspective, ProjectionKind::kOrthographic}) {
    for (DepthRange depth : {DepthRange::kStandard, DepthRange::kReversed}) {
      for (int k = 0; k < 10; ++k) {
        Camera c = randomCamera(rng, kind, FrameHandedness::kRightHanded);
        c.setDepthRange(depth);
        float n = c.nearDistance(), f = c.farDistance(), l = c.viewportLeft(),
              r = c.viewportRight(), b = c.viewportBottom(), t = c.viewportTop();
        for (int i = 0; i < 100; ++i) {
          Vec3f x = randomPointNearFrustum(rng, c);
          Vec3f y = c.worldToCamera(x);
          // The seed's explicit formulas (computed in double).
          double xs, ys, zs;
          if (kind == ProjectionKind::kPerspective) {
            double w = double(y.z) / n;  // the seed's w = z/n
            xs = 2.0 / (double(r) - l) * (double(y.x) - (double(r) + l) * y.z / (2.0 * n)) / w;
            ys = 2.0 / (double(t) - b) * (double(y.y) - (double(t) + b) * y.z / (2.0 * n)) / w;
            zs = double(f) / (double(f) - n) * (1 - n / double(y.z));
          } else {
            xs = 2.0 / (double(r) - l) * (y.x - (double(r) + l) / 2);
            ys = 2.0 / (double(t) - b) * (y.y - (double(t) + b) / 2);
            zs = (double(y.z) - n) / (double(f) - n);
          }
          if (depth == DepthRange::kReversed) zs = 1 - zs;
          Vec4f h = c.viewProjectionMatrix() * Vec4f(x, 1.0f);
          Vec3f ndc{h.x / h.w, h.y / h.w, h.z / h.w};
          if (kind == ProjectionKind::kPerspective) {
            EXPECT_NEAR(h.w, y.z, 1e-3 * std::abs(y.z));
          }
          EXPECT_NEAR(ndc.x, xs, 2e-3);
          EXPECT_NEAR(ndc.y, ys, 2e-3);
          EXPECT_NEAR(ndc.z, zs, 2e-3);
          Vec3f e = c.toNdc(x);
          EXPECT_NEAR(e.x, xs, 2e-3);
          EXPECT_NEAR(e.y, ys, 2e-3);
          EXPECT_NEAR(e.z, zs, 2e-3);
        }
      }
    }
  }
}

TEST(Camera, DepthIsZeroAtNearOneAtFarAndReversed) {
  std::mt19937 rng(7);
  for (ProjectionKind kind : {ProjectionKind::kPerspective, ProjectionKind::kOrthographic}) {
    Camera c = randomCamera(rng, kind, FrameHandedness::kRightHanded);
    Vec3f pn = c.cameraToWorld({0.1f, -0.05f, c.nearDistance()});
    Vec3f pf = c.cameraToWorld({0.3f, 0.2f, c.farDistance()});
    EXPECT_NEAR(c.project(pn).z, 0.0f, 1e-4);
    EXPECT_NEAR(c.project(pf).z, 1.0f, 1e-4);
    EXPECT_NEAR(transformPoint(c.viewProjectionMatrix(), pn).z, 0.0f, 1e-4);
    EXPECT_NEAR(transformPoint(c.viewProjectionMatrix(), pf).z, 1.0f, 1e-4);
    c.setDepthRange(DepthRange::kReversed);
    EXPECT_NEAR(c.project(pn).z, 1.0f, 1e-4);
    EXPECT_NEAR(c.project(pf).z, 0.0f, 1e-4);
    EXPECT_NEAR(transformPoint(c.viewProjectionMatrix(), pn).z, 1.0f, 1e-4);
    EXPECT_NEAR(transformPoint(c.viewProjectionMatrix(), pf).z, 0.0f, 1e-4);
  }
}

TEST(Camera, ScreenMappingPutsViewportEdgesOnPixelEdgesAndRowsDown) {
  Camera c = Camera::perspective(-1, 1, -1, 1, 1, 10);
  c.setImageSize(4, 2);
  // Top-left corner of the viewport (x′ = −1, y′ = +1) is pixel position (0, 0); bottom-right
  // (x′ = 1, y′ = −1) is (Sx, Sy).
  Vec3f tl = c.project({-2, 2, 2});
  EXPECT_NEAR(tl.x, 0, 1e-5);
  EXPECT_NEAR(tl.y, 0, 1e-5);
  Vec3f br = c.project({2, -2, 2});
  EXPECT_NEAR(br.x, 4, 1e-5);
  EXPECT_NEAR(br.y, 2, 1e-5);
  // The centre of pixel (1, 0) is x″ = 1.5, y″ = 0.5: x′ = −0.25, y′ = 0.5.
  Ray ray = c.pickRay(1.5f, 0.5f);
  Vec3f hit = ray.at(1.0f / ray.direction.z);  // the point at z = 1
  EXPECT_NEAR(hit.x, -0.25f, 1e-5);
  EXPECT_NEAR(hit.y, 0.5f, 1e-5);
  // Relation to the seed's (S−1) mapping: x″ − Sx/2 = (x_seed + ½ − Sx/2)·Sx/(Sx − 1).
  for (float xp : {-1.0f, -0.3f, 0.0f, 0.7f, 1.0f}) {
    float seed = (4 - 1) * (xp + 1) / 2;
    float ours = c.project({xp * 2, 0, 2}).x;
    EXPECT_NEAR(ours - 2, (seed + 0.5f - 2) * 4 / 3, 1e-5);
  }
}

TEST(Camera, PickRayOfProjectedPointPassesThroughIt) {
  std::mt19937 rng(99);
  for (ProjectionKind kind : {ProjectionKind::kPerspective, ProjectionKind::kOrthographic}) {
    for (FrameHandedness h : {FrameHandedness::kRightHanded, FrameHandedness::kLeftHanded}) {
      for (int k = 0; k < 10; ++k) {
        Camera c = randomCamera(rng, kind, h);
        for (int i = 0; i < 100; ++i) {
          Vec3f x = randomPointNearFrustum(rng, c);
          Vec3f p = c.project(x);
          Ray ray = c.pickRay(p.x, p.y);
          EXPECT_NEAR(length(ray.direction), 1.0f, 1e-5);
          // Distance from X to the ray's line, and X ahead of the origin.
          Vec3f v = x - ray.origin;
          float along = dot(v, ray.direction);
          // Ahead of the eye (perspective); for orthographic the point may lie before the near
          // plane (negative t), at signed distance z − n along D.
          if (kind == ProjectionKind::kPerspective) {
            EXPECT_GT(along, 0);
          } else {
            EXPECT_NEAR(along, c.worldToCamera(x).z - c.nearDistance(), 1e-3f * (1 + length(v)));
          }
          float dist = length(v - ray.direction * along);
          EXPECT_LT(dist, 1e-4f * (1 + length(v)));
          if (kind == ProjectionKind::kPerspective) {
            EXPECT_EQ(ray.origin, c.eye());
          } else {
            EXPECT_NEAR(c.worldToCamera(ray.origin).z, c.nearDistance(), 1e-3);
            EXPECT_NEAR(length(ray.direction - c.direction()), 0, 1e-6);
          }
        }
      }
    }
  }
}

TEST(Camera, FrustumPlanesClassifyLikeTheExplicitTest) {
  std::mt19937 rng(31337);
  int inside = 0, total = 0;
  for (ProjectionKind kind : {ProjectionKind::kPerspective, ProjectionKind::kOrthographic}) {
    for (FrameHandedness h : {FrameHandedness::kRightHanded, FrameHandedness::kLeftHanded}) {
      for (int k = 0; k < 10; ++k) {
        Camera c = randomCamera(rng, kind, h);
        Frustum fr = c.frustum();
        ASSERT_EQ(fr.count, 6u);
        for (const Plane& p : fr.planes) EXPECT_NEAR(length(p.normal), 1.0f, 1e-5);
        for (int i = 0; i < 300; ++i) {
          Vec3f x = randomPointNearFrustum(rng, c);
          Vec3f y = c.worldToCamera(x);
          float px = y.x, py = y.y;
          if (kind == ProjectionKind::kPerspective) {
            px = c.nearDistance() * y.x / y.z;
            py = c.nearDistance() * y.y / y.z;
          }
          bool explicit_inside = y.z >= c.nearDistance() && y.z <= c.farDistance() &&
                                 px >= c.viewportLeft() && px <= c.viewportRight() &&
                                 py >= c.viewportBottom() && py <= c.viewportTop();
          // Skip points within float noise of a plane.
          float margin = 1e-3f * (1 + length(x));
          bool near_plane = false;
          for (const Plane& p : fr.planes) near_plane |= std::abs(p.signedDistance(x)) < margin;
          if (near_plane) continue;
          EXPECT_EQ(fr.contains(x), explicit_inside);
          inside += explicit_inside;
          ++total;
        }
      }
    }
  }
  EXPECT_GT(inside, total / 5);  // both cases are well represented
  EXPECT_LT(inside, total * 4 / 5);
}

}  // namespace
}  // namespace tessera
