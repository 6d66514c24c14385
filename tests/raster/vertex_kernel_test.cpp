// The vertex kernel (src/tessera/raster/vertex_kernel.cpp): the Highway path (the widest
// target this CPU has) gives the same bits as the scalar path on random vertices, including
// vertices behind the eye, outside the guard band, huge and non-finite ones; and both agree
// with a double-precision evaluation of the same formulas.
#include "tessera/raster/detail/vertex_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "tessera/core/quat.h"
#include "tessera/core/transform.h"
#include "tessera/raster/detail/shading.h"
#include "tessera/scene/camera.h"

namespace tessera::detail {
namespace {

struct Buffers {
  std::vector<float> f[9];
  std::vector<int32_t> fx, fy;
  std::vector<uint32_t> code;
  explicit Buffers(size_t n) {
    for (auto& v : f) v.assign(n, -7.0f);
    fx.assign(n, -7);
    fy.assign(n, -7);
    code.assign(n, 7777);
  }
  VertexKernelOut out() {
    return {f[0].data(), f[1].data(), f[2].data(), f[3].data(), f[4].data(), f[5].data(),
            f[6].data(), fx.data(),   fy.data(),   f[7].data(), f[8].data(), code.data()};
  }
};

TEST(VertexKernel, SimdEqualsScalarBitForBitAndDoublePrecision) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    // A real camera and a random similarity, as the pipeline builds them.
    Camera cam = Camera::perspective(0.8f + 0.3f * u(rng), 16.0f / 9, 0.5f, 40);
    if (trial % 4 == 3) cam.setProjection(ProjectionKind::kOrthographic);
    cam.lookAt({12 * u(rng), 12 * u(rng), 14}, {u(rng), u(rng), u(rng)}, {0, 1, 0},
               FrameHandedness::kLeftHanded);
    const Transform world{
        Quatf::fromAxisAngle(normalize(Vec3f{u(rng), u(rng), 1}), 3 * u(rng)).toMatrix(),
        1.5f + u(rng), Vec3f{u(rng), u(rng), u(rng)}};
    const Mat4f mvp = cam.viewProjectionMatrix() * world.toMatrix();
    VertexKernelParams p;
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) p.mvp[4 * r + k] = mvp[r][k];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) p.rot[3 * r + k] = world.rotation[r][k];
    p.scale = world.scale;
    p.trans[0] = world.translation.x, p.trans[1] = world.translation.y;
    p.trans[2] = world.translation.z;
    p.gx = 9.5f, p.gy = 16.2f, p.half_w = 960, p.half_h = 540;
    p.perspective = trial % 4 != 3;
    const size_t n = 1000 + size_t(trial) * 7;  // a tail that is not a multiple of the lanes
    std::vector<float> pos(3 * n);
    for (size_t i = 0; i < 3 * n; ++i) pos[i] = u(rng) * (trial % 3 == 0 ? 1000.0f : 3.0f);
    pos[3] = std::numeric_limits<float>::quiet_NaN();
    pos[7] = std::numeric_limits<float>::infinity();
    pos[11] = 3e38f;
    Buffers simd(n), scalar(n);
    vertexKernel(p, pos.data(), n, simd.out(), true);
    vertexKernel(p, pos.data(), n, scalar.out(), false);
    for (int k = 0; k < 9; ++k)
      ASSERT_EQ(std::memcmp(simd.f[k].data(), scalar.f[k].data(), n * sizeof(float)), 0)
          << "array " << k << " trial " << trial;
    ASSERT_EQ(simd.fx, scalar.fx);
    ASSERT_EQ(simd.fy, scalar.fy);
    ASSERT_EQ(simd.code, scalar.code);
    EXPECT_EQ(scalar.code[1], kInvalid);
    EXPECT_EQ(scalar.code[2], kInvalid);
    size_t projected = 0;
    for (size_t i = 0; i < n; ++i) {
      const double x = pos[3 * i], y = pos[3 * i + 1], z = pos[3 * i + 2];
      if (!std::isfinite(x * y * z) || std::abs(x) + std::abs(y) + std::abs(z) > 1e30) continue;
      double c[4];
      for (int r = 0; r < 4; ++r)
        c[r] = double(p.mvp[4 * r]) * x + double(p.mvp[4 * r + 1]) * y +
               double(p.mvp[4 * r + 2]) * z + double(p.mvp[4 * r + 3]);
      const double mag = std::abs(x) + std::abs(y) + std::abs(z) + 1;
      for (int r = 0; r < 4; ++r) ASSERT_NEAR(scalar.f[r][i], c[r], 1e-5 * mag * 8) << i;
      const double wx =
          (double(p.rot[0]) * x + double(p.rot[1]) * y + double(p.rot[2]) * z) * double(p.scale) +
          double(p.trans[0]);
      ASSERT_NEAR(scalar.f[4][i], wx, 1e-5 * mag * 8);
      if (!(scalar.code[i] & (kNeedsClip | kInvalid))) {
        ++projected;
        const double sx = (c[0] / c[3] + 1) * double(p.half_w) * 256;
        ASSERT_NEAR(double(scalar.fx[i]), sx, 2 + 1e-5 * std::abs(sx)) << i;
        ASSERT_GE(c[2], -1e-4 * std::abs(c[3]));  // in front of the near plane
      }
    }
    if (trial % 3 != 0) {
      EXPECT_GT(projected, n / 10);
    }
    // The screen form (the position pass's): SIMD = scalar, and both equal the full form's
    // results rewritten by its definition.
    p.width = 1920, p.height = 1080;
    std::vector<int32_t> xy_simd(2 * n, -7), xy_scalar(2 * n, -7);
    std::vector<uint32_t> code_simd(n, 7777), code_scalar(n, 7777);
    VertexKernelOut screen{};
    screen.xy = xy_simd.data(), screen.code = code_simd.data();
    vertexKernel(p, pos.data(), n, screen, true);
    screen.xy = xy_scalar.data(), screen.code = code_scalar.data();
    vertexKernel(p, pos.data(), n, screen, false);
    ASSERT_EQ(xy_simd, xy_scalar) << "trial " << trial;
    ASSERT_EQ(code_simd, code_scalar) << "trial " << trial;
    size_t sentinels = 0;
    for (size_t i = 0; i < n; ++i) {
      if (scalar.code[i] & (kNeedsClip | kInvalid)) {
        ++sentinels;
        ASSERT_EQ(xy_scalar[2 * i], kScreenSentinel) << i;
        ASSERT_EQ(xy_scalar[2 * i + 1], kScreenSentinel) << i;
        ASSERT_EQ(code_scalar[i], scalar.code[i]) << i;
        continue;
      }
      ASSERT_EQ(xy_scalar[2 * i], scalar.fx[i]) << i;
      ASSERT_EQ(xy_scalar[2 * i + 1], scalar.fy[i]) << i;
      const int32_t fx = scalar.fx[i], fy = scalar.fy[i];
      const uint32_t side = (fx < 0 ? kOutLeft : 0u) | (fx > 1920 * 256 ? kOutRight : 0u) |
                            (fy > 1080 * 256 ? kOutBottom : 0u) | (fy < 0 ? kOutTop : 0u);
      ASSERT_EQ(code_scalar[i], (scalar.code[i] & ~kOutSides) | side) << i;
    }
    EXPECT_GT(sentinels, 0u);
  }
}

// The light kernel: SIMD = scalar bit for bit, and both agree with detail/shading.h's shade()
// (the per-pixel Phong code) to float rounding.
TEST(LightKernel, SimdEqualsScalarAndMatchesShade) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  const size_t n = 777;
  std::vector<float> normals(3 * n), wx(n), wy(n), wz(n);
  for (size_t i = 0; i < n; ++i) {
    normals[3 * i] = u(rng), normals[3 * i + 1] = u(rng), normals[3 * i + 2] = u(rng);
    wx[i] = 5 * u(rng), wy[i] = 5 * u(rng), wz[i] = 5 * u(rng);
  }
  normals[0] = normals[1] = normals[2] = 0;  // a zero normal: ambient only
  KernelLight lights[2];
  lights[0].dir[0] = 0.48f, lights[0].dir[1] = -0.6f, lights[0].dir[2] = -0.64f;
  lights[0].color[0] = 0.9f, lights[0].color[1] = 0.8f, lights[0].color[2] = 0.7f;
  lights[1].point = true;
  lights[1].pos[0] = 3, lights[1].pos[1] = 4, lights[1].pos[2] = 2;
  for (bool perspective : {true, false}) {
    for (int shininess : {0, 1, 32, 77}) {
      LightKernelParams p;
      const Quatf q = Quatf::fromAxisAngle(normalize(Vec3f{0.2f, 1, 0.3f}), 0.7f);
      const Mat3f rot = q.toMatrix();
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) p.rot[3 * r + k] = rot[r][k];
      p.lights = lights;
      p.light_count = 2;
      p.ambient[0] = 0.1f, p.ambient[1] = 0.12f, p.ambient[2] = 0.14f;
      p.base[0] = 0.8f, p.base[1] = 0.5f, p.base[2] = 0.3f;
      p.specular[0] = p.specular[1] = p.specular[2] = 0.5f;
      p.specular_on = shininess > 0;
      p.shininess = shininess;
      p.eye[0] = 1, p.eye[1] = 2, p.eye[2] = 9;
      p.view[0] = 0, p.view[1] = 0, p.view[2] = -1;
      p.perspective = perspective;
      std::vector<float> a(3 * n), b(3 * n);
      lightKernel(p, normals.data(), wx.data(), wy.data(), wz.data(), n, a.data(), true);
      lightKernel(p, normals.data(), wx.data(), wy.data(), wz.data(), n, b.data(), false);
      ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
      // Against shade().
      RasterMaterial mat;
      mat.base_color = {0.8f, 0.5f, 0.3f, 1};
      mat.specular = {0.5f, 0.5f, 0.5f};
      mat.shininess = float(shininess);
      RasterLight rl[2];
      rl[0].direction = {0.48f, -0.6f, -0.64f};
      rl[0].color = {0.9f, 0.8f, 0.7f};
      rl[1].type = LightType::kPoint;
      rl[1].position = {3, 4, 2};
      ShadeContext sc;
      sc.material = &mat;
      sc.lights = rl;
      sc.ambient = {0.1f, 0.12f, 0.14f};
      sc.eye = {1, 2, 9};
      sc.view_dir = {0, 0, -1};
      sc.perspective = perspective;
      for (size_t i = 0; i < n; ++i) {
        const Vec3f nw = rot * Vec3f{normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]};
        const Vec3f ref = shade(sc, {wx[i], wy[i], wz[i]}, normalizeOrZero(nw));
        ASSERT_NEAR(b[3 * i], ref.x, 1e-5f) << i;
        ASSERT_NEAR(b[3 * i + 1], ref.y, 1e-5f) << i;
        ASSERT_NEAR(b[3 * i + 2], ref.z, 1e-5f) << i;
      }
    }
  }
}

}  // namespace
}  // namespace tessera::detail
