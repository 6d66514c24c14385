// Tests for JSON scene descriptions (src/tessera/scene/json_scene.cpp): the examples load and
// stream byte-identically, meshes named twice are shared, and every bad field is reported with
// its JSON pointer.
#include "tessera/scene/json_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scene_compare.h"
#include "tessera/scene/stream.h"

namespace tessera {
namespace {

const std::filesystem::path kExamples =
    std::filesystem::path(TESSERA_SOURCE_DIR) / "examples/scenes";

NodeId findNode(const Scene& s, const std::string& name) {
  for (NodeId n : testing::preorder(s))
    if (s.name(n) == name) return n;
  return {};
}

std::string errorOf(const std::string& text) {
  JsonSceneOptions o;
  o.allow_files = false;
  auto r = loadJsonScene(text, "scene.json", o);
  return r ? std::string("(loaded)") : r.error();
}

TEST(JsonScene, ExamplesLoadAndStreamByteIdentically) {
  int count = 0;
  for (const char* name : {"solids.json", "instanced.json", "mesh_file.json"}) {
    auto scene = loadJsonSceneFile((kExamples / name).string());
    ASSERT_TRUE(scene.hasValue()) << scene.error();
    ++count;
    auto bytes = saveScene(*scene);
    ASSERT_TRUE(bytes.hasValue()) << bytes.error();
    auto loaded = loadScene(*bytes, name);
    ASSERT_TRUE(loaded.hasValue()) << loaded.error();
    EXPECT_TRUE(testing::scenesEqual(*scene, *loaded)) << name;
    auto again = saveScene(*loaded);
    ASSERT_TRUE(again.hasValue());
    EXPECT_EQ(*again, *bytes) << name;
    scene->update(0);
  }
  EXPECT_EQ(count, 3);
}

TEST(JsonScene, InstancesShareOneMesh) {
  auto s = loadJsonSceneFile((kExamples / "instanced.json").string());
  ASSERT_TRUE(s.hasValue()) << s.error();
  EXPECT_EQ(s->meshCount(), 1u);  // 16 boxes, one generator object
  EXPECT_EQ(s->materialCount(), 1u);
  auto f = loadJsonSceneFile((kExamples / "mesh_file.json").string());
  ASSERT_TRUE(f.hasValue()) << f.error();
  EXPECT_EQ(f->meshCount(), 1u);  // the same file twice
  NodeId left = findNode(*f, "left");
  ASSERT_TRUE(left.valid());
  EXPECT_EQ(f->mesh(f->meshOf(left)).mesh.triangleCount(), 6u);  // quad base triangulated
  auto solids = loadJsonSceneFile((kExamples / "solids.json").string());
  ASSERT_TRUE(solids.hasValue()) << solids.error();
  EXPECT_EQ(solids->meshOf(findNode(*solids, "icosahedron")),
            solids->meshOf(findNode(*solids, "ball-coarse")));
}

TEST(JsonScene, NodesTransformsStatesAndControllers) {
  auto s = loadJsonScene(R"({
    "materials": {"red": {"base_color": [1, 0, 0]}},
    "nodes": [
      {"name": "sun", "type": "light", "light": {"type": "point", "intensity": 2}},
      {"name": "g", "transform": {"translation": [1, 2, 3], "scale": 2,
                                  "rotation": {"axis": [0, 0, 1], "degrees": 90}},
       "state": {"lights": ["sun"], "cull": "front", "wireframe": true},
       "controllers": [{"type": "rotation", "axis": [0, 1, 0], "degrees_per_second": 180}],
       "children": [{"name": "b", "mesh": {"generate": "box"}, "material": "red"},
                    {"name": "s", "type": "switch", "active": 1,
                     "children": [{"name": "x"}, {"name": "y"}]}]}]})",
                         "t.json");
  ASSERT_TRUE(s.hasValue()) << s.error();
  NodeId g = findNode(*s, "g"), sun = findNode(*s, "sun"), sw = findNode(*s, "s");
  const Transform& t = s->local(g);
  EXPECT_EQ(t.translation, (Vec3f{1, 2, 3}));
  EXPECT_EQ(t.scale, 2);
  Vec3f x = t.rotation * Vec3f{1, 0, 0};  // 90° about z: x → y
  EXPECT_NEAR(x.y, 1, 1e-6);
  const StateAttachments* a = s->attachments(g);
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->lights.size(), 1u);
  EXPECT_EQ(a->lights[0], sun);
  EXPECT_EQ(a->cull_mode, CullMode::kFront);
  EXPECT_TRUE(a->wireframe);
  auto cs = s->controllersOf(g);
  ASSERT_EQ(cs.size(), 1u);
  auto* rot = dynamic_cast<const RotationController*>(cs[0]);
  ASSERT_NE(rot, nullptr);
  EXPECT_NEAR(rot->radiansPerSecond(), 3.14159265f, 1e-5);
  EXPECT_EQ(s->activeChild(sw), 1u);
  EXPECT_EQ(s->light(sun).type, LightType::kPoint);
  EXPECT_EQ(s->material(s->materialOf(findNode(*s, "b"))).base_color, (Vec4f{1, 0, 0, 1}));
}

TEST(JsonScene, CameraLooksFromEyeToTarget) {
  auto s = loadJsonScene(R"({"camera": {"eye": [0, 0, 10], "target": [0, 0, 0], "fov": 60,
                                        "near": 0.5, "far": 50}})",
                         "c.json");
  ASSERT_TRUE(s.hasValue()) << s.error();
  NodeId c = findNode(*s, "camera");
  ASSERT_TRUE(c.valid());
  s->update(0);
  auto frame = s->cameraFrame(c);
  ASSERT_TRUE(frame.hasValue()) << frame.error();
  EXPECT_NEAR(frame->direction.z, -1, 1e-6);
  EXPECT_NEAR(frame->up.y, 1, 1e-6);
  EXPECT_NEAR(frame->eye.z, 10, 1e-6);
  EXPECT_NEAR(s->camera(c).fov_y, 3.14159265f / 3, 1e-6);
}

TEST(JsonScene, ErrorsNameTheJsonPath) {
  EXPECT_EQ(errorOf(R"({"nodes": [{}, {}, {}, {"transform": {"scale": -2}}]})"),
            "scene.json: /nodes/3/transform/scale: expected a positive number, got -2");
  EXPECT_EQ(errorOf(R"({"nodes": [{"tranform": {}}]})"),
            "scene.json: /nodes/0/tranform: unknown field (expected one of: name, type, "
            "transform, mesh, material, active, center, ranges, hysteresis, mode, axis, light, "
            "camera, state, controllers, children)");
  EXPECT_EQ(
      errorOf(R"({"nodes": [{"children": [{"transform": {"translation": [1, "a", 3]}}]}]})"),
      "scene.json: /nodes/0/children/0/transform/translation/1: expected a number, got \"a\"");
  // The generator's own message, under the field's path.
  EXPECT_EQ(errorOf(R"({"nodes": [{"mesh": {"generate": "platonic", "schlafli": [6, 3]}}]})")
                .rfind("scene.json: /nodes/0/mesh: {6,3} is not a Platonic solid", 0),
            0u);
  EXPECT_EQ(errorOf(R"({"nodes": [{"mesh": "bunny.ply"}]})"),
            "scene.json: /nodes/0/mesh: file access is disabled: mesh \"bunny.ply\" refused");
  EXPECT_EQ(errorOf(R"({"nodes": [{"mesh": {"generate": "teapot"}}]})"),
            "scene.json: /nodes/0/mesh/generate: expected one of \"platonic\", \"sphere\", "
            "\"geodesic\", \"torus\", \"box\", \"cylinder\", \"cone\", got \"teapot\"");
  EXPECT_EQ(
      errorOf(
          R"({"nodes": [{"mesh": {"generate": "sphere", "slices": 100000, "stacks": 100000}}]})"),
      "scene.json: /nodes/0/mesh: the generator would make 10000000002 vertices, over the "
      "limit of 4194304");
  EXPECT_EQ(errorOf(R"({"nodes": [{"type": "geometry"}]})"),
            "scene.json: /nodes/0: a geometry node needs \"mesh\"");
  EXPECT_EQ(errorOf(R"({"nodes": [{"type": "group", "mesh": {"generate": "box"}}]})"),
            "scene.json: /nodes/0/mesh: only a \"geometry\" node has this field");
  EXPECT_EQ(errorOf(R"({"nodes": [{"mesh": {"generate": "box"}, "material": "chrome"}]})"),
            "scene.json: /nodes/0/material: expected the name of a material in /materials, got "
            "\"chrome\"");
  EXPECT_EQ(errorOf(R"({"materials": {"m": {"base_color": [2, 0, 0]}}})"),
            "scene.json: /materials/m/base_color/0: expected 0..1, got 2");
  EXPECT_EQ(errorOf(R"({"nodes": [{"state": {"lights": ["moon"]}}]})"),
            "scene.json: /nodes/0/state/lights/0: expected the name of a light node, got \"moon\"");
  EXPECT_EQ(
      errorOf(R"({"nodes": [{"type": "switch", "active": 2, "children": [{}]}]})"),
      "scene.json: /nodes/0/active: expected a child index of the switch (1 children), got 2");
  EXPECT_EQ(errorOf(R"({"nodes": [{"type": "lod", "ranges": [[5, 1]]}]})"),
            "scene.json: /nodes/0/ranges/0/1: expected far ≥ near (5), got 1");
  EXPECT_EQ(errorOf(R"({"nodes": [{"type": "light", "children": [{}]}]})"),
            "scene.json: /nodes/0/children: a geometry, light or camera node cannot have children");
  EXPECT_EQ(
      errorOf(R"({"nodes": [{"transform": {"rotation": {"axis": [0, 0, 0], "degrees": 3}}}]})"),
      "scene.json: /nodes/0/transform/rotation/axis: expected a non-zero axis, got [0,0,0]");
  EXPECT_EQ(errorOf(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, 0]}})"),
            "scene.json: /camera/target: expected a target away from the eye, got [0,0,0]");
  EXPECT_EQ(errorOf(R"({"nodes": {"a": 1}})"),
            "scene.json: /nodes: expected an array of nodes, got {\"a\":1}");
  EXPECT_EQ(errorOf(R"([1, 2])"), "scene.json: /: expected an object, got [1,2]");
  EXPECT_EQ(errorOf(R"({"nodes": [)"),
            "scene.json: invalid JSON: parse error at line 1, column 12: syntax error while "
            "parsing value - unexpected end of input; expected '[', '{', or a literal");
}

TEST(JsonScene, AxisWhoseLengthOverflowsIsRefused) {
  EXPECT_EQ(
      errorOf(R"({"nodes": [{"type": "billboard", "mode": "axis", "axis": [3e38, 3e38, 0]}]})"),
      "scene.json: /nodes/0/axis: expected a non-zero axis of finite length, got "
      "[3e+38,3e+38,0]");
}

TEST(JsonScene, DeepNestingIsRefused) {
  std::string text = R"({"nodes": [)";
  for (int i = 0; i < 300; ++i) text += R"({"children": [)";
  for (int i = 0; i < 300; ++i) text += "]}";
  text += "]}";
  std::string e = errorOf(text);
  EXPECT_NE(e.find("nodes nested deeper than 256"), std::string::npos) << e;
}

}  // namespace
}  // namespace tessera
