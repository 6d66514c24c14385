// Camera models — seed 002 §1 (standard and general perspective camera, view transformation
// Y = Rᵀ(X − E), projection to [−1,1]² × [0,1], screen mapping). Derivations in camera.h.
#include "tessera/scene/camera.h"

#include <cmath>

#include "tessera/core/assert.h"

namespace tessera {

Camera Camera::perspective(float fov_y, float aspect, float near, float far) {
  float t = near * std::tan(fov_y * 0.5f);
  float r = aspect * t;
  return perspective(-r, r, -t, t, near, far);
}

Camera Camera::perspective(float l, float r, float b, float t, float near, float far) {
  Camera c;
  c.setFrustum(l, r, b, t, near, far);
  c.kind_ = ProjectionKind::kPerspective;
  return c;
}

Camera Camera::orthographic(float l, float r, float b, float t, float near, float far) {
  Camera c;
  c.setFrustum(l, r, b, t, near, far);
  c.kind_ = ProjectionKind::kOrthographic;
  return c;
}

void Camera::lookAt(const Vec3f& eye, const Vec3f& target, const Vec3f& up,
                    FrameHandedness handedness) {
  Vec3f d = normalize(target - eye);
  Vec3f l = handedness == FrameHandedness::kRightHanded ? cross(up, d) : cross(d, up);
  TESSERA_ASSERT(length(l) > 1e-6f * length(up), "lookAt: up hint parallel to the view direction");
  l = normalize(l);
  Vec3f u = handedness == FrameHandedness::kRightHanded ? cross(d, l) : cross(l, d);
  setFrame(eye, l, u, d);
}

void Camera::setFrame(const Vec3f& eye, const Vec3f& l, const Vec3f& u, const Vec3f& d) {
  TESSERA_ASSERT(std::abs(dot(l, l) - 1) < 1e-4f && std::abs(dot(u, u) - 1) < 1e-4f &&
                     std::abs(dot(d, d) - 1) < 1e-4f && std::abs(dot(l, u)) < 1e-4f &&
                     std::abs(dot(l, d)) < 1e-4f && std::abs(dot(u, d)) < 1e-4f,
                 "Camera::setFrame: L, U, D must be orthonormal");
  eye_ = eye;
  l_axis_ = l;
  u_axis_ = u;
  d_axis_ = d;
}

void Camera::setFrustum(float l, float r, float b, float t, float near, float far) {
  TESSERA_ASSERT(l < r && b < t && near < far, "Camera::setFrustum: need l < r, b < t, n < f");
  TESSERA_ASSERT(kind_ == ProjectionKind::kOrthographic || near > 0,
                 "Camera::setFrustum: perspective needs n > 0");
  l_ = l;
  r_ = r;
  b_ = b;
  t_ = t;
  n_ = near;
  f_ = far;
}

void Camera::setImageSize(int width, int height) {
  TESSERA_ASSERT(width > 0 && height > 0, "Camera::setImageSize: need a positive size");
  width_ = width;
  height_ = height;
}

FrameHandedness Camera::handedness() const {
  return dot(cross(l_axis_, u_axis_), d_axis_) > 0 ? FrameHandedness::kRightHanded
                                                   : FrameHandedness::kLeftHanded;
}

// A triangle with camera-space vertices p_i and normal n_c = (p1 − p0) × (p2 − p0) projects (x
// along L, y along U) to a 2D triangle whose signed area has the sign of det[p0 p1 p2] = p0·n_c
// (perspective, all z > 0) or of n_c.z (orthographic). Front facing means n·(E − X) > 0, i.e.
// p0·n_c < 0 (resp. n_c.z < 0): negative area, clockwise in the (L, U) plane. The image shows L
// to the right and U up, so a front face appears clockwise — when (L, U, D) is right-handed,
// because then n_c = Rᵀn. A left-handed R flips the cross product (n_c = −Rᵀn) and the winding.
ImageWinding Camera::frontFaceWinding() const {
  return handedness() == FrameHandedness::kRightHanded ? ImageWinding::kClockwise
                                                       : ImageWinding::kCounterClockwise;
}

Vec3f Camera::worldToCamera(const Vec3f& x) const {
  Vec3f v = x - eye_;
  return {dot(l_axis_, v), dot(u_axis_, v), dot(d_axis_, v)};
}

Vec3f Camera::cameraToWorld(const Vec3f& y) const {
  return eye_ + l_axis_ * y.x + u_axis_ * y.y + d_axis_ * y.z;
}

Mat4f Camera::viewMatrix() const {
  Mat3f rt = Mat3f::fromRows(l_axis_, u_axis_, d_axis_);
  return Mat4f::affine(rt, -(rt * eye_));
}

Mat4f Camera::projectionMatrix() const {
  Mat4f p{};
  float sx = 2 / (r_ - l_), sy = 2 / (t_ - b_);
  bool rev = depth_ == DepthRange::kReversed;
  if (kind_ == ProjectionKind::kPerspective) {
    p[0] = {2 * n_ / (r_ - l_), 0, -(r_ + l_) / (r_ - l_), 0};
    p[1] = {0, 2 * n_ / (t_ - b_), -(t_ + b_) / (t_ - b_), 0};
    float k = 1 / (f_ - n_);
    p[2] = rev ? Vec4f{0, 0, -n_ * k, f_ * n_ * k} : Vec4f{0, 0, f_ * k, -f_ * n_ * k};
    p[3] = {0, 0, 1, 0};
  } else {
    p[0] = {sx, 0, 0, -(r_ + l_) / (r_ - l_)};
    p[1] = {0, sy, 0, -(t_ + b_) / (t_ - b_)};
    float k = 1 / (f_ - n_);
    p[2] = rev ? Vec4f{0, 0, -k, f_ * k} : Vec4f{0, 0, k, -n_ * k};
    p[3] = {0, 0, 0, 1};
  }
  return p;
}

Mat4f Camera::viewProjectionMatrix() const {
  return projectionMatrix() * viewMatrix();
}

Vec3f Camera::toNdc(const Vec3f& x) const {
  Vec3f y = worldToCamera(x);
  float xp, yp, zp;
  if (kind_ == ProjectionKind::kPerspective) {
    xp = 2 / (r_ - l_) * (n_ * y.x / y.z - (r_ + l_) / 2);
    yp = 2 / (t_ - b_) * (n_ * y.y / y.z - (t_ + b_) / 2);
    zp = f_ / (f_ - n_) * (1 - n_ / y.z);
  } else {
    xp = 2 / (r_ - l_) * (y.x - (r_ + l_) / 2);
    yp = 2 / (t_ - b_) * (y.y - (t_ + b_) / 2);
    zp = (y.z - n_) / (f_ - n_);
  }
  if (depth_ == DepthRange::kReversed) zp = 1 - zp;
  return {xp, yp, zp};
}

Vec3f Camera::project(const Vec3f& x) const {
  Vec3f ndc = toNdc(x);
  return {static_cast<float>(width_) * (ndc.x + 1) * 0.5f,
          static_cast<float>(height_) * (1 - ndc.y) * 0.5f, ndc.z};
}

Ray Camera::pickRay(float x, float y) const {
  // Invert the screen mapping, then the viewport mapping onto the near plane.
  float xp = 2 * x / static_cast<float>(width_) - 1;
  float yp = 1 - 2 * y / static_cast<float>(height_);
  float cx = l_ + (xp + 1) * 0.5f * (r_ - l_);
  float cy = b_ + (yp + 1) * 0.5f * (t_ - b_);
  if (kind_ == ProjectionKind::kPerspective) {
    Vec3f dir = l_axis_ * cx + u_axis_ * cy + d_axis_ * n_;
    return {eye_, normalize(dir)};
  }
  return {cameraToWorld({cx, cy, n_}), d_axis_};
}

Frustum Camera::frustum() const {
  // Inward planes in camera coordinates (normal, d) with normal·Y ≥ d inside, then to world:
  // normal·Rᵀ(X − E) = (R normal)·X − (R normal)·E, so n_w = R n_c, d_w = d_c + n_w·E.
  std::array<Vec3f, 6> nc;
  std::array<float, 6> dc;
  if (kind_ == ProjectionKind::kPerspective) {
    nc = {Vec3f{n_, 0, -l_}, Vec3f{-n_, 0, r_}, Vec3f{0, n_, -b_},
          Vec3f{0, -n_, t_}, Vec3f{0, 0, 1},    Vec3f{0, 0, -1}};
    dc = {0, 0, 0, 0, n_, -f_};
  } else {
    nc = {Vec3f{1, 0, 0},  Vec3f{-1, 0, 0}, Vec3f{0, 1, 0},
          Vec3f{0, -1, 0}, Vec3f{0, 0, 1},  Vec3f{0, 0, -1}};
    dc = {l_, -r_, b_, -t_, n_, -f_};
  }
  Frustum fr;
  fr.count = 6;
  for (int i = 0; i < 6; ++i) {
    float len = length(nc[i]);
    Vec3f v = nc[i] / len;
    Vec3f nw = normalize(l_axis_ * v.x + u_axis_ * v.y + d_axis_ * v.z);
    fr.planes[i] = {nw, dc[i] / len + dot(nw, eye_)};
  }
  return fr;
}

}  // namespace tessera
