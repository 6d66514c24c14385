// Automatic framing (docs/cli.md "render": 60% of the image height, +Z turned 30° about Y and
// 20° up, 40° field of view, near/far from bounds) against independent references: the image
// of a densely sampled sphere projected with Camera::project, hand-computed directions and clip
// distances, Camera::frustum.
#include "tessera/render/framing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace tessera {
namespace {

constexpr double kPi = std::numbers::pi;

struct ImageExtent {
  float x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  float width() const { return x1 - x0; }
  float height() const { return y1 - y0; }
};

// Projects 720 × 360 points of the sphere's surface (latitude-longitude grid in world axes,
// independent of the camera frame) and returns their pixel extent.
ImageExtent projectedSphere(const Camera& camera, const Sphere& s) {
  ImageExtent e;
  for (int j = 0; j <= 360; ++j) {
    double theta = -kPi / 2 + kPi * j / 360;
    for (int i = 0; i < 720; ++i) {
      double phi = 2 * kPi * i / 720;
      Vec3f p = s.center + Vec3f{float(std::cos(theta) * std::cos(phi)), float(std::sin(theta)),
                                 float(std::cos(theta) * std::sin(phi))} *
                               s.radius;
      Vec3f q = camera.project(p);
      e.x0 = std::min(e.x0, q.x);
      e.x1 = std::max(e.x1, q.x);
      e.y0 = std::min(e.y0, q.y);
      e.y1 = std::max(e.y1, q.y);
    }
  }
  return e;
}

void expectNear(const Vec3f& a, const Vec3f& b, float tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

const Sphere kBounds{{1.5f, -2, 3}, 2.5f};

TEST(Framing, BoundsFillSixtyPercentOfTheImageHeight) {
  for (auto [w, h] : {std::pair{1280, 720}, std::pair{640, 480}, std::pair{300, 300}}) {
    Expected<Camera> camera = frameBounds(kBounds, w, h);
    ASSERT_TRUE(camera) << camera.error();
    EXPECT_EQ(camera->imageWidth(), w);
    EXPECT_EQ(camera->imageHeight(), h);
    ImageExtent e = projectedSphere(*camera, kBounds);
    // On the optical axis the image is a disc: 60% of the height both ways, centred.
    EXPECT_NEAR(e.height() / float(h), 0.6f, 0.015f) << w << "x" << h;
    EXPECT_NEAR(e.width() / float(h), 0.6f, 0.015f) << w << "x" << h;
    Vec3f c = camera->project(kBounds.center);
    EXPECT_NEAR(c.x, 0.5f * w, 1e-2f * w);
    EXPECT_NEAR(c.y, 0.5f * h, 1e-2f * h);
  }
}

TEST(Framing, OtherFillAndFieldOfView) {
  FramingOptions options;
  options.fill = 0.9f;
  Expected<Camera> camera = frameBounds(kBounds, 800, 600, 65, options);
  ASSERT_TRUE(camera) << camera.error();
  EXPECT_NEAR(camera->viewportTop() / camera->nearDistance(), std::tan(65 * kPi / 360), 1e-5);
  EXPECT_NEAR(projectedSphere(*camera, kBounds).height() / 600, 0.9f, 0.02f);
}

TEST(Framing, PortraitImageFillsSixtyPercentOfTheWidth) {
  Expected<Camera> camera = frameBounds(kBounds, 480, 1280);
  ASSERT_TRUE(camera) << camera.error();
  ImageExtent e = projectedSphere(*camera, kBounds);
  EXPECT_NEAR(e.width() / 480, 0.6f, 0.015f);
  EXPECT_GE(e.x0, 0);
  EXPECT_LE(e.x1, 480);
}

TEST(Framing, EyeIsPlusZTurnedThirtyDegreesAboutYAndTwentyUp) {
  Expected<Camera> camera = frameBounds(kBounds, 1280, 720);
  ASSERT_TRUE(camera) << camera.error();
  // (cos 20° sin 30°, sin 20°, cos 20° cos 30°), by hand.
  const Vec3f w{0.46984631f, 0.34202014f, 0.81379768f};
  expectNear(normalize(camera->eye() - kBounds.center), w, 1e-5f);
  expectNear(camera->direction(), -w, 1e-5f);
  expectNear(framingEyeDirection(30, 20), w, 1e-6f);
  // sin α = r/d with tan α = 0.6 tan 20°: d = 4.6869 r.
  EXPECT_NEAR(length(camera->eye() - kBounds.center), 4.6869f * kBounds.radius, 1e-3f);
  // World +y is up on the image, the screen's +x is horizontal, and the image is not mirrored:
  // world +x (turned 30° towards the viewer) goes right, a front face is counter-clockwise.
  EXPECT_GT(camera->up().y, 0.9f);
  EXPECT_NEAR(camera->left().y, 0, 1e-6f);
  EXPECT_LT(camera->project(kBounds.center + Vec3f{0, 1, 0}).y, 360);
  EXPECT_GT(camera->project(kBounds.center + Vec3f{1, 0, 0}).x, 640);
  EXPECT_EQ(camera->frontFaceWinding(), ImageWinding::kCounterClockwise);
  EXPECT_EQ(camera->projection(), ProjectionKind::kPerspective);
}

TEST(Framing, NearAndFarHoldTheBounds) {
  Expected<Camera> camera = frameBounds(kBounds, 1280, 720);
  ASSERT_TRUE(camera) << camera.error();
  float d = length(camera->eye() - kBounds.center);
  EXPECT_NEAR(camera->nearDistance(), d - 1.05f * kBounds.radius - 1e-3f * d, 1e-3f);
  EXPECT_NEAR(camera->farDistance(), d + 1.05f * kBounds.radius + 1e-3f * d, 1e-3f);
  EXPECT_EQ(camera->frustum().classify(kBounds), PlaneSide::kInside);
}

TEST(Framing, NearAndFarOverrides) {
  FramingOptions options;
  options.near = 0.5f;
  options.far = 500;
  Expected<Camera> camera = frameBounds(kBounds, 640, 480, 40, options);
  ASSERT_TRUE(camera) << camera.error();
  EXPECT_EQ(camera->nearDistance(), 0.5f);
  EXPECT_EQ(camera->farDistance(), 500);
  options.far = 0.25f;
  Expected<Camera> bad = frameBounds(kBounds, 640, 480, 40, options);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(), "frameBounds: near = 0.5, far = 0.25, needs 0 < near < far");
}

TEST(Framing, ClipRangeFromBoundsByHand) {
  // Centre depth 10, r = 2: m = 2.1 + 0.01.
  Expected<ClipRange> a = clipRangeFromBounds({{0, 0, 0}, 2}, {0, 0, 10}, {0, 0, -1});
  ASSERT_TRUE(a) << a.error();
  EXPECT_NEAR(a->near, 7.89f, 1e-5f);
  EXPECT_NEAR(a->far, 12.11f, 1e-5f);
  // Off-axis centre: only its depth along the view counts (3, not |(4, 0, 3)| = 5).
  Expected<ClipRange> b = clipRangeFromBounds({{4, 0, 0}, 1}, {0, 0, 3}, {0, 0, -2});
  ASSERT_TRUE(b) << b.error();
  EXPECT_NEAR(b->near, 3 - 1.05f - 0.003f, 1e-5f);
  EXPECT_NEAR(b->far, 3 + 1.05f + 0.003f, 1e-5f);
  // Eye inside the bounds: near is 10⁻³ far.
  Expected<ClipRange> c = clipRangeFromBounds({{0, 0, 0}, 20}, {0, 0, 10}, {0, 0, -1});
  ASSERT_TRUE(c) << c.error();
  EXPECT_NEAR(c->far, 10 + 21 + 0.01f, 1e-4f);
  EXPECT_NEAR(c->near, 1e-3f * c->far, 1e-7f);
  // A point still gives near < far.
  Expected<ClipRange> p = clipRangeFromBounds({{0, 0, 0}, 0}, {0, 0, 10}, {0, 0, -1});
  ASSERT_TRUE(p) << p.error();
  EXPECT_LT(p->near, 10);
  EXPECT_GT(p->far, 10);
  // Behind the eye.
  Expected<ClipRange> behind = clipRangeFromBounds({{0, 0, 20}, 1}, {0, 0, 10}, {0, 0, -1});
  ASSERT_FALSE(behind);
  EXPECT_NE(behind.error().find("lie behind the eye"), std::string::npos) << behind.error();
}

TEST(Framing, BadBoundsAndOptionsAreErrors) {
  struct Case {
    Sphere bounds;
    int width, height;
    float fov;
    FramingOptions options;
    const char* message;
  };
  FramingOptions fill0, fill2, pitch90, yaw_nan;
  fill0.fill = 0;
  fill2.fill = 1.5f;
  pitch90.pitch_degrees = 90;
  yaw_nan.yaw_degrees = NAN;
  const Case cases[] = {
      {Sphere{}, 640, 480, 40, {}, "frameBounds: the bounds are empty (nothing to frame)"},
      {{{0, NAN, 0}, 1},
       640,
       480,
       40,
       {},
       "frameBounds: bounds centre (0, nan, 0) radius 1 are not finite"},
      {{{0, 0, 0}, INFINITY},
       640,
       480,
       40,
       {},
       "frameBounds: bounds centre (0, 0, 0) radius inf are not finite"},
      {{{0, 0, 0}, 0},
       640,
       480,
       40,
       {},
       "frameBounds: the bounds have radius 0 (a single point); nothing to frame"},
      {kBounds, 0, 480, 40, {}, "frameBounds: image size 0x480, needs both sides ≥ 1"},
      {kBounds, 640, -1, 40, {}, "frameBounds: image size 640x-1, needs both sides ≥ 1"},
      {kBounds, 640, 480, 0, {}, "frameBounds: fov_y = 0°, needs a value in (0°, 180°)"},
      {kBounds, 640, 480, 180, {}, "frameBounds: fov_y = 180°, needs a value in (0°, 180°)"},
      {kBounds, 640, 480, NAN, {}, "frameBounds: fov_y = nan°, needs a value in (0°, 180°)"},
      {kBounds, 640, 480, 40, fill0, "frameBounds: fill = 0, needs a value in (0, 1]"},
      {kBounds, 640, 480, 40, fill2, "frameBounds: fill = 1.5, needs a value in (0, 1]"},
      {kBounds, 640, 480, 40, pitch90, "frameBounds: pitch = 90°, needs a value in (−90°, 90°)"},
      {kBounds, 640, 480, 40, yaw_nan, "frameBounds: yaw = nan°, needs a finite angle"},
  };
  for (const Case& c : cases) {
    Expected<Camera> camera = frameBounds(c.bounds, c.width, c.height, c.fov, c.options);
    ASSERT_FALSE(camera) << c.message;
    EXPECT_EQ(camera.error(), c.message);
  }
  Expected<Camera> huge = frameBounds({{0, 0, 0}, 1e38f}, 640, 480);
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error(), "frameBounds: bounds radius 1e+38 too large to frame in float");
  FramingOptions steep;
  steep.pitch_degrees = 89.99f;
  Expected<Camera> camera = frameBounds(kBounds, 640, 480, 40, steep);
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.error().find("straight along the up axis"), std::string::npos);
}

TEST(Framing, LookAtCamera) {
  const Sphere unit{{0, 0, 0}, 1};
  Expected<Camera> camera = cameraFromLookAt({0, 0, 10}, {0, 0, 0}, {0, 2, 0.5f}, 40, 640, 480,
                                             std::nullopt, std::nullopt, unit);
  ASSERT_TRUE(camera) << camera.error();
  expectNear(camera->eye(), {0, 0, 10}, 0);
  expectNear(camera->direction(), {0, 0, -1}, 1e-6f);
  expectNear(camera->up(), {0, 1, 0}, 1e-6f);    // the hint made orthogonal to the view
  expectNear(camera->left(), {1, 0, 0}, 1e-6f);  // unmirrored: world +x to the right
  EXPECT_NEAR(camera->nearDistance(), 10 - 1.05f - 0.01f, 1e-5f);
  EXPECT_NEAR(camera->farDistance(), 10 + 1.05f + 0.01f, 1e-5f);
  EXPECT_NEAR(camera->viewportTop() / camera->nearDistance(), std::tan(20 * kPi / 180), 1e-6);
  EXPECT_NEAR(camera->viewportRight() / camera->viewportTop(), 640.0 / 480, 1e-5);
  // The target projects to the image centre.
  expectNear(camera->project({0, 0, 0}), {320, 240, camera->project({0, 0, 0}).z}, 1e-3f);

  // Given near/far win; one given, the other from the bounds.
  Expected<Camera> given =
      cameraFromLookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 40, 640, 480, 0.1f, 100.0f);
  ASSERT_TRUE(given) << given.error();
  EXPECT_EQ(given->nearDistance(), 0.1f);
  EXPECT_EQ(given->farDistance(), 100);
  Expected<Camera> half =
      cameraFromLookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 40, 640, 480, 0.1f, std::nullopt, unit);
  ASSERT_TRUE(half) << half.error();
  EXPECT_EQ(half->nearDistance(), 0.1f);
  EXPECT_NEAR(half->farDistance(), 11.06f, 1e-5f);
}

TEST(Framing, BadLookAtIsAnError) {
  const Sphere unit{{0, 0, 0}, 1};
  const std::optional<float> none;
  struct Case {
    Vec3f eye, target, up;
    float fov;
    int width, height;
    std::optional<float> near, far;
    Sphere bounds;
    const char* message;
  };
  const Case cases[] = {
      {{1, 2, 3},
       {1, 2, 3},
       {0, 1, 0},
       40,
       64,
       48,
       none,
       none,
       unit,
       "cameraFromLookAt: eye (1, 2, 3) and target (1, 2, 3) coincide; no view direction"},
      {{0, 5, 0},
       {0, 0, 0},
       {0, 1, 0},
       40,
       64,
       48,
       none,
       none,
       unit,
       "cameraFromLookAt: up (0, 1, 0) is parallel to the view direction from eye to target "
       "(0, -5, 0)"},
      {{0, 0, 5},
       {0, 0, 0},
       {0, 0, 0},
       40,
       64,
       48,
       none,
       none,
       unit,
       "cameraFromLookAt: up (0, 0, 0) has no direction"},
      {{NAN, 0, 5},
       {0, 0, 0},
       {0, 1, 0},
       40,
       64,
       48,
       none,
       none,
       unit,
       "cameraFromLookAt: eye (nan, 0, 5), target (0, 0, 0), up (0, 1, 0) must be finite"},
      {{0, 0, 5},
       {0, 0, 0},
       {0, 1, 0},
       40,
       64,
       0,
       none,
       none,
       unit,
       "cameraFromLookAt: image size 64x0, needs both sides ≥ 1"},
      {{0, 0, 5},
       {0, 0, 0},
       {0, 1, 0},
       -3,
       64,
       48,
       none,
       none,
       unit,
       "cameraFromLookAt: fov_y = -3°, needs a value in (0°, 180°)"},
      {{0, 0, 5},
       {0, 0, 0},
       {0, 1, 0},
       40,
       64,
       48,
       2.0f,
       1.0f,
       unit,
       "cameraFromLookAt: near = 2, far = 1, needs 0 < near < far"},
      {{0, 0, 5},
       {0, 0, 0},
       {0, 1, 0},
       40,
       64,
       48,
       0.0f,
       1.0f,
       unit,
       "cameraFromLookAt: near = 0, far = 1, needs 0 < near < far"},
      {{0, 0, 5},
       {0, 0, 0},
       {0, 1, 0},
       40,
       64,
       48,
       none,
       none,
       Sphere{},
       "cameraFromLookAt: no bounds to choose near/far from; give both near and far"},
      {{0, 0, 5},
       {0, 0, 0},
       {0, 1, 0},
       40,
       64,
       48,
       none,
       none,
       Sphere{{0, 0, 0}, NAN},
       "cameraFromLookAt: bounds centre (0, 0, 0) radius nan are not finite"},
  };
  for (const Case& c : cases) {
    Expected<Camera> camera =
        cameraFromLookAt(c.eye, c.target, c.up, c.fov, c.width, c.height, c.near, c.far, c.bounds);
    ASSERT_FALSE(camera) << c.message;
    EXPECT_EQ(camera.error(), c.message);
  }
  Expected<Camera> far_apart =
      cameraFromLookAt({-3e38f, 0, 0}, {3e38f, 0, 0}, {0, 1, 0}, 40, 64, 48, 1.0f, 2.0f);
  ASSERT_FALSE(far_apart);
  EXPECT_NE(far_apart.error().find("too far apart"), std::string::npos) << far_apart.error();
  // Looking away from the bounds.
  Expected<Camera> away =
      cameraFromLookAt({0, 0, 5}, {0, 0, 10}, {0, 1, 0}, 40, 64, 48, none, none, unit);
  ASSERT_FALSE(away);
  EXPECT_EQ(away.error().rfind("cameraFromLookAt: clipRangeFromBounds: the bounds", 0), 0u)
      << away.error();
}

TEST(Framing, TurntableOrbitsAboutWorldY) {
  Expected<Camera> base = frameBounds(kBounds, 640, 480);
  ASSERT_TRUE(base) << base.error();
  Expected<Camera> first = turntableCamera(kBounds, 0, 4, 640, 480);
  ASSERT_TRUE(first) << first.error();
  expectNear(first->eye(), base->eye(), 0);
  expectNear(first->direction(), base->direction(), 0);

  const float d = length(base->eye() - kBounds.center);
  // Frame 1 of 4: yaw 30° + 90° = 120°: (cos 20° sin 120°, sin 20°, cos 20° cos 120°).
  Expected<Camera> second = turntableCamera(kBounds, 1, 4, 640, 480);
  ASSERT_TRUE(second) << second.error();
  expectNear(normalize(second->eye() - kBounds.center), {0.81379768f, 0.34202014f, -0.46984631f},
             1e-5f);
  for (int frame = 0; frame < 36; ++frame) {
    Expected<Camera> c = turntableCamera(kBounds, frame, 36, 640, 480);
    ASSERT_TRUE(c) << c.error();
    Vec3f r = c->eye() - kBounds.center;
    EXPECT_NEAR(length(r), d, 1e-3f);
    EXPECT_NEAR(r.y, base->eye().y - kBounds.center.y, 1e-3f);  // height kept: about +y
    // Counter-clockwise seen from above: the angle atan2(x, z) grows by 10° a frame.
    double angle = std::atan2(double(r.x), double(r.z)) * 180 / kPi;
    double expected = std::remainder(30.0 + 10.0 * frame, 360.0);
    EXPECT_NEAR(std::remainder(angle - expected, 360.0), 0, 1e-3) << frame;
    EXPECT_EQ(c->frustum().classify(kBounds), PlaneSide::kInside) << frame;
  }
  Expected<Camera> none = turntableCamera(kBounds, 0, 0, 640, 480);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error(), "turntableCamera: frame_count = 0, needs ≥ 1");
  Expected<Camera> past = turntableCamera(kBounds, 4, 4, 640, 480);
  ASSERT_FALSE(past);
  EXPECT_EQ(past.error(), "turntableCamera: frame = 4, needs 0 ≤ frame < 4");
  Expected<Camera> empty = turntableCamera(Sphere{}, 0, 4, 640, 480);
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error(), "turntableCamera: frameBounds: the bounds are empty (nothing to frame)");
}

}  // namespace
}  // namespace tessera
