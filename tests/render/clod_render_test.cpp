// Continuous LOD in the renderer (seed 002 §19 "Dynamic change in LOD"): an instance of a mesh
// added with Scene::addClodMesh is drawn at the level whose error covers at most the pixel
// threshold — more triangles up close, far fewer far away — and its outline stays within about a
// pixel of a render of the full-detail mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "tessera/lod/clod_mesh.h"
#include "tessera/lod/decimate.h"
#include "tessera/mesh/generators.h"
#include "tessera/render/renderer.h"

namespace tessera {
namespace {

struct Rendered {
  Image image;
  FrameStats stats;
};

Rendered renderAt(Scene& scene, float distance) {
  Camera camera = Camera::perspective(0.7f, 4.0f / 3.0f, 0.1f, 1000.0f);
  camera.setImageSize(320, 240);
  camera.lookAt({0, 0, distance}, {0, 0, 0}, {0, 1, 0});
  Renderer renderer;
  Rendered r;
  EXPECT_TRUE(renderer.render(scene, camera, RenderOptions{}, r.image, &r.stats));
  return r;
}

Scene sceneWith(const TriangleMesh& mesh, std::shared_ptr<const CollapseSequence> clod) {
  Scene scene;
  MeshHandle h = clod ? *scene.addClodMesh(clod, 1.0f) : scene.addMesh(mesh);
  EXPECT_TRUE(scene.addGeometry(scene.root(), h, MaterialHandle{}));
  return scene;
}

bool background(const Image& im, size_t i) {
  return im.pixels[i] == 255 && im.pixels[i + 1] == 255 && im.pixels[i + 2] == 255;
}

// Pixels covered in one image and not in the other. The level bounds the geometric error, not
// the shading (a coarse level with the full mesh's normals shades differently), so coverage is
// what one pixel of error promises: the outline moves by at most about a pixel.
size_t coverageDifference(const Image& a, const Image& b) {
  size_t n = 0;
  for (size_t i = 0; i + 2 < a.pixels.size(); i += size_t(a.channels))
    n += background(a, i) != background(b, i);
  return n;
}

TEST(ClodRender, FewerTrianglesFarAwaySameOutline) {
  TriangleMesh sphere = *geodesicSphere(1.0f, 5);  // 20 480 triangles
  DecimateOptions o;
  o.record_collapses = true;
  o.target_triangles = 20;
  auto result = decimate(sphere, o);
  ASSERT_TRUE(result) << result.status().message();
  ASSERT_TRUE(measureClodErrors(sphere, result->sequence));
  auto seq = std::make_shared<const CollapseSequence>(result->sequence);
  TriangleMesh full;
  full.positions = seq->positions;
  full.normals = seq->normals;
  full.indices = seq->indices;

  size_t dropped_near = 0, dropped_far = 0;
  for (float distance : {1.6f, 30.0f}) {
    Scene lod_scene = sceneWith(full, seq);
    Scene plain_scene = sceneWith(full, nullptr);
    Rendered lod = renderAt(lod_scene, distance);
    Rendered plain = renderAt(plain_scene, distance);
    SCOPED_TRACE(distance);
    EXPECT_EQ(lod.stats.clod_instances, 1u);
    EXPECT_EQ(plain.stats.clod_instances, 0u);
    size_t covered = 0;
    for (size_t i = 0; i < plain.image.pixels.size(); i += size_t(plain.image.channels))
      covered += !background(plain.image, i);
    ASSERT_GT(covered, 100u);
    // The outline of a disc of `covered` pixels is 2√(π covered) long; one pixel of error
    // moves it by at most a pixel.
    EXPECT_LE(double(coverageDifference(lod.image, plain.image)),
              1.5 * 2 * std::sqrt(M_PI * double(covered)));
    (distance > 10 ? dropped_far : dropped_near) = lod.stats.clod_triangles_dropped;
  }
  EXPECT_GT(dropped_far, sphere.triangleCount() * 9 / 10);  // far: under a tenth is drawn
  EXPECT_LT(dropped_near, dropped_far);
  EXPECT_GT(dropped_near, 0u);  // even near, 20k triangles are more than 1 px needs
}

TEST(ClodRender, BadPixelErrorIsAnError) {
  Scene scene;
  auto seq = std::make_shared<const CollapseSequence>();
  EXPECT_FALSE(scene.addClodMesh(seq, 1.0f));
  EXPECT_FALSE(scene.addClodMesh(nullptr, 1.0f));
}

}  // namespace
}  // namespace tessera
