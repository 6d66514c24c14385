// The rasterizer (tessera/raster/pipeline.h) against an independent reference: Mesa's software
// OpenGL (OSMesa, llvmpipe) renders the same meshes with the same camera, and the coverage
// masks (pixel covered by some triangle or not) must agree on ≥ 99.5% of the pixels (issue
// "Correctness"). Where both cover a pixel the depths z′ must agree too (24-bit GL depth vs the
// float z-buffer), and the Gouraud colours are reported (same lighting formula on both sides).
//
// The reference itself is checked first (OsmesaReference.*): small triangles centred on world
// points must land, in GL, where Camera::project puts those points, for right- and left-handed
// frames, an off-centre frustum, orthographic and reversed depth; so a disagreement of the
// masks points at the rasterizer, not at the camera mapping of osmesa_ref.cpp.
//
// Meshes: sphere, torus, an open cylinder (its inside is back-facing: what culling removes
// shows), cube, icosahedron and dodecahedron through triangulate(), three transformed torus
// instances, and armadillo.off when TESSERA_MESHES names a folder holding it. 640×480, cull
// none and back, right- and left-handed frames. Without OSMesa every test is skipped.
// TESSERA_PEER_IMAGES=DIR writes both renderings of every case there as PNG (to look at).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/normals.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/raster/pipeline.h"
#include "tessera/scene/camera.h"

#ifdef TESSERA_HAVE_OSMESA
#include "osmesa/osmesa_ref.h"
#endif

namespace {

using namespace tessera;

[[maybe_unused]] constexpr const char* kNoOsmesa =
    "OSMesa (libosmesa6-dev) not installed: the rasterizer's reference tests need Mesa's "
    "software OpenGL (pkg-config osmesa); install it and reconfigure";

constexpr int kWidth = 640, kHeight = 480;
constexpr double kMinAgreement = 0.995;  // the bound, fraction of all pixels

struct Scene {
  std::vector<TriangleMesh> meshes;
  struct Instance {
    size_t mesh;
    Transform world;
  };
  std::vector<Instance> instances;
};

TriangleMesh withSmoothNormals(TriangleMesh m) {
  if (m.normals.size() != m.positions.size()) m.normals = vertexNormals(m);
  return m;
}

TriangleMesh fromPolygons(const Expected<PolygonMesh>& p) {
  EXPECT_TRUE(p.hasValue()) << p.error();
  return p ? withSmoothNormals(triangulate(*p)) : TriangleMesh{};
}

TriangleMesh fromTriangles(const Expected<TriangleMesh>& t) {
  EXPECT_TRUE(t.hasValue()) << t.error();
  return t ? withSmoothNormals(*t) : TriangleMesh{};
}

Scene single(TriangleMesh m) {
  Scene s;
  s.meshes.push_back(std::move(m));
  s.instances.push_back({0, Transform::identity()});
  return s;
}

struct MeshCase {
  const char* name;
  std::function<Scene()> make;
};

const std::vector<MeshCase>& meshCases() {
  static const std::vector<MeshCase> cases = {
      {"sphere", [] { return single(fromTriangles(sphere(1.0f, 48, 24))); }},
      {"torus", [] { return single(fromTriangles(torus(1.0f, 0.35f, 64, 24))); }},
      {"open_cylinder",
       [] { return single(fromTriangles(cylinder(0.6f, -1.0f, 1.0f, 40, 4, false))); }},
      {"cube",
       [] {
         return single(fromPolygons(box({-0.7f, -0.6f, -0.5f}, {0.7f, 0.6f, 0.5f})));
       }},
      {"icosahedron", [] { return single(fromPolygons(platonicSolid(3, 5))); }},
      {"dodecahedron", [] { return single(fromPolygons(platonicSolid(5, 3))); }},
      {"torus_instances",
       [] {
         Scene s = single(fromTriangles(torus(1.0f, 0.3f, 48, 16)));
         s.instances.clear();
         const Vec3f axes[3] = {{1, 0, 0}, {0, 1, 1}, {1, 1, 0}};
         for (int i = 0; i < 3; ++i) {
           Quat<float> q = Quat<float>::fromAxisAngle(normalize(axes[i]), 0.6f + 0.7f * float(i));
           s.instances.push_back(
               {0, Transform::fromParts(q, 0.45f + 0.15f * float(i),
                                        {-1.3f + 1.3f * float(i), 0.3f * float(i % 2), 0.0f})});
         }
         return s;
       }},
      {"armadillo",
       []() -> Scene {
         const char* dir = std::getenv("TESSERA_MESHES");
         if (!dir || !*dir) return {};
         Expected<io::MeshDocument> doc = io::readMesh(std::string(dir) + "/armadillo.off");
         if (!doc) return {};
         return single(withSmoothNormals(triangulate(doc->mesh)));
       }},
  };
  return cases;
}

struct Bounds {
  Vec3f center;
  float radius;
};

Bounds bounds(const Scene& s) {
  Vec3f lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (const Scene::Instance& in : s.instances)
    for (const Vec3f& p : s.meshes[in.mesh].positions) {
      Vec3f q = in.world.applyPoint(p);
      lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
      hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
    }
  return {(lo + hi) * 0.5f, 0.5f * length(hi - lo)};
}

// lookAt + perspective: the sphere around the bounding box spans the image height, seen from
// an oblique direction so that open and non-convex parts show their back faces.
[[maybe_unused]] Camera frameScene(const Scene& s, FrameHandedness hand, ProjectionKind kind) {
  Bounds b = bounds(s);
  const float fov = 0.7f, aspect = float(kWidth) / float(kHeight);
  const float dist = b.radius / std::sin(fov * 0.5f);
  const Vec3f dir = normalize(Vec3f{0.45f, 0.6f, 0.66f});
  const float near = std::max(dist - 1.3f * b.radius, 0.05f * dist), far = dist + 1.3f * b.radius;
  Camera c;
  if (kind == ProjectionKind::kPerspective) {
    c = Camera::perspective(fov, aspect, near, far);
  } else {
    float t = b.radius;
    c = Camera::orthographic(-aspect * t, aspect * t, -t, t, near, far);
  }
  c.setImageSize(kWidth, kHeight);
  c.lookAt(b.center + dir * dist, b.center, {0, 1, 0}, hand);
  return c;
}

[[maybe_unused]] RasterMaterial material() {
  RasterMaterial m;
  m.base_color = {0.8f, 0.7f, 0.6f, 1};
  m.specular = {0.3f, 0.3f, 0.3f};
  m.shininess = 24;
  return m;
}

[[maybe_unused]] std::vector<RasterLight> lights() {
  RasterLight key;
  key.direction = normalize(Vec3f{-0.4f, -0.8f, -0.45f});
  key.color = {0.9f, 0.9f, 0.85f};
  RasterLight fill;
  fill.type = LightType::kPoint;
  fill.position = {-4, 1, 3};
  fill.color = {0.25f, 0.3f, 0.35f};
  return {key, fill};
}

// Linear camera depth from z′ (standard range), to express depth errors in world units.
[[maybe_unused]] double linearDepth(const Camera& c, double zp) {
  double n = c.nearDistance(), f = c.farDistance();
  if (c.projection() == ProjectionKind::kOrthographic) return n + zp * (f - n);
  return n * f / (f - zp * (f - n));
}

#ifdef TESSERA_HAVE_OSMESA

peers::OsmesaRenderer& reference() {
  static Expected<peers::OsmesaRenderer> r = peers::OsmesaRenderer::create(kWidth, kHeight);
  if (!r) {
    ADD_FAILURE() << r.error();
    std::abort();
  }
  static bool announced = [] {
    std::printf("[ osmesa   ] %s\n", r->description().c_str());
    return true;
  }();
  (void)announced;
  return *r;
}

struct Frame {
  Image color;
  std::vector<float> depth;
  std::vector<uint8_t> covered;
};

Frame renderOsmesa(const Scene& s, const Camera& cam, CullMode cull) {
  peers::OsmesaRenderer& r = reference();
  std::vector<uint32_t> ids;
  for (const TriangleMesh& m : s.meshes) {
    Expected<uint32_t> id = r.upload(m);
    EXPECT_TRUE(id.hasValue()) << id.error();
    ids.push_back(id ? *id : 0);
  }
  std::vector<peers::OsmesaDraw> draws;
  for (const Scene::Instance& in : s.instances) {
    peers::OsmesaDraw d;
    d.mesh = ids[in.mesh];
    d.world = in.world;
    d.material = material();
    d.cull = cull;
    draws.push_back(d);
  }
  std::vector<RasterLight> l = lights();
  Frame f;
  Status st = r.draw(cam, draws, l, peers::OsmesaOptions{});
  EXPECT_TRUE(st.isOk()) << st.message();
  st = r.readBack(f.color, &f.depth, &f.covered);
  EXPECT_TRUE(st.isOk()) << st.message();
  return f;
}

struct TesseraFrame : Frame {
  std::vector<uint8_t> front, back;  // covered by a front- / back-facing triangle
};

TesseraFrame renderTessera(const Scene& s, const Camera& cam, CullMode cull) {
  std::vector<DrawCall> calls;
  for (const Scene::Instance& in : s.instances) {
    DrawCall d;
    d.mesh = &s.meshes[in.mesh];
    d.world = in.world;
    d.material = material();
    d.shading = Shading::kGouraud;
    d.cull = cull;
    calls.push_back(d);
  }
  std::vector<RasterLight> l = lights();
  std::vector<uint16_t> front, back;
  RasterOptions o;
  o.front_counts = &front;
  o.back_counts = &back;
  Rasterizer r;
  TesseraFrame f;
  Status st = r.render(cam, calls, l, o, f.color);
  EXPECT_TRUE(st.isOk()) << st.message();
  f.depth = r.depth();
  const size_t n = size_t(kWidth) * kHeight;
  f.covered.assign(n, 0);
  f.front.assign(n, 0);
  f.back.assign(n, 0);
  if (front.size() != n || back.size() != n || f.depth.size() != n) {
    ADD_FAILURE() << "Rasterizer: counts/depth not sized " << kWidth << "×" << kHeight;
    return f;
  }
  for (size_t i = 0; i < n; ++i) {
    f.front[i] = front[i] > 0;
    f.back[i] = back[i] > 0;
    // With back faces culled only front fragments cover (whether or not back_counts also
    // counts the culled ones).
    f.covered[i] = f.front[i] || (cull == CullMode::kNone && f.back[i]);
  }
  return f;
}

struct MaskAgreement {
  size_t pixels = 0, ours = 0, theirs = 0, both = 0, differ = 0;
  double agreement() const { return 1.0 - double(differ) / double(pixels); }
  double ofUnion() const {
    return double(differ) / double(std::max<size_t>(1, ours + theirs - both));
  }
};

MaskAgreement compareMasks(const std::vector<uint8_t>& ours, const std::vector<uint8_t>& theirs) {
  MaskAgreement a;
  a.pixels = ours.size();
  for (size_t i = 0; i < ours.size(); ++i) {
    a.ours += ours[i];
    a.theirs += theirs[i];
    a.both += ours[i] && theirs[i];
    a.differ += ours[i] != theirs[i];
  }
  return a;
}

struct DepthAgreement {
  size_t compared = 0, within = 0;
  double median = 0, p99 = 0, max = 0;  // |Δz′|
  double median_world = 0;              // |Δz| in camera depth units
};

constexpr double kDepthTolerance = 1e-4;     // |Δz′|, far above 24-bit steps (6e-8)
constexpr double kMaxColorDifference = 1.0;  // mean |ΔRGB| in 0..255 levels

DepthAgreement compareDepth(const Camera& cam, const Frame& ours, const Frame& theirs) {
  std::vector<double> dz, dw;
  for (size_t i = 0; i < ours.covered.size(); ++i) {
    if (!ours.covered[i] || !theirs.covered[i]) continue;
    double a = ours.depth[i], b = theirs.depth[i];
    dz.push_back(std::abs(a - b));
    dw.push_back(std::abs(linearDepth(cam, a) - linearDepth(cam, b)));
  }
  DepthAgreement d;
  d.compared = dz.size();
  if (dz.empty()) return d;
  d.within =
      size_t(std::count_if(dz.begin(), dz.end(), [](double v) { return v <= kDepthTolerance; }));
  auto quantile = [](std::vector<double> v, double q) {
    size_t k = std::min(v.size() - 1, size_t(q * double(v.size())));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return v[k];
  };
  d.median = quantile(dz, 0.5);
  d.p99 = quantile(dz, 0.99);
  d.max = *std::max_element(dz.begin(), dz.end());
  d.median_world = quantile(dw, 0.5);
  return d;
}

// Mean |ΔRGB| in 0..255 levels over the pixels both cover.
double colorDifference(const Frame& ours, const Frame& theirs) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < ours.covered.size(); ++i) {
    if (!ours.covered[i] || !theirs.covered[i]) continue;
    for (int c = 0; c < 3; ++c)
      sum += std::abs(int(ours.color.pixels[4 * i + c]) - int(theirs.color.pixels[4 * i + c]));
    n += 3;
  }
  return n ? sum / double(n) : 0;
}

#endif  // TESSERA_HAVE_OSMESA

const char* cullName(CullMode c) {
  return c == CullMode::kNone ? "none" : "back";
}

// ---------------------------------------------------------------------------------------------
// The reference's camera mapping.

struct MappingCase {
  const char* name;
  std::function<Camera()> make;
};

std::vector<MappingCase> mappingCases() {
  auto look = [](Camera c, FrameHandedness h) {
    c.setImageSize(kWidth, kHeight);
    c.lookAt({1.5f, 2.0f, 6.0f}, {0.2f, -0.1f, 0.0f}, {0, 1, 0}, h);
    return c;
  };
  const float aspect = float(kWidth) / float(kHeight);
  return {
      {"perspective_right_handed",
       [=] {
         return look(Camera::perspective(0.8f, aspect, 2.0f, 12.0f), FrameHandedness::kRightHanded);
       }},
      {"perspective_left_handed",
       [=] {
         return look(Camera::perspective(0.8f, aspect, 2.0f, 12.0f), FrameHandedness::kLeftHanded);
       }},
      {"off_centre_frustum",
       [=] {
         return look(Camera::perspective(-0.9f, 1.5f, -0.5f, 1.2f, 2.0f, 12.0f),
                     FrameHandedness::kRightHanded);
       }},
      {"orthographic",
       [=] {
         return look(Camera::orthographic(-3.0f * aspect, 3.5f * aspect, -2.5f, 3.0f, 1.0f, 12.0f),
                     FrameHandedness::kLeftHanded);
       }},
      {"reversed_depth",
       [=] {
         Camera c =
             look(Camera::perspective(0.8f, aspect, 2.0f, 12.0f), FrameHandedness::kRightHanded);
         c.setDepthRange(DepthRange::kReversed);
         return c;
       }},
  };
}

class OsmesaReference : public testing::TestWithParam<MappingCase> {};

TEST_P(OsmesaReference, PointsLandWhereCameraProjects) {
#ifndef TESSERA_HAVE_OSMESA
  GTEST_SKIP() << kNoOsmesa;
#else
  const Camera cam = GetParam().make();
  // World points spread over the view; around each a triangle in the plane z = const of the
  // camera, circumradius 6 px, centroid on the point, so GL's covered pixels have their mean
  // at the point's image (to discretization error, well under 0.3 px at ~45 pixels).
  const Vec3f points[] = {{0.2f, -0.1f, 0.0f},
                          {-1.2f, 0.8f, 0.5f},
                          {1.6f, -0.9f, -1.0f},
                          {0.9f, 1.1f, 1.5f},
                          {-1.5f, -1.0f, -2.0f}};
  TriangleMesh m;
  const int W = cam.imageWidth();
  for (const Vec3f& p : points) {
    Vec3f y = cam.worldToCamera(p);
    float px = (cam.viewportRight() - cam.viewportLeft()) / float(W);  // world size of a pixel
    if (cam.projection() == ProjectionKind::kPerspective) px *= y.z / cam.nearDistance();
    const float r = 6 * px;
    uint32_t base = uint32_t(m.positions.size());
    for (int k = 0; k < 3; ++k) {
      float a = 0.3f + 2.0943951f * float(k);
      m.positions.push_back(cam.cameraToWorld({y.x + r * std::cos(a), y.y + r * std::sin(a), y.z}));
    }
    m.addTriangle(base, base + 1, base + 2);
  }
  peers::OsmesaRenderer& ref = reference();
  Expected<uint32_t> id = ref.upload(m);
  ASSERT_TRUE(id.hasValue()) << id.error();
  peers::OsmesaDraw d;
  d.mesh = *id;
  d.cull = CullMode::kNone;
  ASSERT_TRUE(ref.draw(cam, {&d, 1}, {}, {}).isOk());
  Frame f;
  ASSERT_TRUE(ref.readBack(f.color, &f.depth, &f.covered).isOk());
  for (const Vec3f& p : points) {
    Vec3f q = cam.project(p);
    double sx = 0, sy = 0, sz = 0;
    int n = 0;
    for (int y = int(q.y) - 10; y <= int(q.y) + 10; ++y)
      for (int x = int(q.x) - 10; x <= int(q.x) + 10; ++x) {
        if (x < 0 || y < 0 || x >= kWidth || y >= kHeight) continue;
        size_t i = size_t(y) * kWidth + size_t(x);
        if (!f.covered[i]) continue;
        sx += x + 0.5, sy += y + 0.5, sz += f.depth[i];
        ++n;
      }
    ASSERT_GT(n, 20) << "no GL triangle near (" << q.x << ", " << q.y << ")";
    EXPECT_NEAR(sx / n, q.x, 0.3) << "point " << p.x << "," << p.y << "," << p.z;
    EXPECT_NEAR(sy / n, q.y, 0.3) << "point " << p.x << "," << p.y << "," << p.z;
    EXPECT_NEAR(sz / n, q.z, 1e-5) << "point " << p.x << "," << p.y << "," << p.z;
  }
#endif
}

INSTANTIATE_TEST_SUITE_P(Cameras, OsmesaReference, testing::ValuesIn(mappingCases()),
                         [](const auto& info) { return std::string(info.param.name); });

// ---------------------------------------------------------------------------------------------
// The rasterizer against the reference.

struct CoverageCase {
  size_t mesh;
  CullMode cull;
  FrameHandedness hand;
  ProjectionKind kind;
};

std::vector<CoverageCase> coverageCases() {
  std::vector<CoverageCase> cases;
  for (size_t m = 0; m < meshCases().size(); ++m)
    for (CullMode c : {CullMode::kNone, CullMode::kBack})
      for (FrameHandedness h : {FrameHandedness::kRightHanded, FrameHandedness::kLeftHanded})
        cases.push_back({m, c, h, ProjectionKind::kPerspective});
  // Orthographic on two meshes.
  cases.push_back(
      {1, CullMode::kBack, FrameHandedness::kRightHanded, ProjectionKind::kOrthographic});
  cases.push_back(
      {2, CullMode::kNone, FrameHandedness::kLeftHanded, ProjectionKind::kOrthographic});
  return cases;
}

std::string caseName(const CoverageCase& c) {
  return std::string(meshCases()[c.mesh].name) + "_cull_" + cullName(c.cull) +
         (c.hand == FrameHandedness::kRightHanded ? "_rh" : "_lh") +
         (c.kind == ProjectionKind::kOrthographic ? "_ortho" : "");
}

class OsmesaCoverage : public testing::TestWithParam<CoverageCase> {};

TEST_P(OsmesaCoverage, MasksAndDepthAgree) {
#ifndef TESSERA_HAVE_OSMESA
  GTEST_SKIP() << kNoOsmesa;
#else
  const CoverageCase& c = GetParam();
  Scene s = meshCases()[c.mesh].make();
  if (s.meshes.empty())
    GTEST_SKIP() << "armadillo.off not found: set TESSERA_MESHES to a folder holding it "
                    "(bash shared/scripts/get-meshes.sh DIR gives DIR/meshes)";
  const Camera cam = frameScene(s, c.hand, c.kind);
  TesseraFrame ours = renderTessera(s, cam, c.cull);
  Frame theirs = renderOsmesa(s, cam, c.cull);
  ASSERT_EQ(ours.covered.size(), theirs.covered.size());

  MaskAgreement a = compareMasks(ours.covered, theirs.covered);
  DepthAgreement d = compareDepth(cam, ours, theirs);
  double color = colorDifference(ours, theirs);
  std::printf(
      "[ coverage ] %-34s covered %6zu / %6zu (tessera / osmesa), %4zu differ: agreement "
      "%.4f%% of the image, %.3f%% of the union; |dz'| median %.1e p99 %.1e max %.1e "
      "(median %.1e in depth units), within %.0e: %.3f%%; colour mean |d| %.2f / 255\n",
      caseName(c).c_str(), a.ours, a.theirs, a.differ, 100 * a.agreement(), 100 * a.ofUnion(),
      d.median, d.p99, d.max, d.median_world, kDepthTolerance,
      d.compared ? 100.0 * double(d.within) / double(d.compared) : 0.0, color);
  if (const char* dir = std::getenv("TESSERA_PEER_IMAGES"); dir && *dir) {
    EXPECT_TRUE(writePng(std::string(dir) + "/" + caseName(c) + "_tessera.png", ours.color));
    EXPECT_TRUE(writePng(std::string(dir) + "/" + caseName(c) + "_osmesa.png", theirs.color));
  }
  RecordProperty("agreement", std::to_string(a.agreement()));
  RecordProperty("differ", std::to_string(a.differ));

  EXPECT_GT(a.theirs, a.pixels / 20) << "the scene should fill a good part of the image";
  EXPECT_GE(a.agreement(), kMinAgreement)
      << a.differ << " of " << a.pixels << " pixels differ (tessera covers " << a.ours
      << ", osmesa " << a.theirs << ")";
  // Depth: 99% of the pixels both cover within kDepthTolerance (the rest: silhouettes where
  // the two pick different surfaces).
  EXPECT_GE(double(d.within), 0.99 * double(d.compared))
      << "|dz'| median " << d.median << ", p99 " << d.p99 << ", max " << d.max;
  // Same lighting formula, per vertex, interpolated perspective-correctly on both sides.
  EXPECT_LE(color, kMaxColorDifference) << "mean |dRGB| over the pixels both cover";
#endif
}

INSTANTIATE_TEST_SUITE_P(Meshes, OsmesaCoverage, testing::ValuesIn(coverageCases()),
                         [](const auto& info) { return caseName(info.param); });

class OsmesaFacing : public testing::TestWithParam<CoverageCase> {};

// Which pixels front- and back-facing triangles cover, without culling: Tessera's
// front_counts/back_counts against GL drawing with back faces culled and with front faces
// culled. This checks the facing decision itself (on a closed mesh culling does not change
// the coverage).
TEST_P(OsmesaFacing, FrontAndBackMasksAgree) {
#ifndef TESSERA_HAVE_OSMESA
  GTEST_SKIP() << kNoOsmesa;
#else
  const CoverageCase& c = GetParam();
  Scene s = meshCases()[c.mesh].make();
  if (s.meshes.empty()) GTEST_SKIP() << "armadillo.off not found (TESSERA_MESHES)";
  const Camera cam = frameScene(s, c.hand, c.kind);
  TesseraFrame ours = renderTessera(s, cam, CullMode::kNone);
  Frame front = renderOsmesa(s, cam, CullMode::kBack);
  Frame back = renderOsmesa(s, cam, CullMode::kFront);
  MaskAgreement af = compareMasks(ours.front, front.covered);
  MaskAgreement ab = compareMasks(ours.back, back.covered);
  std::printf("[ facing   ] %-34s front: %4zu differ of %6zu, back: %4zu differ of %6zu\n",
              caseName(c).c_str(), af.differ, af.theirs, ab.differ, ab.theirs);
  EXPECT_GE(af.agreement(), kMinAgreement) << "front-facing coverage";
  EXPECT_GE(ab.agreement(), kMinAgreement) << "back-facing coverage";
#endif
}

std::vector<CoverageCase> facingCases() {
  std::vector<CoverageCase> cases = coverageCases();
  std::erase_if(cases, [](const CoverageCase& c) { return c.cull != CullMode::kNone; });
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Meshes, OsmesaFacing, testing::ValuesIn(facingCases()),
                         [](const auto& info) { return caseName(info.param); });

}  // namespace
