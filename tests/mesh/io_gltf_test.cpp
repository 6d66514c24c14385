// glTF reader (src/tessera/mesh/io/gltf.cpp) and flattenDocument (flatten.cpp): .gltf files with
// data: URI buffers and .glb files assembled byte by byte in the tests, with exact expected
// meshes; every validation the reader adds on top of tinygltf, with its message; node cycles;
// the flattened world transform.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "io_test_support.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using testing::bytes;
using testing::failsWith;

std::string base64(const std::vector<uint8_t>& data) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < data.size(); i += 3) {
    uint32_t v = uint32_t(data[i]) << 16;
    if (i + 1 < data.size()) v |= uint32_t(data[i + 1]) << 8;
    if (i + 2 < data.size()) v |= data[i + 2];
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < data.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? k[v & 63] : '=';
  }
  return out;
}

// Binary buffer contents built from typed values.
struct Bin {
  std::vector<uint8_t> data;
  template <typename T>
  size_t put(std::initializer_list<T> values) {
    size_t at = data.size();
    for (T v : values) {
      uint8_t b[sizeof(T)];
      std::memcpy(b, &v, sizeof(T));
      data.insert(data.end(), b, b + sizeof(T));
    }
    return at;
  }
  void align4() {
    while (data.size() % 4) data.push_back(0);
  }
};

// A .gltf whose one buffer is `bin` as a data: URI; `rest` holds the other top-level members.
std::string gltfWith(const Bin& bin, const std::string& rest) {
  return "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":" +
         std::to_string(bin.data.size()) + ",\"uri\":\"data:application/octet-stream;base64," +
         base64(bin.data) + "\"}]," + rest + "}";
}

// A .glb: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
std::vector<uint8_t> glbWith(std::string json, std::vector<uint8_t> bin) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
  };
  const uint32_t total = uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size()));
  out.reserve(total);
  u32(0x46546C67);  // "glTF"
  u32(2);
  u32(total);
  u32(uint32_t(json.size()));
  u32(0x4E4F534A);
  out.insert(out.end(), json.begin(), json.end());
  if (!bin.empty()) {
    u32(uint32_t(bin.size()));
    u32(0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

Expected<MeshDocument> readText(const std::string& text, bool strict = false) {
  return testing::readWith(readGltf, text, "t.gltf", strict);
}

// One triangle (0,0,0) (1,0,0) (0,1,0) with normals +z and ushort indices 0 1 2.
Bin triangleBin() {
  Bin b;
  b.put<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});  // 36 bytes of positions
  b.put<float>({0, 0, 1, 0, 0, 1, 0, 0, 1});  // 36 bytes of normals at 36
  b.put<uint16_t>({0, 1, 2});                 // 6 bytes of indices at 72
  b.align4();
  return b;
}
const char* kTriangleViews =
    "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":72},"
    "{\"buffer\":0,\"byteOffset\":72,\"byteLength\":6}],"
    "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"},"
    "{\"bufferView\":0,\"byteOffset\":36,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"},"
    "{\"bufferView\":1,\"componentType\":5123,\"count\":3,\"type\":\"SCALAR\"}]";

std::string triangleGltf(const std::string& primitive_extra = "", const std::string& more = "") {
  return gltfWith(triangleBin(),
                  std::string(kTriangleViews) +
                      ",\"meshes\":[{\"name\":\"tri\",\"primitives\":[{\"attributes\":{"
                      "\"POSITION\":0,\"NORMAL\":1},\"indices\":2" +
                      primitive_extra + "}]}]" + more);
}

TEST(Gltf, ReadsATriangleFromADataUriBuffer) {
  auto r = readText(triangleGltf(
      ",\"material\":0",
      ",\"materials\":[{\"name\":\"paint\",\"pbrMetallicRoughness\":{\"baseColorFactor\":"
      "[0.5,0.25,1,0.75],\"baseColorTexture\":{\"index\":0}}}],"
      "\"textures\":[{\"source\":0}],\"images\":[{\"uri\":\"tex/paint.png\"}],"
      "\"nodes\":[{\"name\":\"root\",\"mesh\":0,\"translation\":[1,2,3]}],"
      "\"scenes\":[{\"nodes\":[0]}],\"scene\":0"));
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kGltf);
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(m.positions, (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(m.normals, (std::vector<Vec3f>(3, Vec3f{0, 0, 1})));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(m.offsets, (std::vector<uint32_t>{0, 3}));
  EXPECT_TRUE(m.uvs.empty());
  ASSERT_EQ(r->parts.size(), 1u);
  EXPECT_EQ(r->parts[0].name, "tri");
  EXPECT_EQ(r->parts[0].face_count, 1u);
  EXPECT_EQ(r->parts[0].material, 0);
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].name, "paint");
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{0.5f, 0.25f, 1, 0.75f}));
  EXPECT_EQ(r->materials[0].base_color_texture, "tex/paint.png");
  ASSERT_EQ(r->nodes.size(), 1u);
  EXPECT_EQ(r->nodes[0].name, "root");
  EXPECT_EQ(r->nodes[0].parent, -1);
  EXPECT_EQ(r->nodes[0].parts, (std::vector<int32_t>{0}));
  Mat4f expected = Mat4f::identity();
  expected[0][3] = 1;
  expected[1][3] = 2;
  expected[2][3] = 3;
  EXPECT_EQ(r->nodes[0].local, expected);
  EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];
}

TEST(Gltf, ReadsABinaryGlbBuiltByteByByte) {
  std::string json =
      std::string("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":80}],") +
      kTriangleViews +
      ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":2}]}]}";
  auto glb = glbWith(json, triangleBin().data);
  auto r = readGltf(glb, "t.glb");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kGlb);
  EXPECT_EQ(r->mesh.positions, (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_TRUE(r->mesh.normals.empty());
  ASSERT_EQ(r->parts.size(), 1u);
  EXPECT_EQ(r->parts[0].name, "mesh 0");
  EXPECT_TRUE(r->nodes.empty());
}

// Five vertices on a zigzag; strips and fans over indices 0..4 (no index accessor).
std::string fiveVertexGltf(int mode) {
  Bin b;
  b.put<float>({0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 0});
  return gltfWith(b,
                  "\"bufferViews\":[{\"buffer\":0,\"byteLength\":60}],"
                  "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":5,"
                  "\"type\":\"VEC3\"}],"
                  "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"mode\":" +
                      std::to_string(mode) + "}]}]");
}

TEST(Gltf, TriangleStripBecomesTrianglesWithAlternatingWinding) {
  auto r = readText(fiveVertexGltf(5));
  ASSERT_TRUE(r) << r.error();
  // Seed 000 "Triangle strips": {0,1,2}, {2,1,3}, {2,3,4}.
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4}));
  EXPECT_EQ(r->mesh.faceCount(), 3u);
}

TEST(Gltf, TriangleFanBecomesTrianglesAroundTheFirstVertex) {
  auto r = readText(fiveVertexGltf(6));
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

TEST(Gltf, PointsAndLinesAreSkippedWithAWarning) {
  auto r = readText(fiveVertexGltf(1));
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 0u);
  EXPECT_TRUE(r->parts.empty());
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0], "t.gltf: mesh 0 primitive 0: lines skipped (only triangles are kept)");
}

TEST(Gltf, ReadsInterleavedNormalizedAndSmallComponentTypes) {
  // Interleaved vertex: float3 position, ubyte4 normalized colour, ushort2 normalized uv = 20 B.
  Bin b;
  for (int v = 0; v < 3; ++v) {
    b.put<float>({float(v == 1), float(v == 2), 0});
    b.put<uint8_t>({255, uint8_t(v == 0 ? 0 : 51), 0, 255});
    b.put<uint16_t>({uint16_t(v == 1 ? 65535 : 0), uint16_t(v == 2 ? 65535 : 0)});
  }
  size_t idx = b.put<uint8_t>({2, 1, 0});
  b.align4();
  auto r = readText(
      gltfWith(b,
               "\"bufferViews\":[{\"buffer\":0,\"byteLength\":60,\"byteStride\":20},"
               "{\"buffer\":0,\"byteOffset\":" +
                   std::to_string(idx) +
                   ",\"byteLength\":3}],"
                   "\"accessors\":["
                   "{\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\"},"
                   "{\"bufferView\":0,\"byteOffset\":12,\"componentType\":5121,\"normalized\":true,"
                   "\"count\":3,\"type\":\"VEC4\"},"
                   "{\"bufferView\":0,\"byteOffset\":16,\"componentType\":5123,\"normalized\":true,"
                   "\"count\":3,\"type\":\"VEC2\"},"
                   "{\"bufferView\":1,\"componentType\":5121,\"count\":3,\"type\":\"SCALAR\"}],"
                   "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"COLOR_0\":1,"
                   "\"TEXCOORD_0\":2},\"indices\":3}]}]"));
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(m.positions, (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(m.colors, (std::vector<Vec4f>{{1, 0, 0, 1}, {1, 0.2f, 0, 1}, {1, 0.2f, 0, 1}}));
  EXPECT_EQ(m.uvs, (std::vector<Vec2f>{{0, 0}, {1, 0}, {0, 1}}));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{2, 1, 0}));
}

TEST(Gltf, PrimitivesSharingVertexAccessorsShareVertices) {
  Bin b = triangleBin();
  auto r = readText(
      gltfWith(b, std::string(kTriangleViews) +
                      ",\"materials\":[{},{}],\"meshes\":[{\"name\":\"m\",\"primitives\":["
                      "{\"attributes\":{\"POSITION\":0},\"indices\":2,\"material\":0},"
                      "{\"attributes\":{\"POSITION\":0},\"indices\":2,\"material\":1}]}]"));
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions.size(), 3u);
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 1, 2}));
  ASSERT_EQ(r->parts.size(), 2u);
  EXPECT_EQ(r->parts[0].name, "m #0");
  EXPECT_EQ(r->parts[1].name, "m #1");
  EXPECT_EQ(r->parts[1].first_face, 1u);
  EXPECT_EQ(r->parts[1].material, 1);
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{1, 1, 1, 1}));
}

TEST(Gltf, NodesAreListedInPreOrderWithMatrixAndTrsLocals) {
  // File order: 0 = child of 2, 1 = root without children, 2 = root with child 0.
  auto r = readText(triangleGltf(
      "",
      ",\"nodes\":["
      "{\"name\":\"leaf\",\"mesh\":0,\"matrix\":[2,0,0,0, 0,3,0,0, 0,0,4,0, 5,6,7,1]},"
      "{\"name\":\"lone\"},"
      "{\"name\":\"top\",\"children\":[0],\"rotation\":[0,0,1,0],\"scale\":[2,2,2]}]"));
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->nodes.size(), 3u);
  EXPECT_EQ(r->nodes[0].name, "lone");
  EXPECT_EQ(r->nodes[1].name, "top");
  EXPECT_EQ(r->nodes[2].name, "leaf");
  EXPECT_EQ(r->nodes[2].parent, 1);
  EXPECT_EQ(r->nodes[1].parent, -1);
  Mat4f leaf = Mat4f::identity();
  leaf[0] = {2, 0, 0, 5};  // column-major in the file, rows here
  leaf[1] = {0, 3, 0, 6};
  leaf[2] = {0, 0, 4, 7};
  EXPECT_EQ(r->nodes[2].local, leaf);
  // Rotation by π about z, scale 2: diag(-2, -2, 2).
  const Mat4f& top = r->nodes[1].local;
  EXPECT_NEAR(top[0][0], -2, 1e-6);
  EXPECT_NEAR(top[1][1], -2, 1e-6);
  EXPECT_NEAR(top[2][2], 2, 1e-6);
  EXPECT_NEAR(top[0][1], 0, 1e-6);
}

TEST(Gltf, NodeCycleIsRejected) {
  auto r = readText(triangleGltf(
      "", ",\"nodes\":[{\"children\":[1]},{\"children\":[2]},{\"children\":[0]},{\"mesh\":0}]"));
  EXPECT_TRUE(failsWith(r, "t.gltf: the node hierarchy has a cycle (0 -> 1 -> 2 -> 0)"));
  EXPECT_TRUE(failsWith(readText(triangleGltf("", ",\"nodes\":[{\"children\":[0]}]")),
                        "t.gltf: node 0 is its own child (a cycle)"));
}

TEST(Gltf, NodeWithTwoParentsIsRejected) {
  EXPECT_TRUE(
      failsWith(readText(triangleGltf("", ",\"nodes\":[{\"children\":[2]},{\"children\":[2]},{}]")),
                "t.gltf: node 2 has two parents (nodes 0 and 1); the hierarchy must be a tree"));
}

TEST(Gltf, MissingNodeReferencesAreErrors) {
  EXPECT_TRUE(failsWith(readText(triangleGltf("", ",\"nodes\":[{\"children\":[5]}]")),
                        "t.gltf: node 0: child 5 does not exist (the file has 1 nodes)"));
  EXPECT_TRUE(failsWith(readText(triangleGltf("", ",\"nodes\":[{\"mesh\":3}]")),
                        "t.gltf: node 0: mesh 3 does not exist (the file has 1 meshes)"));
  EXPECT_TRUE(failsWith(readText(triangleGltf("", ",\"nodes\":[{\"translation\":[1,2]}]")),
                        "t.gltf: node 0: translation has 2 numbers, not 3"));
}

TEST(Gltf, AccessorBeyondItsBufferViewIsAnError) {
  // Four positions in a view of 72 bytes is fine (48); the NORMAL accessor at 36 with count 4
  // needs 84.
  std::string views = kTriangleViews;
  views.replace(views.find("\"byteOffset\":36,\"componentType\":5126,\"count\":3"),
                std::string("\"byteOffset\":36,\"componentType\":5126,\"count\":3").size(),
                "\"byteOffset\":36,\"componentType\":5126,\"count\":4");
  auto r =
      readText(gltfWith(triangleBin(), views + ",\"meshes\":[{\"primitives\":[{\"attributes\":{"
                                               "\"POSITION\":1}}]}]"));
  EXPECT_TRUE(failsWith(r,
                        "t.gltf: mesh 0 primitive 0 POSITION: accessor 1: 4 elements of 12 bytes "
                        "(stride 12) from offset 36 exceed buffer view 0 (72 bytes)"));
}

TEST(Gltf, BufferViewBeyondItsBufferIsAnError) {
  std::string views = kTriangleViews;
  views.replace(views.find("\"byteOffset\":72,\"byteLength\":6"),
                std::string("\"byteOffset\":72,\"byteLength\":6").size(),
                "\"byteOffset\":72,\"byteLength\":60");
  auto r = readText(gltfWith(triangleBin(), views + ",\"meshes\":[{\"primitives\":[{"
                                                    "\"attributes\":{\"POSITION\":0},"
                                                    "\"indices\":2}]}]"));
  EXPECT_TRUE(failsWith(r,
                        "t.gltf: mesh 0 primitive 0 indices: accessor 2: buffer view 1 (offset "
                        "72, length 60) exceeds buffer 0 (80 bytes)"));
}

TEST(Gltf, IndexOutOfRangeIsAnError) {
  Bin b = triangleBin();
  b.data[72] = 9;  // first index 0 -> 9
  auto r = readText(gltfWith(b, std::string(kTriangleViews) +
                                    ",\"meshes\":[{\"primitives\":[{\"attributes\":{"
                                    "\"POSITION\":0},\"indices\":2}]}]"));
  EXPECT_TRUE(failsWith(r,
                        "t.gltf: mesh 0 primitive 0 indices: accessor 2: index 9 at position 0 "
                        "is out of range (POSITION has 3 vertices)"));
}

TEST(Gltf, WrongAccessorsAreErrors) {
  auto prim = [](const std::string& attrs) {
    return readText(
        gltfWith(triangleBin(),
                 std::string(kTriangleViews) + ",\"meshes\":[{\"primitives\":[{" + attrs + "}]}]"));
  };
  EXPECT_TRUE(failsWith(prim("\"attributes\":{\"POSITION\":7}"),
                        "t.gltf: mesh 0 primitive 0 POSITION: accessor 7 does not exist (the "
                        "file has 3 accessors)"));
  EXPECT_TRUE(failsWith(prim("\"attributes\":{\"POSITION\":2}"),
                        "t.gltf: mesh 0 primitive 0 POSITION: accessor 2: element type SCALAR is "
                        "not allowed here"));
  EXPECT_TRUE(failsWith(prim("\"attributes\":{\"POSITION\":0},\"indices\":0"),
                        "t.gltf: mesh 0 primitive 0 indices: accessor 0: element type VEC3 is "
                        "not allowed here"));
  EXPECT_TRUE(failsWith(prim("\"attributes\":{\"POSITION\":0},\"material\":4"),
                        "t.gltf: mesh 0 primitive 0: material 4 does not exist (the file has 0 "
                        "materials)"));
  EXPECT_TRUE(failsWith(prim("\"attributes\":{\"POSITION\":0},\"mode\":9"),
                        "t.gltf: mesh 0 primitive 0: mode 9 is not a glTF primitive mode"));
}

TEST(Gltf, TrianglesWithAnIndexCountNotAMultipleOfThreeIsAnError) {
  std::string views = kTriangleViews;
  views.replace(views.find("\"componentType\":5123,\"count\":3"),
                std::string("\"componentType\":5123,\"count\":3").size(),
                "\"componentType\":5123,\"count\":2");
  auto r = readText(gltfWith(triangleBin(), views + ",\"meshes\":[{\"primitives\":[{"
                                                    "\"attributes\":{\"POSITION\":0},"
                                                    "\"indices\":2}]}]"));
  EXPECT_TRUE(failsWith(r,
                        "t.gltf: mesh 0 primitive 0: TRIANGLES with 2 indices, not a multiple "
                        "of 3"));
}

TEST(Gltf, MaterialTextureReferencesAreChecked) {
  EXPECT_TRUE(
      failsWith(readText(triangleGltf("",
                                      ",\"materials\":[{\"pbrMetallicRoughness\":{"
                                      "\"baseColorTexture\":{\"index\":3}}}]")),
                "t.gltf: material 0: baseColorTexture 3 does not exist (the file has 0 textures)"));
  EXPECT_TRUE(failsWith(readText(triangleGltf("",
                                              ",\"materials\":[{\"pbrMetallicRoughness\":{"
                                              "\"baseColorTexture\":{\"index\":0}}}],"
                                              "\"textures\":[{\"source\":2}]")),
                        "t.gltf: texture 0: image 2 does not exist (the file has 0 images)"));
}

TEST(Gltf, InvalidJsonIsAnErrorFromTinygltf) {
  auto r = readText("{\"asset\": {\"version\": \"2.0\"}, ");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().rfind("t.gltf: invalid glTF: ", 0), 0u) << r.error();
  EXPECT_TRUE(failsWith(readText("{}"), "t.gltf: invalid glTF: JSON string too short."));
  EXPECT_TRUE(failsWith(readText("{\"meshes\":[]}"),
                        "t.gltf: invalid glTF: \"asset\" object not found in .gltf or not an "
                        "object type"));
}

TEST(Gltf, DeeplyNestedJsonIsRejectedBeforeParsing) {
  std::string deep = "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(200, '[') +
                     std::string(200, ']') + "}";
  EXPECT_TRUE(failsWith(readText(deep), "t.gltf: byte 163: JSON nested deeper than 128 levels"));
}

TEST(Gltf, ExternalBufferIsRefusedWithoutALoader) {
  auto r = readText(
      "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":80,\"uri\":\"tri.bin\"}]}");
  EXPECT_TRUE(failsWith(r, "t.gltf: invalid glTF: File not found : tri.bin"));
}

TEST(Gltf, ExternalBufferIsReadThroughTheLoader) {
  const std::vector<uint8_t> bin = triangleBin().data;
  ReadOptions options;
  std::vector<std::string> asked;
  options.load_resource = [&](const std::string& uri) -> Expected<std::vector<uint8_t>> {
    asked.push_back(uri);
    if (uri == "data/tri.bin") return bin;
    return Status::error(uri + ": no such file");
  };
  std::string json = std::string(
                         "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":80,"
                         "\"uri\":\"data/tri.bin\"}],") +
                     kTriangleViews +
                     ",\"images\":[{\"uri\":\"never/read.png\"}],"
                     "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},"
                     "\"indices\":2}]}]}";
  auto r = readGltf(bytes(json), "t.gltf", options);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 1u);
  EXPECT_EQ(asked, (std::vector<std::string>{"data/tri.bin"}));  // images are never read
  EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];
}

TEST(Gltf, FileReadersFindExternalBuffersBesideTheFile) {
  auto dir = std::filesystem::temp_directory_path() / "tessera_gltf_test";
  std::filesystem::create_directories(dir / "data");
  const std::vector<uint8_t> bin = triangleBin().data;
  std::ofstream(dir / "data" / "tri.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
  std::ofstream(dir / "scene.gltf")
      << std::string(
             "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":80,"
             "\"uri\":\"data/tri.bin\"}],") +
             kTriangleViews +
             ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":2}]}]}";
  const std::string path = (dir / "scene.gltf").string();
  auto r = readGltfFile(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 1u);
  auto m = readMesh(path);
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(m->mesh.indices, r->mesh.indices);
  // A buffer naming something that is not a regular file is refused, not read.
  std::ofstream(dir / "dev.gltf") << "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{"
                                     "\"byteLength\":4,\"uri\":\"/dev/zero\"}]}";
  auto z = readGltfFile((dir / "dev.gltf").string());
  ASSERT_FALSE(z);
  EXPECT_NE(z.error().find("/dev/zero: not a regular file"), std::string::npos) << z.error();
  std::filesystem::remove_all(dir);
}

TEST(Gltf, GlbContainerErrorsNameTheByte) {
  std::string json = "{\"asset\":{\"version\":\"2.0\"}}";
  auto good = glbWith(json, {1, 2, 3, 4});
  auto read = [](std::vector<uint8_t> d) { return readGltf(d, "t.glb"); };
  ASSERT_TRUE(read(good)) << read(good).error();

  EXPECT_TRUE(failsWith(read({'g', 'l', 'T', 'F', 2, 0, 0, 0}),
                        "t.glb: byte 8: truncated glTF-binary header (8 bytes, at least 20 "
                        "needed)"));
  auto v1 = good;
  v1[4] = 1;
  EXPECT_TRUE(failsWith(read(v1),
                        "t.glb: byte 4: glTF-binary version 1 (only version 2 is "
                        "supported)"));
  auto truncated = good;
  truncated.resize(truncated.size() - 4);
  EXPECT_TRUE(failsWith(read(truncated),
                        "t.glb: byte 8: header length 60 but the file has 56 "
                        "bytes (truncated)"));
  auto json_long = good;
  json_long[12] = 200;
  EXPECT_TRUE(failsWith(read(json_long),
                        "t.glb: byte 12: JSON chunk length 200 does not fit the file length 60"));
  auto bin_long = good;
  bin_long[48] = 100;
  EXPECT_TRUE(failsWith(read(bin_long),
                        "t.glb: byte 48: BIN chunk length 100 exceeds the file (4 bytes left)"));
  auto bin_type = good;
  bin_type[52] = 'X';
  EXPECT_TRUE(failsWith(read(bin_type),
                        "t.glb: byte 52: second chunk is not BIN (type "
                        "0x004e4958)"));
}

TEST(Gltf, NonFiniteAttributesAreCountedAndRejectedWhenStrict) {
  Bin b = triangleBin();
  float nan = std::nanf("");
  std::memcpy(b.data.data() + 4, &nan, 4);  // position 0, y
  std::string text = gltfWith(b, std::string(kTriangleViews) +
                                     ",\"meshes\":[{\"primitives\":[{\"attributes\":{"
                                     "\"POSITION\":0},\"indices\":2}]}]");
  auto r = readText(text);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->nonfinite_values, 1u);
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0],
            "t.gltf: 1 non-finite attribute value(s), the first in mesh 0 primitive 0 POSITION");
  EXPECT_TRUE(failsWith(readText(text, true),
                        "t.gltf: non-finite attribute value in mesh 0 primitive 0 POSITION"));
}

// ---- flattenDocument ----------------------------------------------------------------------

TEST(Flatten, DocumentWithoutNodesIsReturnedAsItIs) {
  auto r = readText(triangleGltf());
  ASSERT_TRUE(r) << r.error();
  auto f = flattenDocument(*r);
  ASSERT_TRUE(f) << f.error();
  EXPECT_EQ(f->mesh.positions, r->mesh.positions);
  EXPECT_EQ(f->mesh.indices, r->mesh.indices);
  EXPECT_EQ(f->parts.size(), r->parts.size());
}

TEST(Flatten, InstancesEveryPartUnderEveryNodeWithItsWorldTransform) {
  // Root translates by (10, 0, 0) and holds the mesh; its child scales x by 2 (and holds the
  // mesh again), so the child's world is T(10,0,0) · S(2,1,1).
  auto r = readText(triangleGltf(
      "",
      ",\"nodes\":[{\"name\":\"a\",\"mesh\":0,\"translation\":[10,0,0],\"children\":[1]},"
      "{\"name\":\"b\",\"mesh\":0,\"scale\":[2,1,1]}]"));
  ASSERT_TRUE(r) << r.error();
  auto f = flattenDocument(*r);
  ASSERT_TRUE(f) << f.error();
  EXPECT_TRUE(f->nodes.empty());
  EXPECT_EQ(
      f->mesh.positions,
      (std::vector<Vec3f>{{10, 0, 0}, {11, 0, 0}, {10, 1, 0}, {10, 0, 0}, {12, 0, 0}, {10, 1, 0}}));
  EXPECT_EQ(f->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(f->mesh.normals, (std::vector<Vec3f>(6, Vec3f{0, 0, 1})));
  ASSERT_EQ(f->parts.size(), 2u);
  EXPECT_EQ(f->parts[0].name, "a/tri");
  EXPECT_EQ(f->parts[1].name, "b/tri");
  EXPECT_EQ(f->parts[1].first_face, 1u);
}

TEST(Flatten, NormalsMapByTheInverseTranspose) {
  // A shear x' = x + y maps the plane normal n = (1, 0, 0) of the plane x = 0 to A^{-T} n,
  // normalized: (1, -1, 0)/√2 — not A n = (1, 0, 0).
  MeshDocument doc;
  doc.mesh.positions = {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  doc.mesh.normals = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  doc.mesh.addFace({0, 1, 2});
  doc.parts.push_back({"p", 0, 1, -1});
  DocumentNode node;
  node.local[0][1] = 1;  // shear
  node.parts = {0};
  doc.nodes.push_back(node);
  auto f = flattenDocument(doc);
  ASSERT_TRUE(f) << f.error();
  const float s = 1.0f / std::sqrt(2.0f);
  for (const Vec3f& n : f->mesh.normals) {
    EXPECT_NEAR(n.x, s, 1e-6);
    EXPECT_NEAR(n.y, -s, 1e-6);
    EXPECT_NEAR(n.z, 0, 1e-6);
    // Still orthogonal to the transformed face.
    Vec3f e1 = f->mesh.positions[1] - f->mesh.positions[0];
    Vec3f e2 = f->mesh.positions[2] - f->mesh.positions[0];
    EXPECT_NEAR(dot(n, e1), 0, 1e-6);
    EXPECT_NEAR(dot(n, e2), 0, 1e-6);
  }
}

TEST(Flatten, MirroringTransformReversesTheWinding) {
  MeshDocument doc;
  doc.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  doc.mesh.addFace({0, 1, 3, 2});
  doc.mesh.corner_uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  doc.parts.push_back({"quad", 0, 1, -1});
  DocumentNode node;
  node.local[0][0] = -1;  // mirror in x
  node.parts = {0};
  doc.nodes.push_back(node);
  auto f = flattenDocument(doc);
  ASSERT_TRUE(f) << f.error();
  // Corners 0, 3, 2, 1 of the original; vertices numbered in first-use order.
  EXPECT_EQ(f->mesh.positions, (std::vector<Vec3f>{{0, 0, 0}, {0, 1, 0}, {-1, 1, 0}, {-1, 0, 0}}));
  EXPECT_EQ(f->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(f->mesh.corner_uvs, (std::vector<Vec2f>{{0, 0}, {0, 1}, {1, 1}, {1, 0}}));
  // Face normal (right-handed, by the corner order) still points +z.
  Vec3f a = f->mesh.positions[1] - f->mesh.positions[0];
  Vec3f b = f->mesh.positions[3] - f->mesh.positions[0];
  EXPECT_GT(cross(a, b).z, 0.0f);
}

}  // namespace
}  // namespace tessera::io
