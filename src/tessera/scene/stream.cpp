// Streaming of scene graphs (.tsc) — seed 002 §7 (register / save / load / link with unique
// ids, factories, post-link semantics, top-level objects, byte order); seed 000 "Scene graphs".
// The design is described in stream.h, the byte layout in docs/scene-format.md.
#include "tessera/scene/stream.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string_view>
#include <typeinfo>
#include <unordered_map>

#include "tessera/core/image.h"
#include "tessera/scene/detail/tsc_bytes.h"
#include "tessera/scene/detail/tsc_container.h"

namespace tessera {
namespace {

using detail::ByteReader;
using detail::ByteWriter;
using detail::SectionId;

constexpr uint32_t kNone = 0xFFFFFFFFu;

// Type tags (the seed's RTTI identifiers), fixed forever in version 1.
enum class ControllerType : uint32_t { kRotation = 1 };
enum class TopLevelType : uint8_t { kNode = 1 };
enum class TextureEncoding : uint8_t { kRaw = 0, kPng = 1 };

enum MeshFlags : uint8_t {
  kHasNormals = 1,
  kHasUvs = 2,
  kHasColors = 4,
  kHasFaceColors = 8,
  kHasCornerNormals = 16,
  kHasCornerUvs = 32,
};
constexpr uint8_t kAllMeshFlags = 63;
constexpr uint8_t kAllStateBits = (1 << kStateTypeCount) - 1;
// Decoded textures are refused above this many pixels (a PNG header may claim anything).
constexpr int64_t kMaxTexturePixels = int64_t(1) << 26;

// Minimum record sizes, for checking counts against the bytes left before allocating.
constexpr size_t kTransformBytes = 13 * 4;
constexpr size_t kMinNodeBytes = 1 + 4 + kTransformBytes + 4 + 4 + 4;
constexpr size_t kMinMeshBytes = 1 + 4 + 4;
constexpr size_t kMinTextureBytes = 1 + 4;
constexpr size_t kMaterialBytes = 16 + 12 + 4 + 4;
constexpr size_t kMinStateBytes = 1;
constexpr size_t kMinControllerBytes = 4;

// ---------------------------------------------------------------------------------------------
// Register: one pre-order traversal; every object gets its id in first-reach order.

template <typename Key>
struct IdTable {
  std::vector<Key> items;
  std::unordered_map<uint32_t, uint32_t> ids;  // handle / id value → stream id
  uint32_t add(uint32_t key_value, Key key) {
    auto [it, inserted] = ids.try_emplace(key_value, uint32_t(items.size()));
    if (inserted) items.push_back(key);
    return it->second;
  }
  uint32_t find(uint32_t key_value) const {
    auto it = ids.find(key_value);
    return it == ids.end() ? kNone : it->second;
  }
};

struct Registry {
  std::vector<NodeId> nodes;                          // pre-order
  std::unordered_map<uint32_t, uint32_t> node_index;  // NodeId.value → pre-order index
  std::vector<std::string> strings;
  std::unordered_map<std::string, uint32_t> string_ids;
  IdTable<MeshHandle> meshes;
  IdTable<MaterialHandle> materials;
  IdTable<TextureHandle> textures;
  std::vector<uint32_t> state_nodes;  // pre-order index of each node with attachments
  std::vector<const Controller*> controllers;

  uint32_t string(const std::string& s) {
    auto [it, inserted] = string_ids.try_emplace(s, uint32_t(strings.size()));
    if (inserted) strings.push_back(s);
    return it->second;
  }
};

bool hasAttachments(const StateAttachments* a) {
  if (!a) return false;
  uint8_t mask = a->mask;
  if (a->lights.empty()) mask &= uint8_t(~(1u << int(StateType::kLights)));
  return mask != 0;
}

Registry registerScene(const Scene& scene) {
  Registry reg;
  std::vector<NodeId> stack{scene.root()};
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    reg.node_index.emplace(n.value, uint32_t(reg.nodes.size()));
    reg.nodes.push_back(n);
    auto children = scene.children(n);
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
  auto addMaterial = [&](MaterialHandle m) {
    if (!m.valid()) return;
    reg.materials.add(m.index, m);
    TextureHandle t = scene.material(m).texture;
    if (t.valid()) reg.textures.add(t.index, t);
  };
  for (NodeId n : reg.nodes) {
    reg.string(scene.name(n));
    if (scene.kind(n) == NodeKind::kGeometry) {
      MeshHandle mesh = scene.meshOf(n);
      if (mesh.valid()) reg.meshes.add(mesh.index, mesh);
      addMaterial(scene.materialOf(n));
    }
    const StateAttachments* a = scene.attachments(n);
    if (hasAttachments(a)) {
      reg.state_nodes.push_back(reg.node_index.at(n.value));
      if (a->has(StateType::kMaterial)) addMaterial(a->material);
      if (a->has(StateType::kTexture) && a->texture.valid())
        reg.textures.add(a->texture.index, a->texture);
    }
    for (const Controller* c : scene.controllersOf(n)) reg.controllers.push_back(c);
  }
  return reg;
}

// ---------------------------------------------------------------------------------------------
// Save: each object writes its type tag, native data and the ids it refers to.

void writeTransform(ByteWriter& w, const Transform& t) {
  for (int r = 0; r < 3; ++r) w.vec3(t.rotation[r]);
  w.f32(t.scale);
  w.vec3(t.translation);
}

void writeString(ByteWriter& w, const std::string& s) {
  w.u32(uint32_t(s.size()));
  w.bytes(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s.data()), s.size()));
}

void writeMesh(ByteWriter& w, const TriangleMesh& m) {
  uint8_t flags = 0;
  if (!m.normals.empty()) flags |= kHasNormals;
  if (!m.uvs.empty()) flags |= kHasUvs;
  if (!m.colors.empty()) flags |= kHasColors;
  if (!m.face_colors.empty()) flags |= kHasFaceColors;
  if (!m.corner_normals.empty()) flags |= kHasCornerNormals;
  if (!m.corner_uvs.empty()) flags |= kHasCornerUvs;
  w.u8(flags);
  w.u32(uint32_t(m.positions.size()));
  for (const auto& p : m.positions) w.vec3(p);
  for (const auto& n : m.normals) w.vec3(n);
  for (const auto& t : m.uvs) w.vec2(t);
  for (const auto& c : m.colors) w.vec4(c);
  w.u32(uint32_t(m.indices.size()));
  for (uint32_t i : m.indices) w.u32(i);
  for (const auto& c : m.face_colors) w.vec4(c);
  for (const auto& n : m.corner_normals) w.vec3(n);
  for (const auto& t : m.corner_uvs) w.vec2(t);
}

void writeTexture(ByteWriter& w, const Image& image) {
  // PNG when it is smaller than the raw pixels (a function of the pixels alone, so a re-save
  // chooses the same encoding); raw for empty images, which PNG cannot hold.
  if (image.width > 0 && image.height > 0 && image.channels >= 1 && image.channels <= 4) {
    std::vector<uint8_t> png = encodePng(image);
    if (!png.empty() && png.size() < image.pixels.size()) {
      w.u8(uint8_t(TextureEncoding::kPng));
      w.u32(uint32_t(png.size()));
      w.bytes(png);
      return;
    }
  }
  w.u8(uint8_t(TextureEncoding::kRaw));
  w.u32(uint32_t(image.width));
  w.u32(uint32_t(image.height));
  w.u8(uint8_t(image.channels));
  w.bytes(image.pixels);
}

Expected<std::vector<detail::SectionBytes>> saveSections(const Scene& scene, Registry& reg) {
  std::vector<detail::SectionBytes> sections;
  auto finish = [&](SectionId id, ByteWriter& w) { sections.push_back({id, std::move(w.data())}); };

  ByteWriter textures;
  textures.u32(uint32_t(reg.textures.items.size()));
  for (TextureHandle t : reg.textures.items) writeTexture(textures, scene.texture(t));

  ByteWriter meshes;
  meshes.u32(uint32_t(reg.meshes.items.size()));
  for (MeshHandle m : reg.meshes.items) writeMesh(meshes, scene.mesh(m).mesh);

  ByteWriter materials;
  materials.u32(uint32_t(reg.materials.items.size()));
  for (MaterialHandle h : reg.materials.items) {
    const Material& m = scene.material(h);
    materials.vec4(m.base_color);
    materials.vec3(m.specular);
    materials.f32(m.shininess);
    materials.u32(m.texture.valid() ? reg.textures.find(m.texture.index) : kNone);
  }

  ByteWriter states;
  states.u32(uint32_t(reg.state_nodes.size()));
  std::vector<uint32_t> state_of_node(reg.nodes.size(), kNone);
  for (size_t s = 0; s < reg.state_nodes.size(); ++s) {
    uint32_t node_index = reg.state_nodes[s];
    state_of_node[node_index] = uint32_t(s);
    const StateAttachments& a = *scene.attachments(reg.nodes[node_index]);
    std::vector<uint32_t> lights;
    for (NodeId l : a.lights) {
      auto it = reg.node_index.find(l.value);
      if (it != reg.node_index.end()) lights.push_back(it->second);
    }
    uint8_t mask = a.mask & kAllStateBits;
    if (lights.empty()) mask &= uint8_t(~(1u << int(StateType::kLights)));
    if (!a.texture.valid()) mask &= uint8_t(~(1u << int(StateType::kTexture)));
    if (!a.material.valid()) mask &= uint8_t(~(1u << int(StateType::kMaterial)));
    states.u8(mask);
    auto has = [&](StateType t) { return (mask >> int(t)) & 1; };
    if (has(StateType::kMaterial)) states.u32(reg.materials.find(a.material.index));
    if (has(StateType::kTexture)) states.u32(reg.textures.find(a.texture.index));
    if (has(StateType::kLights)) {
      states.u32(uint32_t(lights.size()));
      for (uint32_t l : lights) states.u32(l);
    }
    if (has(StateType::kCullMode)) states.u8(uint8_t(a.cull_mode));
    if (has(StateType::kDepthTest)) states.boolean(a.depth_test);
    if (has(StateType::kWireframe)) states.boolean(a.wireframe);
    if (has(StateType::kShading)) states.u8(uint8_t(a.shading));
  }

  ByteWriter controllers;
  controllers.u32(uint32_t(reg.controllers.size()));
  for (const Controller* c : reg.controllers) {
    if (const auto* rot = dynamic_cast<const RotationController*>(c)) {
      controllers.u32(uint32_t(ControllerType::kRotation));
      controllers.vec3(rot->axis());
      controllers.f32(rot->radiansPerSecond());
      writeTransform(controllers, rot->base());
    } else {
      return Status::errorf(
          "saveScene: a controller of a type the .tsc format cannot store ({}); version 1 "
          "stores RotationController only",
          typeid(*c).name());
    }
  }

  ByteWriter nodes;
  nodes.u32(uint32_t(reg.nodes.size()));
  uint32_t next_controller = 0;
  for (size_t i = 0; i < reg.nodes.size(); ++i) {
    NodeId n = reg.nodes[i];
    NodeKind kind = scene.kind(n);
    nodes.u8(uint8_t(kind));
    NodeId parent = scene.parent(n);
    nodes.u32(parent.valid() ? reg.node_index.at(parent.value) : kNone);
    writeTransform(nodes, scene.local(n));
    nodes.u32(reg.string(scene.name(n)));
    nodes.u32(state_of_node[i]);
    auto cs = scene.controllersOf(n);
    nodes.u32(uint32_t(cs.size()));
    for (size_t k = 0; k < cs.size(); ++k) nodes.u32(next_controller++);
    switch (kind) {
      case NodeKind::kGroup:
        break;
      case NodeKind::kGeometry: {
        MeshHandle mesh = scene.meshOf(n);
        MaterialHandle mat = scene.materialOf(n);
        nodes.u32(mesh.valid() ? reg.meshes.find(mesh.index) : kNone);
        nodes.u32(mat.valid() ? reg.materials.find(mat.index) : kNone);
        break;
      }
      case NodeKind::kSwitch:
        nodes.u32(scene.activeChild(n));
        break;
      case NodeKind::kLod: {
        const LodParams& lod = scene.lod(n);
        nodes.vec3(lod.center);
        nodes.f32(lod.hysteresis);
        nodes.u32(uint32_t(lod.ranges.size()));
        for (const LodRange& r : lod.ranges) {
          nodes.f32(r.near);
          nodes.f32(r.far);
        }
        break;
      }
      case NodeKind::kBillboard: {
        const BillboardParams& b = scene.billboard(n);
        nodes.u8(uint8_t(b.mode));
        nodes.vec3(b.axis);
        break;
      }
      case NodeKind::kLight: {
        const Light& l = scene.light(n);
        nodes.u8(uint8_t(l.type));
        nodes.vec3(l.color);
        nodes.f32(l.intensity);
        break;
      }
      case NodeKind::kCamera: {
        const CameraNodeParams& c = scene.camera(n);
        nodes.f32(c.fov_y);
        nodes.f32(c.aspect);
        nodes.f32(c.near);
        nodes.f32(c.far);
        break;
      }
    }
  }

  ByteWriter top;
  top.u32(1);
  top.u8(uint8_t(TopLevelType::kNode));
  top.u32(0);

  // Strings last among the writers (nodes registered the names), first in the file.
  ByteWriter strings;
  strings.u32(uint32_t(reg.strings.size()));
  for (const auto& s : reg.strings) writeString(strings, s);

  finish(SectionId::kStrings, strings);
  finish(SectionId::kTextures, textures);
  finish(SectionId::kMeshes, meshes);
  finish(SectionId::kMaterials, materials);
  finish(SectionId::kRenderStates, states);
  finish(SectionId::kControllers, controllers);
  finish(SectionId::kNodes, nodes);
  finish(SectionId::kTopLevel, top);
  for (const auto& s : sections) {
    if (s.bytes.size() > 0xF0000000u) {
      return Status::errorf(
          "saveScene: section '{}' has {} bytes, over the format's 4 GiB "
          "limit",
          detail::sectionName(s.id), s.bytes.size());
    }
  }
  return sections;
}

// ---------------------------------------------------------------------------------------------
// Load: parse every section into link records (native data + unresolved ids), range-checking
// each id against the section it refers to. Nothing is linked yet.

struct NodeRecord {
  size_t offset = 0;
  NodeKind kind = NodeKind::kGroup;
  uint32_t parent = kNone;
  Transform local;
  uint32_t name = 0;
  uint32_t state = kNone;
  std::vector<uint32_t> controllers;
  uint32_t mesh = kNone, material = kNone, active_child = kNoSlot;
  LodParams lod;
  BillboardParams billboard;
  Light light;
  CameraNodeParams camera;
};
struct MaterialRecord {
  size_t offset = 0;
  Material material;
  uint32_t texture = kNone;
};
struct StateRecord {
  size_t offset = 0;
  uint8_t mask = 0;
  uint32_t material = kNone, texture = kNone;
  std::vector<uint32_t> lights;
  CullMode cull_mode = CullMode::kBack;
  bool depth_test = true, wireframe = false;
  Shading shading = Shading::kGouraud;
};
struct ControllerRecord {
  size_t offset = 0;
  std::unique_ptr<Controller> controller;
};

struct Loaded {
  std::vector<std::string> strings;
  std::vector<Image> textures;
  std::vector<TriangleMesh> meshes;
  std::vector<MaterialRecord> materials;
  std::vector<StateRecord> states;
  std::vector<ControllerRecord> controllers;
  std::vector<NodeRecord> nodes;
};

Transform readTransform(ByteReader& r) {
  Transform t;
  for (int row = 0; row < 3; ++row) t.rotation[row] = r.vec3();
  t.scale = r.f32();
  t.translation = r.vec3();
  return t;
}

// Reads an id referring to a section of `count` objects; kNone allowed when `optional`.
uint32_t readId(ByteReader& r, size_t count, bool optional, std::string_view what,
                std::string_view owner) {
  size_t at = r.offset();
  uint32_t id = r.u32();
  if (!r.ok()) return kNone;
  if (id == kNone && optional) return id;
  if (id >= count) {
    if (count == 0) {
      r.failAt(at, "{}: {} id {} out of range (there are none)", owner, what, id);
    } else {
      r.failAt(at, "{}: {} id {} out of range (0..{})", owner, what, id, count - 1);
    }
    return kNone;
  }
  return id;
}

// Checks that `n` elements of `size` bytes fit in what is left before anything is resized.
bool fits(ByteReader& r, uint64_t n, size_t size, std::string_view what) {
  if (!r.ok()) return false;
  if (n * size > r.remaining()) {
    r.failAt(r.offset(), "{}: {} elements need {} bytes, the section has {} left", what, n,
             n * size, r.remaining());
    return false;
  }
  return true;
}

Status loadStrings(ByteReader& r, Loaded& out) {
  uint32_t n = r.count(4, "string");
  out.strings.reserve(n);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    uint32_t len = r.count(1, "string byte");
    auto b = r.bytes(len);
    out.strings.emplace_back(reinterpret_cast<const char*>(b.data()), b.size());
  }
  r.expectEnd();
  return r.status();
}

Status loadTextures(ByteReader& r, Loaded& out, const std::string& file) {
  uint32_t n = r.count(kMinTextureBytes, "texture");
  out.textures.reserve(n);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    size_t at = r.offset();
    uint8_t enc = r.u8();
    if (!r.ok()) break;
    if (enc == uint8_t(TextureEncoding::kPng)) {
      uint32_t size = r.count(1, "PNG byte");
      auto png = r.bytes(size);
      if (!r.ok()) break;
      auto image = decodeImage(png.data(), png.size(), file + " texture " + std::to_string(i), 0,
                               kMaxTexturePixels);
      if (!image) {
        r.failAt(at, "texture {}: the PNG does not decode: {}", i, image.error());
        break;
      }
      out.textures.push_back(std::move(*image));
    } else if (enc == uint8_t(TextureEncoding::kRaw)) {
      uint32_t w = r.u32(), h = r.u32();
      uint8_t c = r.u8();
      if (!r.ok()) break;
      if (c < 1 || c > 4) {
        r.failAt(at, "texture {}: {} channels, expected 1..4", i, c);
        break;
      }
      if (w > 0x7FFFFFFF || h > 0x7FFFFFFF) {
        r.failAt(at, "texture {}: size {}×{} is too large", i, w, h);
        break;
      }
      uint64_t bytes = uint64_t(w) * h * c;
      if (!fits(r, bytes, 1, "texture pixels")) break;
      Image image;
      image.width = int(w);
      image.height = int(h);
      image.channels = c;
      auto px = r.bytes(size_t(bytes));
      image.pixels.assign(px.begin(), px.end());
      out.textures.push_back(std::move(image));
    } else {
      r.failAt(at, "texture {}: unknown encoding {} (0 raw, 1 PNG)", i, enc);
    }
  }
  r.expectEnd();
  return r.status();
}

template <typename T, typename ReadFn>
void readArray(ByteReader& r, std::vector<T>& v, uint64_t n, size_t size, std::string_view what,
               ReadFn read) {
  if (!fits(r, n, size, what)) return;
  v.resize(size_t(n));
  for (auto& x : v) x = read();
}

Status loadMeshes(ByteReader& r, Loaded& out) {
  uint32_t n = r.count(kMinMeshBytes, "mesh");
  out.meshes.reserve(n);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    size_t at = r.offset();
    uint8_t flags = r.u8();
    if (r.ok() && (flags & ~kAllMeshFlags)) {
      r.failAt(at, "mesh {}: unknown attribute flags 0x{:02x}", i, flags);
      break;
    }
    TriangleMesh m;
    uint32_t v = r.count(12, "vertex");
    auto v3 = [&] { return r.vec3(); };
    auto v2 = [&] { return r.vec2(); };
    auto v4 = [&] { return r.vec4(); };
    readArray(r, m.positions, v, 12, "positions", v3);
    if (flags & kHasNormals) readArray(r, m.normals, v, 12, "normals", v3);
    if (flags & kHasUvs) readArray(r, m.uvs, v, 8, "uvs", v2);
    if (flags & kHasColors) readArray(r, m.colors, v, 16, "colors", v4);
    size_t index_at = r.offset();
    uint32_t k = r.count(4, "index");
    if (!r.ok()) break;
    if (k % 3 != 0) {
      r.failAt(index_at, "mesh {}: {} indices is not a multiple of 3", i, k);
      break;
    }
    m.indices.resize(k);
    for (uint32_t j = 0; j < k; ++j) {
      size_t ia = r.offset();
      uint32_t idx = r.u32();
      if (r.ok() && idx >= v) {
        r.failAt(ia, "mesh {}: index {} is {}, but the mesh has {} vertices", i, j, idx, v);
        break;
      }
      m.indices[j] = idx;
    }
    if (flags & kHasFaceColors) readArray(r, m.face_colors, k / 3, 16, "face colors", v4);
    if (flags & kHasCornerNormals) readArray(r, m.corner_normals, k, 12, "corner normals", v3);
    if (flags & kHasCornerUvs) readArray(r, m.corner_uvs, k, 8, "corner uvs", v2);
    out.meshes.push_back(std::move(m));
  }
  r.expectEnd();
  return r.status();
}

Status loadMaterials(ByteReader& r, Loaded& out) {
  uint32_t n = r.count(kMaterialBytes, "material");
  out.materials.resize(n);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    MaterialRecord& m = out.materials[i];
    m.offset = r.offset();
    m.material.base_color = r.vec4();
    m.material.specular = r.vec3();
    m.material.shininess = r.f32();
    m.texture = readId(r, out.textures.size(), true, "texture", fmt::format("material {}", i));
  }
  r.expectEnd();
  return r.status();
}

Status loadStates(ByteReader& r, Loaded& out, size_t node_count) {
  uint32_t n = r.count(kMinStateBytes, "render state");
  out.states.resize(n);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    StateRecord& s = out.states[i];
    s.offset = r.offset();
    const std::string owner = fmt::format("render state {}", i);
    s.mask = r.u8();
    if (!r.ok()) break;
    if (s.mask == 0 || (s.mask & ~kAllStateBits)) {
      r.failAt(s.offset, "{}: state mask 0x{:02x} is not a non-empty set of the {} state types",
               owner, s.mask, kStateTypeCount);
      break;
    }
    auto has = [&](StateType t) { return (s.mask >> int(t)) & 1; };
    if (has(StateType::kMaterial))
      s.material = readId(r, out.materials.size(), false, "material", owner);
    if (has(StateType::kTexture))
      s.texture = readId(r, out.textures.size(), false, "texture", owner);
    if (has(StateType::kLights)) {
      size_t at = r.offset();
      uint32_t count = r.count(4, "light");
      if (r.ok() && count == 0) {
        r.failAt(at, "{}: the lights state is attached with no lights", owner);
        break;
      }
      s.lights.reserve(count);
      for (uint32_t k = 0; k < count && r.ok(); ++k)
        s.lights.push_back(readId(r, node_count, false, "light node", owner));
    }
    auto enumByte = [&](uint8_t limit, std::string_view what) {
      size_t at = r.offset();
      uint8_t v = r.u8();
      if (r.ok() && v >= limit)
        r.failAt(at, "{}: {} is {}, expected 0..{}", owner, what, v, limit - 1);
      return v;
    };
    if (has(StateType::kCullMode)) s.cull_mode = CullMode(enumByte(3, "cull mode"));
    if (has(StateType::kDepthTest)) s.depth_test = r.boolean();
    if (has(StateType::kWireframe)) s.wireframe = r.boolean();
    if (has(StateType::kShading)) s.shading = Shading(enumByte(3, "shading"));
  }
  r.expectEnd();
  return r.status();
}

// An axis the Scene accepts: finite, and normalizable (a finite axis whose squared length
// overflows would normalize to zero). The Scene keeps axes as given, so they stream exactly.
bool isUsableAxis(const Vec3f& v) {
  return isFinite(v) && lengthSquared(normalize(v)) > 0.5f;
}

// The controller factory: type tag → loader of that type's parameters.
using ControllerFactory = std::unique_ptr<Controller> (*)(ByteReader&);

std::unique_ptr<Controller> loadRotationController(ByteReader& r) {
  size_t at = r.offset();
  Vec3f axis = r.vec3();
  // Any usable axis, or zero (a zero axis does not rotate).
  if (r.ok() && !isUsableAxis(axis) && !(axis == Vec3f{0, 0, 0})) {
    r.failAt(at, "rotation controller axis ({}, {}, {}) is not finite or cannot be normalized",
             axis.x, axis.y, axis.z);
    return nullptr;
  }
  float speed = r.f32();
  Transform base = readTransform(r);
  if (!r.ok()) return nullptr;
  return std::make_unique<RotationController>(axis, speed, base);
}

ControllerFactory controllerFactory(uint32_t type) {
  switch (ControllerType(type)) {
    case ControllerType::kRotation:
      return &loadRotationController;
  }
  return nullptr;
}

Status loadControllers(ByteReader& r, Loaded& out) {
  uint32_t n = r.count(kMinControllerBytes, "controller");
  out.controllers.reserve(n);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    ControllerRecord c;
    c.offset = r.offset();
    uint32_t type = r.u32();
    if (!r.ok()) break;
    ControllerFactory factory = controllerFactory(type);
    if (!factory) {
      r.failAt(c.offset, "controller {}: unknown controller type {} (1 rotation)", i, type);
      break;
    }
    c.controller = factory(r);
    out.controllers.push_back(std::move(c));
  }
  r.expectEnd();
  return r.status();
}

// Nodes refer to every section loaded before them; the render states' light lists refer back
// to nodes, and are checked against the node count peeked by loadScene.
Status loadNodes(ByteReader& r, Loaded& out) {
  uint32_t n = r.count(kMinNodeBytes, "node");
  if (r.ok() && n == 0) return r.failAt(r.offset() - 4, "node count is 0; the root is required");
  out.nodes.resize(n);
  std::vector<uint32_t> path;  // pre-order indices from the root to the previous node
  std::vector<bool> state_used(out.states.size(), false);
  std::vector<bool> controller_used(out.controllers.size(), false);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    NodeRecord& node = out.nodes[i];
    node.offset = r.offset();
    const std::string owner = fmt::format("node {}", i);
    uint8_t kind = r.u8();
    if (r.ok() && kind > uint8_t(NodeKind::kCamera)) {
      r.failAt(node.offset, "{}: unknown node kind {} (0..{})", owner, kind,
               int(NodeKind::kCamera));
      break;
    }
    node.kind = NodeKind(kind);
    size_t parent_at = r.offset();
    node.parent = r.u32();
    if (!r.ok()) break;
    if (i == 0) {
      if (node.parent != kNone) {
        r.failAt(parent_at, "node 0 (the root) has parent {}, expected none (0x{:08x})",
                 node.parent, kNone);
        break;
      }
      if (node.kind != NodeKind::kGroup) {
        r.failAt(node.offset, "node 0 (the root) has kind {}, expected 0 (group)", kind);
        break;
      }
    } else {
      if (node.parent >= i) {
        r.failAt(parent_at,
                 "{}: parent index {} out of range (nodes are in pre-order, so the "
                 "parent of node {} is one of nodes 0..{})",
                 owner, node.parent, i, i - 1);
        break;
      }
      while (!path.empty() && path.back() != node.parent) path.pop_back();
      if (path.empty()) {
        r.failAt(parent_at,
                 "{}: parent {} is not on the path from the root to node {}, so the "
                 "nodes are not in pre-order",
                 owner, node.parent, i - 1);
        break;
      }
    }
    path.push_back(i);
    node.local = readTransform(r);
    node.name = readId(r, out.strings.size(), false, "name string", owner);
    node.state = readId(r, out.states.size(), true, "render state", owner);
    if (r.ok() && node.state != kNone) {
      if (state_used[node.state]) {
        r.failAt(r.offset() - 4, "{}: render state {} is already used by another node", owner,
                 node.state);
        break;
      }
      state_used[node.state] = true;
    }
    uint32_t nc = r.count(4, "controller");
    node.controllers.reserve(nc);
    for (uint32_t k = 0; k < nc && r.ok(); ++k) {
      uint32_t c = readId(r, out.controllers.size(), false, "controller", owner);
      if (!r.ok()) break;
      if (controller_used[c]) {
        r.failAt(r.offset() - 4, "{}: controller {} is already used by another node", owner, c);
        break;
      }
      controller_used[c] = true;
      node.controllers.push_back(c);
    }
    switch (node.kind) {
      case NodeKind::kGroup:
        break;
      case NodeKind::kGeometry:
        node.mesh = readId(r, out.meshes.size(), false, "mesh", owner);
        node.material = readId(r, out.materials.size(), true, "material", owner);
        break;
      case NodeKind::kSwitch:
        node.active_child = r.u32();
        break;
      case NodeKind::kLod: {
        node.lod.center = r.vec3();
        node.lod.hysteresis = r.f32();
        uint32_t nr = r.count(8, "LOD range");
        node.lod.ranges.resize(nr);
        for (auto& range : node.lod.ranges) {
          range.near = r.f32();
          range.far = r.f32();
        }
        break;
      }
      case NodeKind::kBillboard: {
        size_t at = r.offset();
        uint8_t mode = r.u8();
        if (r.ok() && mode > uint8_t(BillboardMode::kAxisAligned))
          r.failAt(at, "{}: billboard mode {} is not 0 (screen) or 1 (axis)", owner, mode);
        node.billboard.mode = BillboardMode(mode);
        size_t axis_at = r.offset();
        node.billboard.axis = r.vec3();
        if (r.ok() && node.billboard.mode == BillboardMode::kAxisAligned) {
          if (!isUsableAxis(node.billboard.axis)) {
            r.failAt(axis_at,
                     "{}: billboard axis ({}, {}, {}) is not finite or cannot be normalized", owner,
                     node.billboard.axis.x, node.billboard.axis.y, node.billboard.axis.z);
            break;
          }
        }
        break;
      }
      case NodeKind::kLight: {
        size_t at = r.offset();
        uint8_t type = r.u8();
        if (r.ok() && type > uint8_t(LightType::kPoint))
          r.failAt(at, "{}: light type {} is not 0 (directional) or 1 (point)", owner, type);
        node.light.type = LightType(type);
        node.light.color = r.vec3();
        node.light.intensity = r.f32();
        break;
      }
      case NodeKind::kCamera:
        node.camera.fov_y = r.f32();
        node.camera.aspect = r.f32();
        node.camera.near = r.f32();
        node.camera.far = r.f32();
        break;
    }
  }
  if (r.ok()) {
    for (size_t c = 0; c < controller_used.size(); ++c) {
      if (!controller_used[c]) {
        return r.failAt(r.offset(), "controller {} is not attached to any node", c);
      }
    }
    for (size_t s = 0; s < state_used.size(); ++s) {
      if (!state_used[s]) return r.failAt(r.offset(), "render state {} is used by no node", s);
    }
  }
  r.expectEnd();
  return r.status();
}

Status loadTopLevel(ByteReader& r, size_t node_count) {
  size_t at = r.offset();
  uint32_t n = r.count(5, "top-level object");
  if (r.ok() && n != 1) {
    return r.failAt(at, "{} top-level objects; version 1 has exactly one (the root node)", n);
  }
  at = r.offset();
  uint8_t type = r.u8();
  if (r.ok() && type != uint8_t(TopLevelType::kNode))
    return r.failAt(at, "top-level object type {} is not 1 (node)", type);
  uint32_t id = readId(r, node_count, false, "node", "top-level object 0");
  if (r.ok() && id != 0) return r.failAt(at + 1, "top-level node is {}, expected 0 (the root)", id);
  r.expectEnd();
  return r.status();
}

// ---------------------------------------------------------------------------------------------
// Link: build the Scene, turning ids into handles. Each object is created from its own record
// and the id → handle tables of the sections before it; no object's link reads another
// object's state. The Scene's own checks (a transform that is not a rotation, a LOD range with
// far < near, a child under a leaf) are reported at the record's offset.

Expected<Scene> link(Loaded& in, const std::string& file) {
  auto at = [&](SectionId id, size_t offset, const std::string& what) {
    return Status::errorf("{}: section '{}' at byte {}: {}", file, detail::sectionName(id), offset,
                          what);
  };
  Scene scene;
  std::vector<TextureHandle> textures;
  textures.reserve(in.textures.size());
  for (auto& t : in.textures) textures.push_back(scene.addTexture(std::move(t)));
  std::vector<MeshHandle> meshes;
  meshes.reserve(in.meshes.size());
  for (auto& m : in.meshes) meshes.push_back(scene.addMesh(std::move(m)));
  std::vector<MaterialHandle> materials;
  materials.reserve(in.materials.size());
  for (auto& m : in.materials) {
    m.material.texture = m.texture == kNone ? TextureHandle{} : textures[m.texture];
    auto h = scene.addMaterial(m.material);
    if (!h) return at(SectionId::kMaterials, m.offset, h.error());
    materials.push_back(*h);
  }

  // Nodes arrive in pre-order, so each is added under a parent on the rightmost path: O(depth)
  // per node without a batch (Scene::addGroup's cost rule).
  std::vector<NodeId> ids(in.nodes.size());
  for (size_t i = 0; i < in.nodes.size(); ++i) {
    NodeRecord& n = in.nodes[i];
    const std::string& name = in.strings[n.name];
    auto fail = [&](const std::string& what) {
      return at(SectionId::kNodes, n.offset, fmt::format("node {}: {}", i, what));
    };
    if (i == 0) {
      ids[0] = scene.root();
      Status s = scene.setLocal(ids[0], n.local);
      if (!s) return fail(s.message());
      s = scene.setName(ids[0], name);
      if (!s) return fail(s.message());
      continue;
    }
    NodeId parent = ids[n.parent];
    Expected<NodeId> id = Status::error("unreachable");
    switch (n.kind) {
      case NodeKind::kGroup:
        id = scene.addGroup(parent, n.local, name);
        break;
      case NodeKind::kGeometry:
        id = scene.addGeometry(parent, meshes[n.mesh],
                               n.material == kNone ? MaterialHandle{} : materials[n.material],
                               n.local, name);
        break;
      case NodeKind::kSwitch:
        id = scene.addSwitch(parent, n.local, name);
        break;
      case NodeKind::kLod:
        id = scene.addLod(parent, n.lod, n.local, name);
        break;
      case NodeKind::kBillboard:
        id = scene.addBillboard(parent, n.billboard, n.local, name);
        break;
      case NodeKind::kLight:
        id = scene.addLight(parent, n.light, n.local, name);
        break;
      case NodeKind::kCamera:
        id = scene.addCamera(parent, n.camera, n.local, name);
        break;
    }
    if (!id) return fail(id.error());
    ids[i] = *id;
  }
  for (size_t i = 0; i < in.nodes.size(); ++i) {
    NodeRecord& n = in.nodes[i];
    for (uint32_t c : n.controllers) {
      auto cid = scene.addController(ids[i], std::move(in.controllers[c].controller));
      if (!cid) {
        return at(SectionId::kControllers, in.controllers[c].offset,
                  fmt::format("controller {}: {}", c, cid.error()));
      }
    }
    if (n.state == kNone) continue;
    const StateRecord& s = in.states[n.state];
    auto has = [&](StateType t) { return (s.mask >> int(t)) & 1; };
    auto check = [&](Status st) {
      if (st) return st;
      return at(SectionId::kRenderStates, s.offset,
                fmt::format("render state {} (of node {}): {}", n.state, i, st.message()));
    };
    if (has(StateType::kMaterial))
      TESSERA_TRY(check(scene.attachMaterial(ids[i], materials[s.material])));
    if (has(StateType::kTexture))
      TESSERA_TRY(check(scene.attachTexture(ids[i], textures[s.texture])));
    for (uint32_t l : s.lights) TESSERA_TRY(check(scene.attachLight(ids[i], ids[l])));
    if (has(StateType::kCullMode)) TESSERA_TRY(check(scene.attachCullMode(ids[i], s.cull_mode)));
    if (has(StateType::kDepthTest)) TESSERA_TRY(check(scene.attachDepthTest(ids[i], s.depth_test)));
    if (has(StateType::kWireframe)) TESSERA_TRY(check(scene.attachWireframe(ids[i], s.wireframe)));
    if (has(StateType::kShading)) TESSERA_TRY(check(scene.attachShading(ids[i], s.shading)));
  }

  // Post-link: a switch's active child needs its children to exist.
  std::vector<uint32_t> child_count(in.nodes.size(), 0);
  for (size_t i = 1; i < in.nodes.size(); ++i) ++child_count[in.nodes[i].parent];
  for (size_t i = 0; i < in.nodes.size(); ++i) {
    const NodeRecord& n = in.nodes[i];
    if (n.kind != NodeKind::kSwitch) continue;
    // A switch without children reports active child 0 ("the first child once it exists").
    if (n.active_child == 0 && child_count[i] == 0) continue;
    if (n.active_child != kNoSlot && n.active_child >= child_count[i]) {
      return at(SectionId::kNodes, n.offset,
                fmt::format("node {}: active child {} out of range (the switch has {} children)", i,
                            n.active_child, child_count[i]));
    }
    Status s = scene.setActiveChild(ids[i], n.active_child);
    if (!s) return at(SectionId::kNodes, n.offset, fmt::format("node {}: {}", i, s.message()));
  }
  return scene;
}

}  // namespace

bool isTscData(std::span<const uint8_t> data) {
  return data.size() >= 4 && data[0] == 'T' && data[1] == 'S' && data[2] == 'C' && data[3] == 0;
}

Expected<std::vector<uint8_t>> saveScene(const Scene& scene) {
  Registry reg = registerScene(scene);
  auto sections = saveSections(scene, reg);
  if (!sections) return sections.status();
  return detail::writeContainer(*sections);
}

Status saveSceneFile(const std::string& path, const Scene& scene) {
  auto bytes = saveScene(scene);
  if (!bytes) return bytes.status().withContext(path);
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) return Status::errorf("{}: cannot open for writing", path);
  if (std::fwrite(bytes->data(), 1, bytes->size(), f.get()) != bytes->size())
    return Status::errorf("{}: write failed", path);
  if (std::fclose(f.release()) != 0) return Status::errorf("{}: write failed", path);
  return Status::ok();
}

Expected<Scene> loadScene(std::span<const uint8_t> data, const std::string& name) {
  auto sections = detail::readContainer(data, name);
  if (!sections) return sections.status();
  for (uint32_t id = 1; id <= detail::kSectionIdCount; ++id) {
    if (!(*sections)[id - 1].present) {
      return Status::errorf("{}: header at byte 12: section '{}' is missing", name,
                            detail::sectionName(SectionId(id)));
    }
  }
  auto reader = [&](SectionId id) {
    const auto& s = (*sections)[uint32_t(id) - 1];
    return ByteReader(s.bytes, name, detail::sectionName(id), s.offset);
  };
  // The node count is needed to range-check the light ids of render states, which are loaded
  // before the nodes that refer to them; it is peeked here and checked again by loadNodes.
  size_t node_count = 0;
  {
    ByteReader r = reader(SectionId::kNodes);
    node_count = r.u32();
    if (!r.ok()) return r.status();
  }
  Loaded loaded;
  {
    ByteReader r = reader(SectionId::kStrings);
    TESSERA_TRY(loadStrings(r, loaded));
  }
  {
    ByteReader r = reader(SectionId::kTextures);
    TESSERA_TRY(loadTextures(r, loaded, name));
  }
  {
    ByteReader r = reader(SectionId::kMeshes);
    TESSERA_TRY(loadMeshes(r, loaded));
  }
  {
    ByteReader r = reader(SectionId::kMaterials);
    TESSERA_TRY(loadMaterials(r, loaded));
  }
  {
    ByteReader r = reader(SectionId::kRenderStates);
    TESSERA_TRY(loadStates(r, loaded, node_count));
  }
  {
    ByteReader r = reader(SectionId::kControllers);
    TESSERA_TRY(loadControllers(r, loaded));
  }
  {
    ByteReader r = reader(SectionId::kNodes);
    TESSERA_TRY(loadNodes(r, loaded));
  }
  {
    ByteReader r = reader(SectionId::kTopLevel);
    TESSERA_TRY(loadTopLevel(r, loaded.nodes.size()));
  }
  return link(loaded, name);
}

Expected<Scene> loadSceneFile(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return Status::errorf("{}: cannot open for reading", path);
  std::vector<uint8_t> bytes;
  uint8_t buf[65536];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f.get())) > 0)
    bytes.insert(bytes.end(), buf, buf + got);
  if (std::ferror(f.get())) return Status::errorf("{}: read failed", path);
  return loadScene(bytes, path);
}

}  // namespace tessera
