// Geometry images and chart atlases — seed 001 §3.1 (geometry images: a surface sampled on a
// regular (2^m+1)² grid, four neighbouring samples a quadrilateral) and §4.1 (smooth multi-chart
// atlas: charts whose shared borders are sampled with the same density and direction, so that
// they stitch exactly; several charts and models packed into one atlas, squares sorted by size),
// plus the sources the P-quadtree (pquadtree.h) is built from: height fields (a seeded
// diamond-square generator, binary PGM height maps, ESRI ASCII grids) and parametric surfaces
// sampled as several charts (a cube-sphere of six charts, a torus of A × B charts).
//
// Chart sides and links. Sample (u, v) of a chart of side n is positions[v·n + u]. The four
// sides are numbered counter-clockwise in (u, v): 0 bottom (v = 0), 1 right (u = n−1), 2 top
// (v = n−1), 3 left (u = 0), and each is walked by a parameter t = 0 … n−1 that runs along +u
// (bottom, top) or +v (right, left). A link says that side e of chart c is side e' of chart c'
// with t' = t (or t' = n−1−t when `reversed`); links are symmetric and join charts of the same
// size only. Triangles are wound counter-clockwise in (u, v), so the outward normal is along
// ∂P/∂u × ∂P/∂v; every generator here orients its charts that way.
//
// Errors (bad files, impossible sizes) are Expected/Status messages naming the file and the
// place (byte offset for PGM, line for ASCII grids). Memory is bounded before it is allocated:
// a header's size is checked against what the file holds and against kMaxHeightMapSamples.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"

namespace tessera {

// ---- Height maps (a grid of scalar samples) ----

inline constexpr int64_t kMaxHeightMapSamples = int64_t(1) << 26;  // 8193², 256 MiB of floats

// width × height samples, row-major, row 0 first (the top row of an image, north of a DEM).
struct HeightMap {
  int width = 0;
  int height = 0;
  std::vector<float> values;
  // Horizontal distance between samples in the file's units (ESRI grids), or 0 when the values
  // are normalized to [0, 1] and unitless (PGM, the generator).
  double cell_size = 0;

  float at(int x, int y) const { return values[size_t(y) * size_t(width) + size_t(x)]; }
};

// True for n = 2^m + 1 with m ≥ 1 (3, 5, 9, …, 513, 1025, …).
bool isPowerOfTwoPlusOne(int64_t n);

// Diamond-square fractal terrain on a size × size grid (size = 2^m + 1), values normalized to
// [0, 1]. Each step's displacement is amplitude · r with r ∈ [−1, 1) hashed from (seed, x, y), so
// the map depends on the seed only; the amplitude is multiplied by `roughness` (0 < roughness
// < 1; larger is rougher) at every halving of the step. Error for a bad size or roughness.
Expected<HeightMap> diamondSquare(int size, uint64_t seed, double roughness = 0.55);

// Bilinear resampling onto width × height samples spanning the same extent (corner samples
// map onto corner samples). The input must have at least one sample.
HeightMap resampleHeightMap(const HeightMap& map, int width, int height);

// Binary PGM ("P5"): magic, width, height, maxval (1 … 65535) as ASCII decimals separated by
// whitespace, '#' comments to the end of a line allowed between them, one whitespace byte,
// then width·height samples of one byte (maxval < 256) or two big-endian bytes. Values are
// returned divided by maxval. A sample above maxval, a truncated raster, a bad header or more
// than `max_samples` samples is an error naming `name` and the byte offset. Bytes after the
// raster are ignored (netpbm allows several images in one file; the first is read).
Expected<HeightMap> readPgm(std::span<const uint8_t> data, const std::string& name,
                            int64_t max_samples = kMaxHeightMapSamples);
Expected<HeightMap> readPgmFile(const std::string& path,
                                int64_t max_samples = kMaxHeightMapSamples);
// The inverse: values clamped to [0, 1], rounded to maxval (1 … 65535) steps.
std::vector<uint8_t> encodePgm(const HeightMap& map, int maxval = 65535);

// ESRI ASCII grid (a regular-grid DEM): header lines `ncols N`, `nrows N`, `xllcorner X` (or
// xllcenter), `yllcorner Y` (or yllcenter), `cellsize C`, optionally `NODATA_value V`, in any
// order and any case, then nrows · ncols numbers, north row first. Values are kept in the
// file's units; NODATA samples take the lowest valid value. cell_size is set. Errors name
// `name` and the line.
Expected<HeightMap> readAsciiGrid(std::span<const uint8_t> data, const std::string& name,
                                  int64_t max_samples = kMaxHeightMapSamples);
// A height-map file by its contents: "P5" → PGM, a line starting "ncols" (any case) → ASCII
// grid; anything else is an error naming the file.
Expected<HeightMap> readHeightMapFile(const std::string& path,
                                      int64_t max_samples = kMaxHeightMapSamples);

// ---- Geometry images ----

inline constexpr int kMaxChartSize = 8193;                     // 2^13 + 1 samples per side
inline constexpr int64_t kMaxAtlasSamples = int64_t(1) << 26;  // all charts together
inline constexpr int kMaxCharts = 65535;

enum ChartSide : uint8_t { kSideBottom = 0, kSideRight = 1, kSideTop = 2, kSideLeft = 3 };

struct ChartLink {
  int32_t chart = -1;  // -1: the side is on the atlas border
  uint8_t side = 0;    // ChartSide of the other chart
  bool reversed = false;
  bool linked() const { return chart >= 0; }
  friend bool operator==(const ChartLink&, const ChartLink&) = default;
};

struct Chart {
  int size = 0;                  // samples per side, 2^m + 1
  std::vector<Vec3f> positions;  // size², sample (u, v) at v·size + u
  std::vector<Vec3f> normals;    // size² unit normals, or empty (then computed from positions)
};

// Several charts, possibly of several models, and how their sides join.
struct GeometryImage {
  std::vector<Chart> charts;
  std::vector<std::array<ChartLink, 4>> links;  // per chart, per side; empty = no links

  size_t sampleCount() const;
};

// Checks sizes (2^m + 1 in [3, kMaxChartSize]; all charts ≤ kMaxAtlasSamples samples), array
// lengths, finite positions, and links (in range, symmetric, same size on both sides, no side
// linked to itself). The error names the chart and side.
Status validateGeometryImage(const GeometryImage& image);

// Unit normals ∂P/∂u × ∂P/∂v by central differences (one-sided on the border); a zero cross
// product gives (0, 0, 0) there.
void computeChartNormals(Chart& chart);

// Links every pair of sides (of the same chart or two charts of equal size) whose samples
// coincide within `tolerance`, forwards or reversed. Sides already linked are kept. Error when a
// side matches several others (a degenerate side).
Status linkChartsByPosition(GeometryImage& image, float tolerance);

// One atlas of several models (the seed packs "multiple models into a single LOD atlas"):
// their charts sorted by size, largest first (stable), with the links renumbered.
GeometryImage mergeGeometryImages(std::span<const GeometryImage> parts);

// A chart from a surface sampled at s, t ∈ [0, 1] (s along u, t along v): `surface` returns the
// position and unit normal there.
using ParametricSurface = std::function<void(double s, double t, Vec3f& position, Vec3f& normal)>;
Expected<Chart> sampleChart(int size, const ParametricSurface& surface);

// A height field as one chart: x = (u − (n−1)/2)·spacing, z = ((n−1)/2 − v)·spacing,
// y = value · height_scale (rows of the map run towards −z, so +y is the outward normal).
// The map must be square with side 2^m + 1.
struct HeightFieldOptions {
  double spacing = 1;
  double height_scale = 1;
};
Expected<GeometryImage> heightFieldImage(const HeightMap& map, const HeightFieldOptions& options);

// The terrain the CLI and the benchmark use. With `heightmap` empty: diamondSquare(size, seed,
// roughness); else the file (PGM or ASCII grid) resampled to size × size when its dimensions
// differ. Spacing 1 per cell for generated and PGM maps, heights scaled by height_scale (0:
// 0.15 · (size − 1)); an ASCII grid keeps its cellsize (stretched by the resampling) and its
// heights in file units. Errors name the file.
struct TerrainOptions {
  int size = 513;
  uint64_t seed = 1;
  double roughness = 0.55;
  std::string heightmap;
  double height_scale = 0;
};
Expected<GeometryImage> makeTerrain(const TerrainOptions& options);

// A sphere of `radius` as six charts of size × size samples, one per cube face, projected
// equi-angularly (a = tan(π/4 · (2s − 1))), linked along the twelve cube edges. Closed, genus 0.
Expected<GeometryImage> makeCubeSphere(int size, float radius);

// A torus about the y axis (major radius R, minor r < R) as `around` × `tube` charts of size ×
// size samples, θ = 2π(a + s)/around about the axis and φ = 2π(b + t)/tube around the tube,
// linked periodically (1 × 1 is a single chart linked to itself). Closed, genus 1.
Expected<GeometryImage> makeTorus(int size, float major_radius, float minor_radius, int around,
                                  int tube);

}  // namespace tessera
