// Loading anything `tessera scene` and `tessera render` accept as a scene: a .tsc binary scene
// (by its magic, whatever the name), a .json scene description, a glTF/GLB node hierarchy, or
// any mesh file (flattened, triangulated, and put under the root as one geometry node).
#pragma once

#include <string>

#include "tessera/core/error.h"
#include "tessera/mesh/polygon_mesh.h"
#include "tessera/scene/scene.h"

namespace tessera::cli {

struct Loaded {
  Scene scene;
  std::string format;  // "tsc", "json", "gltf", "mesh"
};

// Errors name the file. With `for_rendering` a mesh file without normals gets smooth vertex
// normals, and its triangles and vertices are reordered for the post-transform cache and for
// fetch locality (mesh/vertex_cache.h); the image is the same up to the order of equal-depth
// fragments.
Expected<Loaded> loadAny(const std::string& path, bool for_rendering = false);

// Any mesh file `info` reads, flattened and triangulated (errors name the file).
Expected<TriangleMesh> loadTriangleMesh(const std::string& path);

}  // namespace tessera::cli
