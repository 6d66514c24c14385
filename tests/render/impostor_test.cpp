// Billboard impostors (tessera/render/impostor.h, seed 002 §18): the object rendered into a
// texture with a transparent background and drawn as a camera-facing quad with alpha cutout
// covers the same pixels as the object itself — checked against a render of the mesh from far
// away (nearly orthographic), with a shape whose mirror image would not match (a cone pointing
// along +x), and from a second direction.
#include "tessera/render/impostor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tessera/mesh/generators.h"
#include "tessera/render/renderer.h"

namespace tessera {
namespace {

TriangleMesh sidewaysCone() {
  TriangleMesh m = *coneWithRadius(1.0f, 3.0f, 48, 4, true);
  for (Vec3f& p : m.positions) p = Vec3f{p.z, p.y, -p.x};  // axis z → x: apex to one side
  for (Vec3f& n : m.normals) n = Vec3f{n.z, n.y, -n.x};
  return m;
}

Image renderFrom(Scene& scene, const Vec3f& eye) {
  Camera camera = Camera::perspective(0.05f, 1.0f, 1.0f, 1000.0f);
  camera.setImageSize(200, 200);
  camera.lookAt(eye, {0, 0, 0}, {0, 1, 0});
  Renderer renderer;
  Image out;
  EXPECT_TRUE(renderer.render(scene, camera, RenderOptions{}, out));
  return out;
}

bool covered(const Image& im, size_t i) {
  return !(im.pixels[i] == 255 && im.pixels[i + 1] == 255 && im.pixels[i + 2] == 255);
}

TEST(Impostor, CoversTheSamePixelsAsTheObject) {
  TriangleMesh mesh = sidewaysCone();
  for (Vec3f dir : {Vec3f{0, 0, -1}, normalize(Vec3f{1, 0.3f, -1})}) {
    const Vec3f eye = dir * -150.0f;  // looking along dir at the origin
    Scene object;
    ASSERT_TRUE(object.addGeometry(object.root(), object.addMesh(mesh), MaterialHandle{}));
    Image a = renderFrom(object, eye);

    ImpostorOptions o;
    o.size = 256;
    o.view_dir = dir;
    auto imp = renderImpostor(mesh, Material{}, o);
    ASSERT_TRUE(imp) << imp.status().message();
    // The texture is transparent outside the object.
    size_t opaque = 0;
    for (size_t i = 3; i < imp->image.pixels.size(); i += 4) opaque += imp->image.pixels[i] == 255;
    EXPECT_GT(opaque, 1000u);
    EXPECT_LT(opaque, imp->image.pixels.size() / 4 / 2);
    Scene billboard;
    ASSERT_TRUE(addImpostor(billboard, billboard.root(), *imp));
    Image b = renderFrom(billboard, eye);

    size_t cov = 0, differ = 0;
    for (size_t i = 0; i + 2 < a.pixels.size(); i += size_t(a.channels)) {
      cov += covered(a, i);
      differ += covered(a, i) != covered(b, i);
    }
    SCOPED_TRACE(dir.x);
    ASSERT_GT(cov, 2000u);
    // About one pixel along the outline (2√(π·cov) long), and far below a mirror image's
    // mismatch (the apex and the base swap sides).
    EXPECT_LE(double(differ), 2.0 * 2 * std::sqrt(M_PI * double(cov)));
  }
}

TEST(Impostor, BadInputsAreErrors) {
  EXPECT_FALSE(renderImpostor(TriangleMesh{}, Material{}));
  ImpostorOptions o;
  o.size = 1;
  EXPECT_FALSE(renderImpostor(sidewaysCone(), Material{}, o));
  o.size = 64;
  o.view_dir = {0, 1, 0};  // parallel to up
  EXPECT_FALSE(renderImpostor(sidewaysCone(), Material{}, o));
}

}  // namespace
}  // namespace tessera
