// Back-face tests — seed 000 "Back-Face Culling" (closed meshes: faces turned away from the
// viewer are never visible and can be dropped before rasterization) and seed 004 "Back-face
// Culling" (polygons that face away from the eye).
//
// Convention: a triangle (a, b, c) is front-facing on the side its right-hand-rule normal
// n = (b − a) × (c − a) points to (counter-clockwise seen from the front, as OBJ/glTF/OpenGL).
//
// World space: back-facing iff n · (V − a) ≤ 0 with V the eye (perspective); for an orthographic
// camera use the direction test with −D instead of V − a. Edge-on (= 0) counts as back.
//
// Screen space: pixel coordinates with x to the right and y DOWN (Camera::project). The cross
// product k = (b − a).x (c − a).y − (c − a).x (b − a).y is positive for a triangle that is
// clockwise *as displayed* (y down flips the usual orientation), so the signed area that is
// positive for a counter-clockwise-as-displayed triangle is A = −k/2. With front faces
// counter-clockwise on the image the triangle is back-facing iff A ≤ 0; with clockwise, iff
// A ≥ 0. Which winding a world front face shows on the image depends on the camera frame:
// Camera::frontFaceWinding() (counter-clockwise for a left-handed, non-mirroring (L, U, D);
// clockwise for the seed's right-handed one). The two tests agree for triangles in front of the
// eye (all z > 0) — a vertex behind the eye flips the projected orientation, so clip first.
#pragma once

#include "tessera/core/vec.h"
#include "tessera/scene/camera.h"

namespace tessera {

inline bool isBackFacingToward(const Vec3f& a, const Vec3f& b, const Vec3f& c,
                               const Vec3f& to_viewer) {
  return dot(cross(b - a, c - a), to_viewer) <= 0.0f;
}

// Perspective: the view vector from the triangle to the eye.
inline bool isBackFacing(const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& eye) {
  return isBackFacingToward(a, b, c, eye - a);
}

// Either camera kind: the eye for perspective, −D for orthographic.
inline bool isBackFacing(const Vec3f& a, const Vec3f& b, const Vec3f& c, const Camera& camera) {
  return camera.projection() == ProjectionKind::kPerspective
             ? isBackFacing(a, b, c, camera.eye())
             : isBackFacingToward(a, b, c, -camera.direction());
}

// Signed area in y-down pixel coordinates, positive when counter-clockwise as displayed.
inline float signedScreenArea(const Vec2f& a, const Vec2f& b, const Vec2f& c) {
  float k = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  return -0.5f * k;
}

inline bool isBackFacingScreen(const Vec2f& a, const Vec2f& b, const Vec2f& c,
                               ImageWinding front = ImageWinding::kCounterClockwise) {
  float area = signedScreenArea(a, b, c);
  return front == ImageWinding::kCounterClockwise ? area <= 0.0f : area >= 0.0f;
}

}  // namespace tessera
