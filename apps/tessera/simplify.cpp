// tessera simplify IN OUT (--ratio R | --triangles N | --error E) — edge-collapse decimation
// (tessera/lod/decimate.h, seed 002 §19) of any mesh file; polygons are triangulated first.
//
//   --ratio R          keep this fraction of the triangles (0 < R ≤ 1)
//   --triangles N      keep at most N triangles
//   --error E          stop before the first collapse whose error exceeds E (object units)
//                      (several of these: it stops at whichever comes first)
//   --lock-boundary    never move or remove a boundary vertex (default: boundary quadrics)
//   --placement optimal|endpoint, --max-angle DEG (the fold look-ahead, default 75)
//   --measure          also measure the Hausdorff distance between IN and OUT (sampled,
//                      tessera/lod/mesh_distance.h) and print it
//   --json             {"triangles_in", "triangles_out", "ms", "max_error"} (+ "hausdorff",
//                      "hausdorff_bound" with --measure); ms is the decimation alone
// OUT is written with positions only (normals, uv and colours are not carried over).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <optional>

#include "command.h"
#include "tessera/lod/decimate.h"
#include "tessera/lod/mesh_distance.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/triangulate.h"

namespace tessera::cli {
namespace {

struct SimplifyOptions {
  std::string input, output;
  std::optional<double> ratio;
  std::optional<size_t> triangles;
  std::optional<double> error;
  bool lock_boundary = false;
  std::string placement = "optimal";
  double max_angle = 75;
  bool measure = false;
  bool json = false;
};

int run(const SimplifyOptions& o) {
  if (!o.ratio && !o.triangles && !o.error)
    throw UsageError{"wants a target: --ratio R, --triangles N or --error E"};
  if (o.ratio && !(*o.ratio > 0 && *o.ratio <= 1))
    throw UsageError{fmt::format("--ratio wants a fraction in (0, 1], not {}", *o.ratio)};
  if (o.error && !(*o.error >= 0))
    throw UsageError{fmt::format("--error wants a distance ≥ 0, not {}", *o.error)};
  if (!(o.max_angle > 0 && o.max_angle <= 180))
    throw UsageError{fmt::format("--max-angle wants degrees in (0, 180], not {}", o.max_angle)};
  io::Format out_format = io::formatFromExtension(o.output);
  if (out_format == io::Format::kUnknown || out_format == io::Format::kGltf ||
      out_format == io::Format::kGlb || out_format == io::Format::kVrml)
    throw UsageError{fmt::format(
        "cannot write '{}': the output must end in .off, .obj, .stl or .ply", o.output)};

  auto doc = io::readMesh(o.input);
  if (!doc) {
    fmt::print(stderr, "tessera simplify: {}\n", doc.error());
    return kExitBadInput;
  }
  auto flat = io::flattenDocument(*doc);
  if (!flat) {
    fmt::print(stderr, "tessera simplify: {}\n", flat.error());
    return kExitBadInput;
  }
  TriangleMesh mesh = triangulate(flat->mesh);

  DecimateOptions d;
  d.lock_boundary = o.lock_boundary;
  d.placement = o.placement == "endpoint" ? Placement::kEndpoint : Placement::kOptimal;
  d.max_normal_angle = o.max_angle;
  if (o.error) d.max_error = *o.error;
  size_t target = 0;
  if (o.ratio) target = size_t(std::floor(*o.ratio * double(mesh.triangleCount())));
  if (o.triangles) target = std::max(target, *o.triangles);
  d.target_triangles = target;

  auto t0 = std::chrono::steady_clock::now();
  auto result = decimate(mesh, d);
  double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!result) {
    fmt::print(stderr, "tessera simplify: {}: {}\n", o.input, result.status().message());
    return kExitBadInput;
  }
  std::optional<MeshDistance> measured;
  if (o.measure) {
    auto m = meshDistance(mesh, result->mesh);
    if (!m) {
      fmt::print(stderr, "tessera simplify: measuring {}: {}\n", o.input, m.status().message());
      return kExitBadInput;
    }
    measured = *m;
  }
  if (Status s = io::writeMesh(o.output, toPolygonMesh(result->mesh)); !s) {
    fmt::print(stderr, "tessera simplify: {}\n", s.message());
    return kExitBadInput;
  }
  const DecimateStats& st = result->stats;
  if (o.json) {
    std::string extra;
    if (measured)
      extra =
          fmt::format(", \"hausdorff\": {:.9g}, \"hausdorff_bound\": {:.9g}", measured->hausdorff,
                      std::max(measured->a_to_b.error_bound, measured->b_to_a.error_bound));
    fmt::print(
        "{{\"triangles_in\": {}, \"triangles_out\": {}, \"ms\": {:.3f}, \"max_error\": "
        "{:.9g}{}}}\n",
        mesh.triangleCount(), st.triangles_out, ms, st.max_error, extra);
  } else {
    fmt::print("{} → {} triangles in {:.1f} ms, max error {:.6g}", mesh.triangleCount(),
               st.triangles_out, ms, st.max_error);
    if (measured) fmt::print(", Hausdorff {:.6g}", measured->hausdorff);
    fmt::print("\n");
  }
  return kExitOk;
}

}  // namespace

Action addSimplify(CLI::App& app) {
  auto o = std::make_shared<SimplifyOptions>();
  CLI::App* sub =
      app.add_subcommand("simplify", "Decimate a mesh by edge collapses (quadric error)");
  sub->add_option("IN", o->input, "Input mesh (OFF, OBJ, STL, PLY, glTF/GLB, VRML)")->required();
  sub->add_option("OUT", o->output, "Output mesh (.off .obj .stl .ply)")->required();
  sub->add_option("--ratio", o->ratio, "Keep this fraction of the triangles, in (0, 1]");
  sub->add_option("--triangles", o->triangles, "Keep at most N triangles");
  sub->add_option("--error", o->error, "Stop before a collapse of error > E (object units)");
  sub->add_flag("--lock-boundary", o->lock_boundary, "Never move or remove boundary vertices");
  sub->add_option("--placement", o->placement, "Where a collapsed vertex goes")
      ->check(CLI::IsMember({"optimal", "endpoint"}));
  sub->add_option("--max-angle", o->max_angle,
                  "The look-ahead: no triangle turns by more than DEG (default 75)");
  sub->add_flag("--measure", o->measure, "Measure the Hausdorff distance of OUT to IN");
  sub->add_flag("--json", o->json, "Print the statistics as JSON");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
