// Tests for the glTF → Scene import (src/tessera/scene/gltf_import.cpp): hierarchy and
// instancing are kept, world-space geometry equals io::flattenDocument (an independent
// reference: it applies the full 4×4 world matrices), non-similarity transforms are baked or
// rejected naming the node, reader errors keep the file name.
#include "tessera/scene/gltf_import.h"

#include <gtest/gtest.h>

#include <span>
#include <string>

#include "scene_compare.h"
#include "tessera/scene/stream.h"

namespace tessera {
namespace {

std::span<const uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

// One triangle mesh (positions + normals, a red material) instanced by three nodes:
// a (translation, children [b]), b (rotation and non-uniform scale [1, 2, 1]), c (a matrix).
const std::string kGltf = R"({"asset": {"version": "2.0"},
 "buffers": [{"byteLength": 80, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAABAAIAAAA="}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 72},
                 {"buffer": 0, "byteOffset": 72, "byteLength": 6}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
               {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3"},
               {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
 "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
 "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}],
 "nodes": [{"name": "a", "mesh": 0, "translation": [1, 2, 3], "children": [1]},
           {"name": "b", "mesh": 0, "rotation": [0, 0, 0.7071068, 0.7071068], "scale": [1, 2, 1]},
           {"name": "c", "matrix": [0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 5, 5, 5, 1], "mesh": 0}],
 "scenes": [{"nodes": [0, 2]}], "scene": 0})";

TEST(GltfImport, KeepsHierarchyAndInstancing) {
  auto s = importGltf(bytes(kGltf), "t.gltf");
  ASSERT_TRUE(s.hasValue()) << s.error();
  auto nodes = testing::preorder(*s);
  // root, a, a/tri, b, b/tri, c, c/tri
  ASSERT_EQ(nodes.size(), 7u);
  EXPECT_EQ(s->name(nodes[1]), "a");
  EXPECT_EQ(s->name(nodes[3]), "b");
  EXPECT_EQ(s->parent(nodes[3]), nodes[1]);
  EXPECT_EQ(s->name(nodes[5]), "c");
  EXPECT_EQ(s->parent(nodes[5]), s->root());
  EXPECT_EQ(s->kind(nodes[2]), NodeKind::kGeometry);
  // a and c instance the shared mesh; b's non-uniform scale is baked into its own copy.
  EXPECT_EQ(s->meshOf(nodes[2]), s->meshOf(nodes[6]));
  EXPECT_NE(s->meshOf(nodes[2]), s->meshOf(nodes[4]));
  EXPECT_EQ(s->meshCount(), 2u);
  EXPECT_EQ(s->materialCount(), 1u);
  EXPECT_EQ(s->material(s->materialOf(nodes[2])).base_color, (Vec4f{1, 0, 0, 1}));
}

TEST(GltfImport, WorldGeometryEqualsFlattenedDocument) {
  auto doc = io::readGltf(bytes(kGltf), "t.gltf");
  ASSERT_TRUE(doc.hasValue()) << doc.error();
  auto flat = io::flattenDocument(*doc);
  ASSERT_TRUE(flat.hasValue()) << flat.error();
  auto s = importDocument(*doc, "t.gltf");
  ASSERT_TRUE(s.hasValue()) << s.error();
  s->update(0);
  size_t part = 0;
  for (NodeId n : testing::preorder(*s)) {
    if (s->kind(n) != NodeKind::kGeometry) continue;
    ASSERT_LT(part, flat->parts.size());
    const io::MeshPart& p = flat->parts[part++];
    const TriangleMesh& m = s->mesh(s->meshOf(n)).mesh;
    ASSERT_EQ(m.triangleCount(), p.face_count);
    for (uint32_t t = 0; t < p.face_count; ++t) {
      auto face = flat->mesh.face(p.first_face + t);
      for (int k = 0; k < 3; ++k) {
        Vec3f mine = s->world(n).applyPoint(m.positions[m.indices[3 * t + size_t(k)]]);
        Vec3f ref = flat->mesh.positions[face[size_t(k)]];
        EXPECT_NEAR(mine.x, ref.x, 1e-5);
        EXPECT_NEAR(mine.y, ref.y, 1e-5);
        EXPECT_NEAR(mine.z, ref.z, 1e-5);
      }
    }
  }
  EXPECT_EQ(part, flat->parts.size());
}

TEST(GltfImport, NonSimilarityIsRejectedNamingTheNodeWhenNotBaking) {
  GltfImportOptions o;
  o.bake_non_similarity = false;
  auto s = importGltf(bytes(kGltf), "t.gltf", o);
  ASSERT_FALSE(s.hasValue());
  EXPECT_EQ(s.error(),
            "t.gltf: node 1 \"b\": the transform has non-uniform scale, shear or a mirror, which a "
            "scene node cannot hold (import with baking to copy it into the node's meshes)");
}

TEST(GltfImport, ReaderErrorsKeepTheFileName) {
  std::string cycle = kGltf;
  cycle.replace(cycle.find(R"("scale": [1, 2, 1]})"), 19,
                R"("scale": [1, 2, 1], "children": [0]})");
  auto s = importGltf(bytes(cycle), "cycle.gltf");
  ASSERT_FALSE(s.hasValue());
  EXPECT_EQ(s.error().rfind("cycle.gltf: ", 0), 0u) << s.error();
  EXPECT_NE(s.error().find("cycle"), std::string::npos) << s.error();
  std::string missing = kGltf;
  missing.replace(missing.find(R"("children": [1])"), 15, R"("children": [9])");
  s = importGltf(bytes(missing), "missing.gltf");
  ASSERT_FALSE(s.hasValue());
  EXPECT_EQ(s.error(), "missing.gltf: node 0: child 9 does not exist (the file has 3 nodes)");
}

TEST(GltfImport, ImportedSceneStreamsByteIdentically) {
  auto s = importGltf(bytes(kGltf), "t.gltf");
  ASSERT_TRUE(s.hasValue()) << s.error();
  auto b = saveScene(*s);
  ASSERT_TRUE(b.hasValue()) << b.error();
  auto l = loadScene(*b, "t.tsc");
  ASSERT_TRUE(l.hasValue()) << l.error();
  EXPECT_TRUE(testing::scenesEqual(*s, *l));
  EXPECT_EQ(*saveScene(*l), *b);
}

// A perspective camera on a node rotated 90° about +y and moved to (10, 0, 0): glTF cameras look
// down their node's −z, so the camera looks along −x from (10, 0, 0) with +y up (hand-computed).
TEST(GltfImport, ImportsPerspectiveCameras) {
  const std::string gltf = R"({"asset": {"version": "2.0"},
   "cameras": [{"name": "cam", "type": "perspective",
                "perspective": {"yfov": 0.8, "aspectRatio": 1.5, "znear": 0.25, "zfar": 40}},
               {"type": "orthographic",
                "orthographic": {"xmag": 2, "ymag": 2, "znear": 0, "zfar": 10}},
               {"type": "perspective", "perspective": {"yfov": 0.5, "znear": 2}}],
   "nodes": [{"name": "eye", "camera": 0, "translation": [10, 0, 0],
              "rotation": [0, 0.7071068, 0, 0.7071068]},
             {"name": "ortho", "camera": 1},
             {"name": "far", "camera": 2}],
   "scenes": [{"nodes": [0, 1, 2]}], "scene": 0})";
  auto s = importGltf(bytes(gltf), "cam.gltf");
  ASSERT_TRUE(s.hasValue()) << s.error();
  s->update(0);
  std::vector<NodeId> cams;
  for (NodeId n : testing::preorder(*s))
    if (s->kind(n) == NodeKind::kCamera) cams.push_back(n);
  ASSERT_EQ(cams.size(), 2u);  // the orthographic one is skipped
  EXPECT_EQ(s->name(cams[0]), "cam");
  EXPECT_EQ(s->name(s->parent(cams[0])), "eye");
  const CameraNodeParams& p = s->camera(cams[0]);
  EXPECT_FLOAT_EQ(p.fov_y, 0.8f);
  EXPECT_FLOAT_EQ(p.aspect, 1.5f);
  EXPECT_FLOAT_EQ(p.near, 0.25f);
  EXPECT_FLOAT_EQ(p.far, 40.0f);
  auto f = s->cameraFrame(cams[0]);
  ASSERT_TRUE(f.hasValue());
  EXPECT_NEAR(f->eye.x, 10, 1e-5);
  EXPECT_NEAR(f->direction.x, -1, 1e-5);
  EXPECT_NEAR(f->direction.z, 0, 1e-5);
  EXPECT_NEAR(f->up.y, 1, 1e-5);
  // No aspectRatio: the default; no zfar: 1e6 · znear.
  EXPECT_FLOAT_EQ(s->camera(cams[1]).aspect, CameraNodeParams{}.aspect);
  EXPECT_FLOAT_EQ(s->camera(cams[1]).far, 2e6f);
}

TEST(GltfImport, BadCameraNamesItAndTheFile) {
  const std::string gltf = R"({"asset": {"version": "2.0"},
   "cameras": [{"type": "perspective", "perspective": {"yfov": -1, "znear": 1}}],
   "nodes": [{"camera": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
  auto s = importGltf(bytes(gltf), "badcam.gltf");
  ASSERT_FALSE(s.hasValue());
  EXPECT_NE(s.error().find("badcam.gltf"), std::string::npos) << s.error();
  EXPECT_NE(s.error().find("camera 0"), std::string::npos) << s.error();
}

// A base colour texture named by URI is read through the resource loader, decoded and attached
// to the material; a missing one is an error naming it.
TEST(GltfImport, ImportsBaseColourTexturesByUri) {
  Image img(2, 2, 3);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = uint8_t(40 * i);
  const std::vector<uint8_t> png = encodePng(img);
  std::string gltf = kGltf;
  const std::string mat =
      R"("materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}}])";
  const size_t at = gltf.find(mat);
  ASSERT_NE(at, std::string::npos);
  gltf.replace(at, mat.size(),
               R"("materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
                  "textures": [{"source": 0}], "images": [{"uri": "tex.png"}])");
  GltfImportOptions options;
  std::vector<std::string> asked;
  options.read.load_resource = [&](const std::string& uri) -> Expected<std::vector<uint8_t>> {
    asked.push_back(uri);
    if (uri == "tex.png") return png;
    return Status::error("no such file");
  };
  auto s = importGltf(bytes(gltf), "t.gltf", options);
  ASSERT_TRUE(s.hasValue()) << s.error();
  EXPECT_EQ(asked, std::vector<std::string>{"tex.png"});  // decoded once for every instance
  ASSERT_EQ(s->textureCount(), 1u);
  EXPECT_EQ(s->texture(TextureHandle{0}), img);
  EXPECT_EQ(s->material(MaterialHandle{0}).texture.index, 0u);

  const size_t u = gltf.find("tex.png");
  gltf.replace(u, 7, "gone.png");
  auto bad = importGltf(bytes(gltf), "t.gltf", options);
  ASSERT_FALSE(bad.hasValue());
  EXPECT_NE(bad.error().find("gone.png"), std::string::npos) << bad.error();
  EXPECT_NE(bad.error().find("t.gltf"), std::string::npos) << bad.error();
}

}  // namespace
}  // namespace tessera
