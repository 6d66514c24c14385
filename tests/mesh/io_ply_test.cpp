// PLY reader and writer (src/tessera/mesh/io/ply.cpp): ascii and both binary byte orders,
// unknown elements and list properties, every scalar type, and every error path with its
// message (file:line for the header and ascii data, file: byte OFFSET for binary data).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "io_test_support.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using testing::bytes;
using testing::failsWith;

// A binary file under construction: header text, then values in the chosen byte order.
class Bin {
 public:
  explicit Bin(bool big_endian = false) : big_(big_endian) {}
  Bin& text(const std::string& s) {
    data.insert(data.end(), s.begin(), s.end());
    return *this;
  }
  template <typename T>
  Bin& put(T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_ != (std::endian::native == std::endian::big))
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    data.insert(data.end(), b, b + sizeof(T));
    return *this;
  }
  Bin& xyz(float x, float y, float z) { return put(x).put(y).put(z); }
  Bin& tri(int32_t a, int32_t b, int32_t c) { return put<uint8_t>(3).put(a).put(b).put(c); }
  size_t size() const { return data.size(); }
  std::vector<uint8_t> data;

 private:
  bool big_;
};

Expected<MeshDocument> read(std::span<const uint8_t> data, bool strict = false) {
  ReadOptions options;
  options.strict = strict;
  return readPly(data, "t.ply", options);
}
Expected<MeshDocument> read(const std::string& text, bool strict = false) {
  return read(bytes(text), strict);
}
Expected<MeshDocument> read(const Bin& bin, bool strict = false) {
  return read(bin.data, strict);
}

std::string at(size_t offset) {
  return "t.ply: byte " + std::to_string(offset) + ": ";
}

const char* const kTriangleHeaderLE =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
    "property float y\nproperty float z\nelement face 2\nproperty list uchar int "
    "vertex_indices\nend_header\n";

// ---- reading ----

TEST(Ply, ReadsAsciiWithNormalsColorsAndUnknownPropertiesAndElements) {
  // CGAL's colored_tetra.ply: double coordinates and normals, uchar colours, an int id per
  // vertex; per-face colours and label; an "edge" element nobody asked for.
  auto r = read(
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty double nx\nproperty double ny\nproperty double nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int id\n"
      "element face 4\nproperty list uchar int vertex_indices\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nproperty int label\nelement edge 6\n"
      "property int vertex1\nproperty int vertex2\nproperty float confidence\nend_header\n"
      "0 0 0 -0.5 -0.5 -0.5 255 255 0 0\n0 0 1 -0.5 -0.5 0 0 255 255 1\n"
      "0 1 0 -0.5 0 -0.5 128 0 255 2\n1 0 0 0 -0.5 -0.5 255 128 0 3\n"
      "3 0 1 2 255 0 0 -1\n3 0 3 1 0 255 0 1\n3 1 3 2 0 0 255 -1\n3 0 2 3 255 0 255 0\n"
      "0 1 0.1\n0 2 0.2\n0 3 0.3\n1 2 0.4\n1 3 0.5\n2 3 0.6\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(r->format, Format::kPlyAscii);
  EXPECT_EQ(m.positions, (std::vector<Vec3f>{{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {1, 0, 0}}));
  EXPECT_EQ(m.normals[1], (Vec3f{-0.5f, -0.5f, 0}));
  const float h = 128 / 255.0f;
  EXPECT_EQ(m.colors, (std::vector<Vec4f>{{1, 1, 0, 1}, {0, 1, 1, 1}, {h, 0, 1, 1}, {1, h, 0, 1}}));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3}));
  EXPECT_EQ(m.offsets, (std::vector<uint32_t>{0, 3, 6, 9, 12}));
  EXPECT_EQ(m.face_colors,
            (std::vector<Vec4f>{{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 0, 1, 1}}));
  EXPECT_TRUE(r->warnings.empty());
}

Bin triangles(bool big) {
  Bin b(big);
  std::string header = kTriangleHeaderLE;
  if (big) header.replace(header.find("little"), 6, "big");
  b.text(header).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0.25f).tri(0, 1, 2).tri(2, 1, 0);
  return b;
}

TEST(Ply, ReadsBinaryLittleEndian) {
  auto r = read(triangles(false));
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kPlyBinaryLittleEndian);
  EXPECT_EQ(r->mesh.positions, (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0.25f}}));
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 0}));
  EXPECT_EQ(r->mesh.offsets, (std::vector<uint32_t>{0, 3, 6}));
}

TEST(Ply, ReadsBinaryBigEndianLikeLittleEndian) {
  auto little = read(triangles(false));
  auto big = read(triangles(true));
  ASSERT_TRUE(big) << big.error();
  EXPECT_EQ(big->format, Format::kPlyBinaryBigEndian);
  EXPECT_EQ(big->mesh.positions, little->mesh.positions);
  EXPECT_EQ(big->mesh.indices, little->mesh.indices);
  EXPECT_EQ(big->mesh.offsets, little->mesh.offsets);
}

// Interleaved vertex data and a face with a trailing colour take the general path; the result
// must be the same in both byte orders.
Bin interleaved(bool big) {
  Bin b(big);
  b.text(std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\nelement vertex 3\nproperty uchar red\nproperty double x\nproperty float y\n"
         "property float z\nproperty short nx\nproperty float ny\nproperty float nz\n"
         "element face 1\nproperty list uchar uint vertex_indices\nproperty ushort green\n"
         "end_header\n");
  for (int v = 0; v < 3; ++v) {
    b.put<uint8_t>(uint8_t(v * 100)).put<double>(v).put<float>(2.0f * v).put<float>(-1.0f);
    b.put<int16_t>(int16_t(-v)).put<float>(0).put<float>(1);
  }
  b.put<uint8_t>(3).put<uint32_t>(2).put<uint32_t>(0).put<uint32_t>(1).put<uint16_t>(65535);
  return b;
}

TEST(Ply, InterleavedPropertiesReadTheSameInBothByteOrders) {
  for (bool big : {false, true}) {
    auto r = read(interleaved(big));
    ASSERT_TRUE(r) << r.error();
    const PolygonMesh& m = r->mesh;
    EXPECT_EQ(m.positions, (std::vector<Vec3f>{{0, 0, -1}, {1, 2, -1}, {2, 4, -1}}));
    EXPECT_EQ(m.normals, (std::vector<Vec3f>{{0, 0, 1}, {-1, 0, 1}, {-2, 0, 1}}));
    EXPECT_EQ(m.colors[2], (Vec4f{200 / 255.0f, 0, 0, 1}));
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{2, 0, 1}));
    EXPECT_EQ(m.face_colors, (std::vector<Vec4f>{{0, 1, 0, 1}}));
  }
}

TEST(Ply, ReadsPolygonsInTheTriangleFastPath) {
  // Ten quads and a triangle: more indices than the 3 per face first reserved.
  Bin b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 11\nproperty list uchar int "
      "vertex_indices\nend_header\n");
  b.xyz(0, 0, 0).xyz(1, 0, 0).xyz(1, 1, 0).xyz(0, 1, 0);
  std::vector<uint32_t> want_indices, want_offsets{0};
  for (int f = 0; f < 10; ++f) {
    b.put<uint8_t>(4);
    for (int k = 0; k < 4; ++k) {
      b.put<int32_t>((f + k) % 4);
      want_indices.push_back(uint32_t((f + k) % 4));
    }
    want_offsets.push_back(uint32_t(want_indices.size()));
  }
  b.tri(0, 1, 2);
  want_indices.insert(want_indices.end(), {0, 1, 2});
  want_offsets.push_back(uint32_t(want_indices.size()));
  auto r = read(b);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.indices, want_indices);
  EXPECT_EQ(r->mesh.offsets, want_offsets);
}

TEST(Ply, SkipsUnknownElementsAndListPropertiesInBinary) {
  Bin b;
  b.text(
      "ply\nformat binary_little_endian 1.0\ncomment lists everywhere\n"
      "element material 2\nproperty list uint8 float weights\nproperty uchar id\n"
      "element vertex 3\nproperty float x\nproperty list ushort int extra\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list int char junk\nproperty list uchar uint vertex_indices\n"
      "property float quality\nobj_info anywhere\n"
      "element edge 1\nproperty int a\nproperty int b\nend_header\n");
  b.put<uint8_t>(2).put<float>(0.5f).put<float>(0.5f).put<uint8_t>(7);
  b.put<uint8_t>(0).put<uint8_t>(8);
  for (int v = 0; v < 3; ++v) {
    b.put<float>(float(v)).put<uint16_t>(uint16_t(v));
    for (int k = 0; k < v; ++k) b.put<int32_t>(-1);
    b.put<float>(1).put<float>(2).put<uint8_t>(255).put<uint8_t>(0).put<uint8_t>(51);
  }
  b.put<int32_t>(5).text("abcde");
  b.put<uint8_t>(3).put<uint32_t>(0).put<uint32_t>(1).put<uint32_t>(2).put<float>(0.75f);
  b.put<int32_t>(0).put<int32_t>(1);
  auto r = read(b);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions, (std::vector<Vec3f>{{0, 1, 2}, {1, 1, 2}, {2, 1, 2}}));
  EXPECT_EQ(r->mesh.colors[0], (Vec4f{1, 0, 0.2f, 1}));
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Ply, ReadsEveryScalarTypeUnderBothNames) {
  Bin b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty char x\n"
      "property uint16 y\nproperty float64 z\nproperty short nx\nproperty int32 ny\n"
      "property uint nz\nproperty uchar red\nproperty int8 green\nproperty ushort blue\n"
      "property float32 alpha\nproperty double u\nproperty int v\nproperty uint8 a\n"
      "property int16 b\nproperty uint32 c\nproperty float d\n"
      "element face 1\nproperty list ushort int16 vertex_indices\nend_header\n");
  b.put<int8_t>(-3).put<uint16_t>(65535).put<double>(0.5).put<int16_t>(-2).put<int32_t>(-100000);
  b.put<uint32_t>(4000000000u).put<uint8_t>(255).put<int8_t>(127).put<uint16_t>(65535);
  b.put<float>(0.5f).put<double>(0.25).put<int32_t>(2);
  b.put<uint8_t>(1).put<int16_t>(2).put<uint32_t>(3).put<float>(4);
  b.put<uint16_t>(3).put<int16_t>(0).put<int16_t>(0).put<int16_t>(0);
  auto r = read(b);
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(m.positions[0], (Vec3f{-3, 65535, 0.5f}));
  EXPECT_EQ(m.normals[0], (Vec3f{-2, -100000, 4e9f}));
  EXPECT_EQ(m.colors[0], (Vec4f{1, 1, 1, 0.5f}));
  EXPECT_EQ(m.uvs[0], (Vec2f{0.25f, 2}));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 0, 0}));
}

TEST(Ply, ReadsTextureCoordinatesUnderTheirCommonNames) {
  for (const char* names : {"s t", "u v", "texture_u texture_v"}) {
    std::string n(names);
    std::string u = n.substr(0, n.find(' ')), v = n.substr(n.find(' ') + 1);
    auto r = read(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\nproperty float " +
        u + "\nproperty float " + v + "\nend_header\n1 2 3 0.25 0.75\n");
    ASSERT_TRUE(r) << r.error();
    EXPECT_EQ(r->mesh.uvs, (std::vector<Vec2f>{{0.25f, 0.75f}})) << names;
  }
}

TEST(Ply, HeaderWithCrLfLineEndsStartsBinaryDataAfterTheNewline) {
  std::string header = kTriangleHeaderLE;
  std::string crlf;
  for (char c : header) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  Bin b;
  b.text(crlf).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0).tri(0, 1, 2).tri(0, 2, 1);
  auto r = read(b);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions[2], (Vec3f{0, 1, 0}));
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 1}));
}

TEST(Ply, ElementWithoutPropertiesIsSkippedWhateverItsCount) {
  auto r = read(
      "ply\nformat ascii 1.0\nelement nothing 18446744073709551615\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n1 2 3\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions, (std::vector<Vec3f>{{1, 2, 3}}));
}

// ---- errors: header ----

TEST(Ply, HeaderErrorsNameTheLine) {
  EXPECT_TRUE(failsWith(read("plx\n"), "t.ply:1: not a PLY file: the first line is not 'ply'"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 1\n"),
                        "t.ply:4: truncated file: the header has no 'end_header'"));
  EXPECT_TRUE(failsWith(read("ply\nformat binary_middle_endian 1.0\nend_header\n"),
                        "t.ply:2: unknown PLY format 'binary_middle_endian'"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nproperty float x\nend_header\n"),
                        "t.ply:3: 'property' before any 'element'"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\n"),
                        "t.ply:4: unknown property type 'float128'"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement face 1\n"
                             "property list float int vertex_indices\n"),
                        "t.ply:4: list count type 'float' is not an integer type"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex -5\n"),
                        "t.ply:3: negative element count '-5'"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex many\n"),
                        "t.ply:3: non-numeric token 'many' as element count"));
  EXPECT_TRUE(failsWith(read("ply\nelement vertex 0\nend_header\n"),
                        "t.ply:3: the header has no 'format' line"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                             "end_header\n1\n"),
                        "t.ply:3: element 'vertex' has no x, y and z properties"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement face 1\nproperty int x\n"
                             "end_header\n1\n"),
                        "t.ply:3: element 'face' needs one vertex_indices list, it has 0"));
  EXPECT_TRUE(
      failsWith(read("ply\nformat ascii 1.0\nelement face 1\nproperty int vertex_indices\n"),
                "t.ply:4: face property 'vertex_indices' must be a list"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nbogus line\n"),
                        "t.ply:3: unknown header keyword 'bogus'"));
}

TEST(Ply, HeaderCountLargerThanFileIsRejected) {
  Bin b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n");
  b.xyz(0, 0, 0);
  EXPECT_TRUE(failsWith(read(b),
                        "t.ply:3: header count larger than the file can hold: element 'vertex' "
                        "declares 1000000000 items of at least 12 bytes, but only 12 bytes follow "
                        "the header"));
  // The faces' minimum is three indices each (13 bytes); the vertices come first.
  Bin f;
  f.text(kTriangleHeaderLE).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0).tri(0, 1, 2);
  EXPECT_TRUE(failsWith(read(f),
                        "t.ply:7: header count larger than the file can hold: element 'face' "
                        "declares 2 items of at least 13 bytes, but only 49 bytes follow the "
                        "header, 13 after the elements before it"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n0 0 0\n"),
                        "t.ply:3: header count larger than the file can hold: element 'vertex' "
                        "declares 4000000000 items of at least 3 numbers, but only 6 bytes follow "
                        "the header"));
}

// ---- errors: data ----

TEST(Ply, ListCountLargerThanFileIsRejected) {
  // An unknown list property with a 4e9 count: checked before skipping.
  Bin b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nproperty list uint int extra\nend_header\n");
  const size_t data = b.size();
  b.xyz(0, 0, 0).put<uint32_t>(4000000000u).put<int32_t>(1);
  EXPECT_TRUE(failsWith(read(b), at(data + 12) +
                                     "truncated file: list count 4000000000 in property 'extra' "
                                     "of vertex 0 is larger than the rest of the file can hold"));
  // A face of 200 vertices in the triangle fast path.
  Bin f;
  f.text(kTriangleHeaderLE).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0).tri(0, 1, 2);
  const size_t second = f.size();
  f.put<uint8_t>(200).put<int32_t>(0).put<int32_t>(1).put<int32_t>(2);
  EXPECT_TRUE(
      failsWith(read(f), at(second) + "truncated file: face 1 needs 801 bytes, 13 are left"));
}

TEST(Ply, NegativeListCountIsRejected) {
  Bin b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list char int "
      "vertex_indices\nend_header\n");
  b.xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0);
  const size_t face = b.size();
  b.put<int8_t>(-1).put<int32_t>(0).put<int32_t>(1).put<int32_t>(2);
  EXPECT_TRUE(failsWith(read(b), at(face) + "negative list count -1 in property 'vertex_indices' "
                                            "of face 0"));
}

TEST(Ply, IndexOutOfRangeIsRejected) {
  Bin b;
  b.text(kTriangleHeaderLE).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0).tri(0, 1, 2);
  const size_t second = b.size();
  b.tri(0, 9, 1);
  EXPECT_TRUE(failsWith(read(b), at(second + 5) + "face 1 has vertex index 9 out of range (the "
                                                  "file has 3 vertices)"));
  Bin n;
  n.text(kTriangleHeaderLE).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0).tri(0, 1, 2).tri(0, 1, -1);
  EXPECT_TRUE(failsWith(read(n), at(second + 9) + "face 1 has vertex index -1 out of range (the "
                                                  "file has 3 vertices)"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1\n3\n"),
                        "t.ply:14: face 0 has vertex index 3 out of range (the file has 3 "
                        "vertices)"));
  // General path, a float index that is not an integer.
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar float vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"),
                        "t.ply:13: face 0 has vertex index 1.5 out of range (the file has 3 "
                        "vertices)"));
}

TEST(Ply, NonNumericTokenIsRejected) {
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n"
                             "0 0 0\n1 abc 0\n"),
                        "t.ply:9: non-numeric token 'abc' in property 'y' of vertex 1"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\nthree 0 1 2\n"),
                        "t.ply:13: non-numeric token 'three' in property 'vertex_indices' of "
                        "face 0"));
}

TEST(Ply, FaceWithFewerThanThreeVerticesIsRejected) {
  Bin b;
  b.text(kTriangleHeaderLE).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0);
  const size_t face = b.size();
  b.put<uint8_t>(2).put<int32_t>(0).put<int32_t>(1).tri(0, 1, 2).put<int32_t>(0);
  EXPECT_TRUE(failsWith(read(b), at(face) + "face 0 has 2 vertices (a face needs at least 3)"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n2 0 1     \n"),
                        "t.ply:13: face 0 has 2 vertices (a face needs at least 3)"));
}

TEST(Ply, TruncatedFileIsRejected) {
  // Two quads declared, the second cut short (the minimum size check passes: 2 × 13 bytes).
  Bin b;
  b.text(kTriangleHeaderLE).xyz(0, 0, 0).xyz(1, 0, 0).xyz(0, 1, 0);
  b.put<uint8_t>(4).put<int32_t>(0).put<int32_t>(1).put<int32_t>(2).put<int32_t>(0);
  const size_t second = b.size();
  b.put<uint8_t>(4).put<int32_t>(0).put<int32_t>(1);
  EXPECT_TRUE(failsWith(read(b), at(second) + "truncated file: face 1 needs 17 bytes, 9 are left"));
  // The general path: an unknown list makes the vertex element variable-sized.
  Bin g;
  g.text(
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty list uchar uchar l\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n");
  g.put<uint8_t>(0).xyz(1, 2, 3).put<uint8_t>(12);
  const size_t end = g.size();
  g.text("123456789012");
  EXPECT_TRUE(failsWith(read(g), at(end + 12) + "truncated file: vertex 1 of 2 ends before "
                                                "property 'x'"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n"
                             "0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1\n"),
                        "t.ply:14: truncated file: face 0 of 1 ends before property "
                        "'vertex_indices'"));
}

// Fuzzer finding: checkCounts takes every list at its shortest, so a long list in an earlier
// element could leave a fixed-size element fewer bytes than its count needs; read out of bounds
// before each element was checked against what is really left.
TEST(Ply, LongListBeforeAFixedElementCannotPushItPastTheEnd) {
  Bin b;
  b.text(
      "ply\nformat binary_little_endian 1.0\nelement material 1\nproperty list uchar uchar w\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  const size_t data = b.size();
  b.put<uint8_t>(10).text("0123456789").xyz(0, 0, 0).xyz(1, 0, 0).put<float>(0).put<float>(1);
  EXPECT_TRUE(failsWith(read(b), at(data + 11) + "truncated file: element 'vertex' declares 3 "
                                                 "items of at least 12 bytes, the rest of the "
                                                 "file holds 32"));
  // The same in ascii, where the minimum is counted in numbers.
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement material 1\n"
                             "property list uchar uchar w\nelement vertex 2\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n"
                             "6 1 2 3 4 5 6\n0 0 0\n"),
                        "t.ply:10: truncated file: element 'vertex' declares 2 items of at least 3 "
                        "numbers, the rest of the file holds 4"));
}

TEST(Ply, NonFiniteCoordinatesAreCountedAndReported) {
  Bin b;
  b.text(kTriangleHeaderLE).xyz(0, 0, 0).xyz(NAN, 0, INFINITY).xyz(0, -INFINITY, 0);
  const size_t vertex1 = b.size() - 24;
  b.tri(0, 1, 2).tri(2, 1, 0);
  auto r = read(b);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->nonfinite_values, 3u);
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0], at(vertex1) +
                                "vertex 1 has a non-finite coordinate (NaN or Inf); 3 "
                                "non-finite value(s) in all");
  EXPECT_TRUE(failsWith(read(b, true), at(vertex1) + "vertex 1 has a non-finite coordinate (NaN "
                                                     "or Inf), rejected in strict mode"));
  EXPECT_TRUE(failsWith(read("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n"
                             "0 0 0\n1 nan 0\n",
                             true),
                        "t.ply:9: vertex 1 has a non-finite coordinate (NaN or Inf), rejected in "
                        "strict mode"));
}

// ---- writer ----

TEST(Ply, AsciiWriterOutputIsExact) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.1f, 1, 0}, {0, 1, -1e-7f}};
  m.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {0.5f, 0.5f, 0.5f, 0}};
  m.addFace({0, 1, 2});
  m.addFace({0, 2, 3, 1});
  auto out = writePly(m, Format::kPlyAscii);
  ASSERT_TRUE(out) << out.error();
  EXPECT_EQ(std::string(out->begin(), out->end()),
            "ply\nformat ascii 1.0\ncomment written by Tessera\nelement vertex 4\n"
            "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
            "property uchar green\nproperty uchar blue\nproperty uchar alpha\nelement face 2\n"
            "property list uchar int vertex_indices\nend_header\n"
            "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0.1 1 0 0 0 255 255\n0 1 -1e-07 128 128 128 0\n"
            "3 0 1 2\n4 0 2 3 1\n");
}

TEST(Ply, WriterUsesAWideListCountForFacesOverTwoHundredFiftyFiveVertices) {
  PolygonMesh m;
  std::vector<uint32_t> big;
  for (uint32_t i = 0; i < 300; ++i) {
    m.positions.push_back({std::cos(float(i)), std::sin(float(i)), 0});
    big.push_back(i);
  }
  m.addFace(big);
  auto out = writePly(m, Format::kPlyBinaryLittleEndian);
  ASSERT_TRUE(out) << out.error();
  std::string text(out->begin(), out->end());
  EXPECT_NE(text.find("property list uint int vertex_indices\n"), std::string::npos);
  auto back = read(*out);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->mesh.indices, big);
}

TEST(Ply, WriterRejectsANonPlyFormat) {
  PolygonMesh m;
  auto out = writePly(m, Format::kOff);
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error(), "writePly: the format is not a PLY format");
}

}  // namespace
}  // namespace tessera::io
