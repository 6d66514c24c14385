// OFF reader and writer (src/tessera/mesh/io/off.cpp): tiny hand-written files with exact
// expected meshes, and every error path with the message it must give (file:line: what).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io_test_support.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using testing::bytes;
using testing::failsWith;

Expected<MeshDocument> readText(const std::string& text, bool strict = false) {
  return testing::readWith(readOff, text, "t.off", strict);
}

TEST(Off, ReadsQuadWithCommentsAndCountsOnTheHeaderLine) {
  auto r = readText(
      "# a comment before the keyword\n"
      "OFF 4 1 0\n"
      "0 0 0\n"
      "1 0 0 # a comment after a vertex\n"
      "\n"
      "1 1 0.5\n"
      "0 1 -2.5e-3\n"
      "4 0 1 2 3\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(r->format, Format::kOff);
  EXPECT_EQ(m.positions,
            (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5f}, {0, 1, -2.5e-3f}}));
  EXPECT_EQ(m.offsets, (std::vector<uint32_t>{0, 4}));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_TRUE(m.colors.empty());
  EXPECT_TRUE(m.face_colors.empty());
  EXPECT_TRUE(r->warnings.empty());
  EXPECT_EQ(r->nonfinite_values, 0u);
}

TEST(Off, ReadsCountsOnTheirOwnLineWithoutEdgeCount) {
  auto r = readText("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 1u);
  EXPECT_EQ(r->mesh.positions.size(), 3u);
}

TEST(Off, ReadsPolygonsOfAnySize) {
  // A pentagon (0..4) and a triangle (0, 4, 5).
  auto r = readText(
      "OFF\n6 2 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n-1 0 0\n"
      "5 0 1 2 3 4\n3 0 4 5\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.offsets, (std::vector<uint32_t>{0, 5, 8}));
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 0, 4, 5}));
}

TEST(Off, ReadsFloatVertexColorsFollowedByCommentsWithoutSpace) {
  // As in CGAL's mesh_with_colors.off: "0.9 0 0#red".
  auto r = readText(
      "COFF\n3 1 0\n"
      "0 0 0 0.9 0.0 0.0 #red\n"
      "1 0 0 0 0 0.5#blue\n"
      "0 1 0 0.25 0.5 0.75 0.5\n"
      "3 0 1 2\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.colors,
            (std::vector<Vec4f>{{0.9f, 0, 0, 1}, {0, 0, 0.5f, 1}, {0.25f, 0.5f, 0.75f, 0.5f}}));
}

TEST(Off, IntegerColorsAreBytes) {
  auto r = readText(
      "COFF\n3 1 0\n"
      "0 0 0 255 0 51 255\n"
      "1 0 0 0 255 0\n"
      "0 1 0 0 0 255 0\n"
      "3 0 1 2 255 255 0\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.colors[0], (Vec4f{1, 0, 51 / 255.0f, 1}));
  EXPECT_EQ(r->mesh.colors[1], (Vec4f{0, 1, 0, 1}));
  EXPECT_EQ(r->mesh.colors[2], (Vec4f{0, 0, 1, 0}));
  EXPECT_EQ(r->mesh.face_colors, (std::vector<Vec4f>{{1, 1, 0, 1}}));
}

TEST(Off, FaceColorsFollowTheIndicesAndMissingOnesAreWhite) {
  auto r = readText(
      "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n"
      "3 0 1 2\n"               // no colour
      "3 1 3 2 0.5 0.25 1.0\n"  // RGB
      "3 0 2 3 7\n");           // a colormap index: ignored
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.face_colors,
            (std::vector<Vec4f>{{1, 1, 1, 1}, {0.5f, 0.25f, 1, 1}, {1, 1, 1, 1}}));
}

TEST(Off, ReadsNormalsAndTextureCoordinates) {
  auto r = readText(
      "STNOFF\n3 1 0\n"
      "0 0 0  0 0 1  0 0\n"
      "1 0 0  0 0 1  1 0\n"
      "0 1 0  0 1 0  0 1\n"
      "3 0 1 2\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.normals, (std::vector<Vec3f>{{0, 0, 1}, {0, 0, 1}, {0, 1, 0}}));
  EXPECT_EQ(r->mesh.uvs, (std::vector<Vec2f>{{0, 0}, {1, 0}, {0, 1}}));
}

TEST(Off, HomogeneousCoordinatesAreDividedByW) {
  auto r = readText("4OFF\n3 1 0\n2 4 6 2\n1 0 0 1\n0 1 0 0.5\n3 0 1 2\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions, (std::vector<Vec3f>{{1, 2, 3}, {1, 0, 0}, {0, 2, 0}}));
}

TEST(Off, ExtraValuesOnAPlainVertexLineAreIgnored) {
  auto r = readText("OFF\n3 1 0\n0 0 0 9 9\n1 0 0\n0 1 0\n3 0 1 2\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions[1], (Vec3f{1, 0, 0}));
}

// ---- errors ----

TEST(Off, MissingKeywordIsRejected) {
  EXPECT_TRUE(failsWith(readText("3 1 0\n"),
                        "t.off:1: expected an OFF header keyword ('OFF', 'COFF', 'NOFF', ...), "
                        "found '3'"));
  EXPECT_TRUE(failsWith(readText(""),
                        "t.off:1: expected an OFF header keyword ('OFF', 'COFF', 'NOFF', ...), "
                        "found end of file"));
}

TEST(Off, BinaryOffIsRejected) {
  EXPECT_TRUE(failsWith(readText("OFF BINARY\n\x00\x00"),
                        "t.off:1: binary OFF is not supported (convert it to ascii OFF)"));
}

TEST(Off, IndexOutOfRangeIsRejected) {
  EXPECT_TRUE(
      failsWith(readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                "t.off:6: face 0 has vertex index 7 out of range (the file has 3 vertices)"));
  EXPECT_TRUE(failsWith(readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                        "t.off:6: face 0 has vertex index -1 out of range (the file has 3 "
                        "vertices)"));
}

TEST(Off, NonNumericTokenIsRejected) {
  EXPECT_TRUE(failsWith(readText("OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
                        "t.off:4: non-numeric token 'zero' where vertex 1 y was expected"));
  EXPECT_TRUE(failsWith(readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 x2\n"),
                        "t.off:6: non-numeric token 'x2' where an index of face 0 was expected"));
  EXPECT_TRUE(failsWith(readText("OFF\nthree 1 0\n"),
                        "t.off:2: non-numeric token 'three' where the vertex count was expected"));
  EXPECT_TRUE(failsWith(readText("COFF\n3 1 0\n0 0 0 1 0 red\n1 0 0 1 0 0\n0 1 0 1 1 1\n3 0 1 2\n"),
                        "t.off:3: non-numeric token 'red' on the line of vertex 0"));
}

TEST(Off, FaceWithFewerThanThreeVerticesIsRejected) {
  EXPECT_TRUE(failsWith(readText("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n"),
                        "t.off:7: face 1 has 2 vertices (a face needs at least 3)"));
}

TEST(Off, TruncatedFileIsRejected) {
  EXPECT_TRUE(failsWith(readText("OFF\n4 1 0\n0.000 0.000 0.000\n1.000 0.000 0.000\n"
                                 "0.000 1.000 0.000\n"),
                        "t.off:6: truncated file: expected 4 vertices, found 3 (missing x)"));
  EXPECT_TRUE(failsWith(readText("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n           \n"),
                        "t.off:8: truncated file: expected 2 faces, found 1"));
  EXPECT_TRUE(failsWith(readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"),
                        "t.off:7: truncated file: face 0 ends after 3 of its 4 indices"));
}

TEST(Off, HeaderCountLargerThanFileIsRejected) {
  // One billion vertices in a 30-byte file: rejected before anything is allocated.
  EXPECT_TRUE(failsWith(readText("OFF\n1000000000 1 0\n0 0 0\n"),
                        "t.off:2: header count larger than the file can hold: 1000000000 "
                        "vertices and 1 faces need at least 6000000008 bytes, 7 are left"));
  EXPECT_TRUE(
      failsWith(readText("OFF\n3 99999999999999999 0\n0 0 0\n1 0 0\n0 1 0\n"),
                "t.off:2: header count larger than the file can hold: 3 vertices and "
                "99999999999999999 faces need at least 800000000000000010 bytes, 19 are left"));
}

TEST(Off, NegativeCountIsRejected) {
  EXPECT_TRUE(
      failsWith(readText("OFF\n-3 1 0\n"), "t.off:2: negative count -3 for the vertex count"));
}

TEST(Off, HugeFaceSizeIsRejectedBeforeReading) {
  EXPECT_TRUE(failsWith(readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"),
                        "t.off:6: truncated file: face 0 declares 4000000000 vertices, more than "
                        "the rest of the file holds"));
}

TEST(Off, WrongNumberOfColorValuesIsRejected) {
  EXPECT_TRUE(failsWith(readText("COFF\n3 1 0\n0 0 0 1 0\n1 0 0 1 0 0\n0 1 0 1 1 1\n3 0 1 2\n"),
                        "t.off:3: vertex 0 has 2 colour values (expected 3 or 4)"));
  EXPECT_TRUE(failsWith(readText("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1 0\n"),
                        "t.off:6: face 0 is followed by 2 values (a colour has 3 or 4)"));
}

TEST(Off, NonFiniteCoordinatesAreCountedAndReported) {
  auto r = readText("OFF\n3 1 0\n0 0 0\nnan 0 inf\n0 1 0\n3 0 1 2\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->nonfinite_values, 2u);
  EXPECT_TRUE(std::isnan(r->mesh.positions[1].x));
  EXPECT_TRUE(std::isinf(r->mesh.positions[1].z));
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0],
            "t.off:4: vertex 1 has a non-finite coordinate (NaN or Inf); 2 non-finite value(s) in "
            "all");
}

TEST(Off, NonFiniteCoordinatesAreRejectedWhenStrict) {
  EXPECT_TRUE(failsWith(readText("OFF\n3 1 0\n0 0 0\n1 0 1e999\n0 1 0\n3 0 1 2\n", true),
                        "t.off:4: vertex 1 has a non-finite coordinate (NaN or Inf), rejected in "
                        "strict mode"));
}

// ---- writer ----

TEST(Off, WriterOutputIsExact) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.1f, 1, 0}, {0, 1, 1e-7f}};
  m.addFace({0, 1, 2});
  m.addFace({0, 2, 3, 1});
  auto out = writeOff(m);
  ASSERT_TRUE(out) << out.error();
  EXPECT_EQ(std::string(out->begin(), out->end()),
            "OFF\n4 2 0\n0 0 0\n1 0 0\n0.1 1 0\n0 1 1e-07\n3 0 1 2\n4 0 2 3 1\n");
}

TEST(Off, WriterMarksColorsAsDecimalsSoTheyReadBackAsFractions) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.colors = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0.5f, 0.5f, 1, 0}};
  m.addFace({0, 1, 2});
  m.face_colors = {{0, 0, 1, 1}};
  auto out = writeOff(m);
  ASSERT_TRUE(out) << out.error();
  EXPECT_EQ(std::string(out->begin(), out->end()),
            "COFF\n3 1 0\n0 0 0 1.0 0.0 0.0 1.0\n1 0 0 0.0 1.0 0.0 1.0\n"
            "0 1 0 0.5 0.5 1.0 0.0\n3 0 1 2 0.0 0.0 1.0 1.0\n");
  auto back = readOff(*out, "w.off");
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->mesh.colors, m.colors);
  EXPECT_EQ(back->mesh.face_colors, m.face_colors);
}

TEST(Off, WriterRejectsAnIndexOutOfRange) {
  PolygonMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.addFace({0, 1, 5});
  auto out = writeOff(m);
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error(), "cannot write mesh: index 2 (value 5) is out of range (3 vertices)");
}

}  // namespace
}  // namespace tessera::io
