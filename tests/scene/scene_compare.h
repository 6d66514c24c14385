// Test helpers for the streaming tests: a random scene of every node kind, state and resource
// (fixed seed), and a structural comparison of two scenes that maps handles and node ids
// through a traversal (loaded scenes have their own handle values).
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "tessera/core/quat.h"
#include "tessera/scene/scene.h"

namespace tessera::testing {

inline std::vector<NodeId> preorder(const Scene& s) {
  std::vector<NodeId> out, stack{s.root()};
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    out.push_back(n);
    auto c = s.children(n);
    for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
  }
  return out;
}

inline bool sameBits(float a, float b) {
  return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
}
inline bool sameTransform(const Transform& a, const Transform& b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (!sameBits(a.rotation[r][c], b.rotation[r][c])) return false;
  return sameBits(a.scale, b.scale) && sameBits(a.translation.x, b.translation.x) &&
         sameBits(a.translation.y, b.translation.y) && sameBits(a.translation.z, b.translation.z);
}

// A handle map that must stay a bijection: resource i of `a` is always resource j of `b`.
struct Bijection {
  std::map<uint32_t, uint32_t> ab, ba;
  bool map(uint32_t a, uint32_t b) {
    auto [i, new_a] = ab.emplace(a, b);
    auto [j, new_b] = ba.emplace(b, a);
    return i->second == b && j->second == a && new_a == new_b;
  }
};

inline bool sameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  return a.positions == b.positions && a.normals == b.normals && a.uvs == b.uvs &&
         a.colors == b.colors && a.indices == b.indices && a.face_colors == b.face_colors &&
         a.corner_normals == b.corner_normals && a.corner_uvs == b.corner_uvs;
}

// a and b have the same hierarchy (kinds, names, transforms bit for bit, payloads), the same
// resources shared in the same pattern, the same attached states and controller parameters.
inline ::testing::AssertionResult scenesEqual(const Scene& a, const Scene& b) {
  auto fail = [](const std::string& what) { return ::testing::AssertionFailure() << what; };
  auto na = preorder(a), nb = preorder(b);
  if (na.size() != nb.size())
    return fail("node counts " + std::to_string(na.size()) + " vs " + std::to_string(nb.size()));
  std::map<uint32_t, uint32_t> node_map;
  std::map<uint32_t, size_t> index_a;
  for (size_t i = 0; i < na.size(); ++i) {
    node_map[na[i].value] = nb[i].value;
    index_a[na[i].value] = i;
  }
  Bijection meshes, materials, textures;
  auto texturesMatch = [&](TextureHandle ta, TextureHandle tb) {
    if (ta.valid() != tb.valid()) return false;
    if (!ta.valid()) return true;
    return textures.map(ta.index, tb.index) && a.texture(ta) == b.texture(tb);
  };
  auto materialsMatch = [&](MaterialHandle ma, MaterialHandle mb) {
    if (ma.valid() != mb.valid()) return false;
    if (!ma.valid()) return true;
    const Material &x = a.material(ma), &y = b.material(mb);
    return materials.map(ma.index, mb.index) && x.base_color == y.base_color &&
           x.specular == y.specular && sameBits(x.shininess, y.shininess) &&
           texturesMatch(x.texture, y.texture);
  };
  for (size_t i = 0; i < na.size(); ++i) {
    NodeId x = na[i], y = nb[i];
    const std::string at = "node " + std::to_string(i) + ": ";
    if (a.kind(x) != b.kind(y)) return fail(at + "kind");
    if (a.name(x) != b.name(y)) return fail(at + "name " + a.name(x) + " vs " + b.name(y));
    if (!sameTransform(a.local(x), b.local(y))) return fail(at + "local transform");
    NodeId px = a.parent(x), py = b.parent(y);
    if (px.valid() != py.valid() || (px.valid() && node_map[px.value] != py.value))
      return fail(at + "parent");
    switch (a.kind(x)) {
      case NodeKind::kGeometry:
        if (!meshes.map(a.meshOf(x).index, b.meshOf(y).index) ||
            !sameMesh(a.mesh(a.meshOf(x)).mesh, b.mesh(b.meshOf(y)).mesh))
          return fail(at + "mesh");
        if (!materialsMatch(a.materialOf(x), b.materialOf(y))) return fail(at + "material");
        break;
      case NodeKind::kSwitch:
        if (a.activeChild(x) != b.activeChild(y)) return fail(at + "active child");
        break;
      case NodeKind::kLod:
        if (!(a.lod(x) == b.lod(y))) return fail(at + "lod");
        break;
      case NodeKind::kBillboard:
        if (!(a.billboard(x) == b.billboard(y))) return fail(at + "billboard");
        break;
      case NodeKind::kLight:
        if (!(a.light(x) == b.light(y))) return fail(at + "light");
        break;
      case NodeKind::kCamera:
        if (!(a.camera(x) == b.camera(y))) return fail(at + "camera");
        break;
      case NodeKind::kGroup:
        break;
    }
    const StateAttachments *sa = a.attachments(x), *sb = b.attachments(y);
    uint8_t ma = sa ? sa->mask : 0, mb = sb ? sb->mask : 0;
    if (ma != mb) return fail(at + "state mask");
    if (ma) {
      if (sa->has(StateType::kMaterial) && !materialsMatch(sa->material, sb->material))
        return fail(at + "attached material");
      if (sa->has(StateType::kTexture) && !texturesMatch(sa->texture, sb->texture))
        return fail(at + "attached texture");
      if (sa->lights.size() != sb->lights.size()) return fail(at + "light count");
      for (size_t k = 0; k < sa->lights.size(); ++k)
        if (node_map[sa->lights[k].value] != sb->lights[k].value) return fail(at + "light");
      if (sa->has(StateType::kCullMode) && sa->cull_mode != sb->cull_mode)
        return fail(at + "cull mode");
      if (sa->has(StateType::kDepthTest) && sa->depth_test != sb->depth_test)
        return fail(at + "depth test");
      if (sa->has(StateType::kWireframe) && sa->wireframe != sb->wireframe)
        return fail(at + "wireframe");
      if (sa->has(StateType::kShading) && sa->shading != sb->shading) return fail(at + "shading");
    }
    auto ca = a.controllersOf(x), cb = b.controllersOf(y);
    if (ca.size() != cb.size()) return fail(at + "controller count");
    for (size_t k = 0; k < ca.size(); ++k) {
      auto* ra = dynamic_cast<const RotationController*>(ca[k]);
      auto* rb = dynamic_cast<const RotationController*>(cb[k]);
      if (!ra || !rb) return fail(at + "controller type");
      if (!(ra->axis() == rb->axis()) ||
          !sameBits(ra->radiansPerSecond(), rb->radiansPerSecond()) ||
          !sameTransform(ra->base(), rb->base()))
        return fail(at + "rotation controller parameters");
    }
  }
  return ::testing::AssertionSuccess();
}

// ---- Random scenes ----

struct Rng {
  std::mt19937 gen;
  explicit Rng(uint32_t seed) : gen(seed) {}
  float uniform(float lo, float hi) { return lo + (hi - lo) * float(gen() >> 8) / float(1 << 24); }
  uint32_t below(uint32_t n) { return gen() % n; }
  Vec3f vec(float r) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }
  Transform transform() {
    Vec3f axis = vec(1);
    if (lengthSquared(axis) < 1e-4f) axis = {0, 0, 1};
    return Transform::fromParts(Quatf::fromAxisAngle(axis, uniform(-3, 3)), uniform(0.25f, 4),
                                vec(10));
  }
};

inline TriangleMesh randomMesh(Rng& rng) {
  TriangleMesh m;
  uint32_t v = 3 + rng.below(10);
  for (uint32_t i = 0; i < v; ++i) m.positions.push_back(rng.vec(2));
  uint32_t t = 1 + rng.below(8);
  for (uint32_t i = 0; i < t; ++i) m.addTriangle(rng.below(v), rng.below(v), rng.below(v));
  uint32_t flags = rng.below(64);
  if (flags & 1) m.normals.assign(v, Vec3f{0, 0, 1});
  if (flags & 2)
    for (uint32_t i = 0; i < v; ++i) m.uvs.push_back({rng.uniform(0, 1), rng.uniform(0, 1)});
  if (flags & 4) m.colors.assign(v, Vec4f{1, 0.5f, 0.25f, 1});
  if (flags & 8) m.face_colors.assign(t, Vec4f{0, 1, 0, 1});
  if (flags & 16) m.corner_normals.assign(3 * t, Vec3f{0, 1, 0});
  if (flags & 32) m.corner_uvs.assign(3 * t, Vec2f{0.5f, 0.25f});
  return m;
}

inline Image randomImage(Rng& rng, bool noisy) {
  Image img(1 + int(rng.below(8)), 1 + int(rng.below(8)), 1 + int(rng.below(4)));
  for (auto& p : img.pixels) p = noisy ? uint8_t(rng.below(256)) : uint8_t(77);
  return img;
}

class TestController final : public Controller {
 public:
  bool update(double, Scene&, NodeId) override { return false; }
};

// A random scene: every node kind, shared meshes and materials, textures (noisy ones stay raw,
// flat ones compress as PNG), every state type, lights lighting subtrees, rotation controllers.
inline Scene randomScene(uint32_t seed, int max_nodes = 40) {
  Rng rng(seed);
  Scene s;
  std::vector<TextureHandle> textures;
  for (int i = 0; i < 3; ++i) textures.push_back(s.addTexture(randomImage(rng, i != 1)));
  std::vector<MaterialHandle> materials;
  for (int i = 0; i < 4; ++i) {
    Material m;
    m.base_color = {rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1), 1};
    m.specular = {rng.uniform(0, 1), 0.5f, 0.25f};
    m.shininess = rng.uniform(1, 64);
    if (i % 2) m.texture = textures[rng.below(3)];
    materials.push_back(*s.addMaterial(m));
  }
  std::vector<MeshHandle> meshes;
  for (int i = 0; i < 4; ++i) meshes.push_back(s.addMesh(randomMesh(rng)));
  (void)s.setLocal(s.root(), rng.transform());
  std::vector<NodeId> parents{s.root()};
  std::vector<NodeId> lights;
  int n = 1 + int(rng.below(uint32_t(max_nodes)));
  for (int i = 0; i < n; ++i) {
    NodeId parent = parents[rng.below(uint32_t(parents.size()))];
    std::string name = rng.below(4) == 0 ? std::string() : "n" + std::to_string(rng.below(20));
    Transform t = rng.transform();
    Expected<NodeId> id = Status::error("none");
    switch (rng.below(8)) {
      case 0:
        id = s.addGroup(parent, t, name);
        break;
      case 1:
      case 2:
        id = s.addGeometry(parent, meshes[rng.below(4)],
                           rng.below(5) == 0 ? MaterialHandle{} : materials[rng.below(4)], t, name);
        break;
      case 3:
        id = s.addSwitch(parent, t, name);
        break;
      case 4: {
        LodParams lod;
        lod.center = rng.vec(1);
        lod.hysteresis = rng.uniform(0, 1);
        float d = 0;
        for (uint32_t k = 0, nr = rng.below(4); k < nr; ++k, d += 10)
          lod.ranges.push_back({d, d + 10});
        id = s.addLod(parent, lod, t, name);
        break;
      }
      case 5: {
        BillboardParams b;
        b.mode = rng.below(2) ? BillboardMode::kAxisAligned : BillboardMode::kScreenAligned;
        b.axis = {0, 1, 0};
        id = s.addBillboard(parent, b, t, name);
        break;
      }
      case 6: {
        Light l;
        l.type = rng.below(2) ? LightType::kPoint : LightType::kDirectional;
        l.color = {rng.uniform(0, 1), 1, 0.5f};
        l.intensity = rng.uniform(0, 3);
        id = s.addLight(parent, l, t, name);
        if (id) lights.push_back(*id);
        break;
      }
      default: {
        CameraNodeParams c;
        c.fov_y = rng.uniform(0.5f, 1.5f);
        c.aspect = rng.uniform(0.5f, 2);
        c.near = 0.5f;
        c.far = 500;
        id = s.addCamera(parent, c, t, name);
        break;
      }
    }
    EXPECT_TRUE(id.hasValue()) << id.error();
    if (!id) continue;
    NodeKind k = s.kind(*id);
    if (k != NodeKind::kGeometry && k != NodeKind::kLight && k != NodeKind::kCamera)
      parents.push_back(*id);
    if (rng.below(4) == 0) {
      Vec3f axis = rng.below(2) ? Vec3f{0, 1, 0} : Vec3f{1, 0, 0};
      (void)s.addController(*id, std::make_unique<RotationController>(axis, rng.uniform(-2, 2), t));
    }
  }
  auto all = preorder(s);
  for (NodeId id : all) {
    if (s.kind(id) == NodeKind::kSwitch) {
      uint32_t c = uint32_t(s.children(id).size());
      if (c > 0) {
        EXPECT_TRUE(s.setActiveChild(id, rng.below(c + 1) == c ? kNoSlot : rng.below(c)));
      }
    }
    if (rng.below(3) != 0) continue;
    switch (rng.below(7)) {
      case 0:
        (void)s.attachMaterial(id, materials[rng.below(4)]);
        break;
      case 1:
        (void)s.attachTexture(id, textures[rng.below(3)]);
        break;
      case 2:
        if (!lights.empty()) (void)s.attachLight(id, lights[rng.below(uint32_t(lights.size()))]);
        break;
      case 3:
        (void)s.attachCullMode(id, CullMode(rng.below(3)));
        break;
      case 4:
        (void)s.attachDepthTest(id, rng.below(2));
        break;
      case 5:
        (void)s.attachWireframe(id, rng.below(2));
        break;
      default:
        (void)s.attachShading(id, Shading(rng.below(3)));
        break;
    }
    if (rng.below(2) == 0) (void)s.attachShading(id, Shading::kFlat);
  }
  return s;
}

}  // namespace tessera::testing
