// See scene_loader.h.
#include "scene_loader.h"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/normals.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/mesh/vertex_cache.h"
#include "tessera/scene/gltf_import.h"
#include "tessera/scene/json_scene.h"
#include "tessera/scene/stream.h"

namespace tessera::cli {

namespace {

bool endsWith(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(uint8_t(a)) == b; });
}

}  // namespace

Expected<Loaded> loadAny(const std::string& path, bool for_rendering) {
  auto bytes = io::readFileBytes(path);
  if (!bytes) return bytes.status();
  if (isTscData(*bytes)) {
    auto s = loadScene(*bytes, path);
    if (!s) return s.status();
    return Loaded{std::move(*s), "tsc"};
  }
  if (endsWith(path, ".json")) {
    auto s = loadJsonSceneFile(path);
    if (!s) return s.status();
    return Loaded{std::move(*s), "json"};
  }
  if (endsWith(path, ".gltf") || endsWith(path, ".glb")) {
    auto s = importGltfFile(path);
    if (!s) return s.status();
    return Loaded{std::move(*s), "gltf"};
  }
  auto loaded = loadTriangleMesh(path);
  if (!loaded) return loaded.status();
  Loaded l{Scene(), "mesh"};
  TriangleMesh mesh = std::move(*loaded);
  if (for_rendering && mesh.normals.size() != mesh.positions.size()) {
    mesh.normals.assign(mesh.positions.size(), Vec3f{0, 0, 0});
    computeTriangleVertexNormals(mesh.positions, mesh.indices, NormalWeighting::kAngle,
                                 mesh.normals);
  }
  if (for_rendering) {
    // For rendering: triangles in vertex-cache order and vertices in first-use order, so the
    // pipeline's vertex fetches are local (a file's own order is often far from it).
    optimizeVertexCache(mesh);
    optimizeVertexFetch(mesh);
  }
  MeshHandle handle = l.scene.addMesh(std::move(mesh));
  auto node = l.scene.addGeometry(l.scene.root(), handle, {});
  if (!node) return node.status();
  return l;
}

Expected<TriangleMesh> loadTriangleMesh(const std::string& path) {
  auto doc = io::readMesh(path);
  if (!doc) return doc.status();
  auto flat = io::flattenDocument(*doc);
  if (!flat) return flat.status();
  return triangulate(flat->mesh);
}

}  // namespace tessera::cli
