// Tests for geometry images and their sources — seed 001 §3.1 (geometry images), §4.1 (a
// multi-chart atlas stitched along equally sampled borders): PGM (8/16-bit) and ESRI ASCII grid
// readers with hand-written files and every error path (messages checked), the diamond-square
// generator's determinism, resampling, height-field charts, cube-sphere and torus atlases and
// their links, validation and merging.
#include "tessera/lod/geometry_image.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace tessera {
namespace {

std::vector<uint8_t> bytes(const std::string& s) {
  return {s.begin(), s.end()};
}

void expectError(const Expected<HeightMap>& r, const std::string& part) {
  ASSERT_FALSE(r) << "expected an error containing '" << part << "'";
  EXPECT_NE(r.error().find(part), std::string::npos) << r.error();
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tessera_gi_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void writeFile(const std::string& path, const std::vector<uint8_t>& data) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
}

// ---- PGM ----

TEST(GeometryImagePgm, Reads8BitSamplesDividedByMaxval) {
  std::vector<uint8_t> d = bytes("P5\n3 2\n255\n");
  for (uint8_t v : {0, 51, 102, 153, 204, 255}) d.push_back(v);
  auto r = readPgm(d, "a.pgm");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->width, 3);
  EXPECT_EQ(r->height, 2);
  ASSERT_EQ(r->values.size(), 6u);
  EXPECT_FLOAT_EQ(r->at(1, 0), 0.2f);
  EXPECT_FLOAT_EQ(r->at(0, 1), 0.6f);
  EXPECT_EQ(r->at(2, 1), 1.0f);
  EXPECT_EQ(r->cell_size, 0);
}

TEST(GeometryImagePgm, Reads16BitBigEndianSamplesAndComments) {
  std::vector<uint8_t> d = bytes("P5 # a comment\n2 # width\n# a whole comment line\n2\t1000\r");
  for (uint8_t v : {0x00, 0x00, 0x01, 0xf4, 0x03, 0xe8, 0x00, 0x01}) d.push_back(v);
  d.push_back(0xff);  // a trailing byte after the raster is ignored
  auto r = readPgm(d, "b.pgm");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->values, (std::vector<float>{0.0f, 0.5f, 1.0f, 0.001f}));
}

TEST(GeometryImagePgm, EncodeReadRoundTrip) {
  HeightMap m;
  m.width = 5;
  m.height = 3;
  for (int i = 0; i < 15; ++i) m.values.push_back(float(i) / 14);
  for (int maxval : {255, 65535}) {
    auto r = readPgm(encodePgm(m, maxval), "rt.pgm");
    ASSERT_TRUE(r) << r.error();
    ASSERT_EQ(r->values.size(), 15u);
    for (int i = 0; i < 15; ++i)
      EXPECT_NEAR(r->values[size_t(i)], m.values[size_t(i)], 0.5 / maxval + 1e-7);
  }
}

TEST(GeometryImagePgm, BadFilesGiveErrorsNamingTheFileAndByte) {
  expectError(readPgm({}, "e.pgm"), "e.pgm: byte 0: not a binary PGM");
  expectError(readPgm(bytes("P6\n1 1\n255\n\x01"), "c.pgm"), "expected 'P5', found 'P6'");
  expectError(readPgm(bytes("P2\n1 1\n255\n1\n"), "p2.pgm"), "only binary PGM");
  expectError(readPgm(bytes("P5\n3"), "h.pgm"), "h.pgm: byte 4: the file ends before the height");
  expectError(readPgm(bytes("P5\n3 x 255\n"), "x.pgm"),
              "byte 5: the height is not a decimal number (found 'x')");
  expectError(readPgm(bytes("P5\n0 3 255\n"), "z.pgm"), "both sides must be at least 1");
  expectError(readPgm(bytes("P5\n3 3 0\n"), "m0.pgm"), "maxval is 0");
  expectError(readPgm(bytes("P5\n3 3 70000\n"), "mx.pgm"), "the maxval is larger than 65535");
  expectError(readPgm(bytes("P5\n99999999999 3 255\n"), "w.pgm"), "the width is larger than");
  expectError(readPgm(bytes("P5\n3 3 255"), "nr.pgm"), "ends after the header");
  expectError(readPgm(bytes("P5\n1 1 255x\x01"), "ws.pgm"),
              "byte 10: expected one whitespace byte after maxval");
  expectError(readPgm(bytes("P5x1 1 255\n\x01"), "p5x.pgm"),
              "byte 2: expected whitespace after 'P5'");
  expectError(
      readPgm(bytes("P5\n4 4 65535\n0123456789"), "t.pgm"),
      "t.pgm: byte 13: truncated raster: 4x4 samples of 2 bytes need 32 bytes, the file has 10");
  std::vector<uint8_t> over = bytes("P5\n2 1 300\n");
  for (uint8_t v : {0x00, 0x05, 0x01, 0x2d}) over.push_back(v);  // 5, 301
  expectError(readPgm(over, "o.pgm"), "o.pgm: byte 13: sample (1, 0) is 301, above maxval 300");
}

TEST(GeometryImagePgm, AbsurdSizeIsRefusedBeforeAllocating) {
  // 60000² samples announced in a 20-byte file: refused by the sample limit, not by bad_alloc.
  expectError(readPgm(bytes("P5\n60000 60000 255\n"), "big.pgm"), "more than the limit of");
  expectError(readPgm(bytes("P5\n9000 9000 255\n"), "big2.pgm", int64_t(1) << 30),
              "truncated raster");
  expectError(readPgm(bytes("P5\n8 8 255\n"), "lim.pgm", 63),
              "64 samples, more than the limit of 63");
}

TEST(GeometryImagePgm, FilesAreReadAndMissingFilesNamed) {
  HeightMap m;
  m.width = m.height = 3;
  m.values = {0, 0.5f, 1, 0, 0.5f, 1, 0, 0.5f, 1};
  const std::string path = tempPath("ok.pgm");
  writeFile(path, encodePgm(m, 255));
  auto r = readPgmFile(path);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->width, 3);
  auto any = readHeightMapFile(path);
  ASSERT_TRUE(any) << any.error();
  std::remove(path.c_str());
  expectError(readPgmFile(path), path + ": cannot open");
  const std::string junk = tempPath("junk.bin");
  writeFile(junk, bytes("hello world"));
  expectError(readHeightMapFile(junk), junk + ": not a height map");
  std::remove(junk.c_str());
}

// ---- ESRI ASCII grid ----

TEST(GeometryImageAsciiGrid, ReadsHeaderValuesAndNodata) {
  const std::string text =
      "ncols 3\nNROWS 2\nxllcorner 100.5\nyllcorner -3\ncellsize 30\nNODATA_value -9999\n"
      "1 2 3\n4 -9999 +6.5e0\n";
  auto r = readAsciiGrid(bytes(text), "g.asc");
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->width, 3);
  EXPECT_EQ(r->height, 2);
  EXPECT_EQ(r->cell_size, 30);
  EXPECT_EQ(r->values, (std::vector<float>{1, 2, 3, 4, 1, 6.5f}));  // NODATA → lowest value
}

TEST(GeometryImageAsciiGrid, BadFilesGiveErrorsNamingTheLine) {
  expectError(readAsciiGrid(bytes("ncols 2\nnrows 1\n1 2\n"), "a.asc"),
              "needs ncols, nrows and cellsize");
  expectError(readAsciiGrid(bytes("ncols 2\nnrows 1\ncellsize x\n"), "b.asc"),
              "b.asc:3: cellsize wants a number");
  expectError(readAsciiGrid(bytes("ncols 2\nnrows 2\ncellsize 1\n1 2\n3 y\n"), "c.asc"),
              "c.asc:5: value 3 ('y')");
  expectError(readAsciiGrid(bytes("ncols 2\nnrows 2\ncellsize 1\n1 2\n3 \n"), "d.asc"),
              "the file ends after 3 of 4 values");
  expectError(readAsciiGrid(bytes("ncols 1\nnrows 1\ncellsize 1\n1 2\n"), "e.asc"),
              "more than nrows · ncols");
  expectError(readAsciiGrid(bytes("ncols 2.5\nnrows 1\ncellsize 1\n1 2\n"), "f.asc"),
              "whole numbers");
  expectError(readAsciiGrid(bytes("ncols 50000\nnrows 50000\ncellsize 1\n1 2\n"), "g.asc"),
              "more than the limit");
  expectError(readAsciiGrid(bytes("ncols 100\nnrows 100\ncellsize 1\n1 2\n"), "h.asc"),
              "10000 values announced but only");
  expectError(readAsciiGrid(bytes("ncols 1\nnrows 1\nweird 3\ncellsize 1\n1\n"), "i.asc"),
              "i.asc:3: unknown header field 'weird'");
  expectError(readAsciiGrid(bytes("ncols 1\nnrows 1\ncellsize 1\nnodata_value 5\n5\n"), "j.asc"),
              "every value is NODATA");
}

// ---- Generator, resampling ----

TEST(GeometryImageDiamondSquare, DeterministicForASeedAndNormalized) {
  auto a = diamondSquare(65, 42), b = diamondSquare(65, 42), c = diamondSquare(65, 43);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->values, b->values);
  EXPECT_NE(a->values, c->values);
  EXPECT_EQ(*std::min_element(a->values.begin(), a->values.end()), 0.0f);
  EXPECT_EQ(*std::max_element(a->values.begin(), a->values.end()), 1.0f);
  // Rougher maps vary more between neighbours.
  auto roughness = [](const HeightMap& m) {
    double s = 0;
    for (int y = 0; y < m.height; ++y)
      for (int x = 1; x < m.width; ++x) s += std::abs(m.at(x, y) - m.at(x - 1, y));
    return s;
  };
  EXPECT_GT(roughness(*diamondSquare(129, 1, 0.8)), 2 * roughness(*diamondSquare(129, 1, 0.4)));
  EXPECT_FALSE(diamondSquare(100, 1));
  EXPECT_FALSE(diamondSquare(1, 1));
  EXPECT_FALSE(diamondSquare(65, 1, 1.5));
}

TEST(GeometryImageResample, KeepsCornersAndLinearMaps) {
  HeightMap m;
  m.width = 4;
  m.height = 3;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) m.values.push_back(float(2 * x + 3 * y));
  m.cell_size = 10;
  const HeightMap r = resampleHeightMap(m, 7, 5);
  EXPECT_EQ(r.at(0, 0), 0);
  EXPECT_EQ(r.at(6, 4), 12);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_NEAR(r.at(x, y), 2 * (x * 0.5) + 3 * (y * 0.5), 1e-5);
  EXPECT_DOUBLE_EQ(r.cell_size, 5);
}

// ---- Charts ----

TEST(GeometryImageHeightField, PositionsAndUpwardNormals) {
  HeightMap m;
  m.width = m.height = 5;
  m.values.assign(25, 0.25f);
  m.values[size_t(1 * 5 + 3)] = 1;  // (u, v) = (3, 1)
  auto g = heightFieldImage(m, {2.0, 4.0});
  ASSERT_TRUE(g) << g.error();
  const Chart& c = g->charts[0];
  EXPECT_EQ(c.positions[size_t(1 * 5 + 3)], (Vec3f{2, 4, 2}));  // x = (3 − 2)·2, z = (2 − 1)·2
  EXPECT_EQ(c.positions[0], (Vec3f{-4, 1, 4}));
  EXPECT_EQ(c.normals[24], (Vec3f{0, 1, 0}));
  for (const Vec3f& n : c.normals) EXPECT_GT(n.y, 0);
  EXPECT_TRUE(validateGeometryImage(*g));
  m.width = 4;
  auto bad = heightFieldImage(m, {});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("square with side 2^m + 1"), std::string::npos) << bad.error();
}

TEST(GeometryImageTerrain, FromAHeightmapFileResampledToTheSize) {
  HeightMap m;
  m.width = 20;
  m.height = 10;
  for (int i = 0; i < 200; ++i) m.values.push_back(float(i % 20) / 19);
  const std::string path = tempPath("t.pgm");
  writeFile(path, encodePgm(m, 65535));
  TerrainOptions o;
  o.size = 33;
  o.heightmap = path;
  auto g = makeTerrain(o);
  ASSERT_TRUE(g) << g.error();
  EXPECT_EQ(g->charts[0].size, 33);
  EXPECT_NEAR(g->charts[0].positions[32].y, 0.15 * 32, 1e-4);  // u = 32: value 1
  std::remove(path.c_str());
  auto missing = makeTerrain(o);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find(path), std::string::npos);
  o.heightmap.clear();
  o.size = 30;
  EXPECT_FALSE(makeTerrain(o));
}

TEST(GeometryImageCubeSphere, SixChartsLinkedAlongTwelveEdges) {
  auto g = makeCubeSphere(9, 3.0f);
  ASSERT_TRUE(g) << g.error();
  ASSERT_EQ(g->charts.size(), 6u);
  EXPECT_TRUE(validateGeometryImage(*g));
  int links = 0;
  for (size_t c = 0; c < 6; ++c)
    for (int e = 0; e < 4; ++e) {
      const ChartLink l = g->links[c][e];
      ASSERT_TRUE(l.linked());
      EXPECT_NE(size_t(l.chart), c);
      ++links;
    }
  EXPECT_EQ(links, 24);
  for (const Chart& c : g->charts)
    for (size_t i = 0; i < c.positions.size(); ++i) {
      EXPECT_NEAR(length(c.positions[i]), 3.0f, 1e-5f);
      EXPECT_GT(dot(c.positions[i], c.normals[i]), 0);  // outward
    }
  // Counter-clockwise (u, v) faces outward: ∂P/∂u × ∂P/∂v along the normal.
  const Chart& c = g->charts[0];
  const Vec3f du = c.positions[4 * 9 + 5] - c.positions[4 * 9 + 3],
              dv = c.positions[5 * 9 + 4] - c.positions[3 * 9 + 4];
  EXPECT_GT(dot(cross(du, dv), c.normals[4 * 9 + 4]), 0);
}

TEST(GeometryImageTorus, PeriodicLinksForOneAndManyCharts) {
  auto one = makeTorus(9, 2, 0.5f, 1, 1);
  ASSERT_TRUE(one) << one.error();
  EXPECT_EQ(one->links[0][kSideLeft], (ChartLink{0, kSideRight, false}));
  EXPECT_EQ(one->links[0][kSideBottom], (ChartLink{0, kSideTop, false}));
  auto many = makeTorus(5, 2, 0.5f, 3, 2);
  ASSERT_TRUE(many) << many.error();
  EXPECT_EQ(many->charts.size(), 6u);
  EXPECT_TRUE(validateGeometryImage(*many));
  EXPECT_EQ(many->links[0][kSideRight], (ChartLink{1, kSideLeft, false}));
  EXPECT_EQ(many->links[2][kSideRight], (ChartLink{0, kSideLeft, false}));
  EXPECT_EQ(many->links[0][kSideTop], (ChartLink{3, kSideBottom, false}));
  EXPECT_FALSE(makeTorus(9, 1, 2, 1, 1));
}

TEST(GeometryImageValidate, RejectsBadSizesArraysAndLinks) {
  auto g = makeCubeSphere(5, 1.0f);
  ASSERT_TRUE(g);
  GeometryImage a = *g;
  a.links[0][0].reversed = !a.links[0][0].reversed;
  Status s = validateGeometryImage(a);
  EXPECT_FALSE(s);
  EXPECT_NE(s.message().find("does not link back"), std::string::npos) << s.message();
  GeometryImage b = *g;
  b.charts[1].positions.pop_back();
  EXPECT_NE(validateGeometryImage(b).message().find("chart 1: 24 positions"), std::string::npos);
  GeometryImage c = *g;
  c.links[0][1] = {0, 1, false};
  EXPECT_NE(validateGeometryImage(c).message().find("linked to itself"), std::string::npos);
  GeometryImage d = *g;
  d.charts[2].positions[3].x = NAN;
  EXPECT_NE(validateGeometryImage(d).message().find("not finite"), std::string::npos);
  GeometryImage e;
  e.charts.push_back({5, std::vector<Vec3f>(25), {}});
  e.charts.push_back({9, std::vector<Vec3f>(81), {}});
  e.links.assign(2, {});
  e.links[0][0] = {1, 0, false};
  e.links[1][0] = {0, 0, false};
  EXPECT_NE(validateGeometryImage(e).message().find("same size"), std::string::npos);
}

TEST(GeometryImageMerge, SortsChartsBySizeAndRenumbersLinks) {
  auto small = makeTorus(5, 2, 0.5f, 2, 1);
  auto big = makeCubeSphere(9, 1.0f);
  ASSERT_TRUE(small && big);
  const GeometryImage parts[2] = {*small, *big};
  const GeometryImage m = mergeGeometryImages(parts);
  ASSERT_EQ(m.charts.size(), 8u);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(m.charts[size_t(c)].size, 9);
  EXPECT_EQ(m.links[6][kSideRight].chart, 7);  // the torus charts, now 6 and 7
  EXPECT_EQ(m.links[0][0].chart, big->links[0][0].chart);
  EXPECT_TRUE(validateGeometryImage(m));
}

TEST(GeometryImageLinking, AmbiguousSideIsAnError) {
  // Two flat charts identical in position: every side matches two others.
  Chart c;
  c.size = 3;
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 3; ++u) c.positions.push_back({float(u), 0, float(v)});
  GeometryImage g;
  g.charts = {c, c, c};
  const Status s = linkChartsByPosition(g, 1e-6f);
  EXPECT_FALSE(s);
  EXPECT_NE(s.message().find("matches 2 sides"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace tessera
