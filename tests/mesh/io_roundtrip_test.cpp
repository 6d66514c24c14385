// Read → write → read round trips for every writer (OFF, PLY ascii/LE/BE, STL ascii/binary,
// OBJ), bit-exact on random float bit patterns with a fixed seed; the dispatcher
// (src/tessera/mesh/io/mesh_io.cpp): content sniffing, extensions, names, files.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

// Any finite float: random bits, NaN/Inf patterns rejected (subnormals and -0 kept).
float randomFloat(std::mt19937& rng) {
  for (;;) {
    uint32_t bits = rng();
    if ((bits & 0x7f800000u) == 0x7f800000u) continue;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
}

// A mesh of `nv` vertices and polygons of 3..max_size corners, with attributes when asked.
// Colours are multiples of 1/255 so that PLY's uchar channels keep them.
PolygonMesh randomMesh(uint32_t seed, size_t nv, size_t nf, uint32_t max_size, bool attributes) {
  std::mt19937 rng(seed);
  PolygonMesh m;
  auto byte = [&] { return float(rng() % 256) / 255.0f; };
  for (size_t v = 0; v < nv; ++v) {
    m.positions.push_back({randomFloat(rng), randomFloat(rng), randomFloat(rng)});
    if (attributes) {
      m.normals.push_back({randomFloat(rng), randomFloat(rng), randomFloat(rng)});
      m.uvs.push_back({randomFloat(rng), randomFloat(rng)});
      m.colors.push_back({byte(), byte(), byte(), byte()});
    }
  }
  std::vector<uint32_t> face;
  for (size_t f = 0; f < nf; ++f) {
    face.clear();
    const uint32_t size = 3 + rng() % (max_size - 2);
    for (uint32_t k = 0; k < size; ++k) face.push_back(uint32_t(rng() % nv));
    m.addFace(face);
    if (attributes) m.face_colors.push_back({byte(), byte(), byte(), byte()});
  }
  return m;
}

template <typename T>
::testing::AssertionResult bitEqual(const std::vector<T>& a, const std::vector<T>& b,
                                    const char* what) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << what << ": size " << a.size() << " vs " << b.size();
  if (!a.empty() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) != 0)
    return ::testing::AssertionFailure() << what << " differ in their bits";
  return ::testing::AssertionSuccess();
}

void expectSameTopology(const PolygonMesh& a, const PolygonMesh& b) {
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.indices, b.indices);
}

// Writes, reads back, writes again: the mesh must come back and the bytes must repeat.
Expected<MeshDocument> roundTrip(const PolygonMesh& mesh, Format format) {
  auto bytes = writeMeshToMemory(mesh, format);
  if (!bytes) return bytes.status();
  auto doc = readMeshFromMemory(*bytes, "rt", format);
  if (!doc) return doc.status();
  auto again = writeMeshToMemory(doc->mesh, format);
  if (!again) return again.status();
  if (*again != *bytes) return Status::error("the second write differs from the first");
  return doc;
}

TEST(RoundTrip, BinaryPlyIsBitExactInBothByteOrders) {
  for (Format format : {Format::kPlyBinaryLittleEndian, Format::kPlyBinaryBigEndian}) {
    for (bool attributes : {false, true}) {
      PolygonMesh m = randomMesh(12111, 300, 400, 7, attributes);
      auto r = roundTrip(m, format);
      ASSERT_TRUE(r) << r.error();
      EXPECT_EQ(r->format, format);
      EXPECT_TRUE(bitEqual(r->mesh.positions, m.positions, "positions"));
      EXPECT_TRUE(bitEqual(r->mesh.normals, m.normals, "normals"));
      EXPECT_TRUE(bitEqual(r->mesh.uvs, m.uvs, "uvs"));
      EXPECT_EQ(r->mesh.colors, m.colors);
      EXPECT_EQ(r->mesh.face_colors, m.face_colors);
      expectSameTopology(r->mesh, m);
    }
  }
}

TEST(RoundTrip, TrianglePlyTakesTheFastPathsBitExactly) {
  PolygonMesh m = randomMesh(7, 1000, 2000, 3, false);
  for (Format format : {Format::kPlyBinaryLittleEndian, Format::kPlyBinaryBigEndian}) {
    auto r = roundTrip(m, format);
    ASSERT_TRUE(r) << r.error();
    EXPECT_TRUE(bitEqual(r->mesh.positions, m.positions, "positions"));
    expectSameTopology(r->mesh, m);
  }
}

TEST(RoundTrip, AsciiPlyKeepsEveryFloatExactly) {
  PolygonMesh m = randomMesh(5, 300, 400, 6, true);
  auto r = roundTrip(m, Format::kPlyAscii);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(bitEqual(r->mesh.positions, m.positions, "positions"));
  EXPECT_TRUE(bitEqual(r->mesh.normals, m.normals, "normals"));
  EXPECT_TRUE(bitEqual(r->mesh.uvs, m.uvs, "uvs"));
  EXPECT_EQ(r->mesh.colors, m.colors);
  expectSameTopology(r->mesh, m);
}

TEST(RoundTrip, OffKeepsEveryFloatExactly) {
  PolygonMesh m = randomMesh(3, 300, 400, 9, true);
  // OFF colours are decimals: any value in [0, 1] comes back, not only multiples of 1/255.
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> unit(0, 1);
  for (Vec4f& c : m.colors) c = {unit(rng), unit(rng), unit(rng), unit(rng)};
  m.colors[0] = {0, 1, 1e-30f, 0.5f};
  auto r = roundTrip(m, Format::kOff);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(bitEqual(r->mesh.positions, m.positions, "positions"));
  EXPECT_TRUE(bitEqual(r->mesh.normals, m.normals, "normals"));
  EXPECT_TRUE(bitEqual(r->mesh.uvs, m.uvs, "uvs"));
  EXPECT_TRUE(bitEqual(r->mesh.colors, m.colors, "colors"));
  EXPECT_TRUE(bitEqual(r->mesh.face_colors, m.face_colors, "face colors"));
  expectSameTopology(r->mesh, m);
}

// STL is a face set: a mesh already in that form (corner vertices 0, 1, 2, 3, …) comes back as
// it is; a shared-vertex mesh comes back with each corner's position.
PolygonMesh faceSet(const PolygonMesh& shared) {
  PolygonMesh out;
  for (uint32_t v : shared.indices) {
    out.indices.push_back(uint32_t(out.positions.size()));
    out.positions.push_back(shared.positions[v]);
  }
  out.offsets = shared.offsets;
  return out;
}

TEST(RoundTrip, StlIsBitExactForAFaceSet) {
  PolygonMesh m = faceSet(randomMesh(11, 200, 500, 3, false));
  for (Format format : {Format::kStlBinary, Format::kStlAscii}) {
    auto r = roundTrip(m, format);
    ASSERT_TRUE(r) << r.error();
    EXPECT_EQ(r->format, format);
    EXPECT_TRUE(bitEqual(r->mesh.positions, m.positions, "positions"));
    expectSameTopology(r->mesh, m);
  }
}

TEST(RoundTrip, StlOfPolygonsKeepsTheFanCorners) {
  PolygonMesh m = randomMesh(13, 50, 40, 6, false);
  auto bytes = writeMeshToMemory(m, Format::kStlBinary);
  ASSERT_TRUE(bytes) << bytes.error();
  auto r = readStl(*bytes, "fan.stl");
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->mesh.faceCount(), m.triangleCount());
  size_t t = 0;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    auto face = m.face(f);
    for (size_t i = 1; i + 1 < face.size(); ++i, ++t) {
      EXPECT_EQ(r->mesh.positions[3 * t], m.positions[face[0]]);
      EXPECT_EQ(r->mesh.positions[3 * t + 1], m.positions[face[i]]);
      EXPECT_EQ(r->mesh.positions[3 * t + 2], m.positions[face[i + 1]]);
    }
  }
}

TEST(RoundTrip, ObjKeepsPositionsAndTopology) {
  PolygonMesh m = randomMesh(17, 100, 120, 5, false);
  auto bytes = writeObj(m);
  ASSERT_TRUE(bytes) << bytes.error();
  auto r = readMeshFromMemory(*bytes, "rt.obj", Format::kObj);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(bitEqual(r->mesh.positions, m.positions, "positions"));
  expectSameTopology(r->mesh, m);
}

TEST(RoundTrip, ObjWriterOutputIsExact) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5f}};
  m.uvs = {{0, 0}, {1, 0}, {0, 1}};
  m.addFace({0, 1, 2});
  m.corner_normals = {{0, 0, 1}, {0, 0, 1}, {0, 0.6f, 0.8f}};
  auto out = writeObj(m);
  ASSERT_TRUE(out) << out.error();
  EXPECT_EQ(std::string(out->begin(), out->end()),
            "# written by Tessera\nv 0 0 0\nv 1 0 0\nv 0 1 0.5\nvt 0 0\nvt 1 0\nvt 0 1\n"
            "vn 0 0 1\nvn 0 0 1\nvn 0 0.6 0.8\nf 1/1/1 2/2/2 3/3/3\n");
  m.uvs.clear();
  m.corner_normals.clear();
  m.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  out = writeObj(m);
  ASSERT_TRUE(out) << out.error();
  EXPECT_EQ(std::string(out->begin(), out->end()),
            "# written by Tessera\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0.5 0 0 1\nf 1 2 3\n");
}

// ---- dispatch ----

TEST(RoundTrip, ReadMeshFromMemorySniffsTheContentsWhateverTheHint) {
  PolygonMesh m = faceSet(randomMesh(19, 20, 10, 3, false));
  for (Format format : {Format::kOff, Format::kPlyAscii, Format::kPlyBinaryLittleEndian,
                        Format::kPlyBinaryBigEndian, Format::kStlAscii, Format::kStlBinary}) {
    auto bytes = writeMeshToMemory(m, format);
    ASSERT_TRUE(bytes) << bytes.error();
    auto r = readMeshFromMemory(*bytes, "x.obj", Format::kObj);
    ASSERT_TRUE(r) << formatName(format) << ": " << r.error();
    EXPECT_EQ(r->format, format);
  }
}

TEST(RoundTrip, OffWithLeadingCommentsIsSniffed) {
  std::string text =
      "# made by hand\n\nCOFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0 1 0\n0 1 0 0 0 1\n3 0 1 2\n";
  auto r = readMeshFromMemory({reinterpret_cast<const uint8_t*>(text.data()), text.size()}, "noext",
                              Format::kUnknown);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kOff);
}

TEST(RoundTrip, UnknownContentsWithoutAHintIsAnError) {
  std::string text = "hello world\n";
  auto r = readMeshFromMemory({reinterpret_cast<const uint8_t*>(text.data()), text.size()},
                              "notes.txt", Format::kUnknown);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(),
            "notes.txt: unknown mesh format (the contents match no known format and "
            "the extension names none; known: .off .obj .stl .ply .gltf .glb .wrl)");
}

TEST(RoundTrip, FormatNamesAndExtensions) {
  EXPECT_EQ(formatFromExtension("a/b/Mesh.OFF"), Format::kOff);
  EXPECT_EQ(formatFromExtension("x.obj"), Format::kObj);
  EXPECT_EQ(formatFromExtension("x.stl"), Format::kStlBinary);
  EXPECT_EQ(formatFromExtension("x.ply"), Format::kPlyBinaryLittleEndian);
  EXPECT_EQ(formatFromExtension("x.gltf"), Format::kGltf);
  EXPECT_EQ(formatFromExtension("x.glb"), Format::kGlb);
  EXPECT_EQ(formatFromExtension("x.wrl"), Format::kVrml);
  EXPECT_EQ(formatFromExtension("dir.ply/noext"), Format::kUnknown);
  EXPECT_EQ(formatFromExtension("x.txt"), Format::kUnknown);
  EXPECT_EQ(formatName(Format::kStlBinary), "stl-binary");
  EXPECT_EQ(formatName(Format::kPlyAscii), "ply-ascii");
  EXPECT_EQ(formatName(Format::kPlyBinaryBigEndian), "ply-binary-be");
  EXPECT_EQ(formatName(Format::kOff), "off");
}

TEST(RoundTrip, WriteMeshAndReadMeshThroughFiles) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tessera_io_rt_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  PolygonMesh m = faceSet(randomMesh(23, 30, 20, 3, false));
  struct Case {
    const char* file;
    bool ascii;
    Format format;
  };
  for (Case c :
       {Case{"a.off", false, Format::kOff}, Case{"a.ply", false, Format::kPlyBinaryLittleEndian},
        Case{"b.ply", true, Format::kPlyAscii}, Case{"a.stl", false, Format::kStlBinary},
        Case{"b.stl", true, Format::kStlAscii}}) {
    const std::string path = (dir / c.file).string();
    WriteOptions options;
    options.ascii = c.ascii;
    ASSERT_TRUE(writeMesh(path, m, options)) << path;
    auto r = readMesh(path);
    ASSERT_TRUE(r) << r.error();
    EXPECT_EQ(r->format, c.format) << c.file;
    EXPECT_TRUE(bitEqual(r->mesh.positions, m.positions, c.file));
  }
  std::filesystem::remove_all(dir);
}

TEST(RoundTrip, ReadMeshNamesAMissingFile) {
  auto r = readMesh("/nonexistent/dir/none.off");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "/nonexistent/dir/none.off: cannot open: No such file or directory");
}

TEST(RoundTrip, WritingAReadOnlyFormatIsAnError) {
  PolygonMesh m;
  auto r = writeMeshToMemory(m, Format::kGltf);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "writing gltf is not supported (OFF, OBJ, STL and PLY are)");
  Status s = writeMesh("/tmp/x.gltf", m);
  EXPECT_EQ(s.message(), "/tmp/x.gltf: cannot write this format (use .off, .obj, .stl or .ply)");
}

}  // namespace
}  // namespace tessera::io
