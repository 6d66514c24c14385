// tessera info FILE… — per mesh: format, counts, bounding box, boundary loops, components,
// manifold/closed/orientable, Euler characteristic, genus, non-manifold counts.
// With --json, one JSON object per file per line, with exactly the keys of issue 2.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "command.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/topology.h"

namespace tessera::cli {
namespace {

struct InfoOptions {
  std::vector<std::string> files;
  bool json = false;
  bool strict = false;
};

nlohmann::ordered_json toJson(const std::string& file, const io::MeshDocument& doc,
                              const TopologyReport& t, const Aabb& box) {
  // Shortest decimal that reads back as the same float (0.8506508, not 0.8506507873535156).
  auto num = [](float f) { return std::stod(fmt::format("{}", f)); };
  auto vec = [&](const Vec3f& v) { return nlohmann::json::array({num(v.x), num(v.y), num(v.z)}); };
  nlohmann::ordered_json j;
  j["file"] = file;
  j["format"] = io::formatName(doc.format);
  j["vertices"] = t.vertices;
  j["unreferenced_vertices"] = t.unreferenced_vertices;
  j["edges"] = t.edges;
  j["faces"] = t.faces;
  j["triangles"] = t.triangles;
  j["boundary_edges"] = t.boundary_edges;
  j["boundary_loops"] = t.boundary_loops;
  j["components"] = t.components;
  j["nonmanifold_edges"] = t.nonmanifold_edges;
  j["nonmanifold_vertices"] = t.nonmanifold_vertices;
  j["manifold"] = t.manifold;
  j["closed"] = t.closed;
  j["orientable"] = t.orientable;
  j["euler"] = t.euler;
  if (t.genus >= 0)
    j["genus"] = t.genus;
  else
    j["genus"] = nullptr;  // not defined (see topology.h)
  j["bbox_min"] = box.isEmpty() ? nlohmann::json(nullptr) : vec(box.min);
  j["bbox_max"] = box.isEmpty() ? nlohmann::json(nullptr) : vec(box.max);
  return j;
}

void printText(const std::string& file, const io::MeshDocument& doc, const TopologyReport& t,
               const Aabb& box) {
  auto yes = [](bool b) { return b ? "yes" : "no"; };
  fmt::print("{}\n", file);
  fmt::print("  format        {}\n", io::formatName(doc.format));
  fmt::print("  vertices      {} ({} unreferenced)\n", t.vertices, t.unreferenced_vertices);
  fmt::print("  edges         {} ({} on the boundary)\n", t.edges, t.boundary_edges);
  fmt::print("  faces         {} ({} triangles)\n", t.faces, t.triangles);
  if (!box.isEmpty())
    fmt::print("  bounding box  [{}, {}, {}] .. [{}, {}, {}]\n", box.min.x, box.min.y, box.min.z,
               box.max.x, box.max.y, box.max.z);
  fmt::print("  components    {}\n", t.components);
  fmt::print("  boundary      {} loops\n", t.boundary_loops);
  fmt::print("  manifold      {} ({} non-manifold edges, {} non-manifold vertices)\n",
             yes(t.manifold), t.nonmanifold_edges, t.nonmanifold_vertices);
  fmt::print("  closed        {}\n", yes(t.closed));
  fmt::print("  orientable    {}\n", yes(t.orientable));
  fmt::print("  euler         {}\n", t.euler);
  if (t.genus >= 0)
    fmt::print("  genus         {}\n", t.genus);
  else
    fmt::print("  genus         not defined (non-orientable or non-manifold)\n");
  if (doc.nonfinite_values) fmt::print("  non-finite    {} coordinates\n", doc.nonfinite_values);
}

int run(const InfoOptions& o) {
  int status = kExitOk;
  for (const std::string& file : o.files) {
    io::ReadOptions ro;
    ro.strict = o.strict;
    auto doc = io::readMesh(file, ro);
    if (!doc) {
      fmt::print(stderr, "tessera info: {}\n", doc.error());
      status = kExitBadInput;
      continue;
    }
    for (const std::string& w : doc->warnings) fmt::print(stderr, "tessera info: warning: {}\n", w);
    auto flattened = io::flattenDocument(*doc);
    if (!flattened) {
      fmt::print(stderr, "tessera info: {}\n", flattened.error());
      status = kExitBadInput;
      continue;
    }
    const io::MeshDocument& flat = *flattened;
    TopologyReport t = analyzeTopology(flat.mesh);
    Aabb box = referencedBoundingBox(flat.mesh);
    if (o.json)
      fmt::print("{}\n", toJson(file, flat, t, box).dump());
    else
      printText(file, flat, t, box);
    std::fflush(stdout);
  }
  return status;
}

}  // namespace

Action addInfo(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Print topology and counts of mesh files");
  sub->add_option("files", o->files, "Mesh files (OFF, OBJ, STL, PLY, glTF/GLB, VRML)")->required();
  sub->add_flag("--json", o->json, "One JSON object per file, one per line");
  sub->add_flag("--strict", o->strict, "Reject files with NaN/Inf coordinates");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
