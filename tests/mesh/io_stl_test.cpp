// STL reader and writer (src/tessera/mesh/io/stl.cpp): the face set (3 vertices per facet),
// ascii/binary detection whatever the first bytes say, and every error path with its message.
#include <gtest/gtest.h>

#include <array>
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

Expected<MeshDocument> read(std::span<const uint8_t> data, bool strict = false) {
  ReadOptions options;
  options.strict = strict;
  return readStl(data, "t.stl", options);
}
Expected<MeshDocument> read(const std::string& text, bool strict = false) {
  return read(bytes(text), strict);
}

// A binary STL: 80-byte header (`header` padded with spaces), count, then the triangles.
std::vector<uint8_t> binary(const std::string& header,
                            const std::vector<std::array<Vec3f, 3>>& tris,
                            uint32_t count_override = UINT32_MAX) {
  std::vector<uint8_t> out(80, ' ');
  std::memcpy(out.data(), header.data(), std::min<size_t>(header.size(), 80));
  uint32_t n = count_override == UINT32_MAX ? uint32_t(tris.size()) : count_override;
  auto put = [&out](const void* p, size_t size) {
    const auto* b = static_cast<const uint8_t*>(p);
    out.insert(out.end(), b, b + size);
  };
  put(&n, 4);
  for (const auto& t : tris) {
    const float normal[3] = {0, 0, 1};
    put(normal, 12);
    put(t.data(), 36);
    const uint16_t attribute = 0;
    put(&attribute, 2);
  }
  return out;
}

const std::vector<std::array<Vec3f, 3>> kTwo = {
    {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
    {{{1, 0, 0}, {1, 1, 0.5f}, {0, 1, 0}}},
};

const char* const kAscii =
    "solid two\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 1 0 0\n"
    "      vertex 1 1 0.5\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid two\n";

void expectTwoTriangles(const MeshDocument& doc) {
  EXPECT_EQ(
      doc.mesh.positions,
      (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0.5f}, {0, 1, 0}}));
  EXPECT_EQ(doc.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(doc.mesh.offsets, (std::vector<uint32_t>{0, 3, 6}));
}

TEST(Stl, ReadsAsciiAsAFaceSetWithThreeVerticesPerFacet) {
  auto r = read(kAscii);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kStlAscii);
  expectTwoTriangles(*r);
  ASSERT_EQ(r->parts.size(), 1u);
  EXPECT_EQ(r->parts[0].name, "two");
  EXPECT_EQ(r->parts[0].face_count, 2u);
}

TEST(Stl, AsciiKeywordsAreCaseInsensitiveAndSolidsMayFollowEachOther) {
  auto r = read(
      "SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\n"
      "ENDLOOP\nENDFACET\nENDSOLID a\n"
      "solid b\nfacet normal 0 0 0\nouter loop\nvertex 0 0 1\nvertex 1 0 1\nvertex 1 1 1\n"
      "vertex 0 1 1\nendloop\nendfacet\nendsolid\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.offsets, (std::vector<uint32_t>{0, 3, 7}));  // the second loop is a quad
  ASSERT_EQ(r->parts.size(), 2u);
  EXPECT_EQ(r->parts[1].name, "b");
  EXPECT_EQ(r->parts[1].first_face, 1u);
}

TEST(Stl, ReadsBinary) {
  auto data = binary("made by hand", kTwo);
  auto r = read(data);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kStlBinary);
  expectTwoTriangles(*r);
  EXPECT_TRUE(r->warnings.empty());
}

// Fuzzer finding: the non-finite scan took the address of the first position of an empty array.
TEST(Stl, BinaryWithoutTrianglesReadsAsAnEmptyMesh) {
  auto r = read(binary("", {}));
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kStlBinary);
  EXPECT_TRUE(r->mesh.positions.empty());
  EXPECT_EQ(r->mesh.faceCount(), 0u);
}

TEST(Stl, BinaryStartingWithSolidIsReadAsBinary) {
  auto data = binary("solid exported by a CAD program", kTwo);
  auto r = read(data);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->format, Format::kStlBinary);
  expectTwoTriangles(*r);
  // And through the sniffing dispatcher, whatever the extension says.
  auto s = readMeshFromMemory(data, "t.obj", Format::kObj);
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->format, Format::kStlBinary);
}

TEST(Stl, BinaryWithoutSolidButWrongSizeIsJudgedAsBinary) {
  auto data = binary("x", kTwo);
  data.resize(data.size() - 7);
  EXPECT_TRUE(failsWith(read(data),
                        "t.stl: byte 134: truncated file: the header declares 2 "
                        "triangles (184 bytes), the file has 177 bytes"));
}

TEST(Stl, TruncatedBinaryStartingWithSolidReportsTheBinaryError) {
  auto data = binary("solid", kTwo);
  data.resize(data.size() - 1);
  EXPECT_TRUE(failsWith(read(data),
                        "t.stl: byte 134: truncated file: the header declares 2 "
                        "triangles (184 bytes), the file has 183 bytes"));
}

TEST(Stl, HeaderCountLargerThanFileIsRejected) {
  auto data = binary("", kTwo, 1000000000u);
  EXPECT_TRUE(failsWith(read(data),
                        "t.stl: byte 184: truncated file: the header declares "
                        "1000000000 triangles (50000000084 bytes), the file has 184 "
                        "bytes"));
}

TEST(Stl, FileShorterThanTheBinaryHeaderIsRejected) {
  EXPECT_TRUE(failsWith(read(std::string(40, '\x01')),
                        "t.stl: byte 40: truncated file: a binary STL needs an 84-byte header, "
                        "the file has 40 bytes"));
}

TEST(Stl, TrailingBytesAfterBinaryTrianglesAreAWarning) {
  auto data = binary("", kTwo);
  data.push_back(0);
  data.push_back(0);
  auto r = read(data);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0], "t.stl: byte 184: 2 bytes after the last triangle ignored");
}

TEST(Stl, TruncatedAsciiIsRejected) {
  std::string text = kAscii;
  EXPECT_TRUE(failsWith(read(text.substr(0, text.find("endsolid"))),
                        "t.stl:16: truncated file: 'endsolid' is missing"));
  EXPECT_TRUE(failsWith(read(text.substr(0, text.find("vertex 1 1 0.5") + 10)),
                        "t.stl:12: truncated file: expected a vertex z"));
  EXPECT_TRUE(failsWith(read("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"),
                        "t.stl:5: truncated file: facet 0 has no 'endloop'"));
}

TEST(Stl, NonNumericTokenIsRejected) {
  std::string text = kAscii;
  text.replace(text.find("1 1 0.5"), 7, "1 one 0");
  EXPECT_TRUE(failsWith(read(text),
                        "t.stl:12: non-numeric token 'one' where a vertex y was "
                        "expected"));
}

TEST(Stl, FacetWithFewerThanThreeVerticesIsRejected) {
  EXPECT_TRUE(failsWith(read("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                             "vertex 1 0 0\nendloop\nendfacet\nendsolid x\n"),
                        "t.stl:6: facet 0 has 2 vertices (a face needs at least 3)"));
}

TEST(Stl, UnexpectedKeywordIsRejected) {
  EXPECT_TRUE(failsWith(read("solid x\nfacet normal 0 0 1\ninner loop\n"),
                        "t.stl:3: expected 'outer', found 'inner'"));
  EXPECT_TRUE(failsWith(read("solid x\nfacets\n"),
                        "t.stl:2: expected 'facet' or 'endsolid', found 'facets'"));
}

TEST(Stl, NonFiniteCoordinatesAreCountedAndReported) {
  std::vector<std::array<Vec3f, 3>> tris = kTwo;
  tris[1][2] = {NAN, 0, INFINITY};
  auto data = binary("", tris);
  auto r = read(data);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->nonfinite_values, 2u);
  ASSERT_EQ(r->warnings.size(), 1u);
  // Triangle 1 starts at 134; its third corner at 134 + 12 + 24.
  EXPECT_EQ(r->warnings[0],
            "t.stl: byte 170: vertex 5 has a non-finite coordinate (NaN or "
            "Inf); 2 non-finite value(s) in all");
  EXPECT_TRUE(failsWith(read(data, true),
                        "t.stl: byte 170: vertex 5 has a non-finite coordinate "
                        "(NaN or Inf), rejected in strict mode"));
  std::string text = kAscii;
  text.replace(text.find("1 1 0.5"), 7, "1 1 nan");
  EXPECT_TRUE(failsWith(read(text, true),
                        "t.stl:12: vertex 4 has a non-finite coordinate (NaN "
                        "or Inf), rejected in strict mode"));
}

// ---- writer ----

TEST(Stl, WriterFanTriangulatesPolygonsAndComputesNormals) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  m.addFace({0, 1, 2, 3});
  auto out = writeStl(m, false);
  ASSERT_TRUE(out) << out.error();
  ASSERT_EQ(out->size(), 84u + 2 * 50);
  EXPECT_NE(std::string(out->begin(), out->begin() + 5), "solid");  // never taken for ascii
  float normal[3];
  std::memcpy(normal, out->data() + 84, 12);
  EXPECT_EQ(normal[2], 1.0f);
  auto r = read(*out);
  ASSERT_TRUE(r) << r.error();
  // (0, 1, 2) and (0, 2, 3)
  EXPECT_EQ(r->mesh.positions,
            (std::vector<Vec3f>{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 0, 0}, {2, 2, 0}, {0, 2, 0}}));
}

TEST(Stl, AsciiWriterOutputIsExact) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0.1f, 0}};
  m.addFace({0, 1, 2});
  auto out = writeStl(m, true);
  ASSERT_TRUE(out) << out.error();
  EXPECT_EQ(std::string(out->begin(), out->end()),
            "solid tessera\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n"
            "      vertex 1 0 0\n      vertex 0 0.1 0\n    endloop\n  endfacet\n"
            "endsolid tessera\n");
}

TEST(Stl, WriterGivesADegenerateTriangleAZeroNormal) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  m.addFace({0, 1, 2});
  auto out = writeStl(m, true);
  ASSERT_TRUE(out) << out.error();
  EXPECT_NE(std::string(out->begin(), out->end()).find("facet normal 0 0 0\n"), std::string::npos);
}

}  // namespace
}  // namespace tessera::io
