// A JSON scene description for people — seed 000 "Scene graphs" (a tree of transforms over
// shared geometry) and seed 002 §2–4 (node kinds, render state, controllers); the binary
// counterpart is stream.h (seed 002 §7). The schema is in docs/scene-format.md; in short:
//
//   { "materials": { "red": { "base_color": [1,0,0], "specular": [1,1,1], "shininess": 32,
//                              "texture": "checker.png" } },
//     "camera": { "eye": [0,2,8], "target": [0,0,0], "up": [0,1,0], "fov": 60,
//                 "near": 0.1, "far": 100, "aspect": 1.5 },
//     "nodes": [ { "name": "ball", "type": "geometry",
//                  "transform": { "translation": [0,1,0],
//                                 "rotation": { "axis": [0,1,0], "degrees": 30 },
//                                 "scale": 2 },
//                  "mesh": { "generate": "sphere", "radius": 1 },   // or "mesh": "bunny.ply"
//                  "material": "red",
//                  "state": { "wireframe": true, "cull": "none", "lights": ["sun"] },
//                  "controllers": [ { "type": "rotation", "axis": [0,1,0],
//                                     "degrees_per_second": 90 } ],
//                  "children": [] } ] }
//
// "nodes" are the root's children. Node types: group (default), geometry, switch ("active"),
// lod ("center", "ranges": [[near, far], ...], "hysteresis"), billboard ("mode": "screen" or
// "axis", "axis"), light ("light": {"type": "directional" | "point", "color", "intensity"}),
// camera ("camera": {"fov" degrees, "aspect", "near", "far"}). The top-level "camera" adds a
// camera node named "camera" under the root, placed by eye/target/up.
//
// Geometry: a mesh file path relative to the JSON file's directory (read with io::readMesh,
// node hierarchies flattened, polygons triangulated), or a generator object: "platonic"
// ("schlafli": [p, q]), "sphere" (radius, slices, stacks), "geodesic" (radius, subdivisions),
// "torus" (major, minor, major_segments, minor_segments), "box" (min, max), "cylinder"
// (radius, height, slices, stacks), "cone" (radius, height, slices, stacks). Two nodes naming
// the same file, or equal generator objects, share one mesh resource (instancing).
//
// Errors name the file and the JSON pointer of the bad field, then what was expected and what
// was found: "scene.json: /nodes/3/transform/scale: expected a positive number, got -2".
// Unknown fields are errors too (they are usually typos).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "tessera/core/error.h"
#include "tessera/scene/scene.h"

namespace tessera {

struct JsonSceneOptions {
  // Directory mesh and texture paths are relative to (loadJsonSceneFile sets the file's).
  std::string directory;
  // When false every mesh or texture path is refused with an error naming it (fuzzing, and
  // descriptions from untrusted sources). Generators still work.
  bool allow_files = true;
  // Upper bound on the vertices one generator may make (a description never makes the
  // library allocate without bound).
  uint64_t max_generated_vertices = uint64_t(1) << 22;
  // Deepest node nesting accepted.
  int max_depth = 256;
};

// Builds a Scene from JSON text; `name` is used in messages.
Expected<Scene> loadJsonScene(std::string_view text, const std::string& name,
                              const JsonSceneOptions& options = {});
// Reads the file; paths in it are relative to its directory.
Expected<Scene> loadJsonSceneFile(const std::string& path, JsonSceneOptions options = {});

}  // namespace tessera
