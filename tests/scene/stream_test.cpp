// Tests for the .tsc streaming of scenes (src/tessera/scene/stream.cpp) — seed 002 §7:
// save → load → save is byte-identical, the loaded scene equals the original (hierarchy,
// transforms, shared resources written once, states, controller parameters), and every bad
// file gives an error naming the section and byte offset.
#include "tessera/scene/stream.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene_compare.h"
#include "tessera/scene/detail/tsc_bytes.h"
#include "tessera/scene/detail/tsc_container.h"

namespace tessera {
namespace {

using detail::SectionId;
using testing::randomScene;
using testing::scenesEqual;

std::vector<uint8_t> save(const Scene& s) {
  auto b = saveScene(s);
  EXPECT_TRUE(b.hasValue()) << b.error();
  return b ? *b : std::vector<uint8_t>{};
}

// Equal bytes, or the first differing offset and the section holding it.
::testing::AssertionResult sameBytes(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a == b) return ::testing::AssertionSuccess();
  // The first difference in the sections (the table's CRCs would only say which).
  size_t start = a.size() >= 16 ? 16 + 16 * size_t(a[12]) + 4 : 0;
  size_t i = std::min(start, std::min(a.size(), b.size()));
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  if (i == std::min(a.size(), b.size())) i = 0;
  std::string where = "header";
  if (auto v = detail::readContainer(a, "a.tsc"))
    for (const auto& s : *v)
      if (s.present && i >= s.offset && i < s.offset + s.bytes.size())
        where = fmt::format("section '{}' +{}", detail::sectionName(s.id), i - s.offset);
  return ::testing::AssertionFailure()
         << "sizes " << a.size() << " vs " << b.size() << ", first difference at byte " << i << " ("
         << where << ")";
}

// Rewrites one section of a valid file with `edit` and fixes the CRCs, so the loader's checks
// past the CRC are reached.
template <typename Edit>
std::vector<uint8_t> editSection(const std::vector<uint8_t>& file, SectionId id, Edit edit) {
  auto views = detail::readContainer(file, "edit.tsc");
  EXPECT_TRUE(views.hasValue()) << views.error();
  std::vector<detail::SectionBytes> sections;
  for (uint32_t i = 1; i <= detail::kSectionIdCount; ++i) {
    const auto& v = (*views)[i - 1];
    sections.push_back({SectionId(i), std::vector<uint8_t>(v.bytes.begin(), v.bytes.end())});
  }
  // The canonical order of saveScene.
  const SectionId order[] = {
      SectionId::kStrings,      SectionId::kTextures,    SectionId::kMeshes, SectionId::kMaterials,
      SectionId::kRenderStates, SectionId::kControllers, SectionId::kNodes,  SectionId::kTopLevel};
  std::vector<detail::SectionBytes> ordered;
  for (SectionId o : order) {
    auto s = sections[uint32_t(o) - 1];
    if (o == id) edit(s.bytes);
    ordered.push_back(std::move(s));
  }
  return detail::writeContainer(ordered);
}

void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + size_t(i)] = uint8_t(v >> (8 * i));
}

// File offset where section `id` starts (from the table).
size_t sectionOffset(const std::vector<uint8_t>& file, SectionId id) {
  auto views = detail::readContainer(file, "x.tsc");
  return (*views)[uint32_t(id) - 1].offset;
}

// A small scene with one of everything the node records can hold, in known order:
// 0 root, 1 group "g", 2 geometry "box" (mesh 0, material 0), 3 light, 4 switch, 5 geometry.
Scene smallScene() {
  Scene s;
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.addTriangle(0, 1, 2);
  MeshHandle mesh = s.addMesh(m);
  Image img(2, 2, 3);
  for (auto& p : img.pixels) p = 9;
  TextureHandle tex = s.addTexture(img);
  Material mat;
  mat.base_color = {1, 0, 0, 1};
  mat.texture = tex;
  MaterialHandle mh = *s.addMaterial(mat);
  NodeId g = *s.addGroup(s.root(), Transform::fromTranslation({1, 2, 3}), "g");
  NodeId box = *s.addGeometry(g, mesh, mh, {}, "box");
  NodeId light = *s.addLight(g, Light{}, {}, "sun");
  NodeId sw = *s.addSwitch(s.root(), {}, "switch");
  (void)*s.addGeometry(sw, mesh, mh, {}, "inst");
  EXPECT_TRUE(s.attachLight(g, light));
  EXPECT_TRUE(s.attachWireframe(box, true));
  EXPECT_TRUE(s.addController(g, std::make_unique<RotationController>(
                                     Vec3f{0, 0, 1}, 1.5f, Transform::fromTranslation({1, 2, 3}))));
  return s;
}

TEST(Stream, Crc32MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(detail::crc32({reinterpret_cast<const uint8_t*>(s.data()), s.size()}), 0xCBF43926u);
}

TEST(Stream, RandomScenesRoundTripByteIdentical) {
  for (uint32_t seed = 1; seed <= 60; ++seed) {
    Scene original = randomScene(seed);
    auto bytes = save(original);
    auto loaded = loadScene(bytes, "random.tsc");
    ASSERT_TRUE(loaded.hasValue()) << "seed " << seed << ": " << loaded.error();
    EXPECT_TRUE(scenesEqual(original, *loaded)) << "seed " << seed;
    EXPECT_TRUE(sameBytes(save(*loaded), bytes)) << "seed " << seed;
    // Saving twice gives the same bytes (no addresses, timestamps or uninitialised bytes).
    EXPECT_TRUE(sameBytes(save(original), bytes)) << "seed " << seed;
  }
}

TEST(Stream, SharedResourcesAreWrittenOnce) {
  Scene s;
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.addTriangle(0, 1, 2);
  MeshHandle mesh = s.addMesh(m);
  MaterialHandle mat = *s.addMaterial(Material{});
  (void)s.addMesh(m);  // not reached by any node: not written
  for (int i = 0; i < 100; ++i)
    ASSERT_TRUE(s.addGeometry(s.root(), mesh, mat, Transform::fromTranslation({float(i), 0, 0})));
  auto bytes = save(s);
  auto loaded = loadScene(bytes, "shared.tsc");
  ASSERT_TRUE(loaded.hasValue()) << loaded.error();
  EXPECT_EQ(loaded->meshCount(), 1u);
  EXPECT_EQ(loaded->materialCount(), 1u);
  auto kids = loaded->children(loaded->root());
  ASSERT_EQ(kids.size(), 100u);
  for (NodeId k : kids) EXPECT_EQ(loaded->meshOf(k), loaded->meshOf(kids[0]));
  // One mesh of 3 vertices: far less than 100 copies would take.
  EXPECT_LT(bytes.size(), 100u * 80 + 400);
}

TEST(Stream, SmallSceneKeepsStatesControllersAndSwitch) {
  Scene s = smallScene();
  auto bytes = save(s);
  auto loaded = loadScene(bytes, "small.tsc");
  ASSERT_TRUE(loaded.hasValue()) << loaded.error();
  EXPECT_TRUE(scenesEqual(s, *loaded));
  EXPECT_EQ(loaded->controllerCount(), 1u);
  EXPECT_EQ(loaded->textureCount(), 1u);
  // Derived data is not written: an update (controllers at t = 0, world transforms, bounds,
  // effective states) leaves the file as it was.
  loaded->update(0);
  EXPECT_TRUE(sameBytes(save(*loaded), bytes));
}

TEST(Stream, RotationControllerWithArbitraryAxisRoundTrips) {
  Scene s;
  testing::Rng rng(1000);
  for (int i = 0; i < 500; ++i) {
    NodeId n = *s.addGroup(s.root());
    ASSERT_TRUE(s.addController(
        n, std::make_unique<RotationController>(rng.vec(3), rng.uniform(-5, 5), rng.transform())));
    BillboardParams b{BillboardMode::kAxisAligned, {rng.uniform(-1, 1), 1, rng.uniform(-1, 1)}};
    ASSERT_TRUE(s.addBillboard(n, b));
  }
  auto bytes = save(s);
  auto loaded = loadScene(bytes, "rot.tsc");
  ASSERT_TRUE(loaded.hasValue()) << loaded.error();
  EXPECT_TRUE(sameBytes(save(*loaded), bytes));
}

TEST(Stream, TruncatedFileAtEveryOffsetGivesAnErrorNamingThePlace) {
  auto bytes = save(smallScene());
  for (size_t n = 0; n < bytes.size(); ++n) {
    std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
    auto r = loadScene(cut, "cut.tsc");
    ASSERT_FALSE(r.hasValue()) << "prefix " << n;
    const std::string& e = r.error();
    EXPECT_EQ(e.rfind("cut.tsc: ", 0), 0u) << e;
    EXPECT_TRUE(e.find("header at byte") != std::string::npos ||
                e.find("section '") != std::string::npos)
        << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << "prefix " << n << ": " << e;
  }
}

TEST(Stream, FlippedByteGivesCrcErrorNamingTheSection) {
  auto bytes = save(smallScene());
  auto views = *detail::readContainer(bytes, "x.tsc");
  for (const auto& v : views) {
    for (size_t k = 0; k < v.bytes.size(); ++k) {
      auto bad = bytes;
      bad[v.offset + k] ^= 0x10;
      auto r = loadScene(bad, "flip.tsc");
      ASSERT_FALSE(r.hasValue());
      EXPECT_EQ(r.error().rfind(fmt::format("flip.tsc: section '{}' at byte {}: CRC mismatch",
                                            detail::sectionName(v.id), v.offset),
                                0),
                0u)
          << r.error();
    }
  }
  // A flipped byte in the header or the table is caught by the header CRC (or the magic).
  for (size_t k = 4; k < detail::kTscHeaderSize + 8 * detail::kTscTableEntrySize; ++k) {
    auto bad = bytes;
    bad[k] ^= 0x01;
    auto r = loadScene(bad, "flip.tsc");
    ASSERT_FALSE(r.hasValue());
    EXPECT_EQ(r.error().rfind("flip.tsc: header at byte ", 0), 0u) << r.error();
  }
}

TEST(Stream, HeaderErrors) {
  auto bytes = save(smallScene());
  auto bad = bytes;
  bad[0] = 'X';
  EXPECT_EQ(loadScene(bad, "a.tsc").error(),
            "a.tsc: header at byte 0: not a .tsc file (magic is not \"TSC\\0\")");
  bad = bytes;
  bad[4] = 2;
  EXPECT_EQ(loadScene(bad, "a.tsc").error(),
            "a.tsc: header at byte 4: version 2.0 is not supported (this build reads 1.0 to 1.0)");
  EXPECT_EQ(loadScene({}, "a.tsc").error(),
            "a.tsc: header at byte 0: truncated: a .tsc file has at least 16 bytes, this one 0");
  bad = bytes;
  bad.push_back(0);
  EXPECT_EQ(loadScene(bad, "a.tsc").error(),
            fmt::format("a.tsc: header at byte {}: 1 bytes after the last section", bytes.size()));
}

TEST(Stream, MissingSectionIsNamed) {
  auto bytes = save(smallScene());
  auto views = *detail::readContainer(bytes, "x.tsc");
  std::vector<detail::SectionBytes> sections;
  for (const auto& v : views)
    if (v.id != SectionId::kControllers)
      sections.push_back({v.id, std::vector<uint8_t>(v.bytes.begin(), v.bytes.end())});
  auto file = detail::writeContainer(sections);
  EXPECT_EQ(loadScene(file, "m.tsc").error(),
            "m.tsc: header at byte 12: section 'controllers' is missing");
}

// Node record layout: kind u8, parent u32, transform 13×f32, name u32, state u32, controller
// count u32, controller ids, payload. Node 1 ("g") starts after the count and node 0 (root:
// 1 + 4 + 52 + 4 + 4 + 4 = 69 bytes).
constexpr size_t kNode1 = 4 + 69;

TEST(Stream, ParentIndexOutOfRangeNamesNodeSectionAndOffset) {
  auto bytes = save(smallScene());
  auto bad = editSection(bytes, SectionId::kNodes, [](auto& b) { put32(b, kNode1 + 1, 77); });
  size_t at = sectionOffset(bad, SectionId::kNodes) + kNode1 + 1;
  EXPECT_EQ(loadScene(bad, "x.tsc").error(),
            fmt::format("x.tsc: section 'nodes' at byte {}: node 1: parent index 77 out of range "
                        "(nodes are in pre-order, so the parent of node 1 is one of nodes 0..0)",
                        at));
}

TEST(Stream, NodesNotInPreOrderAreRejected) {
  // Node 5 (the geometry under the switch, node 4) claims parent 1 ("g"), whose subtree
  // closed when node 4 began: in pre-order its parent must be on the path 0 → 4.
  Scene s = smallScene();
  auto bytes = save(s);
  // Node 5 is the last record: geometry payload 8 bytes, no controllers.
  auto bad = editSection(bytes, SectionId::kNodes, [](auto& b) {
    size_t node5 = b.size() - (1 + 4 + 52 + 4 + 4 + 4 + 8);
    put32(b, node5 + 1, 1);
  });
  auto r = loadScene(bad, "x.tsc");
  ASSERT_FALSE(r.hasValue());
  EXPECT_NE(r.error().find("node 5: parent 1 is not on the path from the root to node 4, so the "
                           "nodes are not in pre-order"),
            std::string::npos)
      << r.error();
}

TEST(Stream, HugeCountIsRejectedBeforeAllocating) {
  auto bytes = save(smallScene());
  auto bad = editSection(bytes, SectionId::kMeshes,
                         [](auto& b) { put32(b, 4 + 1, 0xFFFFFFF0u); });  // mesh 0 vertex count
  size_t at = sectionOffset(bad, SectionId::kMeshes) + 5;
  EXPECT_EQ(loadScene(bad, "x.tsc").error(),
            fmt::format("x.tsc: section 'meshes' at byte {}: vertex count 4294967280 needs "
                        "51539607360 bytes but the section has 52 left",
                        at));
  bad = editSection(bytes, SectionId::kNodes, [](auto& b) { put32(b, 0, 0x7FFFFFFF); });
  EXPECT_NE(loadScene(bad, "x.tsc").error().find("section 'nodes' at byte"), std::string::npos);
}

TEST(Stream, BadIdsAndTagsAreNamed) {
  auto bytes = save(smallScene());
  // Mesh index out of range: the triangle's first index (after flags, count, 3 positions, count).
  auto bad =
      editSection(bytes, SectionId::kMeshes, [](auto& b) { put32(b, 4 + 1 + 4 + 36 + 4, 9); });
  size_t at = sectionOffset(bad, SectionId::kMeshes) + 4 + 1 + 4 + 36 + 4;
  EXPECT_EQ(loadScene(bad, "x.tsc").error(),
            fmt::format("x.tsc: section 'meshes' at byte {}: mesh 0: index 0 is 9, but the mesh "
                        "has 3 vertices",
                        at));
  // Unknown controller type.
  bad = editSection(bytes, SectionId::kControllers, [](auto& b) { put32(b, 4, 42); });
  at = sectionOffset(bad, SectionId::kControllers) + 4;
  EXPECT_EQ(loadScene(bad, "x.tsc").error(),
            fmt::format("x.tsc: section 'controllers' at byte {}: controller 0: unknown "
                        "controller type 42 (1 rotation)",
                        at));
  // Unknown node kind.
  bad = editSection(bytes, SectionId::kNodes, [](auto& b) { b[kNode1] = 12; });
  at = sectionOffset(bad, SectionId::kNodes) + kNode1;
  EXPECT_EQ(
      loadScene(bad, "x.tsc").error(),
      fmt::format("x.tsc: section 'nodes' at byte {}: node 1: unknown node kind 12 (0..6)", at));
  // Name string id out of range.
  bad = editSection(bytes, SectionId::kNodes, [](auto& b) { put32(b, kNode1 + 57, 1000); });
  at = sectionOffset(bad, SectionId::kNodes) + kNode1 + 57;
  EXPECT_EQ(loadScene(bad, "x.tsc").error(),
            fmt::format("x.tsc: section 'nodes' at byte {}: node 1: name string id 1000 out of "
                        "range (0..5)",
                        at));
  // A rotation that is not a rotation: the Scene's own check, reported at the node record.
  bad = editSection(bytes, SectionId::kNodes,
                    [](auto& b) { put32(b, kNode1 + 5, std::bit_cast<uint32_t>(3.0f)); });
  at = sectionOffset(bad, SectionId::kNodes) + kNode1;
  auto r = loadScene(bad, "x.tsc");
  ASSERT_FALSE(r.hasValue());
  EXPECT_EQ(r.error().rfind(fmt::format("x.tsc: section 'nodes' at byte {}: node 1: ", at), 0), 0u)
      << r.error();
  // Trailing bytes in a section.
  bad = editSection(bytes, SectionId::kTopLevel, [](auto& b) { b.push_back(0); });
  at = sectionOffset(bad, SectionId::kTopLevel) + 9;
  EXPECT_EQ(
      loadScene(bad, "x.tsc").error(),
      fmt::format("x.tsc: section 'top_level' at byte {}: 1 unexpected bytes at the end", at));
}

TEST(Stream, UnknownControllerTypeCannotBeSaved) {
  Scene s;
  ASSERT_TRUE(s.addController(s.root(), std::make_unique<testing::TestController>()));
  auto r = saveScene(s);
  ASSERT_FALSE(r.hasValue());
  EXPECT_NE(r.error().find("saveScene: a controller of a type the .tsc format cannot store"),
            std::string::npos)
      << r.error();
}

TEST(Stream, FilesRoundTripAndMissingFileIsNamed) {
  auto dir = std::filesystem::temp_directory_path() / "tessera_stream_test";
  std::filesystem::create_directories(dir);
  std::string path = (dir / "small.tsc").string();
  Scene s = smallScene();
  ASSERT_TRUE(saveSceneFile(path, s));
  auto loaded = loadSceneFile(path);
  ASSERT_TRUE(loaded.hasValue()) << loaded.error();
  EXPECT_TRUE(scenesEqual(s, *loaded));
  auto missing = loadSceneFile((dir / "nope.tsc").string());
  ASSERT_FALSE(missing.hasValue());
  EXPECT_NE(missing.error().find("nope.tsc: cannot open"), std::string::npos);
}

// The fuzz corpus (fuzz/corpus/tsc) loads and re-saves to the same bytes; with
// TESSERA_WRITE_TSC_CORPUS=DIR set the test (re)writes it there.
TEST(Stream, FuzzCorpusLoads) {
  if (const char* out = std::getenv("TESSERA_WRITE_TSC_CORPUS")) {
    auto write = [&](const std::string& name, const std::vector<uint8_t>& b) {
      std::ofstream(std::string(out) + "/" + name, std::ios::binary)
          .write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
    };
    write("small.tsc", save(smallScene()));
    write("empty.tsc", save(Scene()));
    write("random3.tsc", save(randomScene(3, 12)));
    write("random7.tsc", save(randomScene(7, 12)));
    write("truncated.tsc", [&] {
      auto b = save(smallScene());
      b.resize(b.size() / 2);
      return b;
    }());
  }
  std::filesystem::path dir = std::filesystem::path(TESSERA_SOURCE_DIR) / "fuzz/corpus/tsc";
  ASSERT_TRUE(std::filesystem::exists(dir)) << "no corpus at " << dir;
  int loaded = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), {});
    auto s = loadScene(b, e.path().filename().string());
    if (!s) continue;
    ++loaded;
    EXPECT_TRUE(sameBytes(save(*s), b)) << e.path();
  }
  EXPECT_GE(loaded, 1);
}

}  // namespace
}  // namespace tessera

namespace tessera {
namespace {

// Found by fuzz_tsc: an axis whose squared length overflows passed the Scene's check and
// normalized to zero, which the re-saved file could not load. The loader refuses such axes.
TEST(Stream, UnnormalizableBillboardAxisIsRejected) {
  Scene s;
  ASSERT_TRUE(s.addBillboard(s.root(), {BillboardMode::kAxisAligned, {0, 1, 0}}));
  auto bytes = save(s);
  auto bad = editSection(bytes, SectionId::kNodes, [](auto& b) {
    put32(b, b.size() - 12, std::bit_cast<uint32_t>(3e38f));
    put32(b, b.size() - 8, std::bit_cast<uint32_t>(3e38f));
  });
  auto r = loadScene(bad, "x.tsc");
  ASSERT_FALSE(r.hasValue());
  EXPECT_NE(r.error().find("section 'nodes' at byte"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find(
                "node 1: billboard axis (3e+38, 3e+38, 0) is not finite or cannot be normalized"),
            std::string::npos)
      << r.error();
}

}  // namespace
}  // namespace tessera
