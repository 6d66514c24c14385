// The default scene of `tessera render` (docs/cli.md: five Platonic solids, one of each quadric
// primitive, a ground plane, a point and a directional light) checked from the scene's public
// queries and the meshes' own vertices: object census by name and kind, lights, resting on the
// ground, flat versus smooth normals by cross products, and the default camera's frustum.
#include "tessera/render/default_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tessera {
namespace {

const std::set<std::string> kPlatonic{"tetrahedron", "cube", "octahedron", "dodecahedron",
                                      "icosahedron"};
const std::set<std::string> kQuadrics{"sphere", "cylinder", "cone", "torus", "box"};

std::vector<NodeId> liveNodes(const Scene& scene) {
  std::vector<NodeId> ids;
  // Ids are handed out from 0 and the default scene removes none.
  for (uint32_t i = 0; ids.size() < scene.nodeCount(); ++i)
    if (scene.contains(NodeId{i})) ids.push_back(NodeId{i});
  return ids;
}

std::map<std::string, NodeId> geometryByName(const Scene& scene) {
  std::map<std::string, NodeId> out;
  for (NodeId id : liveNodes(scene))
    if (scene.kind(id) == NodeKind::kGeometry) out[scene.name(id)] = id;
  return out;
}

std::vector<Vec3f> worldPositions(const Scene& scene, NodeId id) {
  std::vector<Vec3f> out;
  for (const Vec3f& p : scene.mesh(scene.meshOf(id)).mesh.positions)
    out.push_back(scene.world(id).applyPoint(p));
  return out;
}

TEST(DefaultScene, FivePlatonicSolidsFiveQuadricsAndAGround) {
  Scene scene = makeDefaultScene();
  std::map<std::string, NodeId> geometry = geometryByName(scene);
  std::set<std::string> expected = kPlatonic;
  expected.insert(kQuadrics.begin(), kQuadrics.end());
  expected.insert("ground");
  std::set<std::string> names;
  for (const auto& [name, id] : geometry) names.insert(name);
  EXPECT_EQ(names, expected);
  size_t geometry_nodes = 0;
  for (NodeId id : liveNodes(scene)) geometry_nodes += scene.kind(id) == NodeKind::kGeometry;
  EXPECT_EQ(geometry_nodes, 11u);  // no duplicate names hiding in the map

  // Triangle counts of the Platonic solids: F·(p − 2) for {p,q}.
  const std::map<std::string, size_t> triangles{{"tetrahedron", 4},
                                                {"cube", 12},
                                                {"octahedron", 8},
                                                {"dodecahedron", 36},
                                                {"icosahedron", 20}};
  for (const auto& [name, count] : triangles)
    EXPECT_EQ(scene.mesh(scene.meshOf(geometry.at(name))).mesh.triangleCount(), count) << name;
  EXPECT_EQ(scene.mesh(scene.meshOf(geometry.at("box"))).mesh.triangleCount(), 12u);
}

TEST(DefaultScene, OnePointAndOneDirectionalLightLightEverything) {
  Scene scene = makeDefaultScene();
  std::vector<NodeId> lights;
  std::multiset<LightType> types;
  for (NodeId id : liveNodes(scene))
    if (scene.kind(id) == NodeKind::kLight) {
      lights.push_back(id);
      types.insert(scene.light(id).type);
      EXPECT_GT(scene.light(id).intensity, 0);
    }
  EXPECT_EQ(types, (std::multiset<LightType>{LightType::kDirectional, LightType::kPoint}));
  for (const auto& [name, id] : geometryByName(scene)) {
    Expected<RenderState> state = scene.effectiveState(id);
    ASSERT_TRUE(state) << state.error();
    std::set<NodeId> lit(state->lights.begin(), state->lights.end());
    EXPECT_EQ(lit, std::set<NodeId>(lights.begin(), lights.end())) << name;
  }
  // The directional light shines down (along its world −z), the point light is above ground.
  for (NodeId id : lights) {
    const Transform& world = scene.world(id);
    if (scene.light(id).type == LightType::kDirectional)
      EXPECT_LT(world.applyVector({0, 0, -1}).y, -0.5f);
    else
      EXPECT_GT(world.translation.y, 2);
  }
}

TEST(DefaultScene, ObjectsRestOnTheGroundWithoutTouchingEachOther) {
  Scene scene = makeDefaultScene();
  std::map<std::string, NodeId> geometry = geometryByName(scene);
  std::vector<Vec3f> ground = worldPositions(scene, geometry.at("ground"));
  float gx0 = INFINITY, gx1 = -INFINITY, gz0 = INFINITY, gz1 = -INFINITY;
  for (const Vec3f& p : ground) {
    EXPECT_EQ(p.y, 0);
    gx0 = std::min(gx0, p.x), gx1 = std::max(gx1, p.x);
    gz0 = std::min(gz0, p.z), gz1 = std::max(gz1, p.z);
  }
  std::vector<Sphere> spheres;
  for (const auto& [name, id] : geometry) {
    if (name == "ground") continue;
    std::vector<Vec3f> points = worldPositions(scene, id);
    float lowest = INFINITY;
    for (const Vec3f& p : points) {
      lowest = std::min(lowest, p.y);
      EXPECT_TRUE(p.x > gx0 + 10 && p.x < gx1 - 10 && p.z > gz0 + 10 && p.z < gz1 - 10)
          << name << " is not well inside the ground";
    }
    EXPECT_NEAR(lowest, 0, 1e-5f) << name << " does not rest on the ground";
    spheres.push_back(scene.worldSphere(id));
  }
  for (size_t i = 0; i < spheres.size(); ++i)
    for (size_t j = i + 1; j < spheres.size(); ++j)
      EXPECT_GT(distance(spheres[i].center, spheres[j].center),
                spheres[i].radius + spheres[j].radius)
          << i << " " << j;
  // The ground faces up: every triangle's (b − a) × (c − a) points along +y.
  const TriangleMesh& g = scene.mesh(scene.meshOf(geometry.at("ground"))).mesh;
  for (size_t t = 0; t < g.triangleCount(); ++t) {
    Vec3f a = g.positions[g.indices[3 * t]], b = g.positions[g.indices[3 * t + 1]],
          c = g.positions[g.indices[3 * t + 2]];
    ASSERT_GT(cross(b - a, c - a).y, 0) << t;
  }
  EXPECT_GE(gx1 - gx0, 40);
  EXPECT_GE(gz1 - gz0, 40);
}

// Flat: every triangle's three vertex normals equal its unit geometric normal (so a vertex is
// never shared by faces of different planes). Smooth: some vertex is shared by triangles of
// different normals, and its normal is the surface's.
TEST(DefaultScene, FlatNormalsOnPolyhedraSmoothOnCurvedSurfaces) {
  Scene scene = makeDefaultScene();
  std::map<std::string, NodeId> geometry = geometryByName(scene);
  std::set<std::string> flat = kPlatonic;
  flat.insert("box");
  for (const std::string& name : flat) {
    const TriangleMesh& m = scene.mesh(scene.meshOf(geometry.at(name))).mesh;
    ASSERT_EQ(m.normals.size(), m.positions.size()) << name;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      const uint32_t* v = &m.indices[3 * t];
      Vec3f n = normalize(
          cross(m.positions[v[1]] - m.positions[v[0]], m.positions[v[2]] - m.positions[v[0]]));
      for (int k = 0; k < 3; ++k) EXPECT_GT(dot(m.normals[v[k]], n), 0.9999f) << name << " " << t;
    }
  }
  // Sphere and torus: shared vertices with the analytic normal (the generators' +z axis model).
  const TriangleMesh& sphere = scene.mesh(scene.meshOf(geometry.at("sphere"))).mesh;
  EXPECT_LT(sphere.positions.size(), sphere.indices.size() / 2);  // shared, ~6 corners a vertex
  for (size_t i = 0; i < sphere.positions.size(); ++i)
    EXPECT_GT(dot(sphere.normals[i], normalize(sphere.positions[i])), 0.9999f);
  const TriangleMesh& torus = scene.mesh(scene.meshOf(geometry.at("torus"))).mesh;
  EXPECT_LT(torus.positions.size(), torus.indices.size() / 2);
  // Cylinder and cone: smooth sides (a vertex normal shared by two side triangles of different
  // planes) and flat caps (cap vertices have normals ±z).
  for (const char* name : {"cylinder", "cone"}) {
    const TriangleMesh& m = scene.mesh(scene.meshOf(geometry.at(name))).mesh;
    std::vector<int> uses(m.positions.size());
    size_t cap_corners = 0;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      const uint32_t* v = &m.indices[3 * t];
      Vec3f n = normalize(
          cross(m.positions[v[1]] - m.positions[v[0]], m.positions[v[2]] - m.positions[v[0]]));
      if (std::abs(n.z) > 0.9999f) {  // a cap triangle: its corners carry the cap normal
        for (int k = 0; k < 3; ++k) EXPECT_GT(dot(m.normals[v[k]], n), 0.9999f) << name;
        cap_corners += 3;
      } else {
        for (int k = 0; k < 3; ++k) ++uses[v[k]];
        for (int k = 0; k < 3; ++k) EXPECT_GT(dot(m.normals[v[k]], n), 0.9f) << name;  // outward
      }
    }
    EXPECT_GT(cap_corners, 0u) << name;
    EXPECT_GE(*std::max_element(uses.begin(), uses.end()), 2) << name << " sides not smooth";
  }
}

TEST(DefaultScene, EveryObjectHasItsOwnMaterial) {
  Scene scene = makeDefaultScene();
  std::set<std::tuple<float, float, float>> colors;
  for (const auto& [name, id] : geometryByName(scene)) {
    ASSERT_TRUE(scene.materialOf(id).valid()) << name;
    const Material& m = scene.material(scene.materialOf(id));
    colors.insert({m.base_color.x, m.base_color.y, m.base_color.z});
    EXPECT_EQ(m.base_color.w, 1) << name;
    if (name == "ground") {
      EXPECT_GT(std::min({m.base_color.x, m.base_color.y, m.base_color.z}), 0.6f);  // light grey
      EXPECT_LT(std::max({m.base_color.x, m.base_color.y, m.base_color.z}) -
                    std::min({m.base_color.x, m.base_color.y, m.base_color.z}),
                0.05f);
    } else {
      EXPECT_GT(m.specular.x, 0) << name;
      EXPECT_GT(m.shininess, 1) << name;
    }
  }
  EXPECT_EQ(colors.size(), 11u);
}

TEST(DefaultScene, DefaultCameraSeesEveryObject) {
  Scene scene = makeDefaultScene();
  for (auto [w, h] : {std::pair{1280, 720}, std::pair{640, 480}, std::pair{480, 800}}) {
    Expected<Camera> camera = defaultSceneCamera(w, h);
    ASSERT_TRUE(camera) << camera.error();
    EXPECT_EQ(camera->imageWidth(), w);
    EXPECT_EQ(camera->imageHeight(), h);
    EXPECT_NEAR(camera->up().y, 0.88294759f, 1e-5f);  // cos 28°: upright, looking down 28°
    EXPECT_NEAR(camera->left().y, 0, 1e-6f);
    Frustum frustum = camera->frustum();
    float x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const auto& [name, id] : geometryByName(scene)) {
      if (name == "ground") continue;
      // The frustum is convex, so the object is inside iff all its vertices are.
      for (const Vec3f& p : worldPositions(scene, id)) {
        ASSERT_TRUE(frustum.contains(p)) << name << " " << w << "x" << h;
        Vec3f q = camera->project(p);
        x0 = std::min(x0, q.x), x1 = std::max(x1, q.x);
        y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
      }
    }
    // The objects fill the picture: most of its width or height, not a speck in the middle.
    EXPECT_GT(std::max((x1 - x0) / float(w), (y1 - y0) / float(h)), 0.75f) << w << "x" << h;
    // The far plane holds the whole scene, ground included.
    EXPECT_EQ(frustum.classify(scene.worldSphere(scene.root()), 1u << Frustum::kFar),
              PlaneSide::kInside);
  }
  // Looking down 28° (the fitted view; cos 28° sin 30°, sin 28°, cos 28° cos 30° by hand).
  Expected<Camera> still = defaultSceneCamera(1280, 720);
  ASSERT_TRUE(still) << still.error();
  const Vec3f d = still->direction();
  EXPECT_NEAR(d.x, -0.44147372f, 1e-5f);
  EXPECT_NEAR(d.y, -0.46947156f, 1e-5f);
  EXPECT_NEAR(d.z, -0.76465529f, 1e-5f);
  Expected<Camera> bad = defaultSceneCamera(0, 10);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error(), "defaultSceneCamera: image size 0x10, needs both sides ≥ 1");
}

TEST(DefaultScene, TurntableKeepsEveryObjectInView) {
  Scene scene = makeDefaultScene();
  Expected<Camera> still = defaultSceneCamera(1280, 720);
  ASSERT_TRUE(still) << still.error();
  const int kFrames = 24;
  Expected<Camera> first = defaultSceneCamera(1280, 720, 0, kFrames);
  ASSERT_TRUE(first) << first.error();
  Expected<Camera> opposite = defaultSceneCamera(1280, 720, kFrames / 2, kFrames);
  ASSERT_TRUE(opposite) << opposite.error();
  // The orbit's vertical axis passes halfway between opposite eyes.
  const Vec3f axis = (first->eye() + opposite->eye()) * 0.5f;
  const float orbit = std::hypot(first->eye().x - axis.x, first->eye().z - axis.z);
  float radius = std::hypot(still->direction().x, still->direction().z);
  for (int frame = 0; frame < kFrames; ++frame) {
    Expected<Camera> camera = defaultSceneCamera(1280, 720, frame, kFrames);
    ASSERT_TRUE(camera) << camera.error();
    EXPECT_NEAR(camera->eye().y, first->eye().y, 1e-4f);
    EXPECT_NEAR(camera->direction().y, still->direction().y, 1e-5f);
    // The horizontal view direction turns by 15° a frame, counter-clockwise from above.
    double angle = std::atan2(double(camera->direction().x), double(camera->direction().z)) -
                   std::atan2(double(still->direction().x), double(still->direction().z));
    EXPECT_NEAR(
        std::remainder(angle - 2 * 3.14159265358979 * frame / kFrames, 2 * 3.14159265358979), 0,
        1e-4)
        << frame;
    EXPECT_NEAR(std::hypot(camera->direction().x, camera->direction().z), radius, 1e-5f);
    // On the orbit, looking at the axis: the horizontal view direction points at it.
    Vec3f e = camera->eye(), v = camera->direction();
    EXPECT_NEAR(std::hypot(e.x - axis.x, e.z - axis.z), orbit, 1e-3f) << frame;
    EXPECT_NEAR((axis.x - e.x) * v.z - (axis.z - e.z) * v.x, 0, 1e-3f) << frame;
    EXPECT_GT((axis.x - e.x) * v.x + (axis.z - e.z) * v.z, 0) << frame;
    Frustum frustum = camera->frustum();
    for (const auto& [name, id] : geometryByName(scene)) {
      if (name == "ground") continue;
      for (const Vec3f& p : worldPositions(scene, id))
        ASSERT_TRUE(frustum.contains(p)) << name << " frame " << frame;
    }
  }
  for (auto [frame, count, message] :
       {std::tuple{0, 0, "defaultSceneCamera: frame_count = 0, needs ≥ 1"},
        std::tuple{3, 3, "defaultSceneCamera: frame = 3, needs 0 ≤ frame < 3"},
        std::tuple{-1, 3, "defaultSceneCamera: frame = -1, needs 0 ≤ frame < 3"}}) {
    Expected<Camera> bad = defaultSceneCamera(64, 64, frame, count);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(), message);
  }
}

}  // namespace
}  // namespace tessera
