// Back-face tests in world and screen space agree — seed 000 "Back-Face Culling", seed 004.
#include "tessera/visibility/backface.h"

#include <gtest/gtest.h>

#include <random>

namespace tessera {
namespace {

TEST(Backface, HandTriangleFacingTheEye) {
  // Counter-clockwise seen from +z: normal +z.
  Vec3f a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_FALSE(isBackFacing(a, b, c, Vec3f{0, 0, 5}));
  EXPECT_TRUE(isBackFacing(a, b, c, Vec3f{0, 0, -5}));
  EXPECT_TRUE(isBackFacing(a, b, c, Vec3f{3, 3, 0}));  // edge-on counts as back
  // On a y-down image, (0,0) → (1,0) → (0,1) goes right then down: clockwise as displayed.
  EXPECT_LT(signedScreenArea({0, 0}, {1, 0}, {0, 1}), 0);
  EXPECT_TRUE(isBackFacingScreen({0, 0}, {1, 0}, {0, 1}, ImageWinding::kCounterClockwise));
  EXPECT_FALSE(isBackFacingScreen({0, 0}, {1, 0}, {0, 1}, ImageWinding::kClockwise));
  EXPECT_FLOAT_EQ(signedScreenArea({0, 0}, {0, 1}, {1, 0}), 0.5f);
}

TEST(Backface, NonMirroringCameraShowsFrontFacesCounterClockwise) {
  Camera cam = Camera::perspective(1.0f, 1.0f, 0.5f, 100.0f);
  cam.lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, FrameHandedness::kLeftHanded);
  EXPECT_EQ(cam.frontFaceWinding(), ImageWinding::kCounterClockwise);
  Vec3f a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};  // front-facing toward +z, where the eye is
  Vec3f pa = cam.project(a), pb = cam.project(b), pc = cam.project(c);
  EXPECT_GT(pb.x, pa.x);  // world +x is on the image's right: not mirrored
  EXPECT_GT(signedScreenArea({pa.x, pa.y}, {pb.x, pb.y}, {pc.x, pc.y}), 0);
  // The seed's right-handed frame mirrors: the same triangle is clockwise on the image.
  cam.lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, FrameHandedness::kRightHanded);
  EXPECT_EQ(cam.frontFaceWinding(), ImageWinding::kClockwise);
  pa = cam.project(a), pb = cam.project(b), pc = cam.project(c);
  EXPECT_LT(pb.x, pa.x);
  EXPECT_LT(signedScreenArea({pa.x, pa.y}, {pb.x, pb.y}, {pc.x, pc.y}), 0);
}

TEST(Backface, WorldAndScreenTestsAgreeOnRandomTriangles) {
  std::mt19937 rng(12111);
  std::uniform_real_distribution<float> u(-1, 1);
  int tested = 0, back = 0;
  for (ProjectionKind kind : {ProjectionKind::kPerspective, ProjectionKind::kOrthographic}) {
    for (FrameHandedness h : {FrameHandedness::kRightHanded, FrameHandedness::kLeftHanded}) {
      for (int k = 0; k < 20; ++k) {
        Camera cam = kind == ProjectionKind::kPerspective
                         ? Camera::perspective(-0.8f, 1.1f, -0.6f, 0.9f, 0.5f, 200.0f)
                         : Camera::orthographic(-8, 9, -7, 6, 0.5f, 200.0f);
        Vec3f eye = Vec3f{u(rng), u(rng), u(rng)} * 20.0f;
        cam.lookAt(eye, eye + Vec3f{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, h);
        cam.setImageSize(640, 480);
        for (int i = 0; i < 200; ++i) {
          Vec3f centre = cam.cameraToWorld({u(rng) * 3, u(rng) * 3, 8 + 4 * u(rng)});
          Vec3f a = centre + Vec3f{u(rng), u(rng), u(rng)} * 2.0f;
          Vec3f b = centre + Vec3f{u(rng), u(rng), u(rng)} * 2.0f;
          Vec3f c = centre + Vec3f{u(rng), u(rng), u(rng)} * 2.0f;
          Vec3f n = normalize(cross(b - a, c - a));
          Vec3f view =
              kind == ProjectionKind::kPerspective ? normalize(cam.eye() - a) : -cam.direction();
          if (std::abs(dot(n, view)) < 0.05f || length(cross(b - a, c - a)) < 0.05f) continue;
          Vec3f pa = cam.project(a), pb = cam.project(b), pc = cam.project(c);
          bool world = isBackFacing(a, b, c, cam);
          bool screen =
              isBackFacingScreen({pa.x, pa.y}, {pb.x, pb.y}, {pc.x, pc.y}, cam.frontFaceWinding());
          ASSERT_EQ(world, screen) << "triangle " << i;
          ++tested;
          back += world;
        }
      }
    }
  }
  EXPECT_GT(tested, 10000);
  EXPECT_GT(back, tested / 3);
  EXPECT_LT(back, tested * 2 / 3);
}

}  // namespace
}  // namespace tessera
