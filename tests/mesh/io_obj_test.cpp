// OBJ reader (src/tessera/mesh/io/obj.cpp): tiny hand-written files with exact expected meshes,
// materials through the resource loader, and every error path with its message (file:line: what).
#include <gtest/gtest.h>

#include <cmath>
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

Expected<MeshDocument> readText(const std::string& text, bool strict = false) {
  return testing::readWith(readObj, text, "t.obj", strict);
}

// A loader over in-memory files; unknown names fail like a missing file.
ResourceLoader memoryLoader(std::map<std::string, std::string> files) {
  return [files = std::move(files)](const std::string& uri) -> Expected<std::vector<uint8_t>> {
    auto it = files.find(uri);
    if (it == files.end()) return Status::error(uri + ": no such file");
    return std::vector<uint8_t>(it->second.begin(), it->second.end());
  };
}

//  3---2
//  |   |\      a quad and a triangle sharing the edge 1-2
//  0---1-4
TEST(Obj, ReadsPolygonsThatSharePositionsByIndex) {
  auto r = readText(
      "# two faces\n"
      "v 0 0 0\n"
      "v 1 0 0\n"
      "v 1 1 0\n"
      "v 0 1 0\n"
      "v 2 0 0   # trailing comment\n"
      "\n"
      "f 1 2 3 4\n"
      "f 2 5 3\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(r->format, Format::kObj);
  EXPECT_EQ(m.positions,
            (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}}));
  EXPECT_EQ(m.offsets, (std::vector<uint32_t>{0, 4, 7}));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 3, 1, 4, 2}));
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_TRUE(m.corner_uvs.empty());
  EXPECT_TRUE(m.normals.empty());
  EXPECT_TRUE(m.colors.empty());
  EXPECT_TRUE(r->parts.empty());
  EXPECT_TRUE(r->warnings.empty());
}

TEST(Obj, UvAndNormalArePerVertexWhenEachVertexHasOne) {
  auto r = readText(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n"
      "vn 0 0 1\n"
      "f 1/1/1 2/2/1 3/3/1\n"
      "f 2/2/1 4/4/1 3/3/1\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_EQ(m.uvs, (std::vector<Vec2f>{{0, 0}, {1, 0}, {0, 1}, {1, 1}}));
  EXPECT_EQ(m.normals, (std::vector<Vec3f>(4, Vec3f{0, 0, 1})));
  EXPECT_TRUE(m.corner_uvs.empty());
  EXPECT_TRUE(m.corner_normals.empty());
}

TEST(Obj, UvIsPerCornerWhenAVertexHasTwo) {
  // Vertex 2 (index 1) has vt 2 in the first face and vt 4 in the second: a uv seam.
  auto r = readText(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
      "f 1/1 2/2 3/3\n"
      "f 3/3 2/4 1/1\n");
  ASSERT_TRUE(r) << r.error();
  const PolygonMesh& m = r->mesh;
  EXPECT_TRUE(m.uvs.empty());
  EXPECT_EQ(m.corner_uvs,
            (std::vector<Vec2f>{{0, 0}, {1, 0}, {0, 1}, {0, 1}, {0.5f, 0.5f}, {0, 0}}));
  EXPECT_EQ(m.positions.size(), 3u);  // topology kept: no vertex split
}

TEST(Obj, CornersWithoutUvGetZeroWhenOthersHaveOne) {
  auto r = readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 0.25\nf 1/1 2 3\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.corner_uvs, (std::vector<Vec2f>{{0.5f, 0.25f}, {0, 0}, {0, 0}}));
}

TEST(Obj, ReadsNormalOnlyCorners) {
  auto r = readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//2\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.normals, (std::vector<Vec3f>{{0, 0, 1}, {0, 0, 1}, {0, 0, -1}}));
  EXPECT_TRUE(r->mesh.uvs.empty());
  EXPECT_TRUE(r->mesh.corner_uvs.empty());
}

TEST(Obj, NegativeIndicesCountBackFromTheLastDefinedElement) {
  auto r = readText(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"
      "v 5 5 5\nvt 0 0\nvt 1 1\nf -4/-2 -1/-1 2/1\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 3, 1}));
  EXPECT_EQ(r->mesh.corner_uvs,
            (std::vector<Vec2f>{{0, 0}, {0, 0}, {0, 0}, {0, 0}, {1, 1}, {0, 0}}));
}

TEST(Obj, PositiveIndexMayNameAVertexDefinedLater) {
  auto r = readText("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Obj, ReadsVertexColoursAndIgnoresW) {
  auto r = readText(
      "v 0 0 0 1.0\n"      // x y z w
      "v 1 0 0 1 0 0\n"    // x y z r g b
      "v 0 1 0 1 0 1 0\n"  // x y z w r g b
      "f 1 2 3\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions, (std::vector<Vec3f>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(r->mesh.colors, (std::vector<Vec4f>{{1, 1, 1, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}}));
}

TEST(Obj, AcceptsCrLfLineEndingsAndSignedNumbers) {
  auto r = readText("v +1 -2.5 3e2\r\nv 0 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.positions[0], (Vec3f{1, -2.5f, 300}));
  EXPECT_EQ(r->mesh.faceCount(), 1u);
}

TEST(Obj, GroupsAndMaterialsSplitTheFacesIntoParts) {
  auto r = readText(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
      "f 1 2 3\n"  // before any group: an unnamed part
      "g body\n"
      "usemtl red\n"
      "f 1 2 3\nf 1 2 3\n"
      "usemtl blue\n"
      "f 1 2 3\n"
      "o lid\n"  // keeps the material
      "f 1 2 3\n"
      "g empty\n"  // no faces: no part
      "g tail\n"
      "usemtl red\n"
      "f 1 2 3\n");
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->parts.size(), 5u);
  auto part = [&](size_t i) { return r->parts[i]; };
  EXPECT_EQ(part(0).name, "");
  EXPECT_EQ(part(0).material, -1);
  EXPECT_EQ(part(0).first_face, 0u);
  EXPECT_EQ(part(0).face_count, 1u);
  EXPECT_EQ(part(1).name, "body");
  EXPECT_EQ(part(1).material, 0);
  EXPECT_EQ(part(1).first_face, 1u);
  EXPECT_EQ(part(1).face_count, 2u);
  EXPECT_EQ(part(2).name, "body");
  EXPECT_EQ(part(2).material, 1);
  EXPECT_EQ(part(2).face_count, 1u);
  EXPECT_EQ(part(3).name, "lid");
  EXPECT_EQ(part(3).material, 1);
  EXPECT_EQ(part(4).name, "tail");
  EXPECT_EQ(part(4).material, 0);
  EXPECT_EQ(part(4).first_face, 5u);
  ASSERT_EQ(r->materials.size(), 2u);
  EXPECT_EQ(r->materials[0].name, "red");
  EXPECT_EQ(r->materials[1].name, "blue");
}

TEST(Obj, MaterialLibraryIsReadThroughTheResourceLoader) {
  const std::string mtl =
      "# materials\n"
      "newmtl red\n"
      "Kd 1 0 0\n"
      "d 0.5\n"
      "map_Kd -o 0.5 0.5 -clamp on textures/red brick.png\n"
      "newmtl glass\n"
      "Kd 0.2 0.4 0.6\n"
      "Tr 0.75\n"
      "Ka 1 1 1\n";  // ignored
  ReadOptions options;
  options.load_resource = memoryLoader({{"scene.mtl", mtl}});
  auto r = readObj(bytes("mtllib scene.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                         "usemtl glass\nf 1 2 3\nusemtl red\nf 1 2 3\n"),
                   "t.obj", options);
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->warnings.empty()) << r->warnings[0];
  ASSERT_EQ(r->materials.size(), 2u);
  EXPECT_EQ(r->materials[0].name, "red");
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{1, 0, 0, 0.5f}));
  EXPECT_EQ(r->materials[0].base_color_texture, "textures/red brick.png");
  EXPECT_EQ(r->materials[1].name, "glass");
  EXPECT_EQ(r->materials[1].base_color, (Vec4f{0.2f, 0.4f, 0.6f, 0.25f}));
  ASSERT_EQ(r->parts.size(), 2u);
  EXPECT_EQ(r->parts[0].material, 1);
  EXPECT_EQ(r->parts[1].material, 0);
}

TEST(Obj, MaterialUsedBeforeItsLibraryIsFilledInLater) {
  ReadOptions options;
  options.load_resource = memoryLoader({{"late.mtl", "newmtl m\nKd 0 1 0\n"}});
  auto r = readObj(bytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\nmtllib late.mtl\n"),
                   "t.obj", options);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{0, 1, 0, 1}));
  EXPECT_TRUE(r->warnings.empty());
}

TEST(Obj, MissingMaterialLibraryIsAWarning) {
  ReadOptions options;
  options.load_resource = memoryLoader({});
  auto r = readObj(bytes("mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n"),
                   "t.obj", options);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0],
            "t.obj:1: material library 'gone.mtl' not loaded: gone.mtl: no such file");
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{1, 1, 1, 1}));
}

TEST(Obj, MaterialLibraryFromMemoryWithoutLoaderIsAWarning) {
  auto r = readText("mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0],
            "t.obj:1: material library 'a.mtl' not loaded (read from memory without a resource "
            "loader)");
}

TEST(Obj, MaterialMissingFromALoadedLibraryIsAWarning) {
  ReadOptions options;
  options.load_resource = memoryLoader({{"a.mtl", "newmtl x\nKd 1 1 zero\n"}});
  auto r = readObj(bytes("mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl y\nf 1 2 3\n"), "t.obj",
                   options);
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->warnings.size(), 2u);
  EXPECT_EQ(r->warnings[0], "a.mtl:2: non-numeric or extra token 'zero'; line ignored");
  EXPECT_EQ(r->warnings[1], "t.obj:5: material 'y' is not defined in the libraries");
}

TEST(Obj, FileReaderFindsTheLibraryBesideTheFile) {
  auto dir = std::filesystem::temp_directory_path() / "tessera_obj_test";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "m.mtl") << "newmtl blue\nKd 0 0 1\n";
  std::ofstream(dir / "sub" / "a.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                          "usemtl blue\nf 1 2 3\n";
  auto r = readObjFile((dir / "sub" / "a.obj").string());
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->warnings.empty());
  ASSERT_EQ(r->materials.size(), 1u);
  EXPECT_EQ(r->materials[0].base_color, (Vec4f{0, 0, 1, 1}));
  std::filesystem::remove_all(dir);
}

TEST(Obj, NonFiniteCoordinatesAreCountedWithAWarning) {
  auto r = readText("v 0 0 0\nv nan 0 0\nv 0 inf 1e999\nf 1 2 3\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->nonfinite_values, 3u);
  EXPECT_TRUE(std::isnan(r->mesh.positions[1].x));
  EXPECT_TRUE(std::isinf(r->mesh.positions[2].z));
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0], "t.obj:2: 3 non-finite coordinate value(s), the first here");
}

TEST(Obj, NonFiniteCoordinatesAreAnErrorWhenStrict) {
  EXPECT_TRUE(
      failsWith(readText("v 0 0 0\nv 0 -inf 0\n", true), "t.obj:2: non-finite coordinate -inf"));
}

TEST(Obj, UnknownStatementsAndLineElementsAreWarnings) {
  auto r = readText("v 0 0 0\nv 1 0 0\nv 0 1 0\ns 1\nbogus 1 2\nl 1 2\nf 1 2 3\nxyz\n");
  ASSERT_TRUE(r) << r.error();
  ASSERT_EQ(r->warnings.size(), 2u);
  EXPECT_EQ(r->warnings[0], "t.obj:6: 1 line/point element(s) skipped");
  EXPECT_EQ(r->warnings[1], "t.obj:5: 2 line(s) with unknown statements such as 'bogus'");
}

TEST(Obj, EmptyFileIsAnEmptyMesh) {
  auto r = readText("");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 0u);
  EXPECT_EQ(r->mesh.vertexCount(), 0u);
}

TEST(Obj, IndexOutOfRangeNamesTheLineOfTheLargestIndex) {
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 7\nf 1 2 4\n"),
                        "t.obj:5: vertex index 7 is out of range (the file has 3 vertices)"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n"),
                        "t.obj:5: texture coordinate index 2 is out of range (the file has 1 "
                        "texture coordinates)"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n"),
                        "t.obj:4: normal index 1 is out of range (the file has 0 normals)"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nf 1 2 99999999999999999999\n"),
                        "t.obj:2: vertex index '99999999999999999999' is out of range"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nf 1 2 1/-99999999999999999999\n"),
                        "t.obj:2: texture coordinate index '-99999999999999999999' is out of "
                        "range"));
  // Fuzzer finding: a 20+ digit index overflowed int64 inside the digit loop (UB).
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nf 1 2 5/233333333333333333333333333\n"),
                        "t.obj:2: texture coordinate index '233333333333333333333333333' is out "
                        "of range"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nf 1 2 4611686018427387904\n"),  // 2^62
                        "t.obj:2: vertex index 4611686018427387904 is out of range"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nf 1 2 4611686018427387905\n"),  // 2^62 + 1
                        "t.obj:2: vertex index '4611686018427387905' is out of range"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nf 1 2 4294967296\n"),
                        "t.obj:2: vertex index 4294967296 is out of range"));
}

TEST(Obj, RelativeIndexBeforeTheFirstVertexIsAnError) {
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n"),
                        "t.obj:3: relative vertex index -3 reaches before the first vertex (2 "
                        "defined so far)"));
}

TEST(Obj, IndexZeroIsAnError) {
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
                        "t.obj:4: vertex index 0 is not valid (OBJ indices start at 1)"));
}

TEST(Obj, FaceWithFewerThanThreeVerticesIsAnError) {
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nf 1 2\n"),
                        "t.obj:3: face has 2 vertices; a face needs at least 3"));
  EXPECT_TRUE(
      failsWith(readText("v 0 0 0\nf\n"), "t.obj:2: face has 0 vertices; a face needs at least 3"));
}

TEST(Obj, NonNumericTokensAreErrors) {
  EXPECT_TRUE(
      failsWith(readText("v 0 0 0\nv 1 zero 0\n"), "t.obj:2: non-numeric token 'zero' in vertex"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 2.5.3 0\n"),
                        "t.obj:2: non-numeric token '2.5.3' in vertex"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x3\n"),
                        "t.obj:4: non-numeric token 'x3' in face"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/a 2 3\n"),
                        "t.obj:4: non-numeric token '1/a' in face"));
  EXPECT_TRUE(failsWith(readText("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1/1/1\n"),
                        "t.obj:4: non-numeric token '3/1/1/1' in face"));
  EXPECT_TRUE(
      failsWith(readText("vt 0 x\n"), "t.obj:1: non-numeric token 'x' in texture coordinate"));
  EXPECT_TRUE(failsWith(readText("vn 0 0 1 2\n"), "t.obj:1: non-numeric token '2' in normal"));
}

TEST(Obj, WrongNumberCountsAreErrors) {
  EXPECT_TRUE(failsWith(readText("v 1 2\n"),
                        "t.obj:1: vertex has 2 numbers; expected x y z [w] or x y z [w] r g b"));
  EXPECT_TRUE(failsWith(readText("v 1 2 3 4 5\n"),
                        "t.obj:1: vertex has 5 numbers; expected x y z [w] or x y z [w] r g b"));
  EXPECT_TRUE(failsWith(readText("vn 1 2\n"), "t.obj:1: normal has 2 numbers; expected x y z"));
  EXPECT_TRUE(failsWith(readText("vt\n"),
                        "t.obj:1: texture coordinate without numbers; expected u [v [w]]"));
}

TEST(Obj, ReadMeshDispatchesObjByExtension) {
  auto r = readMeshFromMemory(bytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "x.obj", Format::kObj);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->mesh.faceCount(), 1u);
}

}  // namespace
}  // namespace tessera::io
