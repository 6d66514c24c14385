// tessera scene FILE — loads a scene (.tsc binary, .json description, glTF/GLB node hierarchy)
// or any mesh file (which becomes a root with one geometry node) and prints the hierarchy
// summary of seed 002 §2–4's scene graph: nodes by kind, depth, triangles (instanced total and
// unique), world bounds after Scene::update(). --json prints it as one JSON object on one line;
// --save OUT.tsc also writes the binary scene (seed 002 §7 streaming).
//
// Which loader: .tsc by its magic whatever the name; then by extension: .json → JSON scene,
// .gltf/.glb → glTF import (the node hierarchy, not flattened); anything else → mesh readers.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "scene_loader.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/scene/gltf_import.h"
#include "tessera/scene/json_scene.h"
#include "tessera/scene/scene.h"
#include "tessera/scene/stream.h"

namespace tessera::cli {
namespace {

struct SceneOptions {
  std::string file;
  std::string save;
  bool json = false;
};

constexpr std::array<const char*, 7> kKindNames = {"group",     "geometry", "switch", "lod",
                                                   "billboard", "light",    "camera"};

struct Summary {
  size_t nodes = 0;
  std::array<size_t, 7> by_kind{};
  uint32_t depth = 0;  // edges on the longest root → node path (a lone root has depth 0)
  size_t meshes_used = 0;
  uint64_t triangles = 0;         // Σ over geometry nodes (instances)
  uint64_t unique_triangles = 0;  // Σ over the distinct meshes those nodes use
  Aabb box;
  Sphere sphere;
};

Summary summarize(Scene& scene) {
  scene.update(0);
  SceneArrays a = scene.arrays();
  Summary s;
  s.nodes = a.size();
  std::vector<uint32_t> depth(a.size(), 0);
  std::vector<bool> mesh_seen(scene.meshCount(), false);
  for (uint32_t slot = 0; slot < a.size(); ++slot) {
    if (a.parent[slot] != kNoSlot) depth[slot] = depth[a.parent[slot]] + 1;  // pre-order
    s.depth = std::max(s.depth, depth[slot]);
    s.by_kind[size_t(a.kind[slot])] += 1;
    if (a.kind[slot] != NodeKind::kGeometry) continue;
    MeshHandle h = scene.meshOf(a.id[slot]);
    uint64_t tris = scene.mesh(h).mesh.indices.size() / 3;
    s.triangles += tris;
    if (!mesh_seen[h.index]) {
      mesh_seen[h.index] = true;
      s.unique_triangles += tris;
      s.meshes_used += 1;
    }
  }
  s.box = a.world_box[0];
  s.sphere = a.world_sphere[0];
  return s;
}

// Shortest decimal that reads back as the same float (as `tessera info`).
double num(float f) {
  return std::stod(fmt::format("{}", f));
}

nlohmann::ordered_json toJson(const std::string& file, const Loaded& l, const Summary& s) {
  auto vec = [](const Vec3f& v) { return nlohmann::json::array({num(v.x), num(v.y), num(v.z)}); };
  nlohmann::ordered_json j;
  j["file"] = file;
  j["format"] = l.format;
  j["nodes"] = s.nodes;
  nlohmann::ordered_json kinds;
  for (size_t k = 0; k < kKindNames.size(); ++k) kinds[kKindNames[k]] = s.by_kind[k];
  j["by_kind"] = kinds;
  j["depth"] = s.depth;
  j["meshes"] = l.scene.meshCount();
  j["materials"] = l.scene.materialCount();
  j["textures"] = l.scene.textureCount();
  j["triangles"] = s.triangles;
  j["unique_triangles"] = s.unique_triangles;
  bool empty = s.box.isEmpty();
  j["bbox_min"] = empty ? nlohmann::json(nullptr) : vec(s.box.min);
  j["bbox_max"] = empty ? nlohmann::json(nullptr) : vec(s.box.max);
  j["sphere_center"] = s.sphere.isEmpty() ? nlohmann::json(nullptr) : vec(s.sphere.center);
  j["sphere_radius"] =
      s.sphere.isEmpty() ? nlohmann::json(nullptr) : nlohmann::json(num(s.sphere.radius));
  return j;
}

void printText(const std::string& file, const Loaded& l, const Summary& s) {
  fmt::print("{}\n", file);
  fmt::print("  format        {}\n", l.format);
  std::string kinds;
  for (size_t k = 0; k < kKindNames.size(); ++k)
    if (s.by_kind[k])
      kinds += fmt::format("{}{} {}", kinds.empty() ? "" : ", ", s.by_kind[k], kKindNames[k]);
  fmt::print("  nodes         {} ({})\n", s.nodes, kinds);
  fmt::print("  depth         {}\n", s.depth);
  fmt::print("  resources     {} meshes ({} used), {} materials, {} textures\n",
             l.scene.meshCount(), s.meshes_used, l.scene.materialCount(), l.scene.textureCount());
  fmt::print("  triangles     {} instanced, {} unique\n", s.triangles, s.unique_triangles);
  if (!s.box.isEmpty()) {
    fmt::print("  world box     [{}, {}, {}] .. [{}, {}, {}]\n", s.box.min.x, s.box.min.y,
               s.box.min.z, s.box.max.x, s.box.max.y, s.box.max.z);
    fmt::print("  world sphere  centre [{}, {}, {}], radius {}\n", s.sphere.center.x,
               s.sphere.center.y, s.sphere.center.z, s.sphere.radius);
  } else {
    fmt::print("  world bounds  empty (no geometry)\n");
  }
}

int run(const SceneOptions& o) {
  auto loaded = loadAny(o.file);
  if (!loaded) {
    fmt::print(stderr, "tessera scene: {}\n", loaded.status().message());
    return kExitBadInput;
  }
  Summary s = summarize(loaded->scene);
  if (o.json)
    fmt::print("{}\n", toJson(o.file, *loaded, s).dump());
  else
    printText(o.file, *loaded, s);
  std::fflush(stdout);
  if (!o.save.empty()) {
    Status st = saveSceneFile(o.save, loaded->scene);
    if (!st) {
      fmt::print(stderr, "tessera scene: {}\n", st.message());
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace

Action addScene(CLI::App& app) {
  auto o = std::make_shared<SceneOptions>();
  CLI::App* sub = app.add_subcommand(
      "scene", "Print the hierarchy summary of a scene (.tsc, .json, glTF) or mesh file");
  sub->add_option("file", o->file, "Scene (.tsc, .json, .gltf/.glb) or mesh file")->required();
  sub->add_flag("--json", o->json, "One JSON object on one line");
  sub->add_option("--save", o->save, "Also write the scene as binary .tsc to this path");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
