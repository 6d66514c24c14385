// The similarity transform ⟨sR∣T⟩ of seed 002 §2 (scene graph management: local and world
// transforms): x' = s R x + T with R a rotation, s > 0 a uniform scale, T a translation.
//
// Keeping the factors instead of a 4×4 matrix makes the two operations a scene graph does all
// the time cheap and exact in form:
//   composition  ⟨s1R1∣T1⟩ ∘ ⟨s2R2∣T2⟩ = ⟨s1s2 R1R2 ∣ s1R1T2 + T1⟩   (world = parent ∘ local)
//   inverse      ⟨sR∣T⟩⁻¹ = ⟨(1/s) Rᵀ ∣ −(1/s) Rᵀ T⟩                  (no general matrix inverse)
// Normals transform by R alone (uniform scale keeps angles), and a bounding sphere (c, r) maps to
// (s R c + T, s r).
#pragma once

#include "tessera/core/mat.h"
#include "tessera/core/quat.h"

namespace tessera {

template <typename T>
struct TransformT {
  Mat3<T> rotation = Mat3<T>::identity();
  T scale = 1;
  Vec3<T> translation{};

  static TransformT identity() { return {}; }
  static TransformT fromTranslation(const Vec3<T>& t) { return {Mat3<T>::identity(), 1, t}; }
  static TransformT fromRotation(const Quat<T>& q) { return {q.toMatrix(), 1, {}}; }
  static TransformT fromParts(const Quat<T>& q, T s, const Vec3<T>& t) {
    return {q.toMatrix(), s, t};
  }

  Vec3<T> applyPoint(const Vec3<T>& x) const { return rotation * x * scale + translation; }
  Vec3<T> applyVector(const Vec3<T>& v) const { return rotation * v * scale; }
  Vec3<T> applyNormal(const Vec3<T>& n) const { return rotation * n; }

  // this ∘ other: apply `other` first.
  TransformT operator*(const TransformT& other) const {
    return {rotation * other.rotation, scale * other.scale,
            rotation * other.translation * scale + translation};
  }
  TransformT inverse() const {
    Mat3<T> rt = tessera::transpose(rotation);
    T inv = T(1) / scale;
    return {rt, inv, -(rt * translation) * inv};
  }
  Mat4<T> toMatrix() const { return Mat4<T>::affine(rotation * scale, translation); }
};

using Transform = TransformT<float>;
using Transformd = TransformT<double>;

}  // namespace tessera
