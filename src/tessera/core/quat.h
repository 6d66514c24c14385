// Unit quaternions for rotations — seed 002 "Animation" (quaternions, slerp, squad) and §2
// (the rotation R of ⟨sR∣T⟩).
//
// q = w + xi + yj + zk. A unit quaternion q = (cos θ/2, sin θ/2 · axis) rotates v by q v q*.
// log/exp map between unit quaternions and pure quaternions θ/2·axis, which squad needs for its
// inner control points: s_i = q_i exp(−(log(q_i* q_{i+1}) + log(q_i* q_{i−1}))/4).
#pragma once

#include <cmath>

#include "tessera/core/mat.h"
#include "tessera/core/vec.h"

namespace tessera {

template <typename T>
struct Quat {
  T w = 1, x = 0, y = 0, z = 0;

  static constexpr Quat identity() { return {1, 0, 0, 0}; }
  // Rotation by `angle` radians about `axis` (need not be unit; a zero axis gives identity).
  static Quat fromAxisAngle(const Vec3<T>& axis, T angle) {
    Vec3<T> a = normalize(axis);
    if (lengthSquared(a) == T(0)) return identity();
    T s = std::sin(angle / 2);
    return {std::cos(angle / 2), a.x * s, a.y * s, a.z * s};
  }
  // From a rotation matrix (orthonormal, det +1), by Shepperd's method: take the largest of
  // w², x², y², z² from the trace and diagonal so the division is by a large number.
  static Quat fromMatrix(const Mat3<T>& m) {
    T tr = m[0][0] + m[1][1] + m[2][2];
    Quat q;
    if (tr > 0) {
      T s = std::sqrt(tr + T(1)) * 2;
      q = {s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
      T s = std::sqrt(T(1) + m[0][0] - m[1][1] - m[2][2]) * 2;
      q = {(m[2][1] - m[1][2]) / s, s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
    } else if (m[1][1] > m[2][2]) {
      T s = std::sqrt(T(1) + m[1][1] - m[0][0] - m[2][2]) * 2;
      q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s};
    } else {
      T s = std::sqrt(T(1) + m[2][2] - m[0][0] - m[1][1]) * 2;
      q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4};
    }
    return q.normalized();
  }

  Mat3<T> toMatrix() const {
    T xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z;
    T wx = w * x, wy = w * y, wz = w * z;
    return Mat3<T>::fromRows({1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy)},
                             {2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx)},
                             {2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy)});
  }
  // Angle in [0, 2π] (over π when w < 0) and unit axis; the identity gives axis x.
  void toAxisAngle(Vec3<T>& axis, T& angle) const {
    T s = std::sqrt(x * x + y * y + z * z);
    angle = 2 * std::atan2(s, w);
    axis = s > T(0) ? Vec3<T>{x / s, y / s, z / s} : Vec3<T>{1, 0, 0};
  }

  constexpr Quat conjugate() const { return {w, -x, -y, -z}; }
  constexpr T norm2() const { return w * w + x * x + y * y + z * z; }
  Quat normalized() const {
    T n = std::sqrt(norm2());
    return n > T(0) ? Quat{w / n, x / n, y / n, z / n} : identity();
  }
  Quat inverse() const {
    T n = norm2();
    return {w / n, -x / n, -y / n, -z / n};
  }
  constexpr Vec3<T> vec() const { return {x, y, z}; }

  // Rotates v: v' = v + 2w (u × v) + 2 u × (u × v), with u the vector part (unit q assumed).
  constexpr Vec3<T> rotate(const Vec3<T>& v) const {
    Vec3<T> u{x, y, z};
    Vec3<T> t = cross(u, v) * T(2);
    return v + t * w + cross(u, t);
  }
  friend constexpr bool operator==(const Quat&, const Quat&) = default;
};

// Hamilton product: (a b) rotates by b first, then a.
template <typename T>
constexpr Quat<T> operator*(const Quat<T>& a, const Quat<T>& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
template <typename T>
constexpr Quat<T> operator+(const Quat<T>& a, const Quat<T>& b) {
  return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
}
template <typename T>
constexpr Quat<T> operator*(const Quat<T>& a, T s) {
  return {a.w * s, a.x * s, a.y * s, a.z * s};
}
template <typename T>
constexpr T dot(const Quat<T>& a, const Quat<T>& b) {
  return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

// log of a unit quaternion: (0, θ·axis) where q = (cos θ, sin θ · axis).
template <typename T>
Quat<T> log(const Quat<T>& q) {
  T s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  T theta = std::atan2(s, q.w);
  T k = s > T(1e-12) ? theta / s : T(1);
  return {0, q.x * k, q.y * k, q.z * k};
}
// exp of a pure quaternion (0, θ·axis) = (cos θ, sin θ · axis).
template <typename T>
Quat<T> exp(const Quat<T>& q) {
  T theta = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  T k = theta > T(1e-12) ? std::sin(theta) / theta : T(1);
  return {std::cos(theta), q.x * k, q.y * k, q.z * k};
}

// Spherical linear interpolation along the shorter arc:
// slerp(a, b, t) = (sin((1−t)φ) a + sin(tφ) b) / sin φ, cos φ = a·b (b negated when a·b < 0).
// Falls back to normalized lerp when the quaternions are nearly equal (sin φ → 0).
template <typename T>
Quat<T> slerp(const Quat<T>& a, Quat<T> b, T t) {
  T c = dot(a, b);
  if (c < 0) {
    b = b * T(-1);
    c = -c;
  }
  if (c > T(1) - T(1e-6)) return (a * (1 - t) + b * t).normalized();
  T phi = std::acos(c);
  T s = std::sin(phi);
  return a * (std::sin((1 - t) * phi) / s) + b * (std::sin(t * phi) / s);
}
// Slerp without the shorter-arc flip, as squad requires.
template <typename T>
Quat<T> slerpNoFlip(const Quat<T>& a, const Quat<T>& b, T t) {
  T c = std::clamp(dot(a, b), T(-1), T(1));
  if (std::abs(c) > T(1) - T(1e-6)) return (a * (1 - t) + b * t).normalized();
  T phi = std::acos(c);
  T s = std::sin(phi);
  return a * (std::sin((1 - t) * phi) / s) + b * (std::sin(t * phi) / s);
}

// Inner control point of squad at q_i from its neighbours.
template <typename T>
Quat<T> squadControl(const Quat<T>& prev, const Quat<T>& q, const Quat<T>& next) {
  Quat<T> inv = q.conjugate();
  Quat<T> l = log(inv * next) + log(inv * prev);
  return q * exp(l * T(-0.25));
}
// Spherical quadrangle interpolation between q0 and q1 with inner points a0, a1:
// squad = slerp(slerp(q0, q1, t), slerp(a0, a1, t), 2t(1−t)).
template <typename T>
Quat<T> squad(const Quat<T>& q0, const Quat<T>& a0, const Quat<T>& a1, const Quat<T>& q1, T t) {
  return slerpNoFlip(slerpNoFlip(q0, q1, t), slerpNoFlip(a0, a1, t), 2 * t * (1 - t));
}

using Quatf = Quat<float>;
using Quatd = Quat<double>;

}  // namespace tessera
