// glTF 2.0 node hierarchies → Scene. Not from the seeds (the scene graph it fills is seed 002
// §2 / seed 000 "Scene graphs"); the transform split W = S·B is derived in gltf_import.h.
#include "tessera/scene/gltf_import.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "tessera/core/image.h"
#include "tessera/core/quat.h"
#include "tessera/mesh/triangulate.h"

namespace tessera {
namespace {

// The faces of one part and the vertices they use, renumbered in first-use order.
PolygonMesh extractPart(const PolygonMesh& m, const io::MeshPart& part) {
  PolygonMesh out;
  std::vector<uint32_t> remap(m.positions.size(), UINT32_MAX);
  auto vertex = [&](uint32_t v) {
    if (remap[v] == UINT32_MAX) {
      remap[v] = uint32_t(out.positions.size());
      out.positions.push_back(m.positions[v]);
      if (!m.normals.empty()) out.normals.push_back(m.normals[v]);
      if (!m.uvs.empty()) out.uvs.push_back(m.uvs[v]);
      if (!m.colors.empty()) out.colors.push_back(m.colors[v]);
    }
    return remap[v];
  };
  std::vector<uint32_t> face;
  for (uint32_t f = part.first_face; f < part.first_face + part.face_count; ++f) {
    face.clear();
    for (uint32_t k = m.offsets[f]; k < m.offsets[f + 1]; ++k) {
      face.push_back(vertex(m.indices[k]));
      if (!m.corner_normals.empty()) out.corner_normals.push_back(m.corner_normals[k]);
      if (!m.corner_uvs.empty()) out.corner_uvs.push_back(m.corner_uvs[k]);
    }
    out.addFace(face);
    if (!m.face_colors.empty()) out.face_colors.push_back(m.face_colors[f]);
  }
  return out;
}

// B applied to a mesh: positions by B, normals by B⁻ᵀ (renormalized), winding reversed when B
// mirrors so that outward stays outward.
TriangleMesh bake(TriangleMesh m, const Mat3f& b) {
  Mat3f nt = transpose(*inverse(b));
  for (auto& p : m.positions) p = b * p;
  for (auto& n : m.normals) n = normalize(nt * n);
  for (auto& n : m.corner_normals) n = normalize(nt * n);
  if (determinant(b) < 0) {
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      std::swap(m.indices[t + 1], m.indices[t + 2]);
      if (!m.corner_normals.empty()) std::swap(m.corner_normals[t + 1], m.corner_normals[t + 2]);
      if (!m.corner_uvs.empty()) std::swap(m.corner_uvs[t + 1], m.corner_uvs[t + 2]);
    }
  }
  return m;
}

struct Split {
  Transformd similarity;  // S = ⟨sR∣t⟩
  Mat3d residual;         // B = (sR)⁻¹ A
};

// W = S·B as derived in the header. nullopt when A is singular.
std::optional<Split> split(const Mat4d& w) {
  Mat3d a = w.upper3();
  double det = determinant(a);
  if (!std::isfinite(det) || std::abs(det) < 1e-18) return std::nullopt;
  Vec3d c0 = a.column(0), c1 = a.column(1);
  Vec3d e0 = normalize(c0);
  Vec3d e1 = normalize(c1 - e0 * dot(e0, c1));
  Vec3d e2 = cross(e0, e1);
  if (lengthSquared(e1) < 1e-24) return std::nullopt;
  Split s;
  s.similarity.rotation = Mat3d::fromColumns(e0, e1, e2);
  s.similarity.scale = std::cbrt(std::abs(det));
  s.similarity.translation = {w[0][3], w[1][3], w[2][3]};
  // B = (1/s) Rᵀ A; with det A < 0 the mirror stays in B (R is a proper rotation).
  s.residual = transpose(s.similarity.rotation) * a;
  for (int r = 0; r < 3; ++r) s.residual[r] = s.residual[r] * (1 / s.similarity.scale);
  return s;
}

bool isIdentity(const Mat3d& b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(b[r][c] - (r == c ? 1.0 : 0.0)) > 1e-4) return false;
  return true;
}

Mat4d toDouble(const Mat4f& m) {
  Mat4d d;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d[r][c] = m[r][c];
  return d;
}

// The float similarity for a Scene node; the rotation re-orthonormalized through a quaternion
// so setLocal's orthonormality check always holds after the double → float rounding.
Transform toFloat(const Transformd& t) {
  Transform f;
  Quatd q = Quatd::fromMatrix(t.rotation);
  Mat3d r = q.toMatrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.rotation[i][j] = float(r[i][j]);
  f.scale = float(t.scale);
  f.translation = {float(t.translation.x), float(t.translation.y), float(t.translation.z)};
  return f;
}

}  // namespace

namespace {
// A glTF perspective camera without zfar has an infinite far plane; camera nodes hold a finite
// one, this many times znear (the depth mapping keeps ~1e-6 relative precision there).
constexpr float kInfiniteFarFactor = 1e6f;
}  // namespace

Expected<Scene> importDocument(const io::MeshDocument& doc, const std::string& name,
                               const GltfImportOptions& options) {
  Scene scene;
  std::vector<MaterialHandle> materials;
  std::map<std::string, TextureHandle> textures;  // by URI: one decode per image file
  for (const auto& m : doc.materials) {
    Material mat;
    mat.base_color = m.base_color;
    // Base colour textures named by a file URI, read through the document's resource loader
    // (beside the .gltf for importGltfFile). Images embedded in buffers or data: URIs are
    // not decoded (the material keeps its base colour).
    const std::string& uri = m.base_color_texture;
    if (!uri.empty() && uri.rfind("data:", 0) != 0 && options.read.load_resource) {
      auto it = textures.find(uri);
      if (it == textures.end()) {
        auto bytes = options.read.load_resource(uri);
        if (!bytes)
          return Status::errorf("{}: material \"{}\": texture \"{}\": {}", name, m.name, uri,
                                bytes.error());
        auto image = decodeImage(bytes->data(), bytes->size(), uri);
        if (!image) return Status::errorf("{}: material \"{}\": {}", name, m.name, image.error());
        it = textures.emplace(uri, scene.addTexture(std::move(*image))).first;
      }
      mat.texture = it->second;
    }
    auto h = scene.addMaterial(mat);
    if (!h) return Status::errorf("{}: material \"{}\": {}", name, m.name, h.error());
    materials.push_back(*h);
  }
  std::vector<io::MeshPart> parts = doc.parts;
  if (parts.empty()) parts.push_back({"mesh", 0, uint32_t(doc.mesh.faceCount()), -1});
  std::vector<std::optional<TriangleMesh>> part_mesh(parts.size());
  std::vector<MeshHandle> part_handle(parts.size());
  auto partMesh = [&](size_t p) -> const TriangleMesh& {
    if (!part_mesh[p]) part_mesh[p] = triangulate(extractPart(doc.mesh, parts[p]));
    return *part_mesh[p];
  };
  auto sharedHandle = [&](size_t p) {
    if (!part_handle[p].valid()) part_handle[p] = scene.addMesh(partMesh(p));
    return part_handle[p];
  };
  auto material = [&](size_t p) {
    int32_t m = parts[p].material;
    return m >= 0 && size_t(m) < materials.size() ? materials[size_t(m)] : MaterialHandle{};
  };
  auto partName = [&](size_t p) {
    return parts[p].name.empty() ? fmt::format("part {}", p) : parts[p].name;
  };

  if (doc.nodes.empty()) {
    for (size_t p = 0; p < parts.size(); ++p) {
      auto id = scene.addGeometry(scene.root(), sharedHandle(p), material(p), {}, partName(p));
      if (!id) return Status::errorf("{}: part {}: {}", name, p, id.error());
    }
    return scene;
  }

  const size_t n = doc.nodes.size();
  std::vector<Mat4d> world(n);
  std::vector<Transformd> sim(n);
  std::vector<NodeId> ids(n);
  for (size_t i = 0; i < n; ++i) {
    const io::DocumentNode& dn = doc.nodes[i];
    const std::string label =
        dn.name.empty() ? fmt::format("node {}", i) : fmt::format("node {} \"{}\"", i, dn.name);
    if (dn.parent >= int32_t(i))
      return Status::errorf("{}: {}: parent {} is not before it (nodes must be in pre-order)", name,
                            label, dn.parent);
    Mat4d local = toDouble(dn.local);
    if (local[3][0] != 0 || local[3][1] != 0 || local[3][2] != 0 || local[3][3] != 1)
      return Status::errorf("{}: {}: the matrix is not affine (last row is not 0 0 0 1)", name,
                            label);
    world[i] = dn.parent < 0 ? local : world[size_t(dn.parent)] * local;
    auto s = split(world[i]);
    if (!s) return Status::errorf("{}: {}: the transform is singular (det = 0)", name, label);
    sim[i] = s->similarity;
    const bool similar = isIdentity(s->residual);
    if (!similar && !options.bake_non_similarity) {
      return Status::errorf(
          "{}: {}: the transform has non-uniform scale, shear or a mirror, "
          "which a scene node cannot hold (import with baking to copy it "
          "into the node's meshes)",
          name, label);
    }
    Transformd local_sim = dn.parent < 0 ? sim[i] : sim[size_t(dn.parent)].inverse() * sim[i];
    NodeId parent = dn.parent < 0 ? scene.root() : ids[size_t(dn.parent)];
    auto g = scene.addGroup(parent, toFloat(local_sim), dn.name);
    if (!g) return Status::errorf("{}: {}: {}", name, label, g.error());
    ids[i] = *g;
    Mat3f residual;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) residual[r][c] = float(s->residual[r][c]);
    for (int32_t p : dn.parts) {
      if (p < 0 || size_t(p) >= parts.size())
        return Status::errorf("{}: {}: part {} does not exist", name, label, p);
      MeshHandle mesh =
          similar ? sharedHandle(size_t(p)) : scene.addMesh(bake(partMesh(size_t(p)), residual));
      auto id = scene.addGeometry(*g, mesh, material(size_t(p)), {}, partName(size_t(p)));
      if (!id) return Status::errorf("{}: {}: {}", name, label, id.error());
    }
    if (dn.camera >= 0) {
      if (size_t(dn.camera) >= doc.cameras.size())
        return Status::errorf("{}: {}: camera {} does not exist", name, label, dn.camera);
      const io::DocumentCamera& c = doc.cameras[size_t(dn.camera)];
      if (!c.orthographic) {
        CameraNodeParams params;
        params.fov_y = c.yfov;
        params.aspect = c.aspect > 0 ? c.aspect : params.aspect;
        params.near = c.znear;
        params.far = c.zfar > 0 ? c.zfar : kInfiniteFarFactor * c.znear;
        auto id = scene.addCamera(*g, params, {}, c.name);
        if (!id) return Status::errorf("{}: {}: camera: {}", name, label, id.error());
      }
    }
  }
  return scene;
}

Expected<Scene> importGltf(std::span<const uint8_t> data, const std::string& name,
                           const GltfImportOptions& options) {
  auto doc = io::readGltf(data, name, options.read);
  if (!doc) return doc.status();
  return importDocument(*doc, name, options);
}

Expected<Scene> importGltfFile(const std::string& path, GltfImportOptions options) {
  options.read = io::withLoaderBeside(path, options.read);
  auto doc = io::readGltfFile(path, options.read);
  if (!doc) return doc.status();
  return importDocument(*doc, path, options);
}

}  // namespace tessera
