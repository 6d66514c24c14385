// Camera models — seed 002 §1 "Standard perspective and general camera models", "Mapping from
// model space to screen space", and the orthographic camera with the same frame.
//
// Frame. The camera has eye E and orthonormal axes L, U, D with R = [L U D] (columns). World
// point X and camera coordinates Y = (x, y, z) are related by X = E + R Y, so the view
// transformation is Y = Rᵀ (X − E). L is the screen's +x direction (x″ grows along L), U its up
// direction (y″ shrinks along U, image rows go down) and D the direction of view (z = depth).
// The seed's standard camera is E = 0, L = (1,0,0), U = (0,1,0), D = (0,0,1).
//
// Handedness. The seed asks for a right-handed (L, U, D), i.e. D = L × U; lookAt() builds that by
// default (L = U × D). Note what it implies: a viewer looking along D with U up has the world
// direction D × U = −L on the right, so with a right-handed frame the image of a right-handed
// world is its mirror (the seed's screen is "left-handed"), and world counter-clockwise front
// faces appear clockwise on the image (frontFaceWinding()). FrameHandedness::kLeftHanded builds
// L = D × U instead: the image is not mirrored (OpenGL/glTF-style), front faces appear
// counter-clockwise. Every formula below holds for either, since Rᵀ = R⁻¹ for any orthonormal R.
//
// Perspective projection (viewport l ≤ x ≤ r, b ≤ y ≤ t on the near plane z = n, far plane
// z = f). A point projects to the near plane at (n x / z, n y / z); the seed maps the viewport
// to [−1, 1]² and depth to [0, 1]:
//   x′ = 2/(r−l) · (n x / z − (r+l)/2),   y′ = 2/(t−b) · (n y / z − (t+b)/2),
//   z′ = f/(f−n) · (1 − n/z)                     (z′(n) = 0, z′(f) = 1)
// (the seed writes x′, y′ before the divide by w = z/n). In homogeneous form with w = z:
//   [x_c]   [2n/(r−l)     0     −(r+l)/(r−l)      0      ] [x]
//   [y_c] = [   0      2n/(t−b) −(t+b)/(t−b)      0      ] [y]      x′ = x_c / w, …
//   [z_c]   [   0         0       f/(f−n)    −f n/(f−n)  ] [z]
//   [ w ]   [   0         0          1            0      ] [1]
// Reversed Z uses 1 − z′ = (f n/z − n)/(f − n): row 3 becomes [0 0 −n/(f−n)  f n/(f−n)], so
// z′(n) = 1 and z′(f) = 0 (better float precision far away when the depth buffer is float).
//
// Orthographic projection (box l..r, b..t, n..f in camera coordinates): x′ = 2/(r−l)·(x − (r+l)/2),
// y′ likewise, z′ = (z − n)/(f − n) (reversed: 1 − that), w = 1.
//
// Screen mapping. Pixel (i, j) covers [i, i+1) × [j, j+1) and its centre is (i + 0.5, j + 0.5);
// rows go down. So x′ ∈ [−1, 1] maps onto the whole pixel span [0, Sx]:
//   x″ = Sx (x′ + 1)/2,   y″ = Sy (1 − y′)/2.
// The seed's x″ = (Sx−1)(x′+1)/2 treats integer coordinates as pixel centres and sends x′ = ±1
// to the centres of the edge pixels. Written in our coordinates (centre of pixel i at i + ½) the
// seed's map is x_seed + ½ ∈ [½, Sx − ½]; ours spans [0, Sx], so the viewport edge is the outer
// edge of the edge pixels (as GPU rasterization rules have it) and the two are related by
//   x″ − Sx/2 = (x_seed + ½ − Sx/2) · Sx/(Sx − 1)        (y likewise with Sy),
// a stretch by Sx/(Sx−1) about the image centre; they agree at the centre and differ by ½ pixel
// at the edges.
#pragma once

#include <array>

#include "tessera/core/mat.h"
#include "tessera/core/vec.h"
#include "tessera/geometry/frustum.h"
#include "tessera/geometry/ray.h"

namespace tessera {

enum class ProjectionKind : uint8_t { kPerspective, kOrthographic };
enum class DepthRange : uint8_t {
  kStandard /* z′(n)=0, z′(f)=1 */,
  kReversed /* 1 at n, 0 at f */
};
enum class FrameHandedness : uint8_t { kRightHanded /* seed: D = L × U */, kLeftHanded };
enum class ImageWinding : uint8_t { kCounterClockwise, kClockwise };  // as seen on the image

class Camera {
 public:
  // The seed's standard camera: E = 0, L = x, U = y, D = z, viewport [−1,1]², n = 1, f = 1000,
  // 640×480 pixels.
  Camera() = default;

  // Symmetric perspective frustum: vertical field of view `fov_y` (radians), aspect = width /
  // height, so t = n tan(fov_y/2), r = aspect t, l = −r, b = −t. Standard frame.
  static Camera perspective(float fov_y, float aspect, float near, float far);
  // General perspective frustum with viewport l, r, b, t on the near plane. Standard frame.
  static Camera perspective(float l, float r, float b, float t, float near, float far);
  // Orthographic box. Standard frame.
  static Camera orthographic(float l, float r, float b, float t, float near, float far);

  // Frame from eye, target and an up hint (not parallel to the view direction):
  // D = normalize(target − eye), L = normalize(up × D) (kRightHanded) or normalize(D × up)
  // (kLeftHanded), U = D × L or L × D so that U is the up hint made orthogonal to D.
  void lookAt(const Vec3f& eye, const Vec3f& target, const Vec3f& up,
              FrameHandedness handedness = FrameHandedness::kRightHanded);
  // Any orthonormal frame (asserted).
  void setFrame(const Vec3f& eye, const Vec3f& l, const Vec3f& u, const Vec3f& d);
  void setFrustum(float l, float r, float b, float t, float near, float far);
  void setProjection(ProjectionKind kind) { kind_ = kind; }
  void setDepthRange(DepthRange range) { depth_ = range; }
  void setImageSize(int width, int height);

  const Vec3f& eye() const { return eye_; }
  const Vec3f& left() const { return l_axis_; }  // the seed's L: screen +x
  const Vec3f& up() const { return u_axis_; }
  const Vec3f& direction() const { return d_axis_; }
  float viewportLeft() const { return l_; }
  float viewportRight() const { return r_; }
  float viewportBottom() const { return b_; }
  float viewportTop() const { return t_; }
  float nearDistance() const { return n_; }
  float farDistance() const { return f_; }
  ProjectionKind projection() const { return kind_; }
  DepthRange depthRange() const { return depth_; }
  int imageWidth() const { return width_; }
  int imageHeight() const { return height_; }
  FrameHandedness handedness() const;
  // How a world triangle whose right-hand-rule normal faces the camera appears on the image.
  ImageWinding frontFaceWinding() const;

  // Y = Rᵀ(X − E).
  Vec3f worldToCamera(const Vec3f& x) const;
  Vec3f cameraToWorld(const Vec3f& y) const;
  // [Rᵀ  −RᵀE; 0 1].
  Mat4f viewMatrix() const;
  // The homogeneous projection of the header comment (camera → clip coordinates).
  Mat4f projectionMatrix() const;
  // projectionMatrix() · viewMatrix().
  Mat4f viewProjectionMatrix() const;

  // World point → (x″, y″, z′): pixel position (y down, pixel centres at +0.5) and depth in
  // [0, 1] (reversed if so set). Meaningless for points with z ≤ 0 in perspective.
  Vec3f project(const Vec3f& x) const;
  // Normalized device coordinates (x′, y′, z′) of a world point, by the explicit formulas.
  Vec3f toNdc(const Vec3f& x) const;
  // The ray through pixel position (x, y) (same convention as project): from the eye for
  // perspective, from the near plane along D for orthographic; unit direction. The ray passes
  // through the near-plane point of that pixel position.
  Ray pickRay(float x, float y) const;
  // Six world planes, normals inward, in Frustum::PlaneIndex order (left, right, bottom, top,
  // near, far): a point is inside iff l ≤ n x/z ≤ r, b ≤ n y/z ≤ t, n ≤ z ≤ f in camera
  // coordinates (perspective) or l ≤ x ≤ r, … (orthographic).
  Frustum frustum() const;

 private:
  Vec3f eye_{0, 0, 0};
  Vec3f l_axis_{1, 0, 0}, u_axis_{0, 1, 0}, d_axis_{0, 0, 1};
  float l_ = -1, r_ = 1, b_ = -1, t_ = 1, n_ = 1, f_ = 1000;
  ProjectionKind kind_ = ProjectionKind::kPerspective;
  DepthRange depth_ = DepthRange::kStandard;
  int width_ = 640, height_ = 480;
};

}  // namespace tessera
