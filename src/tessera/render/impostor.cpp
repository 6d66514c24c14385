// Billboard impostors — seed 002 §18 (see impostor.h).
#include "tessera/render/impostor.h"

#include <cmath>

#include "tessera/render/renderer.h"

namespace tessera {

Expected<Impostor> renderImpostor(const TriangleMesh& mesh, const Material& material,
                                  const ImpostorOptions& options) {
  if (mesh.triangleCount() == 0) return Status::error("impostor: the mesh has no triangles");
  if (options.size < 2 || options.size > 4096)
    return Status::errorf("impostor: size {} is not in 2..4096", options.size);
  const Vec3f d = normalize(options.view_dir);
  if (!(lengthSquared(options.view_dir) > 0) || length(cross(d, normalize(options.up))) < 1e-4f)
    return Status::error("impostor: view_dir is zero or parallel to up");

  Scene scene;
  MeshHandle h = scene.addMesh(mesh);
  Material m = material;
  m.texture = TextureHandle{};  // the object's own texture is not this scene's
  auto mat = scene.addMaterial(m);
  if (!mat) return mat.status();
  if (auto g = scene.addGeometry(scene.root(), h, *mat); !g) return g.status();

  const Sphere& s = scene.mesh(h).model_sphere;
  const float r = std::max(s.radius, 1e-20f);
  Camera camera = Camera::orthographic(-r, r, -r, r, 0.5f * r, 3.5f * r);
  camera.setImageSize(options.size, options.size);
  camera.lookAt(s.center - d * (2 * r), s.center, options.up);
  RenderOptions ro;
  ro.raster.background = {0, 0, 0};
  ro.raster.background_alpha = 0;
  Impostor out;
  Renderer renderer;
  if (Status st = renderer.render(scene, camera, ro, out.image); !st) return st;
  out.center = s.center;
  out.half_size = r;
  return out;
}

Expected<NodeId> addImpostor(Scene& scene, NodeId parent, const Impostor& impostor,
                             const Transform& local) {
  const float h = impostor.half_size;
  TriangleMesh quad;
  quad.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  quad.normals.assign(4, Vec3f{0, 0, 1});
  // Image row 0 is the top: v = 0 at +y. Image x runs along the camera's L axis, which a
  // screen-aligned billboard's +x opposes (its frame is [right, up, −view]): u = 1 at −x.
  quad.uvs = {{1, 1}, {0, 1}, {0, 0}, {1, 0}};
  quad.addTriangle(0, 1, 2);
  quad.addTriangle(0, 2, 3);
  Material m;
  m.base_color = {1, 1, 1, 1};
  m.texture = scene.addTexture(impostor.image);
  m.alpha_cutout = true;
  auto mat = scene.addMaterial(m);
  if (!mat) return mat.status();
  Transform at = local;
  at.translation = local.applyPoint(impostor.center);
  auto billboard = scene.addBillboard(parent, BillboardParams{}, at);
  if (!billboard) return billboard.status();
  auto g = scene.addGeometry(*billboard, scene.addMesh(std::move(quad)), *mat);
  if (!g) return g.status();
  return *billboard;
}

}  // namespace tessera
