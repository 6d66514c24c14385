// VRML 2.0 reader (src/tessera/mesh/io/vrml.cpp): tiny hand-written worlds with exact expected
// meshes (shared vertices, transforms, DEF/USE, attributes, skipped nodes) and every error path
// with its message (file:line: what), including the nesting and instancing bounds.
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
  return testing::readWith(readVrml, text, "t.wrl", strict);
}

void expectNear(const Vec3f& a, const Vec3f& b) {
  EXPECT_NEAR(a.x, b.x, 1e-5);
  EXPECT_NEAR(a.y, b.y, 1e-5);
  EXPECT_NEAR(a.z, b.z, 1e-5);
}

const char* kHeader = "#VRML V2.0 utf8\n";

// A quad and a triangle over five shared points (seed 000: shared vertex, faces as index lists).
const char* kQuadAndTriangle =
    "geometry IndexedFaceSet {\n"
    "  coord Coordinate { point [ 0 0 0, 1 0 0, 1 1 0, 0 1 0, 2 0 0 ] }\n"
    "  coordIndex [ 0, 1, 2, 3, -1,\n"
    "               1, 4, 2, -1 ]\n"
    "}\n";

TEST(Vrml, ReadsAnIndexedFaceSetWithSharedVertices) {
  auto r = readText(std::string(kHeader) +
                    "# a comment\n"
                    "DEF Floor Shape {\n"
                    "  appearance Appearance { material DEF Red Material {\n"
                    "    diffuseColor 1 0 0 transparency 0.25 shininess 0.2 } }\n" +
                    kQuadAndTriangle + "}\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(r->format, Format::kVrml);
  EXPECT_EQ(m.positions,
            (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}}));
  EXPECT_EQ(m.offsets, (std::vector<uint32_t>{0, 4, 7}));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 3, 1, 4, 2}));
  ASSERT_EQ(r->parts.size(), 1u);
  EXPECT_EQ(r->parts[0].name, "Floor");
  EXPECT_EQ(r->parts[0].face_count, 2u);
  EXPECT_EQ(r->parts[0].material, 0);
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].name, "Red");
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{1, 0, 0, 0.75f}));
  EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];
}

TEST(Vrml, LastFaceNeedsNoTerminatorAndRepeatedTerminatorsAreEmpty) {
  auto r = readText(std::string(kHeader) +
                    "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0 1 0 0 0 1 "
                    "0] } coordIndex [ -1 0 1 2 -1 -1 2 1 0 ] } }");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 0}));
  EXPECT_EQ(r->parts[0].name, "shape 0");
  EXPECT_EQ(r->parts[0].material, -1);
}

TEST(Vrml, NestedTransformsApplyToCoordinates) {
  // Outer: translate (10, 0, 0), scale 2. Inner: rotate 90° about z. Point (1, 0, 0) →
  // rotated (0, 1, 0) → scaled (0, 2, 0) → translated (10, 2, 0).
  auto r = readText(std::string(kHeader) +
                    "Transform { translation 10 0 0 scale 2 2 2 children [\n"
                    "  Transform { rotation 0 0 1 1.5707963267948966 children Shape {\n"
                    "    geometry IndexedFaceSet { coord Coordinate { point [1 0 0, 0 1 0, 0 0 "
                    "1] } coordIndex [0 1 2] } } }\n"
                    "] }\n");
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->mesh.positions.size(), 3u);
  expectNear(r->mesh.positions[0], {10, 2, 0});
  expectNear(r->mesh.positions[1], {8, 0, 0});
  expectNear(r->mesh.positions[2], {10, 0, 2});
}

TEST(Vrml, TransformCenterAndScaleOrientationFollowTheSpec) {
  // Rotation of 180° about z around center (1, 0, 0): (0,0,0) → (2,0,0).
  auto r = readText(std::string(kHeader) +
                    "Transform { center 1 0 0 rotation 0 0 1 3.141592653589793 children Shape {"
                    " geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 1 0, 1 0 1] }"
                    " coordIndex [0 1 2] } } }");
  ASSERT_TRUE(r) << r.error();
  expectNear(r->mesh.positions[0], {2, 0, 0});
  expectNear(r->mesh.positions[1], {1, -1, 0});
}

TEST(Vrml, UseInstancesADefinedGeometryAndCoordinate) {
  auto r = readText(std::string(kHeader) +
                    "Shape { geometry DEF Tri IndexedFaceSet { coord DEF Pts Coordinate { point "
                    "[0 0 0, 1 0 0, 0 1 0] } coordIndex [0 1 2] } }\n"
                    "Transform { translation 0 0 5 children Shape { geometry USE Tri } }\n"
                    "Shape { geometry IndexedFaceSet { coord USE Pts coordIndex [2 1 0] } }\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions.size(), 9u);
  EXPECT_EQ(r->mesh.positions[3], (Vec3f{0, 0, 5}));
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 8, 7, 6}));
  ASSERT_EQ(r->parts.size(), 3u);
  EXPECT_EQ(r->parts[0].name, "Tri");
  EXPECT_EQ(r->parts[1].name, "Tri");
  EXPECT_EQ(r->parts[2].name, "shape 2");
}

TEST(Vrml, UseOfAGroupInstancesItsShapesAndSharesTheirMaterial) {
  auto r = readText(std::string(kHeader) +
                    "DEF G Group { children [ Shape { appearance DEF A Appearance { material "
                    "Material { diffuseColor 0 0 1 } } geometry IndexedFaceSet { coord "
                    "Coordinate { point [0 0 0, 1 0 0, 0 1 0] } coordIndex [0 1 2] } } ] }\n"
                    "Transform { translation 1 0 0 children USE G }\n");
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->parts.size(), 2u);
  EXPECT_EQ(r->parts[0].material, 0);
  EXPECT_EQ(r->parts[1].material, 0);
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].name, "A");
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{0, 0, 1, 1}));
  EXPECT_EQ(r->mesh.positions[4], (Vec3f{2, 0, 0}));
}

TEST(Vrml, UnknownNodesProtosAndRoutesAreSkipped) {
  auto r = readText(std::string(kHeader) +
                    "PROTO Thing [ field SFFloat size 1 ] { Group { children [] } }\n"
                    "EXTERNPROTO Far [ field SFVec3f p ] [ \"far.wrl#Far\" ]\n"
                    "Background { skyColor [ 0 0 1, 1 1 1 ] groundAngle [ 1.5 ] }\n"
                    "DEF Timer TimeSensor { loop TRUE cycleInterval 5 }\n"
                    "Shape { geometry Box { size 1 1 1 } }\n"
                    "Shape { appearance Appearance { texture ImageTexture { url [ \"a b.png\" "
                    "\"b.png\" ] } textureTransform TextureTransform { scale 2 2 } }\n"
                    "  geometry IndexedFaceSet { solid FALSE creaseAngle 0.5 convex TRUE\n"
                    "    coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } coordIndex [0 1 2] } }\n"
                    "ROUTE Timer.fraction_changed TO Nowhere.set_fraction\n"
                    "Thing { size 2 }\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 1u);
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].base_color_texture, "a b.png");
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{1, 1, 1, 1}));
  ASSERT_EQ(r->warnings.size(), 2u);
  EXPECT_EQ(r->warnings[0],
            "t.wrl: skipped nodes of type Background, Box, TextureTransform, Thing, TimeSensor");
  EXPECT_EQ(r->warnings[1], "t.wrl: 1 Shape(s) without IndexedFaceSet geometry skipped");
}

TEST(Vrml, SwitchShowsItsChoiceAndLodItsFirstLevel) {
  const std::string tri =
      "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } "
      "coordIndex [0 1 2] } }";
  const std::string quad =
      "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 1 1 0, 0 1 0] } "
      "coordIndex [0 1 2 3] } }";
  auto r = readText(std::string(kHeader) + "Switch { whichChoice 1 choice [ " + tri + " " + quad +
                    " ] }\n" + "Switch { choice [ " + tri + " ] }\n" + "LOD { level [ " + tri +
                    " " + quad + " ] range [ 10 ] }\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.offsets, (std::vector<uint32_t>{0, 4, 7}));
}

TEST(Vrml, PerVertexNormalsAndSeamTexcoords) {
  auto r = readText(std::string(kHeader) +
                    "Shape { geometry IndexedFaceSet {\n"
                    "  coord Coordinate { point [0 0 0, 1 0 0, 0 1 0, 1 1 0] }\n"
                    "  coordIndex [0 1 2 -1 1 3 2 -1]\n"
                    "  normal Normal { vector [0 0 1] } normalIndex [0 0 0 -1 0 0 0 -1]\n"
                    "  texCoord TextureCoordinate { point [0 0, 1 0, 0 1, 1 1, 0.5 0.5] }\n"
                    "  texCoordIndex [0 1 2 -1 4 3 2 -1]\n"
                    "} }\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(m.normals, (std::vector<Vec3f>(4, Vec3f{0, 0, 1})));  // one value per vertex
  EXPECT_TRUE(m.corner_normals.empty());
  EXPECT_TRUE(m.uvs.empty());  // vertex 1 has uv (1,0) and (0.5,0.5): a seam
  EXPECT_EQ(m.corner_uvs,
            (std::vector<Vec2f>{{0, 0}, {1, 0}, {0, 1}, {0.5f, 0.5f}, {1, 1}, {0, 1}}));
}

TEST(Vrml, NormalsPerFaceAndColoursPerVertexAndPerFace) {
  auto r = readText(std::string(kHeader) +
                    "Shape { geometry IndexedFaceSet {\n"
                    "  coord Coordinate { point [0 0 0, 1 0 0, 0 1 0, 1 1 0] }\n"
                    "  coordIndex [0 1 2 -1 1 3 2 -1]\n"
                    "  normalPerVertex FALSE normal Normal { vector [0 0 1, 0 0 -1] }\n"
                    "  color Color { color [1 0 0, 0 1 0] } colorIndex [0 0 1 -1 0 1 1 -1]\n"
                    "} }\n"
                    "Shape { geometry IndexedFaceSet {\n"
                    "  coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] } coordIndex [0 1 2]\n"
                    "  colorPerVertex FALSE color Color { color [0 0 1] }\n"
                    "} }\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(m.corner_normals, (std::vector<Vec3f>{{0, 0, 1},
                                                  {0, 0, 1},
                                                  {0, 0, 1},
                                                  {0, 0, -1},
                                                  {0, 0, -1},
                                                  {0, 0, -1},
                                                  {0, 0, 0},
                                                  {0, 0, 0},
                                                  {0, 0, 0}}));
  EXPECT_EQ(m.colors, (std::vector<Vec4f>{{1, 0, 0, 1},
                                          {1, 0, 0, 1},
                                          {0, 1, 0, 1},
                                          {0, 1, 0, 1},
                                          {1, 1, 1, 1},
                                          {1, 1, 1, 1},
                                          {1, 1, 1, 1}}));
  EXPECT_EQ(m.face_colors, (std::vector<Vec4f>{{1, 1, 1, 1}, {1, 1, 1, 1}, {0, 0, 1, 1}}));
  // Vertex 1 gets colour 0 in face 0 and colour 0 in face 1: no conflict; vertex 2 gets 1 and 1.
  EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];
}

TEST(Vrml, ClockwiseFacesAreReversed) {
  auto r = readText(std::string(kHeader) +
                    "Shape { geometry IndexedFaceSet { ccw FALSE coord Coordinate { point [0 0 "
                    "0, 1 0 0, 1 1 0, 0 1 0] } coordIndex [0 3 2 1] } }");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3}));
}

TEST(Vrml, HeaderIsRequired) {
  EXPECT_TRUE(failsWith(readText("Shape {}"),
                        "t.wrl:1: not a VRML 2.0 file (the first line must be '#VRML V2.0 utf8')"));
  EXPECT_TRUE(failsWith(readText("#VRML V1.0 ascii\nSeparator {}"),
                        "t.wrl:1: VRML 1.0 is not supported (only VRML 2.0 / VRML97)"));
  EXPECT_TRUE(failsWith(readText(""),
                        "t.wrl:1: not a VRML 2.0 file (the first line must be '#VRML V2.0 utf8')"));
}

TEST(Vrml, IndexOutOfRangeNamesTheLineOfTheFace) {
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet {\n"
                                      "  coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] }\n"
                                      "  coordIndex [ 0 1 2 -1\n"
                                      "               0 2 9 -1 ] } }"),
      "t.wrl:5: coordIndex 9 is out of range (the Coordinate has 3 points)"));
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet {\n"
                                      "  coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] }\n"
                                      "  coordIndex [ 0 1 2 ] texCoordIndex [ 0 1 2 ]\n"
                                      "  texCoord TextureCoordinate { point [0 0] } } }"),
      "t.wrl:4: texCoordIndex 1 at entry 1 is out of range (1 values)"));
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet {\n"
                                      "  coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] }\n"
                                      "  coordIndex [ 0 1 2 -2 ] } }"),
      "t.wrl:4: coordIndex -2 is out of range (the Coordinate has 3 points)"));
}

TEST(Vrml, FaceWithFewerThanThreeVerticesIsAnError) {
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet {\n"
                                      "  coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] }\n"
                                      "  coordIndex [ 0 1 2 -1\n"
                                      "    1 2 -1 ] } }"),
      "t.wrl:5: face has 2 vertices; a face needs at least 3"));
}

TEST(Vrml, NonNumericTokensAreErrors) {
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet {\n"
                                      "  coord Coordinate { point [0 0 0, 1 zero 0] } } }"),
      "t.wrl:3: non-numeric token 'zero'"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) +
                                 "Shape { geometry IndexedFaceSet { coordIndex [ 0 1 2.5 ] } }"),
                        "t.wrl:2: non-numeric token '2.5' (expected an integer)"));
  // Fuzzer finding: a long digit run overflowed int64 inside the digit loop (UB).
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet { coordIndex [ 0 1 "
                                      "27777777777777777777777777 ] } }"),
      "t.wrl:2: integer '27777777777777777777777777' is out of range"));
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet { coordIndex [ 0 1 "
                                      "-2147483649 ] } }"),
      "t.wrl:2: integer '-2147483649' is out of range"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "Transform { translation 1 2 }"),
                        "t.wrl:2: expected a number, got '}'"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet { "
                                                        "ccw MAYBE } }"),
                        "t.wrl:2: expected TRUE or FALSE, got 'MAYBE'"));
}

TEST(Vrml, PointCountMustBeAMultipleOfThree) {
  EXPECT_TRUE(failsWith(
      readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet { coord Coordinate {\n"
                                      "  point [ 0 0 0 1 ] } } }"),
      "t.wrl:3: 4 numbers, not a multiple of 3"));
}

TEST(Vrml, TruncatedFilesAreErrors) {
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "Shape { geometry IndexedFaceSet {\n"
                                                        "  coord Coordinate { point [ 0 0 0"),
                        "t.wrl:3: unexpected end of file; expected a number or ']'"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "Background {\n skyColor [ 0 0 1"),
                        "t.wrl:2: unexpected end of file inside the block opened here"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "Shape { appearance Appearance {\n"
                                                        "  texture ImageTexture { url \"a.png"),
                        "t.wrl:3: unterminated string"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "Shape {"),
                        "t.wrl:2: unexpected end of file; expected a field name or '}'"));
}

TEST(Vrml, StructuralErrorsNameTheLine) {
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "Background { skyColor [ 0 0 1 } ]"),
                        "t.wrl:2: mismatched '}'"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) + "\nShape { geometry USE Nothing }"),
                        "t.wrl:3: USE of undefined node name 'Nothing'"));
  EXPECT_TRUE(failsWith(readText(std::string(kHeader) +
                                 "Shape { geometry IndexedFaceSet {\n coord Normal { vector [0 0 "
                                 "1] } } }"),
                        "t.wrl:3: field coord needs a Coordinate node, got a Normal node"));
  EXPECT_TRUE(
      failsWith(readText(std::string(kHeader) + "Shape ["), "t.wrl:2: expected '{', got '['"));
}

TEST(Vrml, UseOfANodeDefinedInsideASkippedNodeIsSkipped) {
  auto r = readText(std::string(kHeader) +
                    "Billboard2 { children [ DEF Hidden IndexedFaceSet { } ] }\n"
                    "Shape { geometry USE Hidden }\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 0u);
}

TEST(Vrml, NestingDeeperThanTheLimitIsAnError) {
  std::string deep = kHeader;
  for (int i = 0; i < 300; ++i) deep += "Group { children [\n";
  EXPECT_TRUE(failsWith(readText(deep), "t.wrl:259: nodes nested deeper than 256 levels"));
  std::string ok = kHeader;
  for (int i = 0; i < 100; ++i) ok += "Group { children [\n";
  for (int i = 0; i < 100; ++i) ok += "] }\n";
  EXPECT_TRUE(readText(ok));
}

TEST(Vrml, NestingThroughUseIsBoundedToo) {
  // Each level adds 100 nested groups around a USE of the previous level.
  std::string text = std::string(kHeader) + "DEF L0 Group {}\n";
  for (int level = 1; level <= 4; ++level) {
    text += "DEF L" + std::to_string(level) + " ";
    for (int i = 0; i < 100; ++i) text += "Group { children [ ";
    text += "USE L" + std::to_string(level - 1);
    for (int i = 0; i < 100; ++i) text += " ] }";
    text += "\n";
  }
  auto r = readText(text);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("nodes nested deeper than 256 levels (counting USE)"), std::string::npos)
      << r.error();
}

TEST(Vrml, ExponentialInstancingThroughUseIsBounded) {
  // L_k = Group { USE L_{k-1} USE L_{k-1} }: 2^30 copies of a triangle from a tiny file.
  std::string text = std::string(kHeader) +
                     "DEF L0 Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, "
                     "1 0 0, 0 1 0] } coordIndex [0 1 2] } }\n";
  for (int k = 1; k <= 30; ++k) {
    text += "DEF L" + std::to_string(k) + " Group { children [ USE L" + std::to_string(k - 1) +
            " USE L" + std::to_string(k - 1) + " ] }\n";
  }
  auto r = readText(text);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(),
            "t.wrl:2: USE instancing visits more than 1048576 nodes, vertices and indices (64 per "
            "file byte)");
}

TEST(Vrml, ExponentialVisitsOfEmptyGroupsAreBounded) {
  // The same doubling without any shape: no vertex is made, but 2^40 visits would hang.
  std::string text = std::string(kHeader) + "DEF L0 Group {}\n";
  for (int k = 1; k <= 40; ++k) {
    text += "DEF L" + std::to_string(k) + " Group { children [ USE L" + std::to_string(k - 1) +
            " USE L" + std::to_string(k - 1) + " ] }\n";
  }
  auto r = readText(text);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("USE instancing visits more than 1048576 nodes"), std::string::npos)
      << r.error();
}

TEST(Vrml, NonFiniteCoordinatesAreCountedOrRejectedWhenStrict) {
  const std::string text = std::string(kHeader) +
                           "Shape { geometry IndexedFaceSet {\n"
                           "  coord Coordinate { point [0 0 0, nan 0 0, 0 1e999 0] }\n"
                           "  coordIndex [0 1 2] } }";
  auto r = readText(text);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->nonfinite_values, 2u);
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0], "t.wrl:3: 2 non-finite coordinate value(s), the first here");
  EXPECT_TRUE(failsWith(readText(text, true), "t.wrl:3: non-finite coordinate 'nan'"));
}

}  // namespace
}  // namespace tessera::io
