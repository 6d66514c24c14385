// Discrete level of detail from the decimator — seed 002 §18 ("Discrete Level of Detail":
// several representations of one object, a switch chosen by the distance of the LOD centre
// from the eye; "artists generate these, takes time" — here the decimator does).
//
// addDecimatedLod decimates a mesh to each requested fraction of its triangles, measures each
// level's Hausdorff distance e_i to the full mesh (tessera/lod/mesh_distance.h), and adds a LOD
// node whose child i is level i. The ranges follow from the errors: level i is good from the
// distance at which e_i spans `pixel_error` pixels, d_i = e_i / (pixel_error · pixel_angle),
// pixel_angle = 2 tan(fovy / 2) / image_height (the world size of a pixel at unit distance), to
// d_{i+1}; level 0 (full detail) from 0, the last level to infinity. Levels whose error is not
// above the previous level's are dropped (they would never be chosen).
#pragma once

#include <vector>

#include "tessera/core/error.h"
#include "tessera/scene/scene.h"

namespace tessera {

struct DecimatedLodOptions {
  std::vector<double> ratios{0.5, 0.25, 0.1, 0.03};  // of the triangles, decreasing, in (0, 1)
  double pixel_error = 1.0;
  double fovy_radians = 0.6981317;  // 40°, tessera render's default
  int image_height = 720;
  float hysteresis = 0;  // passed to the LOD node
};

struct DecimatedLod {
  NodeId lod;                     // the LOD node
  std::vector<NodeId> levels;     // its geometry children, full detail first
  std::vector<size_t> triangles;  // per level
  std::vector<double> errors;     // per level, measured Hausdorff distance (0 for level 0)
};

// Errors: a bad ratio list or option, a mesh the decimator or the metric refuses, the Scene's
// own errors (bad parent, material).
Expected<DecimatedLod> addDecimatedLod(Scene& scene, NodeId parent, const TriangleMesh& mesh,
                                       MaterialHandle material,
                                       const DecimatedLodOptions& options = {},
                                       const Transform& local = {});

}  // namespace tessera
