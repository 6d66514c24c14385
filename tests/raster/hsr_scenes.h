// Scenes the hidden-surface tests share (tests/raster/hsr_*_test.cpp, docs/hidden-surface.md):
// the seed 004 analysis table's cases — separate closed objects, intersecting triangles, a
// cyclic overlap, and transparency — each as draw calls, lights and a camera.
#pragma once

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/raster/hsr.h"
#include "tessera/raster/pipeline.h"

namespace tessera::test {

struct HsrTestScene {
  std::string name;
  std::vector<std::unique_ptr<TriangleMesh>> meshes;
  std::vector<DrawCall> calls;
  std::vector<RasterLight> lights;
  Camera camera;

  HsrScene build() const {
    RasterOptions o;
    return buildHsrScene(camera, calls, lights, o).value();
  }
};

inline DrawCall& addMesh(HsrTestScene& s, TriangleMesh mesh, const Transform& world, Vec4f color,
                         CullMode cull = CullMode::kBack) {
  s.meshes.push_back(std::make_unique<TriangleMesh>(std::move(mesh)));
  DrawCall c;
  c.mesh = s.meshes.back().get();
  c.world = world;
  c.material.base_color = color;
  c.material.specular = {0.3f, 0.3f, 0.3f};
  c.material.shininess = 32;
  c.shading = Shading::kFlat;
  c.cull = cull;
  s.calls.push_back(c);
  return s.calls.back();
}

inline Camera hsrCamera(Vec3f eye, Vec3f target, int w, int h, float fov_deg = 40) {
  Camera c = Camera::perspective(fov_deg * std::numbers::pi_v<float> / 180, float(w) / float(h),
                                 0.1f, 100);
  c.lookAt(eye, target, {0, 1, 0});
  c.setImageSize(w, h);
  return c;
}

inline Transform placed(Vec3f at, float scale = 1) {
  return Transform{Mat3f::identity(), scale, at};
}

inline void defaultLights(HsrTestScene& s) {
  RasterLight key;
  key.direction = normalize(Vec3f{-1, -2, -1.5f});
  RasterLight fill;
  fill.direction = normalize(Vec3f{1, -0.5f, 1});
  fill.color = {0.3f, 0.3f, 0.35f};
  s.lights = {key, fill};
}

// Closed, separate objects: the five Platonic solids, a sphere and a torus above a ground slab.
inline HsrTestScene solidsScene(int w = 320, int h = 200) {
  HsrTestScene s;
  s.name = "solids";
  const int symbols[5][2] = {{3, 3}, {4, 3}, {3, 4}, {5, 3}, {3, 5}};
  for (int k = 0; k < 5; ++k) {
    TriangleMesh m = triangulate(platonicSolid(symbols[k][0], symbols[k][1]).value());
    addMesh(s, std::move(m), placed({-4.0f + 2.0f * float(k), 1, 0}, 0.8f),
            {0.3f + 0.15f * float(k), 0.5f, 0.9f - 0.15f * float(k), 1});
  }
  addMesh(s, sphere(0.8f, 24, 12).value(), placed({-1.5f, 1, -2.5f}), {0.9f, 0.3f, 0.3f, 1});
  addMesh(s, torus(0.9f, 0.3f, 32, 12).value(), placed({1.8f, 1, -2.5f}), {0.3f, 0.8f, 0.3f, 1});
  addMesh(s, triangulate(box({-6, -0.2f, -5}, {6, 0, 3}).value()), placed({0, 0, 0}),
          {0.8f, 0.8f, 0.75f, 1});
  defaultLights(s);
  s.camera = hsrCamera({2, 5, 9}, {0, 0.8f, -0.5f}, w, h);
  return s;
}

// Two triangles that pierce each other (no order of whole triangles is right).
inline HsrTestScene intersectingScene(int w = 200, int h = 160) {
  HsrTestScene s;
  s.name = "intersecting";
  TriangleMesh a;
  a.positions = {{-2, -1, 0}, {2, -1, 0}, {0, 2, 0}};
  a.indices = {0, 1, 2};
  TriangleMesh b;
  b.positions = {{-2, 0.5f, -1.5f}, {2, 0.5f, -1.5f}, {0, 0, 1.5f}};
  b.indices = {0, 1, 2};
  addMesh(s, std::move(a), placed({0, 0, 0}), {0.9f, 0.4f, 0.2f, 1}, CullMode::kNone);
  addMesh(s, std::move(b), placed({0, 0, 0}), {0.2f, 0.5f, 0.9f, 1}, CullMode::kNone);
  defaultLights(s);
  s.camera = hsrCamera({0.5f, 1.5f, 6}, {0, 0.3f, 0}, w, h);
  return s;
}

// Three flat bars each lying over the next and under the previous: a cyclic overlap that no
// depth order of whole polygons resolves, though no two bars intersect.
inline HsrTestScene cyclicScene(int w = 200, int h = 200) {
  HsrTestScene s;
  s.name = "cyclic";
  for (int k = 0; k < 3; ++k) {
    const float a = 2 * std::numbers::pi_v<float> * float(k) / 3;
    const Vec3f dir{std::cos(a), std::sin(a), 0}, side{-std::sin(a), std::cos(a), 0};
    // Bar k rises in z from its start (z = 0) to its end (z = 0.6): its end lies over the
    // start of bar k+1.
    const Vec3f p0 = dir * -1.6f + side * 0.6f, p1 = dir * 1.6f + side * 0.6f;
    const Vec3f q0 = p0 + side * 0.5f, q1 = p1 + side * 0.5f;
    TriangleMesh m;
    m.positions = {p0, p1 + Vec3f{0, 0, 0.6f}, q1 + Vec3f{0, 0, 0.6f}, q0};
    m.indices = {0, 1, 2, 0, 2, 3};
    addMesh(s, std::move(m), placed({0, 0, 0}),
            {0.3f + 0.3f * float(k), 0.8f - 0.25f * float(k), 0.4f, 1}, CullMode::kNone);
  }
  defaultLights(s);
  s.camera = hsrCamera({0, 0, 7}, {0, 0, 0}, w, h);
  return s;
}

// The solids with a half-transparent pane in front of them.
inline HsrTestScene transparentScene(int w = 320, int h = 200) {
  HsrTestScene s = solidsScene(w, h);
  s.name = "transparent";
  TriangleMesh pane;
  pane.positions = {{-3, 0.2f, 2}, {1, 0.2f, 2}, {1, 2.5f, 2}, {-3, 2.5f, 2}};
  pane.indices = {0, 1, 2, 0, 2, 3};
  addMesh(s, std::move(pane), placed({0, 0, 0}), {0.2f, 0.4f, 1.0f, 0.5f}, CullMode::kNone);
  return s;
}

}  // namespace tessera::test
