// glTF 2.0 reader (.gltf JSON and .glb binary) through tinygltf. glTF is not among the seeds'
// formats (seed 000 "File Formats" names STL, VRML, OFF and OBJ); its source is the Khronos
// glTF 2.0 specification. Kept: meshes and their primitives (TRIANGLES; TRIANGLE_STRIP and
// TRIANGLE_FAN converted to triangles; points and lines skipped with a warning), the POSITION,
// NORMAL, TEXCOORD_0 and COLOR_0 attributes of any component type, indices, the base colour
// factor and texture of materials, and the node hierarchy with local matrices.
//
// tinygltf parses the JSON and loads the buffers; it does not check that an accessor fits its
// buffer view, that a view fits its buffer, that indices are in range, or that the node graph
// is a tree (DESIGN.md: it accepts cycles). All of that is checked here before a byte is read.
// Before tinygltf sees the input, the GLB container is validated (errors with byte offsets) and
// the JSON nesting depth is bounded (tinygltf converts "extras" recursively).
//
// External files: buffers are read through ReadOptions::load_resource; without it they are
// refused (the fuzz-safe mode). Images are never decoded: a material keeps the image's URI
// (empty for an image embedded in a buffer view or a data: URI).
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "tessera/core/quat.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

constexpr int kMaxJsonDepth = 128;

// ---- input checks before tinygltf -------------------------------------------------------

// Nesting depth of [ and { outside strings; an error names the byte where the limit is passed.
Status checkJsonDepth(std::string_view text, const std::string& name, size_t base_offset) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        return Status::errorf("{}: byte {}: JSON nested deeper than {} levels", name,
                              base_offset + i, kMaxJsonDepth);
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return Status::ok();
}

uint32_t readLe32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// The GLB container: 12-byte header (magic, version 2, length), a JSON chunk, an optional BIN
// chunk; each chunk is (length, type, data) with 4-byte aligned lengths.
Status checkGlb(std::span<const uint8_t> data, const std::string& name) {
  const size_t size = data.size();
  if (size < 20) {
    return Status::errorf(
        "{}: byte {}: truncated glTF-binary header ({} bytes, at least 20 needed)", name, size,
        size);
  }
  const uint8_t* d = data.data();
  uint32_t version = readLe32(d + 4), length = readLe32(d + 8);
  uint32_t json_length = readLe32(d + 12), json_type = readLe32(d + 16);
  if (version != 2) {
    return Status::errorf("{}: byte 4: glTF-binary version {} (only version 2 is supported)", name,
                          version);
  }
  if (length > size) {
    return Status::errorf("{}: byte 8: header length {} but the file has {} bytes (truncated)",
                          name, length, size);
  }
  if (json_type != 0x4E4F534Au) {
    return Status::errorf("{}: byte 16: first chunk is not JSON (type 0x{:08x})", name, json_type);
  }
  if (json_length == 0 || uint64_t(json_length) + 20 > length) {
    return Status::errorf("{}: byte 12: JSON chunk length {} does not fit the file length {}", name,
                          json_length, length);
  }
  TESSERA_TRY(checkJsonDepth(std::string_view(reinterpret_cast<const char*>(d + 20), json_length),
                             name, 20));
  uint64_t bin_at = 20 + uint64_t(json_length);
  if (bin_at == length) return Status::ok();
  if ((bin_at & 3) != 0) {
    return Status::errorf("{}: byte {}: JSON chunk length {} is not a multiple of 4", name, 12,
                          json_length);
  }
  if (bin_at + 8 > length) {
    return Status::errorf("{}: byte {}: truncated BIN chunk header", name, bin_at);
  }
  uint32_t bin_length = readLe32(d + bin_at), bin_type = readLe32(d + bin_at + 4);
  if (bin_type != 0x004E4942u) {
    return Status::errorf("{}: byte {}: second chunk is not BIN (type 0x{:08x})", name, bin_at + 4,
                          bin_type);
  }
  if (bin_at + 8 + bin_length > length) {
    return Status::errorf("{}: byte {}: BIN chunk length {} exceeds the file ({} bytes left)", name,
                          bin_at, bin_length, length - bin_at - 8);
  }
  if (bin_length < 4 || (bin_length & 3) != 0) {
    return Status::errorf("{}: byte {}: BIN chunk length {} is not a positive multiple of 4", name,
                          bin_at, bin_length);
  }
  return Status::ok();
}

// ---- file access for tinygltf ------------------------------------------------------------

struct FsContext {
  const ResourceLoader* loader = nullptr;
};

bool isImageName(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : {".png", ".jpg", ".jpeg", ".ktx", ".ktx2", ".webp", ".dds", ".basis", ".gif",
                        ".bmp", ".tga", ".hdr", ".tif", ".tiff"}) {
    if (ext == e) return true;
  }
  return false;
}

// tinygltf asks FileExists before reading; images are refused here because they are never
// decoded (their URI is all a Material keeps), which also keeps them off the disk.
bool fsFileExists(const std::string& path, void* user) {
  auto* ctx = static_cast<FsContext*>(user);
  return ctx->loader && *ctx->loader && !path.empty() && !isImageName(path);
}
std::string fsExpandFilePath(const std::string& path, void*) {
  return path;
}
bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  auto* ctx = static_cast<FsContext*>(user);
  if (!ctx->loader || !*ctx->loader) {
    if (err) *err = "external files are not read";
    return false;
  }
  auto bytes = (*ctx->loader)(path);
  if (!bytes) {
    if (err) *err = bytes.error();
    return false;
  }
  *out = std::move(*bytes);
  return true;
}
bool fsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                      void*) {
  if (err) *err = "writing is not supported";
  return false;
}
bool skipImageData(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                   const unsigned char*, int, void*) {
  return true;
}

std::string trimMessage(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ';';
  return s;
}

// tinygltf's warnings minus the ones about the images we chose not to load.
void forwardWarnings(const std::string& warn, const std::string& name,
                     std::vector<std::string>& out) {
  size_t pos = 0;
  while (pos < warn.size()) {
    size_t end = warn.find('\n', pos);
    if (end == std::string::npos) end = warn.size();
    std::string line = warn.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line.find("for image[") != std::string::npos) continue;
    constexpr std::string_view kNotFound = "File not found : ";
    if (line.rfind(kNotFound, 0) == 0 && isImageName(line.substr(kNotFound.size()))) continue;
    out.push_back(name + ": " + line);
  }
}

// ---- conversion --------------------------------------------------------------------------

// A checked window onto an accessor's elements: element i starts at data + i * stride, and
// every byte of every element lies inside the buffer.
struct AccessorView {
  const uint8_t* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  int component_type = 0;
  int components = 0;
  bool normalized = false;
};

int componentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

std::string_view typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "unknown";
  }
}

bool isFloatType(int type) {
  return type == TINYGLTF_COMPONENT_TYPE_FLOAT || type == TINYGLTF_COMPONENT_TYPE_DOUBLE;
}

// One component as float; normalized integers map to [0, 1] or [-1, 1] (glTF 2.0 §3.11).
float readComponent(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      uint8_t v = *p;
      return normalized ? float(v) / 255.0f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? float(v) / 65535.0f : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? std::max(float(double(v) / 2147483647.0), -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? float(double(v) / 4294967295.0) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
      double v;
      std::memcpy(&v, p, 8);
      // A double beyond the float range is ±inf, not an undefined conversion.
      if (v > double(std::numeric_limits<float>::max()))
        return std::numeric_limits<float>::infinity();
      if (v < -double(std::numeric_limits<float>::max()))
        return -std::numeric_limits<float>::infinity();
      return float(v);
    }
    default:
      return 0;
  }
}

class GltfConverter {
 public:
  GltfConverter(const tinygltf::Model& model, const std::string& name, const ReadOptions& options,
                bool binary)
      : m_(model), name_(name), options_(options) {
    doc_.format = binary ? Format::kGlb : Format::kGltf;
  }

  Expected<MeshDocument> run() {
    TESSERA_TRY(convertMaterials());
    mesh_parts_.resize(m_.meshes.size());
    for (size_t i = 0; i < m_.meshes.size(); ++i) {
      const auto& mesh = m_.meshes[i];
      for (size_t j = 0; j < mesh.primitives.size(); ++j) {
        TESSERA_TRY(convertPrimitive(i, j));
      }
    }
    finishAttributes();
    TESSERA_TRY(convertNodes());
    if (doc_.nonfinite_values > 0 && options_.strict) {
      return error("non-finite attribute value in {}", first_nonfinite_);
    }
    if (doc_.nonfinite_values > 0) {
      doc_.warnings.push_back(fmt::format("{}: {} non-finite attribute value(s), the first in {}",
                                          name_, doc_.nonfinite_values, first_nonfinite_));
    }
    return std::move(doc_);
  }

 private:
  template <typename... Args>
  Status error(fmt::format_string<Args...> format, Args&&... args) const {
    return Status::error(name_ + ": " + fmt::format(format, std::forward<Args>(args)...));
  }

  // Checks accessor `index` for use as `what` with one of the allowed element types.
  Status view(int index, const std::string& what, std::initializer_list<int> types,
              AccessorView& out) const {
    if (index < 0 || size_t(index) >= m_.accessors.size()) {
      return error("{}: accessor {} does not exist (the file has {} accessors)", what, index,
                   m_.accessors.size());
    }
    const auto& a = m_.accessors[size_t(index)];
    const std::string where = fmt::format("{}: accessor {}", what, index);
    if (std::find(types.begin(), types.end(), a.type) == types.end()) {
      return error("{}: element type {} is not allowed here", where, typeName(a.type));
    }
    int csize = componentSize(a.componentType);
    if (csize == 0) return error("{}: unknown component type {}", where, a.componentType);
    if (a.sparse.isSparse) return error("{}: sparse accessors are not supported", where);
    if (a.bufferView < 0 || size_t(a.bufferView) >= m_.bufferViews.size()) {
      return error("{}: buffer view {} does not exist (the file has {})", where, a.bufferView,
                   m_.bufferViews.size());
    }
    const auto& bv = m_.bufferViews[size_t(a.bufferView)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= m_.buffers.size()) {
      return error("{}: buffer view {}: buffer {} does not exist (the file has {})", where,
                   a.bufferView, bv.buffer, m_.buffers.size());
    }
    const size_t buffer_size = m_.buffers[size_t(bv.buffer)].data.size();
    if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset) {
      return error("{}: buffer view {} (offset {}, length {}) exceeds buffer {} ({} bytes)", where,
                   a.bufferView, bv.byteOffset, bv.byteLength, bv.buffer, buffer_size);
    }
    const int components = a.type == TINYGLTF_TYPE_SCALAR ? 1 : a.type;  // VEC2..VEC4 only
    const size_t elem = size_t(csize) * size_t(components);
    const size_t stride = bv.byteStride ? bv.byteStride : elem;
    if (stride < elem) {
      return error("{}: buffer view {} stride {} is smaller than the element ({} bytes)", where,
                   a.bufferView, stride, elem);
    }
    if (a.count > 0) {
      // offset + (count - 1) * stride + elem <= view length, without overflow.
      if (a.byteOffset > bv.byteLength || elem > bv.byteLength - a.byteOffset ||
          (a.count - 1) > (bv.byteLength - a.byteOffset - elem) / stride) {
        return error(
            "{}: {} elements of {} bytes (stride {}) from offset {} exceed buffer view {} "
            "({} bytes)",
            where, a.count, elem, stride, a.byteOffset, a.bufferView, bv.byteLength);
      }
    }
    out.data = m_.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
    out.count = a.count;
    out.stride = stride;
    out.component_type = a.componentType;
    out.components = components;
    out.normalized = a.normalized;
    return Status::ok();
  }

  // Appends count × N floats from an accessor view (N ≤ components; missing ones stay `fill`).
  template <typename V>
  void readFloats(const AccessorView& v, std::vector<V>& out, V fill, bool normalize,
                  const std::string& what) {
    const int csize = componentSize(v.component_type);
    const int n = std::min(v.components, V::kSize);
    const bool norm = v.normalized || (normalize && !isFloatType(v.component_type));
    out.reserve(out.size() + v.count);
    for (size_t i = 0; i < v.count; ++i) {
      const uint8_t* e = v.data + i * v.stride;
      V x = fill;
      for (int c = 0; c < n; ++c) {
        float f = readComponent(e + c * csize, v.component_type, norm);
        if (!std::isfinite(f) && doc_.nonfinite_values++ == 0) first_nonfinite_ = what;
        x[c] = f;
      }
      out.push_back(x);
    }
  }

  Status convertMaterials() {
    for (size_t i = 0; i < m_.materials.size(); ++i) {
      const auto& gm = m_.materials[i];
      Material mat;
      mat.name = gm.name;
      const auto& f = gm.pbrMetallicRoughness.baseColorFactor;
      if (f.size() != 4) {
        return error("material {}: baseColorFactor has {} numbers, not 4", i, f.size());
      }
      for (int c = 0; c < 4; ++c) {
        double d = f[size_t(c)];
        mat.base_color[c] = std::isfinite(d) ? float(std::clamp(d, -1e30, 1e30)) : 0.0f;
      }
      int tex = gm.pbrMetallicRoughness.baseColorTexture.index;
      if (tex >= 0) {
        if (size_t(tex) >= m_.textures.size()) {
          return error("material {}: baseColorTexture {} does not exist (the file has {} textures)",
                       i, tex, m_.textures.size());
        }
        int src = m_.textures[size_t(tex)].source;
        if (src >= 0) {
          if (size_t(src) >= m_.images.size()) {
            return error("texture {}: image {} does not exist (the file has {} images)", tex, src,
                         m_.images.size());
          }
          mat.base_color_texture = m_.images[size_t(src)].uri;
        }
      }
      doc_.materials.push_back(std::move(mat));
    }
    return Status::ok();
  }

  // Vertices of a primitive: appended once per distinct attribute set, so primitives that share
  // their vertex accessors (one vertex buffer, one index range per material) share vertices.
  Status vertices(size_t mi, size_t pj, const tinygltf::Primitive& prim, uint32_t& base,
                  uint32_t& count) {
    auto find = [&](const char* key) {
      auto it = prim.attributes.find(key);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    const int pos = find("POSITION"), nrm = find("NORMAL"), uv = find("TEXCOORD_0"),
              col = find("COLOR_0");
    auto key = std::make_tuple(pos, nrm, uv, col);
    if (auto it = vertex_sets_.find(key); it != vertex_sets_.end()) {
      base = it->second.first;
      count = it->second.second;
      return Status::ok();
    }
    const std::string what = fmt::format("mesh {} primitive {}", mi, pj);
    AccessorView pv, nv, tv, cv;
    TESSERA_TRY(view(pos, what + " POSITION", {TINYGLTF_TYPE_VEC3}, pv));
    auto same = [&](const AccessorView& v, const char* attr) -> Status {
      if (v.count != pv.count) {
        return error("{} {}: {} elements but POSITION has {}", what, attr, v.count, pv.count);
      }
      return Status::ok();
    };
    if (nrm >= 0) {
      TESSERA_TRY(view(nrm, what + " NORMAL", {TINYGLTF_TYPE_VEC3}, nv));
      TESSERA_TRY(same(nv, "NORMAL"));
    }
    if (uv >= 0) {
      TESSERA_TRY(view(uv, what + " TEXCOORD_0", {TINYGLTF_TYPE_VEC2}, tv));
      TESSERA_TRY(same(tv, "TEXCOORD_0"));
    }
    if (col >= 0) {
      TESSERA_TRY(view(col, what + " COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, cv));
      TESSERA_TRY(same(cv, "COLOR_0"));
    }
    auto& mesh = doc_.mesh;
    if (uint64_t(mesh.positions.size()) + pv.count >= std::numeric_limits<uint32_t>::max()) {
      return error("{}: more than 2^32 - 1 vertices in the document", what);
    }
    base = uint32_t(mesh.positions.size());
    count = uint32_t(pv.count);
    readFloats(pv, mesh.positions, Vec3f{}, false, what + " POSITION");
    // Attributes some primitives lack get defaults (zero normal and uv, white), so that every
    // per-vertex array either is empty or covers all vertices.
    if (nrm >= 0) {
      mesh.normals.resize(base, Vec3f{});
      readFloats(nv, mesh.normals, Vec3f{}, false, what + " NORMAL");
    }
    if (uv >= 0) {
      mesh.uvs.resize(base, Vec2f{});
      readFloats(tv, mesh.uvs, Vec2f{}, false, what + " TEXCOORD_0");
    }
    if (col >= 0) {
      mesh.colors.resize(base, Vec4f{1, 1, 1, 1});
      readFloats(cv, mesh.colors, Vec4f{1, 1, 1, 1}, true, what + " COLOR_0");
    }
    vertex_sets_.emplace(key, std::make_pair(base, count));
    return Status::ok();
  }

  void finishAttributes() {
    auto& mesh = doc_.mesh;
    const size_t n = mesh.positions.size();
    if (!mesh.normals.empty()) mesh.normals.resize(n, Vec3f{});
    if (!mesh.uvs.empty()) mesh.uvs.resize(n, Vec2f{});
    if (!mesh.colors.empty()) mesh.colors.resize(n, Vec4f{1, 1, 1, 1});
  }

  Status convertPrimitive(size_t mi, size_t pj) {
    const auto& prim = m_.meshes[mi].primitives[pj];
    const std::string what = fmt::format("mesh {} primitive {}", mi, pj);
    if (prim.mode >= TINYGLTF_MODE_POINTS && prim.mode <= TINYGLTF_MODE_LINE_STRIP) {
      doc_.warnings.push_back(fmt::format("{}: {}: {} skipped (only triangles are kept)", name_,
                                          what, prim.mode == 0 ? "points" : "lines"));
      return Status::ok();
    }
    if (prim.mode < TINYGLTF_MODE_TRIANGLES || prim.mode > TINYGLTF_MODE_TRIANGLE_FAN) {
      return error("{}: mode {} is not a glTF primitive mode", what, prim.mode);
    }
    if (prim.attributes.find("POSITION") == prim.attributes.end()) {
      doc_.warnings.push_back(fmt::format("{}: {}: no POSITION attribute; skipped", name_, what));
      return Status::ok();
    }
    if (prim.material < -1 || prim.material >= int(doc_.materials.size())) {
      return error("{}: material {} does not exist (the file has {} materials)", what,
                   prim.material, doc_.materials.size());
    }
    uint32_t base = 0, count = 0;
    TESSERA_TRY(vertices(mi, pj, prim, base, count));

    // Index list: from the accessor, or 0 .. count-1.
    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      AccessorView iv;
      TESSERA_TRY(view(prim.indices, what + " indices", {TINYGLTF_TYPE_SCALAR}, iv));
      if (isFloatType(iv.component_type)) {
        return error("{} indices: accessor {}: indices must be integers", what, prim.indices);
      }
      const int csize = componentSize(iv.component_type);
      idx.resize(iv.count);
      for (size_t k = 0; k < iv.count; ++k) {
        const uint8_t* e = iv.data + k * iv.stride;
        int64_t v = 0;
        switch (iv.component_type) {
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            v = *e;
            break;
          case TINYGLTF_COMPONENT_TYPE_BYTE:
            v = int8_t(*e);
            break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t s;
            std::memcpy(&s, e, 2);
            v = s;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t s;
            std::memcpy(&s, e, 2);
            v = s;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t s;
            std::memcpy(&s, e, 4);
            v = s;
            break;
          }
          default: {
            int32_t s;
            std::memcpy(&s, e, size_t(csize));
            v = s;
            break;
          }
        }
        if (v < 0 || v >= int64_t(count)) {
          return error(
              "{} indices: accessor {}: index {} at position {} is out of range "
              "(POSITION has {} vertices)",
              what, prim.indices, v, k, count);
        }
        idx[k] = uint32_t(v);
      }
    } else {
      idx.resize(count);
      for (uint32_t k = 0; k < count; ++k) idx[k] = k;
    }

    auto& mesh = doc_.mesh;
    const uint32_t first_face = uint32_t(mesh.faceCount());
    auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
      mesh.indices.push_back(base + a);
      mesh.indices.push_back(base + b);
      mesh.indices.push_back(base + c);
      mesh.offsets.push_back(uint32_t(mesh.indices.size()));
    };
    if (uint64_t(mesh.indices.size()) + 3 * uint64_t(idx.size()) >=
        std::numeric_limits<uint32_t>::max()) {
      return error("{}: more than 2^32 - 1 face indices in the document", what);
    }
    const size_t n = idx.size();
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
      if (n % 3 != 0) {
        return error("{}: TRIANGLES with {} indices, not a multiple of 3", what, n);
      }
      for (size_t k = 0; k < n; k += 3) tri(idx[k], idx[k + 1], idx[k + 2]);
    } else {
      // Strips as in seed 000 "Triangle strips": {0,1,2}, {2,1,3}, {2,3,4}, ...; fans as in
      // "Triangle fans": {0,1,2}, {0,2,3}, ... Degenerate triangles (strip joins) are dropped.
      if (n < 3) {
        doc_.warnings.push_back(
            fmt::format("{}: {}: strip/fan with {} indices has no triangle", name_, what, n));
      }
      for (size_t k = 0; k + 2 < n; ++k) {
        uint32_t a, b, c;
        if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
          a = (k & 1) ? idx[k + 1] : idx[k];
          b = (k & 1) ? idx[k] : idx[k + 1];
          c = idx[k + 2];
        } else {
          a = idx[0];
          b = idx[k + 1];
          c = idx[k + 2];
        }
        if (a != b && b != c && a != c) tri(a, b, c);
      }
    }
    MeshPart part;
    const auto& gmesh = m_.meshes[mi];
    part.name = gmesh.name.empty() ? fmt::format("mesh {}", mi) : gmesh.name;
    if (gmesh.primitives.size() > 1) part.name += fmt::format(" #{}", pj);
    part.first_face = first_face;
    part.face_count = uint32_t(mesh.faceCount()) - first_face;
    part.material = prim.material;
    mesh_parts_[mi].push_back(int32_t(doc_.parts.size()));
    doc_.parts.push_back(std::move(part));
    return Status::ok();
  }

  Status localMatrix(size_t i, Mat4f& out) const {
    const auto& n = m_.nodes[i];
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16) {
        return error("node {}: matrix has {} numbers, not 16", i, n.matrix.size());
      }
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) out[r][c] = float(n.matrix[size_t(c * 4 + r)]);  // column-major
      return Status::ok();
    }
    auto check = [&](const std::vector<double>& v, size_t want, const char* what) -> Status {
      if (!v.empty() && v.size() != want) {
        return error("node {}: {} has {} numbers, not {}", i, what, v.size(), want);
      }
      return Status::ok();
    };
    TESSERA_TRY(check(n.translation, 3, "translation"));
    TESSERA_TRY(check(n.rotation, 4, "rotation"));
    TESSERA_TRY(check(n.scale, 3, "scale"));
    // M = T · R · S (glTF 2.0 §3.5.3); the rotation is a unit quaternion (x, y, z, w).
    Mat3f r = Mat3f::identity();
    if (!n.rotation.empty()) {
      Quat<float> q{float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]),
                    float(n.rotation[2])};
      r = q.normalized().toMatrix();
    }
    Vec3f s{1, 1, 1}, t{0, 0, 0};
    if (!n.scale.empty()) s = {float(n.scale[0]), float(n.scale[1]), float(n.scale[2])};
    if (!n.translation.empty()) {
      t = {float(n.translation[0]), float(n.translation[1]), float(n.translation[2])};
    }
    out = Mat4f::affine(r * Mat3f::diagonal(s), t);
    return Status::ok();
  }

  // The node graph must be a forest: every child exists, has one parent, and no chain of
  // parents returns to where it started. Nodes are emitted in pre-order from the roots.
  Status convertNodes() {
    const size_t n = m_.nodes.size();
    if (n == 0) return Status::ok();
    std::vector<int32_t> parent(n, -1);
    for (size_t i = 0; i < n; ++i) {
      const auto& node = m_.nodes[i];
      if (node.mesh < -1 || node.mesh >= int(m_.meshes.size())) {
        return error("node {}: mesh {} does not exist (the file has {} meshes)", i, node.mesh,
                     m_.meshes.size());
      }
      for (int c : node.children) {
        if (c < 0 || size_t(c) >= n) {
          return error("node {}: child {} does not exist (the file has {} nodes)", i, c, n);
        }
        if (size_t(c) == i) return error("node {} is its own child (a cycle)", i);
        if (parent[size_t(c)] >= 0) {
          return error("node {} has two parents (nodes {} and {}); the hierarchy must be a tree", c,
                       parent[size_t(c)], i);
        }
        parent[size_t(c)] = int32_t(i);
      }
    }
    std::vector<int32_t> new_index(n, -1);
    std::vector<size_t> order;
    order.reserve(n);
    std::vector<size_t> stack;
    for (size_t root = 0; root < n; ++root) {
      if (parent[root] >= 0) continue;
      stack.push_back(root);
      while (!stack.empty()) {
        size_t i = stack.back();
        stack.pop_back();
        new_index[i] = int32_t(order.size());
        order.push_back(i);
        const auto& ch = m_.nodes[i].children;
        for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(size_t(*it));
      }
    }
    if (order.size() < n) {
      // Every node has at most one parent, so from an unreached node the parent chain never
      // ends at a root: it runs into a cycle. Walk it to name the cycle.
      size_t start = 0;
      while (new_index[start] >= 0) ++start;
      std::vector<uint8_t> seen(n, 0);
      size_t i = start;
      while (!seen[i]) {
        seen[i] = 1;
        i = size_t(parent[i]);
      }
      std::string cycle = fmt::format("{}", i);
      for (size_t j = size_t(parent[i]); j != i; j = size_t(parent[j])) {
        cycle = fmt::format("{} -> {}", j, cycle);
      }
      cycle = fmt::format("{} -> {}", i, cycle);
      return error("the node hierarchy has a cycle ({})", cycle);
    }
    TESSERA_TRY(readCameras());
    doc_.nodes.resize(n);
    for (size_t k = 0; k < n; ++k) {
      size_t i = order[k];
      const auto& gn = m_.nodes[i];
      DocumentNode& dn = doc_.nodes[k];
      dn.name = gn.name;
      dn.parent = parent[i] >= 0 ? new_index[size_t(parent[i])] : -1;
      TESSERA_TRY(localMatrix(i, dn.local));
      if (gn.mesh >= 0) dn.parts = mesh_parts_[size_t(gn.mesh)];
      if (gn.camera >= 0) {
        if (size_t(gn.camera) >= doc_.cameras.size())
          return error("node {}: camera {} does not exist (the file has {} cameras)", i, gn.camera,
                       doc_.cameras.size());
        dn.camera = gn.camera;
      }
    }
    return Status::ok();
  }

  Status readCameras() {
    for (size_t i = 0; i < m_.cameras.size(); ++i) {
      const tinygltf::Camera& gc = m_.cameras[i];
      DocumentCamera c;
      c.name = gc.name;
      auto positive = [](double v) { return std::isfinite(v) && v > 0; };
      if (gc.type == "orthographic") {
        const auto& o = gc.orthographic;
        c.orthographic = true;
        c.xmag = float(o.xmag);
        c.ymag = float(o.ymag);
        c.znear = float(o.znear);
        c.zfar = float(o.zfar);
        if (!positive(std::abs(o.xmag)) || !positive(std::abs(o.ymag)))
          return error("camera {}: orthographic xmag {} and ymag {} must be finite and non-zero", i,
                       o.xmag, o.ymag);
        if (!std::isfinite(o.znear) || o.znear < 0 || !positive(o.zfar) || o.zfar <= o.znear)
          return error("camera {}: orthographic znear {} and zfar {} need 0 <= znear < zfar", i,
                       o.znear, o.zfar);
      } else if (gc.type == "perspective") {
        const auto& p = gc.perspective;
        c.yfov = float(p.yfov);
        c.aspect = float(p.aspectRatio);
        c.znear = float(p.znear);
        c.zfar = float(p.zfar);
        if (!positive(p.yfov) || p.yfov >= 3.14159265358979)
          return error("camera {}: yfov {} is not in (0, pi)", i, p.yfov);
        if (!std::isfinite(p.aspectRatio) || p.aspectRatio < 0)
          return error("camera {}: aspectRatio {} is not finite and positive", i, p.aspectRatio);
        if (!positive(p.znear)) return error("camera {}: znear {} is not positive", i, p.znear);
        if (!std::isfinite(p.zfar) || (p.zfar != 0 && p.zfar <= p.znear))
          return error("camera {}: zfar {} is not beyond znear {}", i, p.zfar, p.znear);
      } else {
        return error("camera {}: type \"{}\" is neither perspective nor orthographic", i, gc.type);
      }
      doc_.cameras.push_back(std::move(c));
    }
    return Status::ok();
  }

  const tinygltf::Model& m_;
  const std::string& name_;
  const ReadOptions& options_;
  MeshDocument doc_;
  std::vector<std::vector<int32_t>> mesh_parts_;
  std::map<std::tuple<int, int, int, int>, std::pair<uint32_t, uint32_t>> vertex_sets_;
  std::string first_nonfinite_;
};

}  // namespace

Expected<MeshDocument> readGltf(std::span<const uint8_t> data, const std::string& name,
                                const ReadOptions& options) {
  if (data.size() >= std::numeric_limits<uint32_t>::max()) {
    return Status::errorf("{}: {} bytes; glTF files are limited to 4 GiB", name, data.size());
  }
  const bool binary = data.size() >= 4 && std::memcmp(data.data(), "glTF", 4) == 0;
  if (binary) {
    TESSERA_TRY(checkGlb(data, name));
  } else {
    TESSERA_TRY(checkJsonDepth(
        std::string_view(reinterpret_cast<const char*>(data.data()), data.size()), name, 0));
  }

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  FsContext ctx{&options.load_resource};
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&fsFileExists, &fsExpandFilePath, &fsReadWholeFile,
                                              &fsWriteWholeFile, &ctx});
  loader.SetImageLoader(&skipImageData, nullptr);
  std::string err, warn;
  bool ok = false;
  try {
    if (binary) {
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data.data(),
                                       static_cast<unsigned int>(data.size()), "");
    } else {
      ok = loader.LoadASCIIFromString(&model, &err, &warn,
                                      reinterpret_cast<const char*>(data.data()),
                                      static_cast<unsigned int>(data.size()), "");
    }
  } catch (const std::exception& e) {
    return Status::errorf("{}: invalid glTF: {}", name, e.what());
  }
  if (!ok) {
    return Status::errorf("{}: invalid glTF: {}", name,
                          err.empty() ? std::string("unknown error") : trimMessage(err));
  }
  auto doc = GltfConverter(model, name, options, binary).run();
  if (doc) forwardWarnings(warn, name, doc->warnings);
  return doc;
}

Expected<MeshDocument> readGltfFile(const std::string& path, const ReadOptions& options) {
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  return readGltf(*bytes, path, withLoaderBeside(path, options));
}

}  // namespace tessera::io
