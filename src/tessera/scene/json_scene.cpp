// JSON scene descriptions — seed 000 "Scene graphs", seed 002 §2–4 (node kinds, render state,
// controllers). Schema in json_scene.h and docs/scene-format.md.
//
// Two passes, as the streaming loader links (seed 002 §7): the first builds nodes, meshes and
// materials depth-first and records the light names the "state" objects refer to; the second
// resolves those names once every light exists, and sets switch choices once every child does.
#include "tessera/scene/json_scene.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tessera/core/image.h"
#include "tessera/core/quat.h"
#include "tessera/mesh/generators.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/scene/detail/json_parse.h"

namespace tessera {
namespace {

using nlohmann::json;
constexpr float kDegrees = 3.14159265358979323846f / 180;

// Short description of what a JSON value is, for "expected X, got Y".
std::string describe(const json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

class Builder {
 public:
  Builder(const std::string& name, const JsonSceneOptions& options)
      : name_(name), options_(options) {}

  Expected<Scene> build(const json& doc) {
    TESSERA_TRY(expectObject(doc, ""));
    TESSERA_TRY(checkKeys(doc, "", {"materials", "camera", "nodes"}));
    if (doc.contains("materials")) TESSERA_TRY(materials(doc["materials"], "/materials"));
    if (doc.contains("nodes")) {
      const json& nodes = doc["nodes"];
      if (!nodes.is_array()) return fail("/nodes", "expected an array of nodes", nodes);
      for (size_t i = 0; i < nodes.size(); ++i)
        TESSERA_TRY(node(nodes[i], fmt::format("/nodes/{}", i), scene_.root(), 1));
    }
    if (doc.contains("camera")) TESSERA_TRY(camera(doc["camera"], "/camera"));
    TESSERA_TRY(link());
    return std::move(scene_);
  }

 private:
  struct PendingLight {
    NodeId node;
    std::string light;
    std::string path;
  };
  struct PendingSwitch {
    NodeId node;
    uint32_t active;
    std::string path;
  };

  Status fail(const std::string& path, const std::string& what) const {
    return Status::errorf("{}: {}: {}", name_, path.empty() ? "/" : path, what);
  }
  Status fail(const std::string& path, const std::string& expected, const json& got) const {
    return fail(path, fmt::format("{}, got {}", expected, describe(got)));
  }
  Status expectObject(const json& j, const std::string& path) const {
    return j.is_object() ? Status::ok() : fail(path, "expected an object", j);
  }
  Status checkKeys(const json& j, const std::string& path,
                   std::initializer_list<std::string_view> allowed) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (auto a : allowed) ok |= it.key() == a;
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        return fail(path + "/" + it.key(), "unknown field (expected one of: " + list + ")");
      }
    }
    return Status::ok();
  }

  // ---- Typed field readers. Each returns an error naming the field's JSON pointer. ----
  Expected<float> number(const json& j, const std::string& path) const {
    if (!j.is_number()) return fail(path, "expected a number", j);
    double v = j.get<double>();
    if (!std::isfinite(v) || std::abs(v) > 3.4e38) return fail(path, "expected a finite number", j);
    return float(v);
  }
  Expected<float> positive(const json& j, const std::string& path) const {
    auto v = number(j, path);
    if (v && !(*v > 0)) return fail(path, "expected a positive number", j);
    return v;
  }
  Expected<float> nonNegative(const json& j, const std::string& path) const {
    auto v = number(j, path);
    if (v && *v < 0) return fail(path, "expected a number ≥ 0", j);
    return v;
  }
  Expected<int> integer(const json& j, const std::string& path, int lo, int hi) const {
    if (!j.is_number_integer() || j.get<int64_t>() < lo || j.get<int64_t>() > hi)
      return fail(path, fmt::format("expected an integer in {}..{}", lo, hi), j);
    return int(j.get<int64_t>());
  }
  Expected<bool> boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) return fail(path, "expected true or false", j);
    return j.get<bool>();
  }
  Expected<std::string> string(const json& j, const std::string& path) const {
    if (!j.is_string()) return fail(path, "expected a string", j);
    return j.get<std::string>();
  }
  Expected<Vec3f> vec3(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3) return fail(path, "expected an array of 3 numbers", j);
    Vec3f v;
    for (int i = 0; i < 3; ++i) {
      auto c = number(j[size_t(i)], fmt::format("{}/{}", path, i));
      if (!c) return c.status();
      v[i] = *c;
    }
    return v;
  }
  // A direction: non-zero, and small enough that its squared length does not overflow.
  Expected<Vec3f> axisVector(const json& j, const std::string& path) const {
    auto v = vec3(j, path);
    if (!v) return v;
    float l2 = lengthSquared(*v);
    if (!(l2 > 1e-12f) || !std::isfinite(l2))
      return fail(path, "expected a non-zero axis of finite length", j);
    return v;
  }
  // [r, g, b] or [r, g, b, a], each in [0, 1].
  Expected<Vec4f> color(const json& j, const std::string& path) const {
    if (!j.is_array() || (j.size() != 3 && j.size() != 4))
      return fail(path, "expected a colour [r, g, b] or [r, g, b, a] in 0..1", j);
    Vec4f v{0, 0, 0, 1};
    for (size_t i = 0; i < j.size(); ++i) {
      auto c = number(j[i], fmt::format("{}/{}", path, i));
      if (!c) return c.status();
      if (*c < 0 || *c > 1) return fail(fmt::format("{}/{}", path, i), "expected 0..1", j[i]);
      v[int(i)] = *c;
    }
    return v;
  }
  template <typename E>
  Expected<E> choice(const json& j, const std::string& path,
                     std::initializer_list<std::pair<std::string_view, E>> options) const {
    std::string list;
    for (const auto& o : options) {
      if (j.is_string() && j.get<std::string>() == o.first) return o.second;
      list += (list.empty() ? "\"" : ", \"") + std::string(o.first) + "\"";
    }
    return fail(path, "expected one of " + list, j);
  }

  std::string resolve(const std::string& path) const {
    std::filesystem::path p(path);
    if (p.is_absolute() || options_.directory.empty()) return path;
    return (std::filesystem::path(options_.directory) / p).string();
  }

  // ---- Transforms ----
  Expected<Transform> transform(const json& j, const std::string& path) const {
    TESSERA_TRY(expectObject(j, path));
    TESSERA_TRY(checkKeys(j, path, {"translation", "rotation", "scale"}));
    Transform t;
    if (j.contains("translation")) {
      auto v = vec3(j["translation"], path + "/translation");
      if (!v) return v.status();
      t.translation = *v;
    }
    if (j.contains("scale")) {
      auto s = positive(j["scale"], path + "/scale");
      if (!s) return s.status();
      t.scale = *s;
    }
    if (j.contains("rotation")) {
      const json& r = j["rotation"];
      const std::string rp = path + "/rotation";
      TESSERA_TRY(expectObject(r, rp));
      if (r.contains("quaternion")) {
        TESSERA_TRY(checkKeys(r, rp, {"quaternion"}));
        const json& q = r["quaternion"];
        if (!q.is_array() || q.size() != 4)
          return fail(rp + "/quaternion", "expected [w, x, y, z]", q);
        float c[4];
        for (size_t i = 0; i < 4; ++i) {
          auto v = number(q[i], fmt::format("{}/quaternion/{}", rp, i));
          if (!v) return v.status();
          c[i] = *v;
        }
        Quatf quat{c[0], c[1], c[2], c[3]};
        if (!(quat.norm2() > 1e-12f))
          return fail(rp + "/quaternion", "expected a non-zero quaternion", q);
        t.rotation = quat.normalized().toMatrix();
      } else {
        TESSERA_TRY(checkKeys(r, rp, {"axis", "degrees"}));
        if (!r.contains("axis") || !r.contains("degrees"))
          return fail(rp,
                      "expected {\"axis\": [x, y, z], \"degrees\": d} or {\"quaternion\": "
                      "[w, x, y, z]}",
                      r);
        auto axis = vec3(r["axis"], rp + "/axis");
        if (!axis) return axis.status();
        if (!(lengthSquared(*axis) > 1e-12f))
          return fail(rp + "/axis", "expected a non-zero axis", r["axis"]);
        auto deg = number(r["degrees"], rp + "/degrees");
        if (!deg) return deg.status();
        t.rotation = Quatf::fromAxisAngle(*axis, *deg * kDegrees).toMatrix();
      }
    }
    return t;
  }

  // ---- Resources ----
  Status materials(const json& j, const std::string& path) {
    TESSERA_TRY(expectObject(j, path));
    for (auto it = j.begin(); it != j.end(); ++it) {
      auto m = material(it.value(), path + "/" + it.key());
      if (!m) return m.status();
      named_materials_[it.key()] = *m;
    }
    return Status::ok();
  }

  Expected<MaterialHandle> material(const json& j, const std::string& path) {
    TESSERA_TRY(expectObject(j, path));
    TESSERA_TRY(checkKeys(j, path, {"base_color", "specular", "shininess", "texture"}));
    Material m;
    if (j.contains("base_color")) {
      auto c = color(j["base_color"], path + "/base_color");
      if (!c) return c.status();
      m.base_color = *c;
    }
    if (j.contains("specular")) {
      auto c = color(j["specular"], path + "/specular");
      if (!c) return c.status();
      m.specular = c->xyz();
    }
    if (j.contains("shininess")) {
      auto s = nonNegative(j["shininess"], path + "/shininess");
      if (!s) return s.status();
      m.shininess = *s;
    }
    if (j.contains("texture")) {
      auto t = texture(j["texture"], path + "/texture");
      if (!t) return t.status();
      m.texture = *t;
    }
    auto h = scene_.addMaterial(m);
    if (!h) return fail(path, h.error());
    return *h;
  }

  Expected<TextureHandle> texture(const json& j, const std::string& path) {
    auto file = string(j, path);
    if (!file) return file.status();
    if (auto it = textures_.find(*file); it != textures_.end()) return it->second;
    if (!options_.allow_files)
      return fail(path, "file access is disabled: texture \"" + *file + "\" refused");
    auto image = readImage(resolve(*file));
    if (!image) return fail(path, image.error());
    TextureHandle h = scene_.addTexture(std::move(*image));
    textures_[*file] = h;
    return h;
  }

  Expected<MaterialHandle> materialRef(const json& j, const std::string& path) {
    if (j.is_string()) {
      auto it = named_materials_.find(j.get<std::string>());
      if (it == named_materials_.end())
        return fail(path, "expected the name of a material in /materials", j);
      return it->second;
    }
    return material(j, path);
  }

  Status checkVertices(uint64_t v, const std::string& path) const {
    if (v > options_.max_generated_vertices)
      return fail(path, fmt::format("the generator would make {} vertices, over the limit of {}", v,
                                    options_.max_generated_vertices));
    return Status::ok();
  }

  Expected<TriangleMesh> generate(const json& j, const std::string& path) const {
    const std::string gp = path + "/generate";
    auto kind = string(j["generate"], gp);
    if (!kind) return kind.status();
    auto num = [&](const char* key, float def) -> Expected<float> {
      if (!j.contains(key)) return def;
      return positive(j[key], path + "/" + key);
    };
    auto count = [&](const char* key, int def, int lo) -> Expected<int> {
      if (!j.contains(key)) return def;
      return integer(j[key], path + "/" + key, lo, 1 << 20);
    };
    auto wrap = [&](auto r) -> Expected<TriangleMesh> {
      if (!r) return fail(path, r.error());
      if constexpr (std::is_same_v<std::decay_t<decltype(*r)>, PolygonMesh>) {
        return triangulate(*r);
      } else {
        return std::move(*r);
      }
    };
#define TESSERA_GET(var, expr) \
  auto var = (expr);           \
  if (!var) return var.status();
    if (*kind == "platonic") {
      TESSERA_TRY(checkKeys(j, path, {"generate", "schlafli"}));
      const json& s = j.contains("schlafli") ? j["schlafli"] : json();
      if (!s.is_array() || s.size() != 2) return fail(path + "/schlafli", "expected [p, q]", s);
      TESSERA_GET(p, integer(s[0], path + "/schlafli/0", 3, 100));
      TESSERA_GET(q, integer(s[1], path + "/schlafli/1", 3, 100));
      return wrap(platonicSolid(*p, *q));
    }
    if (*kind == "sphere") {
      TESSERA_TRY(checkKeys(j, path, {"generate", "radius", "slices", "stacks"}));
      TESSERA_GET(r, num("radius", 1));
      TESSERA_GET(sl, count("slices", 32, 3));
      TESSERA_GET(st, count("stacks", 16, 2));
      TESSERA_TRY(checkVertices(uint64_t(*sl) * uint64_t(*st) + 2, path));
      return wrap(sphere(*r, *sl, *st));
    }
    if (*kind == "geodesic") {
      TESSERA_TRY(checkKeys(j, path, {"generate", "radius", "subdivisions"}));
      TESSERA_GET(r, num("radius", 1));
      TESSERA_GET(n, count("subdivisions", 2, 0));
      if (*n > 10)
        return fail(path + "/subdivisions", "expected an integer in 0..10", j["subdivisions"]);
      TESSERA_TRY(checkVertices(10 * (uint64_t(1) << (2 * *n)) + 2, path));
      return wrap(geodesicSphere(*r, *n));
    }
    if (*kind == "torus") {
      TESSERA_TRY(
          checkKeys(j, path, {"generate", "major", "minor", "major_segments", "minor_segments"}));
      TESSERA_GET(a, num("major", 1));
      TESSERA_GET(b, num("minor", 0.25f));
      TESSERA_GET(ma, count("major_segments", 48, 3));
      TESSERA_GET(mi, count("minor_segments", 16, 3));
      TESSERA_TRY(checkVertices(uint64_t(*ma) * uint64_t(*mi), path));
      return wrap(torus(*a, *b, *ma, *mi));
    }
    if (*kind == "box") {
      TESSERA_TRY(checkKeys(j, path, {"generate", "min", "max"}));
      Vec3f lo{-0.5f, -0.5f, -0.5f}, hi{0.5f, 0.5f, 0.5f};
      if (j.contains("min")) {
        TESSERA_GET(v, vec3(j["min"], path + "/min"));
        lo = *v;
      }
      if (j.contains("max")) {
        TESSERA_GET(v, vec3(j["max"], path + "/max"));
        hi = *v;
      }
      return wrap(box(lo, hi));
    }
    if (*kind == "cylinder" || *kind == "cone") {
      TESSERA_TRY(checkKeys(j, path, {"generate", "radius", "height", "slices", "stacks"}));
      TESSERA_GET(r, num("radius", 0.5f));
      TESSERA_GET(h, num("height", 1));
      TESSERA_GET(sl, count("slices", 32, 3));
      TESSERA_GET(st, count("stacks", 1, 1));
      TESSERA_TRY(checkVertices(uint64_t(*sl) * (uint64_t(*st) + 1) + 2, path));
      if (*kind == "cylinder") return wrap(cylinder(*r, 0, *h, *sl, *st, true));
      return wrap(coneWithRadius(*r, *h, *sl, *st, true));
    }
#undef TESSERA_GET
    return fail(gp,
                "expected one of \"platonic\", \"sphere\", \"geodesic\", \"torus\", \"box\", "
                "\"cylinder\", \"cone\"",
                j["generate"]);
  }

  Expected<MeshHandle> mesh(const json& j, const std::string& path) {
    std::string key;
    if (j.is_string()) {
      key = "file:" + j.get<std::string>();
    } else if (j.is_object() && j.contains("generate")) {
      key = "gen:" + j.dump();  // nlohmann sorts keys: equal objects give equal text
    } else {
      return fail(path, "expected a mesh file path or a {\"generate\": ...} object", j);
    }
    if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;
    TriangleMesh m;
    if (j.is_string()) {
      if (!options_.allow_files)
        return fail(path, "file access is disabled: mesh \"" + j.get<std::string>() + "\" refused");
      auto doc = io::readMesh(resolve(j.get<std::string>()));
      if (!doc) return fail(path, doc.error());
      if (!doc->nodes.empty()) {
        auto flat = io::flattenDocument(*doc);
        if (!flat) return fail(path, flat.error());
        doc = std::move(flat);
      }
      m = triangulate(doc->mesh);
    } else {
      auto g = generate(j, path);
      if (!g) return g.status();
      m = std::move(*g);
    }
    MeshHandle h = scene_.addMesh(std::move(m));
    meshes_[key] = h;
    return h;
  }

  // ---- Nodes ----
  Status node(const json& j, const std::string& path, NodeId parent, int depth) {
    if (depth > options_.max_depth)
      return fail(path, fmt::format("nodes nested deeper than {}", options_.max_depth));
    TESSERA_TRY(expectObject(j, path));
    TESSERA_TRY(checkKeys(
        j, path,
        {"name", "type", "transform", "mesh", "material", "active", "center", "ranges",
         "hysteresis", "mode", "axis", "light", "camera", "state", "controllers", "children"}));
    std::string name;
    if (j.contains("name")) {
      auto n = string(j["name"], path + "/name");
      if (!n) return n.status();
      name = *n;
    }
    NodeKind kind = NodeKind::kGroup;
    if (j.contains("type")) {
      auto k = choice<NodeKind>(j["type"], path + "/type",
                                {{"group", NodeKind::kGroup},
                                 {"geometry", NodeKind::kGeometry},
                                 {"switch", NodeKind::kSwitch},
                                 {"lod", NodeKind::kLod},
                                 {"billboard", NodeKind::kBillboard},
                                 {"light", NodeKind::kLight},
                                 {"camera", NodeKind::kCamera}});
      if (!k) return k.status();
      kind = *k;
    } else if (j.contains("mesh")) {
      kind = NodeKind::kGeometry;
    }
    // Fields that belong to one kind only.
    auto only = [&](const char* key, NodeKind k, const char* type) -> Status {
      if (j.contains(key) && kind != k)
        return fail(path + "/" + key, fmt::format("only a \"{}\" node has this field", type));
      return Status::ok();
    };
    TESSERA_TRY(only("mesh", NodeKind::kGeometry, "geometry"));
    TESSERA_TRY(only("material", NodeKind::kGeometry, "geometry"));
    TESSERA_TRY(only("active", NodeKind::kSwitch, "switch"));
    TESSERA_TRY(only("center", NodeKind::kLod, "lod"));
    TESSERA_TRY(only("ranges", NodeKind::kLod, "lod"));
    TESSERA_TRY(only("hysteresis", NodeKind::kLod, "lod"));
    TESSERA_TRY(only("mode", NodeKind::kBillboard, "billboard"));
    TESSERA_TRY(only("axis", NodeKind::kBillboard, "billboard"));
    TESSERA_TRY(only("light", NodeKind::kLight, "light"));
    TESSERA_TRY(only("camera", NodeKind::kCamera, "camera"));

    Transform local;
    if (j.contains("transform")) {
      auto t = transform(j["transform"], path + "/transform");
      if (!t) return t.status();
      local = *t;
    }

    Expected<NodeId> id = Status::error("unset");
    switch (kind) {
      case NodeKind::kGroup:
        id = scene_.addGroup(parent, local, name);
        break;
      case NodeKind::kGeometry: {
        if (!j.contains("mesh")) return fail(path, "a geometry node needs \"mesh\"");
        auto m = mesh(j["mesh"], path + "/mesh");
        if (!m) return m.status();
        MaterialHandle mat;
        if (j.contains("material")) {
          auto h = materialRef(j["material"], path + "/material");
          if (!h) return h.status();
          mat = *h;
        }
        id = scene_.addGeometry(parent, *m, mat, local, name);
        break;
      }
      case NodeKind::kSwitch:
        id = scene_.addSwitch(parent, local, name);
        break;
      case NodeKind::kLod: {
        LodParams lod;
        if (j.contains("center")) {
          auto c = vec3(j["center"], path + "/center");
          if (!c) return c.status();
          lod.center = *c;
        }
        if (j.contains("hysteresis")) {
          auto h = nonNegative(j["hysteresis"], path + "/hysteresis");
          if (!h) return h.status();
          lod.hysteresis = *h;
        }
        if (j.contains("ranges")) {
          const json& r = j["ranges"];
          if (!r.is_array()) return fail(path + "/ranges", "expected an array of [near, far]", r);
          for (size_t i = 0; i < r.size(); ++i) {
            const std::string rp = fmt::format("{}/ranges/{}", path, i);
            if (!r[i].is_array() || r[i].size() != 2) return fail(rp, "expected [near, far]", r[i]);
            auto n = nonNegative(r[i][0], rp + "/0");
            if (!n) return n.status();
            auto f = number(r[i][1], rp + "/1");
            if (!f) return f.status();
            if (*f < *n)
              return fail(rp + "/1", fmt::format("expected far ≥ near ({})", *n), r[i][1]);
            lod.ranges.push_back({*n, *f});
          }
        }
        id = scene_.addLod(parent, std::move(lod), local, name);
        break;
      }
      case NodeKind::kBillboard: {
        BillboardParams b;
        if (j.contains("mode")) {
          auto m = choice<BillboardMode>(
              j["mode"], path + "/mode",
              {{"screen", BillboardMode::kScreenAligned}, {"axis", BillboardMode::kAxisAligned}});
          if (!m) return m.status();
          b.mode = *m;
        }
        if (j.contains("axis")) {
          auto a = axisVector(j["axis"], path + "/axis");
          if (!a) return a.status();
          b.axis = *a;
        }
        id = scene_.addBillboard(parent, b, local, name);
        break;
      }
      case NodeKind::kLight: {
        Light l;
        if (j.contains("light")) {
          const json& lj = j["light"];
          const std::string lp = path + "/light";
          TESSERA_TRY(expectObject(lj, lp));
          TESSERA_TRY(checkKeys(lj, lp, {"type", "color", "intensity"}));
          if (lj.contains("type")) {
            auto t = choice<LightType>(
                lj["type"], lp + "/type",
                {{"directional", LightType::kDirectional}, {"point", LightType::kPoint}});
            if (!t) return t.status();
            l.type = *t;
          }
          if (lj.contains("color")) {
            auto c = color(lj["color"], lp + "/color");
            if (!c) return c.status();
            l.color = c->xyz();
          }
          if (lj.contains("intensity")) {
            auto i = nonNegative(lj["intensity"], lp + "/intensity");
            if (!i) return i.status();
            l.intensity = *i;
          }
        }
        id = scene_.addLight(parent, l, local, name);
        if (id && !name.empty()) {
          if (lights_.count(name))
            return fail(path + "/name", "two lights are named \"" + name + "\"");
          lights_[name] = *id;
        }
        break;
      }
      case NodeKind::kCamera: {
        CameraNodeParams c;
        if (j.contains("camera")) {
          auto p = cameraParams(j["camera"], path + "/camera", c, false);
          if (!p) return p;
        }
        id = scene_.addCamera(parent, c, local, name);
        break;
      }
    }
    if (!id) return fail(path, id.error());
    if (j.contains("active")) {
      auto a = integer(j["active"], path + "/active", -1, 1 << 30);
      if (!a) return a.status();
      switches_.push_back({*id, *a < 0 ? kNoSlot : uint32_t(*a), path + "/active"});
    }
    if (j.contains("state")) TESSERA_TRY(state(j["state"], path + "/state", *id));
    if (j.contains("controllers"))
      TESSERA_TRY(controllers(j["controllers"], path + "/controllers", *id, local));
    if (j.contains("children")) {
      const json& c = j["children"];
      if (!c.is_array()) return fail(path + "/children", "expected an array of nodes", c);
      if (!c.empty() &&
          (kind == NodeKind::kGeometry || kind == NodeKind::kLight || kind == NodeKind::kCamera))
        return fail(path + "/children", "a geometry, light or camera node cannot have children");
      for (size_t i = 0; i < c.size(); ++i)
        TESSERA_TRY(node(c[i], fmt::format("{}/children/{}", path, i), *id, depth + 1));
    }
    return Status::ok();
  }

  Status cameraParams(const json& j, const std::string& path, CameraNodeParams& c,
                      bool placement) const {
    TESSERA_TRY(expectObject(j, path));
    if (placement) {
      TESSERA_TRY(checkKeys(j, path, {"eye", "target", "up", "fov", "aspect", "near", "far"}));
    } else {
      TESSERA_TRY(checkKeys(j, path, {"fov", "aspect", "near", "far"}));
    }
    if (j.contains("fov")) {
      auto f = positive(j["fov"], path + "/fov");
      if (!f) return f.status();
      if (*f >= 180) return fail(path + "/fov", "expected degrees in (0, 180)", j["fov"]);
      c.fov_y = *f * kDegrees;
    }
    if (j.contains("aspect")) {
      auto a = positive(j["aspect"], path + "/aspect");
      if (!a) return a.status();
      c.aspect = *a;
    }
    if (j.contains("near")) {
      auto n = positive(j["near"], path + "/near");
      if (!n) return n.status();
      c.near = *n;
    }
    if (j.contains("far")) {
      auto f = positive(j["far"], path + "/far");
      if (!f) return f.status();
      c.far = *f;
    }
    if (!(c.far > c.near))
      return fail(path + "/far", fmt::format("expected far > near ({})", c.near), json(c.far));
    return Status::ok();
  }

  // Top-level camera: a camera node under the root looking from eye to target. The node looks
  // down its local −z with local +y up, so its rotation has columns (right, up', back) with
  // back = (eye − target)/|…|, right = up × back normalized, up' = back × right.
  Status camera(const json& j, const std::string& path) {
    CameraNodeParams c;
    TESSERA_TRY(cameraParams(j, path, c, true));
    Vec3f eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
    for (auto [key, v] :
         {std::pair<const char*, Vec3f*>{"eye", &eye}, {"target", &target}, {"up", &up}}) {
      if (!j.contains(key)) continue;
      auto x = vec3(j[key], path + "/" + key);
      if (!x) return x.status();
      *v = *x;
    }
    Vec3f back = eye - target;
    if (!(lengthSquared(back) > 1e-12f))
      return fail(path + "/target", "expected a target away from the eye",
                  j.value("target", json()));
    back = normalize(back);
    Vec3f right = cross(up, back);
    if (!(lengthSquared(right) > 1e-12f))
      return fail(path + "/up", "expected an up vector not parallel to the view direction",
                  j.value("up", json()));
    right = normalize(right);
    Vec3f up2 = cross(back, right);
    Transform t;
    t.rotation = Mat3f::fromColumns(right, up2, back);
    t.translation = eye;
    auto id = scene_.addCamera(scene_.root(), c, t, "camera");
    if (!id) return fail(path, id.error());
    return Status::ok();
  }

  Status state(const json& j, const std::string& path, NodeId node) {
    TESSERA_TRY(expectObject(j, path));
    TESSERA_TRY(checkKeys(
        j, path, {"material", "texture", "lights", "cull", "depth_test", "wireframe", "shading"}));
    auto check = [&](Status s) { return s ? s : fail(path, s.message()); };
    if (j.contains("material")) {
      auto m = materialRef(j["material"], path + "/material");
      if (!m) return m.status();
      TESSERA_TRY(check(scene_.attachMaterial(node, *m)));
    }
    if (j.contains("texture")) {
      auto t = texture(j["texture"], path + "/texture");
      if (!t) return t.status();
      TESSERA_TRY(check(scene_.attachTexture(node, *t)));
    }
    if (j.contains("lights")) {
      const json& l = j["lights"];
      if (!l.is_array()) return fail(path + "/lights", "expected an array of light names", l);
      for (size_t i = 0; i < l.size(); ++i) {
        auto n = string(l[i], fmt::format("{}/lights/{}", path, i));
        if (!n) return n.status();
        pending_lights_.push_back({node, *n, fmt::format("{}/lights/{}", path, i)});
      }
    }
    if (j.contains("cull")) {
      auto c = choice<CullMode>(
          j["cull"], path + "/cull",
          {{"back", CullMode::kBack}, {"front", CullMode::kFront}, {"none", CullMode::kNone}});
      if (!c) return c.status();
      TESSERA_TRY(check(scene_.attachCullMode(node, *c)));
    }
    if (j.contains("depth_test")) {
      auto b = boolean(j["depth_test"], path + "/depth_test");
      if (!b) return b.status();
      TESSERA_TRY(check(scene_.attachDepthTest(node, *b)));
    }
    if (j.contains("wireframe")) {
      auto b = boolean(j["wireframe"], path + "/wireframe");
      if (!b) return b.status();
      TESSERA_TRY(check(scene_.attachWireframe(node, *b)));
    }
    if (j.contains("shading")) {
      auto s = choice<Shading>(
          j["shading"], path + "/shading",
          {{"flat", Shading::kFlat}, {"gouraud", Shading::kGouraud}, {"phong", Shading::kPhong}});
      if (!s) return s.status();
      TESSERA_TRY(check(scene_.attachShading(node, *s)));
    }
    return Status::ok();
  }

  Status controllers(const json& j, const std::string& path, NodeId node, const Transform& local) {
    if (!j.is_array()) return fail(path, "expected an array of controllers", j);
    for (size_t i = 0; i < j.size(); ++i) {
      const json& c = j[i];
      const std::string cp = fmt::format("{}/{}", path, i);
      TESSERA_TRY(expectObject(c, cp));
      TESSERA_TRY(checkKeys(c, cp, {"type", "axis", "degrees_per_second"}));
      if (!c.contains("type")) return fail(cp, "a controller needs \"type\" (\"rotation\")");
      auto t = choice<int>(c["type"], cp + "/type", {{"rotation", 0}});
      if (!t) return t.status();
      Vec3f axis{0, 1, 0};
      if (c.contains("axis")) {
        auto a = axisVector(c["axis"], cp + "/axis");
        if (!a) return a.status();
        axis = *a;
      }
      float speed = 0;
      if (c.contains("degrees_per_second")) {
        auto s = number(c["degrees_per_second"], cp + "/degrees_per_second");
        if (!s) return s.status();
        speed = *s * kDegrees;
      }
      auto id =
          scene_.addController(node, std::make_unique<RotationController>(axis, speed, local));
      if (!id) return fail(cp, id.error());
    }
    return Status::ok();
  }

  // Second pass: names → nodes, switch choices once the children exist.
  Status link() {
    for (const auto& p : pending_lights_) {
      auto it = lights_.find(p.light);
      if (it == lights_.end())
        return fail(p.path, fmt::format("expected the name of a light node, got \"{}\"", p.light));
      Status s = scene_.attachLight(p.node, it->second);
      if (!s) return fail(p.path, s.message());
    }
    for (const auto& s : switches_) {
      Status st = scene_.setActiveChild(s.node, s.active);
      if (!st)
        return fail(s.path,
                    fmt::format("expected a child index of the switch ({} children), got {}",
                                scene_.children(s.node).size(),
                                int64_t(s.active == kNoSlot ? -1 : int64_t(s.active))));
    }
    return Status::ok();
  }

  const std::string& name_;
  const JsonSceneOptions& options_;
  Scene scene_;
  std::map<std::string, MaterialHandle> named_materials_;
  std::map<std::string, MeshHandle> meshes_;
  std::map<std::string, TextureHandle> textures_;
  std::map<std::string, NodeId> lights_;
  std::vector<PendingLight> pending_lights_;
  std::vector<PendingSwitch> switches_;
};

}  // namespace

Expected<Scene> loadJsonScene(std::string_view text, const std::string& name,
                              const JsonSceneOptions& options) {
  auto parsed = detail::parseJsonDocument(text, name);
  if (!parsed) return parsed.status();
  const json& doc = *parsed;
  try {
    Builder b(name, options);
    return b.build(doc);
  } catch (const std::exception& e) {  // nlohmann type errors: a guard, the checks come first
    return Status::errorf("{}: {}", name, e.what());
  }
}

Expected<Scene> loadJsonSceneFile(const std::string& path, JsonSceneOptions options) {
  auto bytes = io::readFileBytes(path);
  if (!bytes) return bytes.status();
  if (options.directory.empty())
    options.directory = std::filesystem::path(path).parent_path().string();
  return loadJsonScene(
      std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()), path, options);
}

}  // namespace tessera
