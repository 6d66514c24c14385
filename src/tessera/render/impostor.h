// Billboards as impostors — seed 002 §18 ("Sprites/Billboards: 2D representations of 3D objects
// … rectangles with alpha blended textures … always face the camera"): the object is rendered
// once by the rasterizer into a texture with a transparent background, and drawn far away as
// one camera-facing quad whose texels of alpha < 0.5 are cut out.
//
// renderImpostor: an orthographic camera fitted to the mesh's bounding sphere (centre c, radius
// r), looking along `view_dir` from c − 2r·view_dir, square image `size` pixels on a side; the
// mesh shaded with `material` under the scene's default lights. addImpostor: the image as a
// texture, a material with alpha cutout, and a 2r × 2r quad centred on c under a screen-aligned
// billboard node, so from any distance the quad covers what the mesh's silhouette would (exactly
// when seen along view_dir with an orthographic camera; closely in perspective once the object
// is small on screen).
#pragma once

#include "tessera/core/error.h"
#include "tessera/core/image.h"
#include "tessera/scene/scene.h"

namespace tessera {

struct ImpostorOptions {
  int size = 256;            // image side, pixels
  Vec3f view_dir{0, 0, -1};  // the direction the impostor shows the object from (model space)
  Vec3f up{0, 1, 0};         // up hint, not parallel to view_dir
};

struct Impostor {
  Image image;          // RGBA, alpha 0 where the object is not
  Vec3f center{};       // model space
  float half_size = 0;  // the quad's half side: the bounding sphere's radius
};

// Errors: an empty mesh, a size outside 2..4096, a view_dir that is zero or parallel to up.
Expected<Impostor> renderImpostor(const TriangleMesh& mesh, const Material& material,
                                  const ImpostorOptions& options = {});

// Adds the impostor under `parent`: billboard node (screen aligned) → geometry (the quad).
// Returns the billboard node.
Expected<NodeId> addImpostor(Scene& scene, NodeId parent, const Impostor& impostor,
                             const Transform& local = {});

}  // namespace tessera
