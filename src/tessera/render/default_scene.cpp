// The default scene of `tessera render` — see default_scene.h (seed 000 "Platonic Solids",
// "Basic Primitives"; seed 002 §2 node transforms and lights).
#include "tessera/render/default_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string_view>
#include <tuple>
#include <vector>

#include "tessera/mesh/generators.h"
#include "tessera/mesh/normals.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/render/framing.h"

namespace tessera {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180;
constexpr Vec3f kUp{0, 1, 0};

// Layout (default_scene.h): rows along a = R_y(30°) x, depth along b = R_y(30°) z.
constexpr float kRowYawDegrees = kDefaultYawDegrees;
constexpr float kRowOffset = 1.8f;  // half the distance between the rows
constexpr float kStep = 2.5f;       // between neighbours in the front row
// The back row is further from the eye, so its spacing is stretched by about the ratio of the
// row depths from the default view: the back objects then appear halfway between the front
// ones across the whole picture, not only in the middle.
constexpr float kBackSpread = 1.25f;
constexpr float kGroundSize = 200;
constexpr int kGroundCells = 40;

// Fitting of defaultSceneCamera: fractions of the half-width and half-height the objects use.
constexpr float kFitWidth = 0.88f;
constexpr float kFitHeight = 0.80f;
// Steeper than the automatic 20°: the rows separate, and the view's top edge points below the
// horizon, so the ground fills the picture and its far edge stays out of it.
constexpr float kViewPitchDegrees = 28;

template <typename T>
T must(Expected<T> e) {
  TESSERA_ASSERT(e.hasValue(), e.error().c_str());
  return std::move(e).value();
}

Mat3f rotationX(float degrees) {
  float c = std::cos(degrees * kDegToRad), s = std::sin(degrees * kDegToRad);
  return Mat3f::fromRows({1, 0, 0}, {0, c, -s}, {0, s, c});
}
Mat3f rotationY(float degrees) {
  float c = std::cos(degrees * kDegToRad), s = std::sin(degrees * kDegToRad);
  return Mat3f::fromRows({c, 0, s}, {0, 1, 0}, {-s, 0, c});
}
// The rotation by the smallest angle taking unit `from` to unit `to`; for opposite vectors a
// half turn about any axis perpendicular to them.
Mat3f rotationTaking(const Vec3f& from, const Vec3f& to) {
  Vec3f axis = cross(from, to);
  float c = std::clamp(dot(from, to), -1.0f, 1.0f);
  if (length(axis) < 1e-6f) {
    if (c > 0) return Mat3f::identity();
    axis = std::abs(from.x) < 0.9f ? cross(from, Vec3f{1, 0, 0}) : cross(from, Vec3f{0, 1, 0});
  }
  return Quat<float>::fromAxisAngle(axis, std::acos(c)).toMatrix();
}

// One vertex per distinct (vertex, corner normal) pair, carrying that normal: smooth where the
// corners of a vertex agree, split along creases. A mesh without corner normals keeps its
// vertex normals. Texture coordinates are dropped (the scene is untextured). O(corners log).
TriangleMesh splitByCornerNormals(const TriangleMesh& in) {
  TriangleMesh out;
  if (in.corner_normals.empty()) {
    out.positions = in.positions;
    out.normals = in.normals;
    out.indices = in.indices;
    return out;
  }
  std::map<std::tuple<uint32_t, float, float, float>, uint32_t> index_of;
  out.indices.reserve(in.indices.size());
  for (size_t k = 0; k < in.indices.size(); ++k) {
    uint32_t v = in.indices[k];
    Vec3f n = in.corner_normals[k];
    auto [it, added] = index_of.try_emplace({v, n.x, n.y, n.z}, uint32_t(out.positions.size()));
    if (added) {
      out.positions.push_back(in.positions[v]);
      out.normals.push_back(n);
    }
    out.indices.push_back(it->second);
  }
  return out;
}

// Flat faces: every corner gets its face's normal, the faces are triangulated, and vertices
// are split per face.
TriangleMesh flatShaded(PolygonMesh poly) {
  std::vector<Vec3f> face_normals = faceNormals(poly);
  poly.corner_normals.clear();
  for (size_t f = 0; f < poly.faceCount(); ++f)
    for (uint32_t k = 0; k < poly.faceSize(f); ++k) poly.corner_normals.push_back(face_normals[f]);
  return splitByCornerNormals(triangulate(poly));
}

// The ground: a square grid in y = 0 centred at the origin, normal +y, counter-clockwise from
// above. (Subdivided so per-vertex lighting of the point light varies over it.)
TriangleMesh groundGrid(float size, int cells) {
  TriangleMesh m;
  const int n = cells + 1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.positions.push_back(
          {size * (float(i) / cells - 0.5f), 0, size * (float(j) / cells - 0.5f)});
      m.normals.push_back(kUp);
    }
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      uint32_t a = uint32_t(j * n + i), b = a + 1, c = a + uint32_t(n), d = c + 1;
      // (c − a) × (b − a) = (0, 0, dz) × (dx, 0, 0) = (0, dz·dx, 0): +y.
      m.addTriangle(a, c, b);
      m.addTriangle(b, c, d);
    }
  return m;
}

Material material(Vec3f rgb, float specular, float shininess) {
  return Material{{rgb.x, rgb.y, rgb.z, 1}, {specular, specular, specular}, shininess, {}};
}

// Position on the ground of slot `u` along the rows, in the row `v` (±kRowOffset).
Vec3f rowPosition(float u, float v) {
  Mat3f r = rotationY(kRowYawDegrees);
  return r * Vec3f{u, 0, 0} + r * Vec3f{0, 0, v};
}

// Places a mesh of the given rotation and scale so that it rests on y = 0 at `ground`: the
// translation lifts its lowest rotated vertex onto the ground.
Transform restingOnGround(const TriangleMesh& mesh, const Mat3f& rotation, float scale,
                          const Vec3f& ground) {
  float lowest = INFINITY;
  for (const Vec3f& p : mesh.positions) lowest = std::min(lowest, (rotation * p).y * scale);
  return Transform{rotation, scale, ground - Vec3f{0, lowest, 0}};
}

struct Object {
  std::string_view name;
  TriangleMesh mesh;
  Material material;
  Transform local;
};

std::vector<Object> platonicSolids() {
  struct Spec {
    std::string_view name;
    int p, q;
    float scale, yaw;
    Vec3f color;
    float specular, shininess;
  };
  // Left to right as seen from the default view. Scales even out the apparent sizes (all have
  // circumradius 1 before scaling; a tetrahedron on a face is only 4/3 tall).
  const std::array<Spec, 5> specs{{
      {"tetrahedron", 3, 3, 1.2f, 75, {0.90f, 0.36f, 0.30f}, 0.35f, 32},
      {"cube", 4, 3, 1.15f, 25, {0.95f, 0.70f, 0.25f}, 0.35f, 32},
      {"octahedron", 3, 4, 1.1f, 10, {0.16f, 0.66f, 0.62f}, 0.40f, 48},
      {"dodecahedron", 5, 3, 0.95f, 0, {0.28f, 0.45f, 0.85f}, 0.40f, 48},
      {"icosahedron", 3, 5, 0.95f, 20, {0.62f, 0.40f, 0.80f}, 0.40f, 48},
  }};
  std::vector<Object> objects;
  for (size_t i = 0; i < specs.size(); ++i) {
    const Spec& s = specs[i];
    PolygonMesh poly = must(platonicSolid(s.p, s.q));
    // Rest on face 0: turn its outward normal to −y.
    Vec3f n0 = faceNormals(poly)[0];
    Mat3f rotation = rotationY(kRowYawDegrees + s.yaw) * rotationTaking(n0, Vec3f{0, -1, 0});
    TriangleMesh mesh = flatShaded(std::move(poly));
    Vec3f at = rowPosition(kBackSpread * kStep * (float(i) - 2.25f), -kRowOffset);
    Transform local = restingOnGround(mesh, rotation, s.scale, at);
    objects.push_back({s.name, std::move(mesh), material(s.color, s.specular, s.shininess), local});
  }
  return objects;
}

std::vector<Object> quadrics() {
  const Mat3f z_up = rotationX(-90);   // generator +z → world +y
  const Mat3f z_down = rotationX(90);  // generator +z → world −y (cone apex up)
  const float yaw = kRowYawDegrees;
  auto at = [](int i) { return rowPosition(-1.75f * kStep + kStep * float(i), kRowOffset); };
  std::vector<Object> objects;
  auto add = [&](std::string_view name, TriangleMesh mesh, const Mat3f& rotation, int slot,
                 Vec3f color, float specular, float shininess) {
    Transform local = restingOnGround(mesh, rotation, 1, at(slot));
    objects.push_back({name, std::move(mesh), material(color, specular, shininess), local});
  };
  add("sphere", splitByCornerNormals(must(sphere(0.85f, 64, 32))), rotationY(yaw) * z_up, 0,
      {0.36f, 0.74f, 0.42f}, 0.6f, 80);
  add("cylinder", splitByCornerNormals(must(cylinder(0.62f, 0, 1.6f, 64, 1, true))),
      rotationY(yaw) * z_up, 1, {0.40f, 0.68f, 0.92f}, 0.5f, 64);
  add("cone", splitByCornerNormals(must(coneWithRadius(0.8f, 1.7f, 64, 1, true))),
      rotationY(yaw) * z_down, 2, {0.98f, 0.55f, 0.20f}, 0.45f, 48);
  // The torus stands on its rim, its axis turned 35° away from the view so the hole shows.
  add("torus", splitByCornerNormals(must(torus(0.62f, 0.26f, 64, 32))), rotationY(yaw - 35), 3,
      {0.90f, 0.42f, 0.62f}, 0.6f, 96);
  add("box", flatShaded(must(box({-0.75f, 0, -0.5f}, {0.75f, 0.9f, 0.5f}))), rotationY(yaw - 20), 4,
      {0.64f, 0.78f, 0.28f}, 0.3f, 24);
  return objects;
}

// A rotation whose local +z is the unit `z` (a directional light shines along local −z).
Mat3f frameWithZ(const Vec3f& z) {
  Vec3f x = normalize(cross(kUp, z));
  Vec3f y = cross(z, x);
  return Mat3f::fromColumns(x, y, z);
}

}  // namespace

Scene makeDefaultScene() {
  // Built depth-first, so every add appends to the end of the arrays (no re-layout).
  Scene scene;
  const NodeId root = scene.root();
  MaterialHandle ground_material = must(scene.addMaterial(material({0.82f, 0.82f, 0.80f}, 0, 0)));
  must(scene.addGeometry(root, scene.addMesh(groundGrid(kGroundSize, kGroundCells)),
                         ground_material, {}, "ground"));
  auto addGroup = [&](std::string_view group_name, std::vector<Object> objects) {
    NodeId group = must(scene.addGroup(root, {}, group_name));
    for (Object& o : objects) {
      MaterialHandle m = must(scene.addMaterial(o.material));
      must(scene.addGeometry(group, scene.addMesh(std::move(o.mesh)), m, o.local, o.name));
    }
  };
  addGroup("platonic solids", platonicSolids());
  addGroup("quadrics", quadrics());

  // Directions relative to the default view: right = a, towards the viewer = b.
  const Mat3f view = rotationY(kRowYawDegrees);
  const Vec3f right = view * Vec3f{1, 0, 0}, towards = view * Vec3f{0, 0, 1};
  const Vec3f to_key = normalize(right * -0.6f + kUp * 1.2f + towards * 0.8f);
  NodeId key =
      must(scene.addLight(root, Light{LightType::kDirectional, {1.0f, 0.95f, 0.88f}, 0.85f},
                          Transform{frameWithZ(to_key), 1, to_key * 20.0f}, "key light"));
  NodeId fill = must(scene.addLight(
      root, Light{LightType::kPoint, {0.75f, 0.85f, 1.0f}, 0.5f},
      Transform::fromTranslation(right * 5.0f + kUp * 4.0f + towards * 5.0f), "fill light"));
  Status attached = scene.attachLight(root, key);
  TESSERA_ASSERT(attached.isOk(), attached.message().c_str());
  attached = scene.attachLight(root, fill);
  TESSERA_ASSERT(attached.isOk(), attached.message().c_str());
  scene.update();
  return scene;
}

Expected<Camera> defaultSceneCamera(int width, int height, int frame, int frame_count) {
  if (width < 1 || height < 1)
    return Status::errorf("defaultSceneCamera: image size {}x{}, needs both sides ≥ 1", width,
                          height);
  if (frame_count < 1)
    return Status::errorf("defaultSceneCamera: frame_count = {}, needs ≥ 1", frame_count);
  if (frame < 0 || frame >= frame_count)
    return Status::errorf("defaultSceneCamera: frame = {}, needs 0 ≤ frame < {}", frame,
                          frame_count);
  Scene scene = makeDefaultScene();
  std::vector<Vec3f> points;  // world vertices of the objects
  Aabb objects;
  for (uint32_t i = 0; i < scene.nodeCount(); ++i) {
    NodeId id{i};
    if (!scene.contains(id) || scene.kind(id) != NodeKind::kGeometry) continue;
    if (scene.name(id) == "ground") continue;
    const Transform& world = scene.world(id);
    for (const Vec3f& p : scene.mesh(scene.meshOf(id)).mesh.positions) {
      points.push_back(world.applyPoint(p));
      objects.extend(points.back());
    }
  }

  // Fit: with the target T and the eye T − s·D, a point with (x, y, z) = (L, U, D)·(p − T) is
  // inside the fitted part of the view iff |x| ≤ fx·tx·(z + s) and |y| ≤ fy·ty·(z + s), so s
  // is the largest of |x|/(fx tx) − z and |y|/(fy ty) − z over the points. O(points).
  const float ty = std::tan(0.5f * kDefaultFovYDegrees * kDegToRad);
  const float tx = ty * float(width) / float(height);
  struct View {
    Vec3f d, l, u;
  };
  auto viewAt = [](float yaw_degrees) {
    Vec3f d = -framingEyeDirection(yaw_degrees, kViewPitchDegrees);
    Vec3f l = normalize(cross(d, kUp));
    return View{d, l, cross(l, d)};
  };
  auto fit = [&](const View& v, const Vec3f& target) {
    float s = 0;
    for (const Vec3f& p : points) {
      Vec3f q = p - target;
      float x = dot(v.l, q), y = dot(v.u, q), z = dot(v.d, q);
      s = std::max({s, std::abs(x) / (kFitWidth * tx) - z, std::abs(y) / (kFitHeight * ty) - z});
    }
    return s;
  };
  const View still = viewAt(kDefaultYawDegrees);
  Vec3f target = objects.center();
  float s = 0;
  if (frame_count == 1) {
    // The still view: fit, then move T so the projected extent is centred (a lateral shift of
    // the target by m·s at depth s moves the image by m), and fit again.
    for (int iteration = 0; iteration < 4; ++iteration) {
      s = fit(still, target);
      float x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
      for (const Vec3f& p : points) {
        Vec3f q = p - target;
        float z = dot(still.d, q) + s;
        x0 = std::min(x0, dot(still.l, q) / z);
        x1 = std::max(x1, dot(still.l, q) / z);
        y0 = std::min(y0, dot(still.u, q) / z);
        y1 = std::max(y1, dot(still.u, q) / z);
      }
      target = target + (still.l * (0.5f * (x0 + x1)) + still.u * (0.5f * (y0 + y1))) * s;
    }
    s = fit(still, target);
    return cameraFromLookAt(target - still.d * s, target, kUp, kDefaultFovYDegrees, width, height,
                            std::nullopt, std::nullopt, scene.worldSphere(scene.root()));
  }
  // A turntable pivots about the vertical through the objects' centre at one distance, the
  // largest fit over 72 directions 5° apart (and this frame's), so nothing leaves the view.
  const float yaw = kDefaultYawDegrees + 360.0f * float(frame) / float(frame_count);
  s = fit(viewAt(yaw), target);
  for (int k = 0; k < 72; ++k) s = std::max(s, fit(viewAt(5.0f * float(k)), target));
  const View v = viewAt(yaw);
  Vec3f eye = target - v.d * s;
  return cameraFromLookAt(eye, target, kUp, kDefaultFovYDegrees, width, height, std::nullopt,
                          std::nullopt, scene.worldSphere(scene.root()));
}

}  // namespace tessera
