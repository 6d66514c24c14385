// Automatic framing — derivations in framing.h (docs/cli.md "render"; seed 002 §1 camera).
#include "tessera/render/framing.h"

#include <cmath>
#include <numbers>

namespace tessera {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180;
constexpr double kBoundsMargin = 1.05;    // sphere radius margin for near/far
constexpr double kRelativeMargin = 1e-3;  // of the centre depth, so r = 0 still gives near < far
constexpr double kMinNearOverFar = 1e-3;  // near ≥ 10⁻³ far
// sin of the smallest angle allowed between the up hint and the view direction (≈ 0.057°).
constexpr double kMinUpSine = 1e-3;

Status checkBounds(const char* function, const Sphere& b) {
  if (!isFinite(b.center) || !std::isfinite(b.radius))
    return Status::errorf("{}: bounds centre ({}, {}, {}) radius {} are not finite", function,
                          b.center.x, b.center.y, b.center.z, b.radius);
  if (b.isEmpty()) return Status::errorf("{}: the bounds are empty (nothing to frame)", function);
  return Status::ok();
}

Status checkImage(const char* function, int width, int height, float fov_y_degrees) {
  if (width < 1 || height < 1)
    return Status::errorf("{}: image size {}x{}, needs both sides ≥ 1", function, width, height);
  if (!(std::isfinite(fov_y_degrees) && fov_y_degrees > 0 && fov_y_degrees < 180))
    return Status::errorf("{}: fov_y = {}°, needs a value in (0°, 180°)", function, fov_y_degrees);
  return Status::ok();
}

Status checkClip(const char* function, const ClipRange& c) {
  if (!(std::isfinite(c.near) && std::isfinite(c.far) && c.near > 0 && c.far > c.near))
    return Status::errorf("{}: near = {}, far = {}, needs 0 < near < far", function, c.near, c.far);
  return Status::ok();
}

// The near/far of the options or parameters where given, the rest from bounds.
Expected<ClipRange> chooseClip(const char* function, std::optional<float> near,
                               std::optional<float> far, const Sphere& bounds, const Vec3f& eye,
                               const Vec3f& direction) {
  ClipRange clip;
  if (!near || !far) {
    if (bounds.isEmpty())
      return Status::errorf("{}: no bounds to choose near/far from; give both near and far",
                            function);
    Expected<ClipRange> from_bounds = clipRangeFromBounds(bounds, eye, direction);
    if (!from_bounds) return from_bounds.status().withContext(function);
    clip = *from_bounds;
  }
  if (near) clip.near = *near;
  if (far) clip.far = *far;
  TESSERA_TRY(checkClip(function, clip));
  return clip;
}

Camera makeCamera(const Vec3f& eye, const Vec3f& target, const Vec3f& up, float fov_y_degrees,
                  int width, int height, const ClipRange& clip) {
  Camera camera = Camera::perspective(float(fov_y_degrees * kDegToRad), float(width) / height,
                                      clip.near, clip.far);
  camera.lookAt(eye, target, up, FrameHandedness::kLeftHanded);
  camera.setImageSize(width, height);
  return camera;
}

}  // namespace

Vec3f framingEyeDirection(float yaw_degrees, float pitch_degrees) {
  double y = yaw_degrees * kDegToRad, p = pitch_degrees * kDegToRad;
  return {float(std::cos(p) * std::sin(y)), float(std::sin(p)), float(std::cos(p) * std::cos(y))};
}

Expected<ClipRange> clipRangeFromBounds(const Sphere& bounds, const Vec3f& eye,
                                        const Vec3f& direction) {
  TESSERA_TRY(checkBounds("clipRangeFromBounds", bounds));
  Vec3d c = vecCast<double>(bounds.center), e = vecCast<double>(eye);
  double zc = dot(c - e, normalize(vecCast<double>(direction)));
  double m = kBoundsMargin * bounds.radius + kRelativeMargin * std::max(zc, 0.0);
  double far = zc + m;
  if (!(far > 0))
    return Status::errorf(
        "clipRangeFromBounds: the bounds (centre ({}, {}, {}), radius {}) lie behind the eye "
        "({}, {}, {}); nothing would be visible",
        bounds.center.x, bounds.center.y, bounds.center.z, bounds.radius, eye.x, eye.y, eye.z);
  double near = std::max(zc - m, kMinNearOverFar * far);
  return ClipRange{float(near), float(far)};
}

Expected<Camera> frameBounds(const Sphere& bounds, int width, int height, float fov_y_degrees,
                             const FramingOptions& options) {
  constexpr const char* kFn = "frameBounds";
  TESSERA_TRY(checkBounds(kFn, bounds));
  if (!(bounds.radius > 0))
    return Status::errorf("{}: the bounds have radius 0 (a single point); nothing to frame", kFn);
  TESSERA_TRY(checkImage(kFn, width, height, fov_y_degrees));
  if (!(std::isfinite(options.fill) && options.fill > 0 && options.fill <= 1))
    return Status::errorf("{}: fill = {}, needs a value in (0, 1]", kFn, options.fill);
  if (!std::isfinite(options.yaw_degrees))
    return Status::errorf("{}: yaw = {}°, needs a finite angle", kFn, options.yaw_degrees);
  if (!(std::isfinite(options.pitch_degrees) && std::abs(options.pitch_degrees) < 90))
    return Status::errorf("{}: pitch = {}°, needs a value in (−90°, 90°)", kFn,
                          options.pitch_degrees);

  // d = r / sin α with tan α = fill · tan θ over the smaller image side (framing.h).
  double tan_half = std::tan(0.5 * fov_y_degrees * kDegToRad);
  double tan_fit = tan_half * std::min(1.0, double(width) / height);
  double alpha = std::atan(options.fill * tan_fit);
  double distance = bounds.radius / std::sin(alpha);

  Vec3f w = framingEyeDirection(options.yaw_degrees, options.pitch_degrees);
  Vec3f eye = vecCast<float>(vecCast<double>(bounds.center) + vecCast<double>(w) * distance);
  if (!isFinite(eye))
    return Status::errorf("{}: bounds radius {} too large to frame in float", kFn, bounds.radius);
  Vec3f up{0, 1, 0};
  if (length(cross(w, up)) < kMinUpSine)
    return Status::errorf("{}: pitch = {}° looks (almost) straight along the up axis +y", kFn,
                          options.pitch_degrees);
  Expected<ClipRange> clip = chooseClip(kFn, options.near, options.far, bounds, eye, -w);
  if (!clip) return clip.status();
  return makeCamera(eye, bounds.center, up, fov_y_degrees, width, height, *clip);
}

Expected<Camera> cameraFromLookAt(const Vec3f& eye, const Vec3f& target, const Vec3f& up,
                                  float fov_y_degrees, int width, int height,
                                  std::optional<float> near, std::optional<float> far,
                                  const Sphere& bounds) {
  constexpr const char* kFn = "cameraFromLookAt";
  if (!isFinite(eye) || !isFinite(target) || !isFinite(up))
    return Status::errorf(
        "{}: eye ({}, {}, {}), target ({}, {}, {}), up ({}, {}, {}) must be finite", kFn, eye.x,
        eye.y, eye.z, target.x, target.y, target.z, up.x, up.y, up.z);
  TESSERA_TRY(checkImage(kFn, width, height, fov_y_degrees));
  Vec3d view = vecCast<double>(target) - vecCast<double>(eye);
  double scale = std::max({1.0, length(vecCast<double>(eye)), length(vecCast<double>(target))});
  if (!isFinite(target - eye))
    return Status::errorf(
        "{}: eye ({}, {}, {}) and target ({}, {}, {}) are too far apart for float", kFn, eye.x,
        eye.y, eye.z, target.x, target.y, target.z);
  if (!(length(view) > 1e-6 * scale))
    return Status::errorf(
        "{}: eye ({}, {}, {}) and target ({}, {}, {}) coincide; no view direction", kFn, eye.x,
        eye.y, eye.z, target.x, target.y, target.z);
  Vec3d up_d = vecCast<double>(up);
  if (!(length(up_d) > 0)) return Status::errorf("{}: up (0, 0, 0) has no direction", kFn);
  if (length(cross(normalize(view), normalize(up_d))) < kMinUpSine)
    return Status::errorf(
        "{}: up ({}, {}, {}) is parallel to the view direction from eye to "
        "target ({}, {}, {})",
        kFn, up.x, up.y, up.z, float(view.x), float(view.y), float(view.z));
  if (!bounds.isEmpty()) TESSERA_TRY(checkBounds(kFn, bounds));
  Expected<ClipRange> clip =
      chooseClip(kFn, near, far, bounds, eye, vecCast<float>(normalize(view)));
  if (!clip) return clip.status();
  return makeCamera(eye, target, up, fov_y_degrees, width, height, *clip);
}

Expected<Camera> turntableCamera(const Sphere& bounds, int frame, int frame_count, int width,
                                 int height, float fov_y_degrees, const FramingOptions& options) {
  if (frame_count < 1)
    return Status::errorf("turntableCamera: frame_count = {}, needs ≥ 1", frame_count);
  if (frame < 0 || frame >= frame_count)
    return Status::errorf("turntableCamera: frame = {}, needs 0 ≤ frame < {}", frame, frame_count);
  FramingOptions turned = options;
  turned.yaw_degrees = float(double(options.yaw_degrees) + 360.0 * frame / frame_count);
  Expected<Camera> camera = frameBounds(bounds, width, height, fov_y_degrees, turned);
  if (!camera) return Status::error("turntableCamera: " + camera.error());
  return camera;
}

}  // namespace tessera
