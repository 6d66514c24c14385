// tessera convert IN OUT — reads any supported mesh file and writes OFF, OBJ, STL or PLY (format
// from OUT's extension), optionally welding duplicate positions and triangulating polygons.
#include <fmt/format.h>

#include <optional>

#include "command.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/mesh/weld.h"

namespace tessera::cli {
namespace {

struct ConvertOptions {
  std::vector<std::string> files;  // IN OUT
  std::string input;
  std::string output;
  // `--weld IN OUT` (no EPS): CLI11 hands IN to --weld; it is put back in front of the files.
  std::vector<std::string> taken_by_weld;
  std::string weld_arg;
  std::optional<float> weld;  // set when --weld was given (value 0: bit-identical positions)
  bool triangulate = false;
  bool ascii = false;
  bool strict = false;
  bool quiet = false;
};

int run(ConvertOptions o) {
  o.files.insert(o.files.begin(), o.taken_by_weld.begin(), o.taken_by_weld.end());
  if (o.files.size() != 2)
    throw UsageError{fmt::format("wants two files, IN and OUT; got {}", o.files.size())};
  o.input = o.files[0];
  o.output = o.files[1];
  if (io::formatFromExtension(o.output) == io::Format::kUnknown ||
      io::formatFromExtension(o.output) == io::Format::kGltf ||
      io::formatFromExtension(o.output) == io::Format::kGlb ||
      io::formatFromExtension(o.output) == io::Format::kVrml)
    throw UsageError{fmt::format(
        "cannot write '{}': the output must end in .off, .obj, .stl or .ply", o.output)};
  if (o.weld && !(*o.weld >= 0))
    throw UsageError{fmt::format("--weld wants a distance ≥ 0, not {}", *o.weld)};
  io::ReadOptions ro;
  ro.strict = o.strict;
  auto doc = io::readMesh(o.input, ro);
  if (!doc) {
    fmt::print(stderr, "tessera convert: {}\n", doc.error());
    return kExitBadInput;
  }
  for (const std::string& w : doc->warnings)
    fmt::print(stderr, "tessera convert: warning: {}\n", w);
  auto flat = io::flattenDocument(*doc);
  if (!flat) {
    fmt::print(stderr, "tessera convert: {}\n", flat.error());
    return kExitBadInput;
  }
  PolygonMesh mesh = std::move(flat->mesh);
  if (o.weld) {
    WeldStats stats;
    mesh = weld(mesh, *o.weld, &stats);
    if (!o.quiet)
      fmt::print(stderr, "welded {} vertices into {} ({} degenerate faces removed)\n",
                 stats.vertices_before, stats.vertices_after, stats.faces_removed);
  }
  if (o.triangulate) {
    TriangulateStats stats;
    mesh = toPolygonMesh(triangulate(mesh, &stats));
    if (stats.faces_dropped && !o.quiet)
      fmt::print(stderr, "triangulate: dropped {} invalid faces\n", stats.faces_dropped);
  }
  io::WriteOptions wo;
  wo.ascii = o.ascii;
  if (Status s = io::writeMesh(o.output, mesh, wo); !s) {
    fmt::print(stderr, "tessera convert: {}\n", s.message());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

Action addConvert(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* sub = app.add_subcommand("convert", "Convert a mesh file (format from the extension)");
  sub->add_option("IN OUT", o->files,
                  "IN (OFF, OBJ, STL, PLY, glTF/GLB, VRML) and OUT (.off .obj .stl .ply)")
      ->expected(0, 2)
      ->type_name("IN OUT");
  CLI::Option* weld = sub->add_option("--weld", o->weld_arg,
                                      "Merge positions within EPS (default 0: identical positions)")
                          ->expected(0, 1)
                          ->allow_extra_args(false)
                          ->type_name("[EPS]");
  sub->add_flag("--triangulate", o->triangulate, "Split polygons into triangles");
  sub->add_flag("--ascii", o->ascii, "STL/PLY: write ascii instead of binary");
  sub->add_flag("--strict", o->strict, "Reject inputs with NaN/Inf coordinates");
  sub->add_flag("-q,--quiet", o->quiet, "No statistics on stderr");
  return [o, weld] {
    if (weld->count() > 0) {
      float eps = 0;
      if (!o->weld_arg.empty()) {
        char* end = nullptr;
        eps = std::strtof(o->weld_arg.c_str(), &end);
        if (end != o->weld_arg.c_str() + o->weld_arg.size()) {
          eps = 0;  // not a number: it is the IN file (`--weld IN OUT`)
          o->taken_by_weld.push_back(o->weld_arg);
        }
      }
      o->weld = eps;
    }
    return run(*o);
  };
}

}  // namespace tessera::cli
