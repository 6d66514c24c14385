// glTF 2.0 node hierarchies → Scene (not from the seeds: the scene graph is seed 002 §2 and
// seed 000 "Scene graphs"; glTF is the interchange format people have such graphs in).
//
// The file is read by tessera::io::readGltf (which validates accessors and rejects cycles and
// missing nodes; its messages name the file). Each glTF node becomes a group node with its
// local transform; each mesh primitive (document part) it instances becomes a geometry child
// of that group. A part becomes one mesh resource (its faces and the vertices they use,
// triangulated) shared by every node that instances it, and a glTF material one Material with
// its base colour. A file without nodes gives one geometry node per part under the root.
//
// Transforms. Scene nodes hold only similarities ⟨sR∣T⟩ (uniform scale). glTF TRS and matrix
// transforms may hold non-uniform scale, shear or a mirror. Every node's world matrix
// W = [A t] is split into a similarity S = ⟨sR∣t⟩ — s = |det A|^(1/3), R by Gram–Schmidt on
// A's columns (the third negated when det A < 0) — and a residual B = (sR)⁻¹A, so W = S·B.
// The group's local transform is S_parent⁻¹ ∘ S. When B is the identity (max |B − I| ≤ 1e-4,
// the usual case) the shared meshes are used as they are; otherwise, with bake_non_similarity,
// B is baked into copies of that node's meshes (positions by B, normals by B⁻ᵀ renormalized,
// winding reversed when det B < 0), and without it the import fails naming the node. Children
// are unaffected either way: their transforms compose with S and their own residuals are
// computed from their world matrices. A singular matrix (det A = 0) is an error naming the
// node.
//
// Cameras. A node's perspective camera becomes a camera child of its group (looking down the
// node's −z, +y up, as in glTF): yfov, aspectRatio (the default 1 when the file leaves it to
// the viewport), znear, and zfar (1e6·znear when the file gives an infinite far plane). A
// non-similarity residual of the node does not apply to its camera. Orthographic cameras are
// skipped (camera nodes are perspective; the renderer takes an orthographic Camera directly).
// Textures: a material's base colour texture named by a file URI is read through
// options.read.load_resource (beside the file for importGltfFile), decoded (PNG/JPEG) and
// attached to the material; an unreadable one is an error naming it. Images embedded in
// buffers and data: URIs are not decoded (the material keeps its base colour).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "tessera/core/error.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/scene/scene.h"

namespace tessera {

struct GltfImportOptions {
  // Bake non-uniform scale, shear and mirrors into per-node mesh copies (true), or reject
  // such a node with an error naming it (false).
  bool bake_non_similarity = true;
  io::ReadOptions read;  // passed to readGltf (external buffers need load_resource)
};

// Imports a .gltf or .glb held in memory; `name` is the file name for messages.
Expected<Scene> importGltf(std::span<const uint8_t> data, const std::string& name,
                           const GltfImportOptions& options = {});
// Reads the file (external buffers relative to it) and imports it.
Expected<Scene> importGltfFile(const std::string& path, GltfImportOptions options = {});
// The same from a document readGltf returned (name for messages).
Expected<Scene> importDocument(const io::MeshDocument& doc, const std::string& name,
                               const GltfImportOptions& options = {});

}  // namespace tessera
