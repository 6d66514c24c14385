// tessera lod SUBCOMMAND — level of detail from the command line.
//
// tessera lod terrain: view-dependent refinement of a height field over a P-quadtree — seed 001
// §4.2 (P-quadtree build), §5.1 (LOD selection, per node and in parallel), §5.2 (triangulation);
// src/tessera/lod/pquadtree.h. Builds the terrain (diamond-square, or --heightmap FILE: a binary
// PGM or ESRI ASCII grid, resampled to --size), selects the nodes for the camera, triangulates
// them and reports
//   {"nodes_total", "nodes_selected", "select_ms", "triangulate_ms", "triangles"} (--json)
// where nodes_selected counts the drawn nodes (after normal-cone culling) and the times are the
// median of --repeat K runs after one warm-up run. -o writes the mesh (PLY, OFF, OBJ or STL).
//
// Camera: --eye/--target/--up/--fovy as `tessera render`, image size --image WxH (default
// 1280x720; --size is the height field's side, 2^m + 1). Without --eye the camera looks across
// the terrain from above: eye c + (0, 0.35 W, 0.75 W), target c + (0, 0, −0.15 W) for a terrain
// of width W centred at c, the view `tessera render --terrain` and bench/terrain_bench.cpp use.
// The selection depends on the eye, the field of view and the image height only (the seed's
// screen-space error test has no frustum test); target and up are checked and otherwise unused.
//
// Exit 1 for a bad height-map file (the message names it), 2 for bad flags (--size not 2^m + 1).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "command.h"
#include "tessera/core/parallel.h"
#include "tessera/lod/polyline.h"
#include "tessera/lod/pquadtree.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/raster/pipeline.h"  // kMaxImageSide
#include "tessera/render/framing.h"

namespace tessera::cli {
namespace {

constexpr int kMaxTerrainSize = 4097;

struct TerrainCliOptions {
  int size = 513;
  uint64_t seed = 1;
  std::string heightmap;
  std::vector<float> eye, target, up;
  float fovy = kDefaultFovYDegrees;
  std::string image = "1280x720";
  double pixel_error = 1;
  bool no_cone_cull = false;
  int threads = 0;
  int repeat = 5;
  std::string output;
  bool json = false;
};

Vec3f vec3(const std::vector<float>& v, const char* name) {
  if (v.size() != 3) throw UsageError{fmt::format("{}: expected x,y,z", name)};
  for (float c : v)
    if (!std::isfinite(c)) throw UsageError{fmt::format("{}: {} is not finite", name, c)};
  return {v[0], v[1], v[2]};
}

std::pair<int, int> parseImage(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
    throw UsageError{fmt::format("--image wants WxH with sides 1..{} (e.g. 1280x720), not '{}'",
                                 kMaxImageSide, text)};
  return {w, h};
}

int runTerrain(const TerrainCliOptions& o) {
  if (!isPowerOfTwoPlusOne(o.size) || o.size > kMaxTerrainSize)
    throw UsageError{fmt::format("--size must be 2^m + 1 in [3, {}] (e.g. 257, 513, 1025), not {}",
                                 kMaxTerrainSize, o.size)};
  const auto [width, height] = parseImage(o.image);
  if (!o.eye.empty() != !o.target.empty()) throw UsageError{"--eye and --target go together"};
  ThreadLimit limit(o.threads);

  TerrainOptions to;
  to.size = o.size;
  to.seed = o.seed;
  to.heightmap = o.heightmap;
  auto image = makeTerrain(to);
  if (!image) {
    fmt::print(stderr, "tessera lod terrain: {}\n", image.error());
    return kExitBadInput;
  }
  auto built = PQuadtree::build(std::move(*image));
  if (!built) {
    fmt::print(stderr, "tessera lod terrain: {}\n", built.error());
    return kExitBadInput;
  }
  const PQuadtree& tree = *built;

  // The eye: given (checked as a camera would be), or across the terrain from above.
  Aabb box;
  for (size_t s = 0; s < tree.sampleCount(); ++s) box.extend(tree.position(uint32_t(s)));
  const Vec3f c = box.center();
  const float w = std::max(box.extent().x, box.extent().z);
  Vec3f eye = c + Vec3f{0, 0.35f * w, 0.75f * w};
  if (!o.eye.empty()) {
    eye = vec3(o.eye, "--eye");
    const Vec3f up = o.up.empty() ? Vec3f{0, 1, 0} : vec3(o.up, "--up");
    auto cam =
        cameraFromLookAt(eye, vec3(o.target, "--target"), up, o.fovy, width, height, 1.0f, 2.0f);
    if (!cam) throw UsageError{cam.error()};
  }
  auto view = makeLodView({eye.x, eye.y, eye.z}, double(o.fovy) * std::numbers::pi / 180, height,
                          o.pixel_error, !o.no_cone_cull);
  if (!view) throw UsageError{view.error()};

  std::vector<uint8_t> state(tree.nodeCount());
  LodTriangulator triangulator;
  TriangleMesh mesh;
  TriangulateStats stats;
  std::vector<double> select_ms, triangulate_ms;
  using Clock = std::chrono::steady_clock;
  for (int k = 0; k <= o.repeat; ++k) {  // run 0 warms the buffers up
    const auto t0 = Clock::now();
    selectNodes(tree, *view, state);
    const auto t1 = Clock::now();
    stats = triangulator.triangulate(tree, state, mesh);
    const auto t2 = Clock::now();
    if (k == 0) continue;
    select_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    triangulate_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }

  if (!o.output.empty()) {
    if (Status s = io::writeMesh(o.output, toPolygonMesh(mesh)); !s) {
      fmt::print(stderr, "tessera lod terrain: {}\n", s.message());
      return kExitBadInput;
    }
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["nodes_total"] = tree.nodeCount();
    j["nodes_selected"] = stats.nodes;
    j["select_ms"] = median(select_ms);
    j["triangulate_ms"] = median(triangulate_ms);
    j["triangles"] = stats.triangles;
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print(
        "terrain {}x{}: {} nodes, {} selected, {} triangles, {} vertices; select {:.3f} ms, "
        "triangulate {:.3f} ms{}\n",
        o.size, o.size, tree.nodeCount(), stats.nodes, stats.triangles, stats.vertices,
        median(select_ms), median(triangulate_ms), o.output.empty() ? "" : ", wrote " + o.output);
  }
  return kExitOk;
}

std::pair<CLI::App*, Action> addTerrain(CLI::App& lod) {
  auto o = std::make_shared<TerrainCliOptions>();
  CLI::App* sub = lod.add_subcommand(
      "terrain", "Select and triangulate a height field for a camera (P-quadtree, seed 001)");
  sub->add_option("--size", o->size, "Height-field side in samples, 2^m + 1")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "Seed of the diamond-square generator")->capture_default_str();
  sub->add_option("--heightmap", o->heightmap,
                  "Height map file (binary PGM or ESRI ASCII grid), resampled to --size");
  addCameraOptions(*sub, o->eye, o->target, o->up, o->fovy);
  sub->add_option("--image", o->image, "Image size WxH the pixel error refers to")
      ->capture_default_str();
  sub->add_option("--pixel-error", o->pixel_error, "Screen-space error threshold, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--no-cone-cull", o->no_cone_cull, "Keep back-facing nodes (no normal-cone test)");
  sub->add_option("--threads", o->threads, "Threads (0: all)")->check(CLI::Range(0, 1024));
  sub->add_option("--repeat", o->repeat, "Timed runs after one warm-up (the median is shown)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("-o,--output", o->output, "Write the mesh (.ply .off .obj .stl)");
  sub->add_flag("--json", o->json, "Print counts and times as JSON");
  return {sub, [o] { return runTerrain(*o); }};
}

// tessera lod polyline IN.txt --keep N: the seed 002 §18 heap reduction of a polyline file
// (src/tessera/lod/polyline.h: one "x y" or "x y z" point per line, `#` comments, an optional
// first line `open` or `closed`) to N points; the kept points are printed in the same format
// (or written to -o), with --json {"points_in", "points_out", "closed"} on stdout instead.
struct PolylineOptions {
  std::string input, output;
  size_t keep = 0;
  bool json = false;
};

int runPolyline(const PolylineOptions& o) {
  auto r = reducePolylineFile(o.input, o.keep);
  if (!r) {
    fmt::print(stderr, "tessera lod polyline: {}\n", r.status().message());
    return kExitBadInput;
  }
  std::string text = writePolylineText(r->polyline);
  if (!o.output.empty()) {
    std::FILE* f = std::fopen(o.output.c_str(), "wb");
    if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
      if (f) std::fclose(f);
      fmt::print(stderr, "tessera lod polyline: cannot write {}\n", o.output);
      return kExitBadInput;
    }
    std::fclose(f);
  }
  if (o.json)
    fmt::print("{{\"points_in\": {}, \"points_out\": {}, \"closed\": {}}}\n", r->input_points,
               r->polyline.points.size(), r->polyline.closed ? "true" : "false");
  else if (o.output.empty())
    fmt::print("{}", text);
  return kExitOk;
}

std::pair<CLI::App*, Action> addPolylineReduction(CLI::App& lod) {
  auto o = std::make_shared<PolylineOptions>();
  CLI::App* sub = lod.add_subcommand("polyline", "Reduce a polyline to N points (seed 002 §18)");
  sub->add_option("IN", o->input, "Polyline text file: x y [z] per line, optional open/closed")
      ->required();
  sub->add_option("--keep", o->keep, "Points to keep")
      ->required()
      ->check(CLI::Range(size_t(1), size_t(1) << 40));
  sub->add_option("-o,--output", o->output, "Write the kept polyline here (same format)");
  sub->add_flag("--json", o->json, "Print counts as JSON");
  return {sub, [o] { return runPolyline(*o); }};
}

}  // namespace

Action addLod(CLI::App& app) {
  CLI::App* lod =
      app.add_subcommand("lod", "Level of detail: view-dependent terrain refinement, polylines");
  lod->require_subcommand(1);
  std::vector<std::pair<CLI::App*, Action>> subs;
  subs.push_back(addTerrain(*lod));
  subs.push_back(addPolylineReduction(*lod));
  return [subs] {
    for (const auto& [sub, action] : subs)
      if (sub->parsed()) return action();
    return kExitUsage;
  };
}

}  // namespace tessera::cli
