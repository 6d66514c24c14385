// Loading anything `tessera scene` and `tessera render` accept as a scene: a .tsc binary scene
// (by its magic, whatever the name), a .json scene description, a glTF/GLB node hierarchy, or
// any mesh file (flattened, triangulated, and put under the root as one geometry node).
#pragma once

#include <string>

#include "tessera/core/error.h"
#include "tessera/scene/scene.h"

namespace tessera::cli {

struct Loaded {
  Scene scene;
  std::string format;  // "tsc", "json", "gltf", "mesh"
};

// Errors name the file. A mesh file without normals gets smooth vertex normals when
// `add_normals` is set (for rendering).
Expected<Loaded> loadAny(const std::string& path, bool add_normals = false);

}  // namespace tessera::cli
