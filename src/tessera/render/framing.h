// Automatic framing for `tessera render` — docs/cli.md: "without eye/target the input is framed
// so that it fills about 60% of the image height, seen from +Z rotated 30° about Y and 20° up",
// vertical field of view 40° by default, near/far "default from bounds". Camera model: seed 002
// §1 (scene/camera.h); all cameras built here are perspective, world +y up, with the unmirrored
// FrameHandedness::kLeftHanded frame (OpenGL-style view of right-handed content).
//
// View direction. The eye sits on the ray from the bounds centre c along
//   w(yaw, pitch) = R_y(yaw) R_x(−pitch) (0, 0, 1) = (cos p sin y, sin p, cos p cos y),
// i.e. +Z turned by `yaw` about +y (right-hand rule: +Z towards +X) and raised by `pitch`. The
// defaults give w = (0.4698, 0.3420, 0.8138).
//
// Distance. A sphere of radius r seen from distance d fills the cone of half-angle α with
// sin α = r/d. With the centre on the optical axis its image is a disc of radius tan α on the
// plane z = 1, while the image spans tan θ from centre to edge vertically (θ = fov_y/2) and
// aspect·tan θ horizontally. Filling the fraction `fill` of the image height needs
// tan α = fill · tan θ, so d = r / sin(atan(fill · tan θ)); for 60% of a 40° view d = 4.687 r.
// For an image taller than wide the width is the smaller side, and the fill applies to it
// instead (tan θ replaced by aspect·tan θ), so the sphere always fits.
//
// Near and far from bounds. With z_c = (c − E)·D the depth of the centre along the view
// direction, every point of the sphere has depth in [z_c − r, z_c + r]. We keep a margin
// m = 1.05 r + 10⁻³ z_c (5% so that a sphere bound computed in float is not clipped, plus a
// relative term so a zero-radius bound still gives near < far) and take
//   far = z_c + m,   near = max(z_c − m, 10⁻³ · far).
// The floor keeps far/near ≤ 1000, which bounds the loss of float z-buffer precision when the
// eye is inside or close to the bounds (the part nearer than 10⁻³ far is then clipped).
//
// Errors (Status messages naming the function, parameter and value): empty, non-finite or
// zero-radius bounds, an image side < 1, a field of view outside (0°, 180°), fill outside
// (0, 1], a non-finite angle or |pitch| ≥ 90°, eye == target, an up hint of zero length or
// (within 0.06°) parallel to the view, bounds entirely behind the eye, and explicit near/far
// with !(0 < near < far).
#pragma once

#include <optional>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/sphere.h"
#include "tessera/scene/camera.h"

namespace tessera {

inline constexpr float kDefaultFovYDegrees = 40;
inline constexpr float kDefaultFill = 0.6f;
inline constexpr float kDefaultYawDegrees = 30;
inline constexpr float kDefaultPitchDegrees = 20;

struct FramingOptions {
  float fill = kDefaultFill;                   // fraction of the image height the bounds span
  float yaw_degrees = kDefaultYawDegrees;      // +Z turned about world +y
  float pitch_degrees = kDefaultPitchDegrees;  // elevation above the xz plane, |pitch| < 90
  std::optional<float> near;                   // override the near distance from bounds
  std::optional<float> far;                    // override the far distance from bounds
};

struct ClipRange {
  float near = 0;
  float far = 0;
};

// The unit vector w(yaw, pitch) from the bounds centre towards the eye (formula above).
Vec3f framingEyeDirection(float yaw_degrees, float pitch_degrees);

// Near and far for a camera at `eye` looking along the unit `direction`, from `bounds` (rule
// above). Error for empty or non-finite bounds, or bounds wholly behind the eye.
Expected<ClipRange> clipRangeFromBounds(const Sphere& bounds, const Vec3f& eye,
                                        const Vec3f& direction);

// The camera looking at the bounds centre from direction w(yaw, pitch), at the distance that
// makes the bounding sphere span `fill` of the image height. O(1).
Expected<Camera> frameBounds(const Sphere& bounds, int width, int height,
                             float fov_y_degrees = kDefaultFovYDegrees,
                             const FramingOptions& options = {});

// A camera at `eye` looking at `target` with the up hint `up` (made orthogonal to the view).
// near/far: as given, else from `bounds` (which may be empty only when both are given).
Expected<Camera> cameraFromLookAt(const Vec3f& eye, const Vec3f& target, const Vec3f& up,
                                  float fov_y_degrees, int width, int height,
                                  std::optional<float> near, std::optional<float> far,
                                  const Sphere& bounds = {});

// Frame `frame` of `frame_count` (0 ≤ frame < frame_count) of a turntable: frameBounds with the
// yaw advanced by 360°·frame/frame_count, so the eye orbits counter-clockwise seen from above
// about the world +y axis through the bounds centre, at fixed distance and pitch. Frame 0 is
// frameBounds' view.
Expected<Camera> turntableCamera(const Sphere& bounds, int frame, int frame_count, int width,
                                 int height, float fov_y_degrees = kDefaultFovYDegrees,
                                 const FramingOptions& options = {});

}  // namespace tessera
