// Tests of the triangle pipeline (src/tessera/raster/pipeline.cpp) — seed 004 slides 16–21.
// References: the parity of closed surfaces (every ray enters as often as it leaves, a convex
// one exactly once), a fan whose triangles tile a disc, ray casting through the pixel centres
// (Camera::pickRay and a double-precision ray/triangle test) for clipping and huge triangles,
// and the same frame on 1, 2 and 4 threads and with SIMD off.
#include "tessera/raster/pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "tessera/core/parallel.h"
#include "tessera/mesh/generators.h"
#include "tessera/mesh/triangulate.h"

namespace tessera {
namespace {

Camera viewOf(Vec3f eye, Vec3f target, int w, int h, float fov_deg = 40) {
  Camera c = Camera::perspective(fov_deg * std::numbers::pi_v<float> / 180, float(w) / float(h),
                                 0.1f, 100);
  c.lookAt(eye, target, {0, 1, 0}, FrameHandedness::kLeftHanded);
  c.setImageSize(w, h);
  return c;
}

struct Counts {
  std::vector<uint16_t> front, back;
  std::vector<float> depth;
  Image image;
  RasterStats stats;
};

Counts render(const Camera& cam, const TriangleMesh& mesh, CullMode cull = CullMode::kNone,
              Shading shading = Shading::kGouraud) {
  Counts c;
  Rasterizer r;
  DrawCall call;
  call.mesh = &mesh;
  call.cull = cull;
  call.shading = shading;
  RasterOptions o;
  o.front_counts = &c.front;
  o.back_counts = &c.back;
  RasterLight light;
  light.direction = normalize(Vec3f{-1, -2, -1});
  EXPECT_TRUE(r.render(cam, {&call, 1}, {&light, 1}, o, c.image, &c.stats).isOk());
  c.depth = r.depth();
  return c;
}

TriangleMesh tri(const PolygonMesh& m) {
  return triangulate(m);
}

// Closed convex meshes: every pixel the silhouette covers gets exactly one front fragment and
// one back fragment; closed non-convex ones: as many front as back fragments on every pixel.
TEST(RasterPipeline, ClosedMeshesAreWatertight) {
  std::vector<std::pair<TriangleMesh, bool>> meshes;  // mesh, convex
  meshes.emplace_back(*sphere(1, 37, 23), true);
  meshes.emplace_back(tri(*platonicSolid(3, 5)), true);
  meshes.emplace_back(tri(*platonicSolid(5, 3)), true);
  meshes.emplace_back(*geodesicSphere(1, 3), true);
  meshes.emplace_back(*torus(1, 0.4f, 41, 19), false);
  const Vec3f eyes[] = {{0.3f, 0.7f, 3.1f}, {2.2f, -1.3f, 1.7f}, {0.01f, 3.3f, 0.02f}};
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    for (const Vec3f& eye : eyes) {
      Counts c = render(viewOf(eye, {0.05f, -0.02f, 0.03f}, 173, 131), meshes[mi].first);
      size_t inside = 0;
      for (size_t p = 0; p < c.front.size(); ++p) {
        if (meshes[mi].second) {
          ASSERT_LE(c.front[p], 1) << "mesh " << mi << " pixel " << p;
          ASSERT_EQ(c.front[p], c.back[p]) << "mesh " << mi << " pixel " << p;
        } else {
          ASSERT_EQ(c.front[p], c.back[p]) << "mesh " << mi << " pixel " << p;
        }
        inside += c.front[p] > 0;
      }
      EXPECT_GT(inside, 1000u) << "mesh " << mi;
    }
  }
}

// 1,000 triangles around one vertex tiling a disc (a closed fan): every pixel centre inside the
// disc's polygon is written exactly once, none twice.
TEST(RasterPipeline, FanAroundOneVertexCoversEachPixelOnce) {
  TriangleMesh fan;
  const int n = 1000;
  fan.positions.push_back({0.013f, -0.007f, 0});
  for (int i = 0; i < n; ++i) {
    const float a = 2 * std::numbers::pi_v<float> * float(i) / float(n);
    fan.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int i = 0; i < n; ++i) fan.addTriangle(0, uint32_t(1 + i), uint32_t(1 + (i + 1) % n));
  Counts c = render(viewOf({0, 0, 3.5f}, {0, 0, 0}, 256, 256), fan);
  size_t covered = 0;
  for (size_t p = 0; p < c.front.size(); ++p) {
    const uint32_t total = uint32_t(c.front[p]) + c.back[p];
    ASSERT_LE(total, 1u) << "pixel " << p;
    covered += total;
  }
  // The disc seen at this distance covers about π r² pixels; all of them are hit once.
  const Camera cam = viewOf({0, 0, 3.5f}, {0, 0, 0}, 256, 256);
  const float r = cam.project({1, 0, 0}).x - cam.project({0, 0, 0}).x;
  EXPECT_NEAR(double(covered), std::numbers::pi * r * r, 0.01 * std::numbers::pi * r * r);
  // Interior pixels well inside the disc are all covered (no holes at the shared edges).
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const float dx = float(x) + 0.5f - 128, dy = float(y) + 0.5f - 128;
      if (dx * dx + dy * dy < (r - 2) * (r - 2)) {
        const size_t p = size_t(y) * 256 + size_t(x);
        ASSERT_EQ(c.front[p] + c.back[p], 1) << x << "," << y;
      }
    }
}

// Möller–Trumbore in double: the pick ray of a pixel hits the triangle at distance t along the
// unit direction, with the barycentric margin (distance from an edge) returned too.
bool rayHits(const Ray& ray, const Vec3f& a, const Vec3f& b, const Vec3f& c, double& t,
             double& margin) {
  auto d3 = [](const Vec3f& v) { return std::array<double, 3>{v.x, v.y, v.z}; };
  auto sub = [](std::array<double, 3> u, std::array<double, 3> v) {
    return std::array<double, 3>{u[0] - v[0], u[1] - v[1], u[2] - v[2]};
  };
  auto crs = [](std::array<double, 3> u, std::array<double, 3> v) {
    return std::array<double, 3>{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                                 u[0] * v[1] - u[1] * v[0]};
  };
  auto dt = [](std::array<double, 3> u, std::array<double, 3> v) {
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  };
  auto o = d3(ray.origin), d = d3(ray.direction);
  auto e1 = sub(d3(b), d3(a)), e2 = sub(d3(c), d3(a));
  auto p = crs(d, e2);
  double det = dt(e1, p);
  if (std::abs(det) < 1e-18) return false;
  auto s = sub(o, d3(a));
  double u = dt(s, p) / det;
  auto q = crs(s, e1);
  double v = dt(d, q) / det;
  t = dt(e2, q) / det;
  margin = std::min({u, v, 1 - u - v});
  return margin >= 0;
}

// Random large triangles, many crossing the near plane or passing behind the eye: the covered
// pixels equal the pixels whose pick ray hits the triangle between near and far, except within
// a hair of an edge (where both answers are legitimate).
TEST(RasterPipeline, ClippingMatchesRayCastingThroughPixelCentres) {
  std::mt19937 rng(404);
  std::uniform_real_distribution<float> u(-6, 6);
  const int w = 120, h = 90;
  const Camera cam = viewOf({0, 0, 0.5f}, {0, 0, -1}, w, h, 60);
  size_t checked = 0, mismatches = 0, depth_checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    TriangleMesh m;
    for (int k = 0; k < 3; ++k) m.positions.push_back({u(rng), u(rng), u(rng) * 1.5f - 2});
    m.addTriangle(0, 1, 2);
    Counts c = render(cam, m);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Ray ray = cam.pickRay(float(x) + 0.5f, float(y) + 0.5f);
        double t = 0, margin = 0;
        bool hit = rayHits(ray, m.positions[0], m.positions[1], m.positions[2], t, margin);
        // Depth of the hit along the view direction within [near, far].
        const double z = t * double(dot(ray.direction, cam.direction()));
        const bool in_depth = z >= cam.nearDistance() && z <= cam.farDistance();
        const size_t p = size_t(y) * w + size_t(x);
        const bool drawn = c.front[p] + c.back[p] > 0;
        if (std::abs(margin) < 2e-3 || std::abs(z - cam.nearDistance()) < 1e-3) continue;
        ++checked;
        if (drawn != (hit && in_depth)) ++mismatches;
        if (!drawn) {
          ASSERT_EQ(c.depth[p], 1.0f) << "cleared depth at " << x << "," << y;
        }
        if (drawn && hit && in_depth) {
          // The z-buffer holds the camera's z′ of the hit point.
          const float ref = cam.project(ray.at(float(t))).z;
          ASSERT_NEAR(c.depth[p], ref, 1e-4f + 1e-3f * (1 - ref)) << x << "," << y;
          ++depth_checked;
        }
      }
  }
  EXPECT_GT(checked, 100000u);
  EXPECT_GT(depth_checked, 50000u);
  EXPECT_EQ(mismatches, 0u);
}

// Back faces are culled by the sign of the image-space area: a closed mesh with culling on
// shows only front fragments, and exactly the pixels it shows with culling off.
TEST(RasterPipeline, BackFaceCullingKeepsTheSilhouette) {
  TriangleMesh m = *sphere(1, 29, 17);
  const Camera cam = viewOf({0.4f, 0.6f, 3}, {0, 0, 0}, 160, 120);
  Counts off = render(cam, m, CullMode::kNone);
  Counts on = render(cam, m, CullMode::kBack);
  for (size_t p = 0; p < on.front.size(); ++p) {
    ASSERT_EQ(on.back[p], 0);
    ASSERT_EQ(on.front[p], off.front[p]);
  }
  EXPECT_GT(on.stats.triangles_culled, m.triangleCount() / 3);
  EXPECT_EQ(on.image, off.image);  // the depth test hid the back faces anyway
}

// The same frame, byte for byte, on 1, 2 and 4 threads and with SIMD off.
TEST(RasterPipeline, ImagesAreBitIdenticalForAnyThreadCountAndSimdPath) {
  // Big and tiny triangles (a dense sphere far away: most are sub-pixel), one crossing the near
  // plane, culling on and off, every shading mode.
  std::vector<TriangleMesh> meshes{*sphere(1, 64, 32), *torus(1.2f, 0.3f, 96, 32),
                                   tri(*platonicSolid(3, 4)), *sphere(0.4f, 400, 200),
                                   TriangleMesh{}};
  // A floor reaching behind the eye (clipped at the near plane).
  meshes[4].positions = {{-100, -1, -100}, {100, -1, -100}, {100, -1, 100}, {-100, -1, 100}};
  meshes[4].addTriangle(0, 2, 1);
  meshes[4].addTriangle(0, 3, 2);
  std::vector<DrawCall> calls;
  const Vec3f places[5] = {{-1.5f, 0, 0}, {0, 0, 0}, {1.5f, 0, 0}, {0.3f, 1.2f, -6}, {0, 0, 0}};
  for (size_t i = 0; i < meshes.size(); ++i) {
    DrawCall c;
    c.mesh = &meshes[i];
    c.world = Transform::fromTranslation(places[i]);
    c.cull = i == 1 ? CullMode::kNone : i == 2 ? CullMode::kFront : CullMode::kBack;
    c.shading = Shading(i % 3);
    c.material.specular = {0.5f, 0.5f, 0.5f};
    c.material.shininess = 32;
    c.wire_overlay = i == 2;
    calls.push_back(c);
  }
  RasterLight lights[2];
  lights[0].direction = normalize(Vec3f{-1, -1, -1});
  lights[1].type = LightType::kPoint;
  lights[1].position = {2, 3, 4};
  const Camera cam = viewOf({0.5f, 1.5f, 5}, {0, 0, 0}, 331, 217);
  Image ref;
  RasterStats ref_stats;
  for (int threads : {1, 2, 4}) {
    for (bool simd : {true, false}) {
      ThreadLimit limit(threads);
      Rasterizer r;
      RasterOptions o;
      o.simd = simd;
      Image img;
      RasterStats st;
      ASSERT_TRUE(r.render(cam, calls, lights, o, img, &st).isOk());
      ASSERT_GT(st.pixels_shaded, 20000u);
      if (ref.pixels.empty()) {
        ref = img;
        ref_stats = st;
        EXPECT_GT(st.triangles_clipped, 0u);
        EXPECT_GT(st.triangles_degenerate, 10000u);
      } else {
        ASSERT_EQ(img, ref) << threads << " threads, simd " << simd;
        EXPECT_EQ(st.triangles_rejected, ref_stats.triangles_rejected);
        EXPECT_EQ(st.triangles_clipped, ref_stats.triangles_clipped);
        EXPECT_EQ(st.triangles_culled, ref_stats.triangles_culled);
        EXPECT_EQ(st.triangles_degenerate, ref_stats.triangles_degenerate);
        EXPECT_EQ(st.triangles_rasterized, ref_stats.triangles_rasterized);
        EXPECT_EQ(st.pixels_shaded, ref_stats.pixels_shaded);
      }
    }
  }
}

// The fast paths for small triangles (boxes of ≤ 2 × 2 pixels: coverage from set-up; ≤ 4 × 4:
// coverage in int32 at raster) against the general per-triangle path, which counting the
// writes forces: the same image and the same write counts, on grids of 1.6- and 3.8-pixel
// cells across the corner of four tiles and on dense spheres.
TEST(RasterPipeline, TinyTrianglePathEqualsTheGeneralPath) {
  // A square of n × n cells at z = 0 whose vertex at world (−0.017, −0.017) lands at pixel
  // 63.4 of the view below, so cells straddle the tile edges x = 64 and y = 64.
  auto grid = [](int n) {
    TriangleMesh m;
    const float cell = 1.4f / float(n), first = -0.017f - cell * float(n / 2);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        m.positions.push_back({first + cell * float(i), first + cell * float(j), 0});
        m.normals.push_back({0, 0, 1});
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n) + 1, d = c + 1;
        m.addTriangle(a, b, d);
        m.addTriangle(a, d, c);
      }
    return m;
  };
  const TriangleMesh fine = grid(30), coarse = grid(13);  // 1.6- and 3.8-pixel cells
  const TriangleMesh dense = *sphere(1, 600, 300);
  RasterLight light;
  light.direction = normalize(Vec3f{-1, -1, -1});
  struct Case {
    const TriangleMesh* mesh;
    Camera cam;
    int copies;
  };
  const Case cases[] = {{&fine, viewOf({0, 0, 5}, {0, 0, 0}, 128, 128), 1},
                        {&coarse, viewOf({0, 0, 5}, {0, 0, 0}, 128, 128), 1},
                        {&dense, viewOf({0.3f, 0.4f, 6}, {0, 0, 0}, 300, 200), 3}};
  for (const Case& k : cases) {
    std::vector<DrawCall> calls;
    for (int i = 0; i < k.copies; ++i) {
      DrawCall c;
      c.mesh = k.mesh;
      c.world = Transform::fromTranslation({1.1f * float(i - k.copies / 2), 0.05f * float(i), 0});
      c.shading = Shading::kGouraud;
      c.cull = CullMode::kNone;
      calls.push_back(c);
    }
    for (bool simd : {true, false}) {
      Rasterizer r;
      RasterOptions fast, general;
      fast.simd = general.simd = simd;
      std::vector<uint16_t> front, back;
      general.front_counts = &front;
      general.back_counts = &back;
      Image a, b;
      RasterStats sa, sb;
      ASSERT_TRUE(r.render(k.cam, calls, {&light, 1}, fast, a, &sa).isOk());
      ASSERT_TRUE(r.render(k.cam, calls, {&light, 1}, general, b, &sb).isOk());
      ASSERT_EQ(a, b) << "simd " << simd;
      EXPECT_EQ(sa.pixels_shaded, sb.pixels_shaded);
      EXPECT_EQ(sa.pixels_covered, sb.pixels_covered);
      EXPECT_GT(sa.triangles_rasterized, 300u);
    }
  }
}

// Strips and fans (seed 004 slides 25–26) draw exactly the triangles of the equivalent list:
// a grid as strips with restarts and a disc as a fan give the same image as their lists.
TEST(RasterPipeline, StripsAndFansEqualTheirTriangleLists) {
  const int n = 12;
  TriangleMesh grid_strip, grid_list;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x)
      grid_strip.positions.push_back(
          {float(x) / n - 0.5f, float(y) / n - 0.5f, 0.1f * float(x % 3)});
  grid_list.positions = grid_strip.positions;
  for (int y = 0; y < n; ++y) {
    if (y > 0) grid_strip.indices.push_back(kPrimitiveRestart);
    for (int x = 0; x <= n; ++x) {
      grid_strip.indices.push_back(uint32_t(y * (n + 1) + x));
      grid_strip.indices.push_back(uint32_t((y + 1) * (n + 1) + x));
    }
    for (int x = 0; x < n; ++x) {
      const uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      grid_list.addTriangle(a, c, b);  // the strip's winding: (a, c, b), then (b, c, d)
      grid_list.addTriangle(b, c, d);
    }
  }
  TriangleMesh fan, fan_list;
  fan.positions.push_back({0, 0, 0.2f});
  for (int i = 0; i <= 30; ++i) {
    const float t = 2 * std::numbers::pi_v<float> * float(i) / 30;
    fan.positions.push_back({0.4f * std::cos(t), 0.4f * std::sin(t), 0});
  }
  fan_list.positions = fan.positions;
  for (uint32_t i = 0; i <= 30; ++i) fan.indices.push_back(i);
  for (uint32_t i = 1; i < 30; ++i) fan_list.addTriangle(0, i, i + 1);
  const Camera cam = viewOf({0.2f, 0.3f, 2}, {0, 0, 0}, 200, 150);
  for (CullMode cull : {CullMode::kNone, CullMode::kBack}) {
    DrawCall a, b;
    a.cull = b.cull = cull;
    a.mesh = &grid_strip;
    a.primitive = Primitive::kTriangleStrip;
    b.mesh = &grid_list;
    DrawCall c = a, d = b;
    c.mesh = &fan;
    c.primitive = Primitive::kTriangleFan;
    c.world = d.world = Transform::fromTranslation({0.3f, 0, 0.3f});
    d.mesh = &fan_list;
    Rasterizer r;
    Image strip_image, list_image;
    RasterStats s1, s2;
    const DrawCall first[2] = {a, c}, second[2] = {b, d};
    ASSERT_TRUE(r.render(cam, first, {}, {}, strip_image, &s1).isOk());
    ASSERT_TRUE(r.render(cam, second, {}, {}, list_image, &s2).isOk());
    EXPECT_EQ(s1.triangles_submitted, size_t(2 * n * n + 29));
    EXPECT_EQ(s1.triangles_submitted, s2.triangles_submitted);
    EXPECT_EQ(s1.triangles_culled, s2.triangles_culled);
    EXPECT_GT(s1.pixels_covered, 5000u);
    EXPECT_EQ(strip_image, list_image);
  }
}

TEST(RasterPipeline, BadInputsGiveErrors) {
  Rasterizer r;
  Image img;
  Camera cam = viewOf({0, 0, 3}, {0, 0, 0}, 20000, 10);
  EXPECT_FALSE(r.render(cam, {}, {}, {}, img).isOk());
  cam.setImageSize(16, 16);
  DrawCall c;  // no mesh
  EXPECT_FALSE(r.render(cam, {&c, 1}, {}, {}, img).isOk());
  TriangleMesh bad;
  bad.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.indices = {0, 1, 7};  // out of range: skipped, never read
  c.mesh = &bad;
  RasterStats st;
  EXPECT_TRUE(r.render(cam, {&c, 1}, {}, {}, img, &st).isOk());
  EXPECT_EQ(st.triangles_rasterized, 0u);
  // NaN positions: rejected or degenerate, never drawn, no crash.
  bad.indices = {0, 1, 2};
  bad.positions[1] = {std::nanf(""), 0, 0};
  EXPECT_TRUE(r.render(cam, {&c, 1}, {}, {}, img, &st).isOk());
  EXPECT_EQ(st.pixels_covered, 0u);
}

}  // namespace
}  // namespace tessera
