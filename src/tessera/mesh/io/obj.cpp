// Wavefront OBJ reader — seed 000 "File Formats": the shared-vertex format (a vertex list
// [x y z] and faces as lists of indices into it), with OBJ's additions: texture coordinates and
// normals in lists of their own, indexed per face corner ("v/vt/vn"); groups and objects;
// materials named by `usemtl` and defined in an MTL library (`mtllib`).
//
// One pass over the lines, no tokens copied: each line is found with memchr and parsed in place
// with std::from_chars (detail/number_scan.h). Positions stay shared by their v index, so the
// topology is the file's. vt/vn become per-corner arrays, or per-vertex arrays when every
// vertex is paired with one and the same vt (vn) wherever it is used — the common case of files
// written from a shared-vertex mesh. Indices are 1-based; negative ones count back from the
// last element defined so far. A positive index may name a vertex defined further down (some
// exporters do that); it is checked against the final count, the error naming the line where
// the largest such index appears.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "tessera/mesh/io/detail/number_scan.h"
#include "tessera/mesh/io/detail/text_cursor.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using detail::quoteToken;
using detail::scanFloat;
using detail::scanInt;

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

inline bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}
inline const char* skipBlanks(const char* p, const char* e) {
  while (p < e && isBlank(*p)) ++p;
  return p;
}
inline const char* tokenEnd(const char* p, const char* e) {
  while (p < e && !isBlank(*p)) ++p;
  return p;
}
inline std::string_view trimmed(const char* p, const char* e) {
  p = skipBlanks(p, e);
  while (e > p && isBlank(e[-1])) --e;
  return {p, size_t(e - p)};
}

// Parses up to `max` blank-separated numbers to the end of the line (or a '#' comment).
// Returns the count, or -1 with `bad` at the offending token.
int scanNumbers(const char* p, const char* e, float* out, int max, const char*& bad) {
  int n = 0;
  p = skipBlanks(p, e);
  while (p < e && *p != '#') {
    if (n == max) {
      bad = p;
      return -1;
    }
    const char* q = scanFloat(p, e, out[n]);
    if (!q || (q < e && !isBlank(*q))) {
      bad = p;
      return -1;
    }
    ++n;
    p = skipBlanks(q, e);
  }
  return n;
}

// Material library (.mtl): newmtl, Kd, d, Tr and map_Kd; everything else is ignored. A bad line
// is a warning naming the library and the line, never an error: the geometry is still good.
void parseMtl(std::span<const uint8_t> data, const std::string& name,
              std::vector<Material>& materials, std::vector<bool>& defined,
              std::unordered_map<std::string, int32_t>& index, std::vector<std::string>& warnings) {
  const char* p = reinterpret_cast<const char*>(data.data());
  const char* end = p + data.size();
  size_t line = 0;
  int32_t current = -1;
  auto warn = [&](std::string_view what, std::string_view token) {
    warnings.push_back(
        fmt::format("{}:{}: {} {}; line ignored", name, line, what, quoteToken(token)));
  };
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
    if (!eol) eol = end;
    const char* b = skipBlanks(p, eol);
    const char* ke = tokenEnd(b, eol);
    std::string_view key(b, size_t(ke - b));
    const char* rest = ke;
    p = eol + (eol < end ? 1 : 0);
    if (key.empty() || key[0] == '#') continue;
    if (key == "newmtl") {
      std::string mname(trimmed(rest, eol));
      auto it = index.find(mname);
      if (it == index.end()) {
        current = int32_t(materials.size());
        index.emplace(mname, current);
        materials.push_back(Material{mname, {1, 1, 1, 1}, {}});
        defined.push_back(true);
      } else {
        current = it->second;
        defined[size_t(current)] = true;
      }
      continue;
    }
    bool is_kd = key == "Kd", is_d = key == "d", is_tr = key == "Tr", is_map = key == "map_Kd";
    if (!is_kd && !is_d && !is_tr && !is_map) continue;
    if (current < 0) {
      warn("statement before any newmtl:", key);
      continue;
    }
    Material& m = materials[size_t(current)];
    if (is_map) {
      // Options ("-o u v w", "-clamp on", ...) come before the file name, which is the rest.
      const char* q = skipBlanks(rest, eol);
      while (q < eol && *q == '-') {
        const char* oe = tokenEnd(q, eol);
        std::string_view opt(q, size_t(oe - q));
        q = skipBlanks(oe, eol);
        int args = (opt == "-o" || opt == "-s" || opt == "-t") ? 3 : opt == "-mm" ? 2 : 1;
        for (int a = 0; a < args && q < eol; ++a) {
          const char* ae = tokenEnd(q, eol);
          float unused;
          // -o/-s/-t take one to three numbers: stop at the first token that is not one.
          if (args == 3 && a > 0 && scanFloat(q, ae, unused) != ae) break;
          q = skipBlanks(ae, eol);
        }
      }
      std::string_view file = trimmed(q, eol);
      if (file.empty()) {
        warn("map_Kd without a file name:", trimmed(rest, eol));
        continue;
      }
      m.base_color_texture = std::string(file);
      continue;
    }
    float v[3];
    const char* bad = nullptr;
    int n = scanNumbers(rest, eol, v, 3, bad);
    if (n < 0) {
      warn("non-numeric or extra token", std::string_view(bad, size_t(tokenEnd(bad, eol) - bad)));
    } else if (is_kd) {
      if (n != 3) {
        warn("Kd needs three numbers (r g b), got", trimmed(rest, eol));
      } else {
        m.base_color.x = v[0];
        m.base_color.y = v[1];
        m.base_color.z = v[2];
      }
    } else if (n != 1) {
      warn("d/Tr needs one number, got", trimmed(rest, eol));
    } else {
      m.base_color.w = is_d ? v[0] : 1.0f - v[0];
    }
  }
}

class ObjParser {
 public:
  ObjParser(std::span<const uint8_t> data, const std::string& name, const ReadOptions& options)
      : begin_(reinterpret_cast<const char*>(data.data())),
        end_(begin_ + data.size()),
        name_(name),
        options_(options) {}

  Expected<MeshDocument> run();

 private:
  // The largest positive (1-based) index used for an element kind and the line it is on.
  struct MaxIndex {
    int64_t value = 0;
    size_t line = 0;
  };

  template <typename... Args>
  Status error(fmt::format_string<Args...> format, Args&&... args) const {
    return Status::error(fmt::format("{}:{}: ", name_, line_) +
                         fmt::format(format, std::forward<Args>(args)...));
  }
  Status badToken(const char* at, const char* eol, std::string_view what) const {
    return error("non-numeric token {} in {}", quoteToken({at, size_t(tokenEnd(at, eol) - at)}),
                 what);
  }
  Status countFinite(const float* v, int n);
  Status parseVertex(const char* p, const char* e);
  Status parseTexcoord(const char* p, const char* e);
  Status parseNormal(const char* p, const char* e);
  Status parseFace(const char* p, const char* e);
  Status resolve(int64_t i, size_t count, std::string_view what) const;
  void beginPart(std::string name, int32_t material);
  void useMaterial(std::string_view name);
  void loadLibrary(std::string_view names);
  Status finish();

  const char* begin_;
  const char* end_;
  const std::string& name_;
  const ReadOptions& options_;
  size_t line_ = 0;

  MeshDocument doc_;
  std::vector<Vec2f> texcoords_;
  std::vector<Vec3f> normals_;
  std::vector<uint32_t> corner_vt_, corner_vn_;  // per face index, kNone where absent
  bool has_vt_ = false, has_vn_ = false;
  MaxIndex max_v_, max_vt_, max_vn_;
  size_t first_nonfinite_line_ = 0;

  MeshPart current_;
  bool parts_used_ = false;
  std::unordered_map<std::string, int32_t> material_index_;
  std::vector<bool> material_defined_;
  std::vector<size_t> material_first_use_;
  bool library_loaded_ = false;
  std::unordered_set<std::string> libraries_;  // names asked for, each read once

  size_t unknown_count_ = 0, unknown_line_ = 0;
  std::string unknown_keyword_;
  size_t skipped_elements_ = 0, skipped_line_ = 0;
};

Status ObjParser::countFinite(const float* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) {
      if (options_.strict) return error("non-finite coordinate {}", v[i]);
      if (doc_.nonfinite_values++ == 0) first_nonfinite_line_ = line_;
    }
  }
  return Status::ok();
}

Status ObjParser::parseVertex(const char* p, const char* e) {
  float v[7];
  const char* bad = nullptr;
  int n = scanNumbers(p, e, v, 7, bad);
  if (n < 0) return badToken(bad, e, "vertex");
  if (n != 3 && n != 4 && n != 6 && n != 7) {
    return error("vertex has {} numbers; expected x y z [w] or x y z [w] r g b", n);
  }
  TESSERA_TRY(countFinite(v, n));
  auto& mesh = doc_.mesh;
  mesh.positions.push_back({v[0], v[1], v[2]});  // w (n = 4, 7) only matters for curves
  if (n >= 6) {
    const float* c = v + (n - 3);
    if (mesh.colors.size() + 1 < mesh.positions.size()) {
      mesh.colors.resize(mesh.positions.size() - 1, Vec4f{1, 1, 1, 1});
    }
    mesh.colors.push_back({c[0], c[1], c[2], 1});
  } else if (!mesh.colors.empty()) {
    mesh.colors.push_back({1, 1, 1, 1});
  }
  return Status::ok();
}

Status ObjParser::parseTexcoord(const char* p, const char* e) {
  float v[3] = {0, 0, 0};
  const char* bad = nullptr;
  int n = scanNumbers(p, e, v, 3, bad);
  if (n < 0) return badToken(bad, e, "texture coordinate");
  if (n == 0) return error("texture coordinate without numbers; expected u [v [w]]");
  TESSERA_TRY(countFinite(v, n));
  texcoords_.push_back({v[0], v[1]});
  return Status::ok();
}

Status ObjParser::parseNormal(const char* p, const char* e) {
  float v[3];
  const char* bad = nullptr;
  int n = scanNumbers(p, e, v, 3, bad);
  if (n < 0) return badToken(bad, e, "normal");
  if (n != 3) return error("normal has {} numbers; expected x y z", n);
  TESSERA_TRY(countFinite(v, n));
  normals_.push_back({v[0], v[1], v[2]});
  return Status::ok();
}

// The error for an index resolveFast() refused.
Status ObjParser::resolve(int64_t i, size_t count, std::string_view what) const {
  if (i > 0) return error("{} index {} is out of range", what, i);
  if (i < 0) {
    return error("relative {} index {} reaches before the first {} ({} defined so far)", what, i,
                 what, count);
  }
  return error("{} index 0 is not valid (OBJ indices start at 1)", what);
}

// The common case inline: a valid index resolved (and the largest positive one tracked), false
// for anything resolve() must report.
inline bool resolveFast(int64_t i, size_t count, int64_t& max, uint32_t& out) {
  if (i > 0 && i < int64_t(kNone)) {
    max = std::max(max, i);
    out = uint32_t(i - 1);
    return true;
  }
  if (i < 0 && uint64_t(-i) <= count) {
    out = uint32_t(int64_t(count) + i);
    return true;
  }
  return false;
}

Status ObjParser::parseFace(const char* p, const char* e) {
  auto& mesh = doc_.mesh;
  const size_t first = mesh.indices.size();
  // Counts and maxima in locals: the pushes below cannot alias them, so they stay in registers.
  const size_t nv = mesh.positions.size(), nt = texcoords_.size(), nn = normals_.size();
  int64_t max_v = max_v_.value, max_t = max_vt_.value, max_n = max_vn_.value;
  p = skipBlanks(p, e);
  while (p < e && *p != '#') {
    const char* tok = p;
    int64_t v = 0, t = 0, n = 0;
    bool ht = false, hn = false;
    // An index that does not scan is either too long a number or not a number at all.
    auto bad = [&](const char* at, std::string_view what) {
      const char* d = at + (at < e && (*at == '-' || *at == '+'));
      const char* de = d;
      while (de < e && unsigned(*de - '0') <= 9) ++de;
      if (de > d && (de == e || isBlank(*de) || *de == '/')) {
        return error("{} index {} is out of range", what, quoteToken({at, size_t(de - at)}));
      }
      return badToken(tok, e, "face");
    };
    const char* q = scanInt(p, e, v);
    if (!q) return bad(p, "vertex");
    if (q < e && *q == '/') {
      ++q;
      if (q < e && *q != '/' && !isBlank(*q)) {
        const char* at = q;
        q = scanInt(q, e, t);
        if (!q) return bad(at, "texture coordinate");
        ht = true;
      }
      if (q < e && *q == '/') {
        ++q;
        if (q < e && !isBlank(*q)) {
          const char* at = q;
          q = scanInt(q, e, n);
          if (!q) return bad(at, "normal");
          hn = true;
        }
      }
    }
    if (q < e && !isBlank(*q)) return badToken(tok, e, "face");
    uint32_t vi, ti = kNone, ni = kNone;
    if (!resolveFast(v, nv, max_v, vi)) return resolve(v, nv, "vertex");
    if (ht && !resolveFast(t, nt, max_t, ti)) return resolve(t, nt, "texture coordinate");
    if (hn && !resolveFast(n, nn, max_n, ni)) return resolve(n, nn, "normal");
    if (ht && !has_vt_) {
      has_vt_ = true;
      corner_vt_.assign(mesh.indices.size(), kNone);
    }
    if (hn && !has_vn_) {
      has_vn_ = true;
      corner_vn_.assign(mesh.indices.size(), kNone);
    }
    if (has_vt_) corner_vt_.push_back(ti);
    if (has_vn_) corner_vn_.push_back(ni);
    mesh.indices.push_back(vi);
    p = skipBlanks(q, e);
  }
  size_t size = mesh.indices.size() - first;
  if (size < 3) return error("face has {} vertices; a face needs at least 3", size);
  if (mesh.indices.size() >= kNone) return error("more than 2^32 - 1 face indices");
  mesh.offsets.push_back(uint32_t(mesh.indices.size()));
  if (max_v > max_v_.value) max_v_ = {max_v, line_};
  if (max_t > max_vt_.value) max_vt_ = {max_t, line_};
  if (max_n > max_vn_.value) max_vn_ = {max_n, line_};
  return Status::ok();
}

void ObjParser::beginPart(std::string name, int32_t material) {
  parts_used_ = true;
  uint32_t faces = uint32_t(doc_.mesh.faceCount());
  if (faces > current_.first_face) {
    current_.face_count = faces - current_.first_face;
    doc_.parts.push_back(current_);
  }
  current_ = MeshPart{std::move(name), faces, 0, material};
}

void ObjParser::useMaterial(std::string_view name) {
  std::string key(name);
  auto it = material_index_.find(key);
  int32_t m;
  if (it == material_index_.end()) {
    // Not (yet) defined: a placeholder a later mtllib may fill in.
    m = int32_t(doc_.materials.size());
    material_index_.emplace(key, m);
    doc_.materials.push_back(Material{key, {1, 1, 1, 1}, {}});
    material_defined_.push_back(false);
  } else {
    m = it->second;
  }
  if (material_first_use_.size() < doc_.materials.size()) {
    material_first_use_.resize(doc_.materials.size(), 0);
  }
  if (material_first_use_[size_t(m)] == 0) material_first_use_[size_t(m)] = line_;
  beginPart(current_.name, m);
}

void ObjParser::loadLibrary(std::string_view names) {
  if (names.empty()) {
    doc_.warnings.push_back(fmt::format("{}:{}: mtllib without a file name", name_, line_));
    return;
  }
  if (!options_.load_resource) {
    doc_.warnings.push_back(fmt::format(
        "{}:{}: material library {} not loaded (read from memory without a resource loader)", name_,
        line_, quoteToken(names)));
    return;
  }
  // Usually one name; several blank-separated ones are allowed. Try the whole text first so a
  // name with spaces works too.
  std::vector<std::string_view> candidates{names};
  if (names.find_first_of(" \t") != std::string_view::npos) {
    const char* p = names.data();
    const char* e = p + names.size();
    for (p = skipBlanks(p, e); p < e; p = skipBlanks(p, e)) {
      const char* te = tokenEnd(p, e);
      candidates.emplace_back(p, size_t(te - p));
      p = te;
    }
  }
  for (size_t c = 0; c < candidates.size(); ++c) {
    std::string uri(candidates[c]);
    if (!libraries_.insert(uri).second) {
      if (c == 0) return;  // read before: its materials are in already
      continue;
    }
    auto bytes = options_.load_resource(uri);
    if (bytes) {
      library_loaded_ = true;
      parseMtl(*bytes, uri, doc_.materials, material_defined_, material_index_, doc_.warnings);
      if (c == 0) return;  // the whole text named one library
      continue;
    }
    if (c == 0 && candidates.size() > 1) continue;  // try the single names
    doc_.warnings.push_back(fmt::format("{}:{}: material library {} not loaded: {}", name_, line_,
                                        quoteToken(uri), bytes.error()));
  }
}

Status ObjParser::finish() {
  auto& mesh = doc_.mesh;
  auto check = [&](const MaxIndex& max, size_t count, std::string_view what,
                   std::string_view plural) -> Status {
    if (max.value > int64_t(count)) {
      return Status::errorf("{}:{}: {} index {} is out of range (the file has {} {})", name_,
                            max.line, what, max.value, count, plural);
    }
    return Status::ok();
  };
  TESSERA_TRY(check(max_v_, mesh.positions.size(), "vertex", "vertices"));
  TESSERA_TRY(check(max_vt_, texcoords_.size(), "texture coordinate", "texture coordinates"));
  TESSERA_TRY(check(max_vn_, normals_.size(), "normal", "normals"));

  const size_t vcount = mesh.positions.size();
  if (!mesh.colors.empty()) mesh.colors.resize(vcount, Vec4f{1, 1, 1, 1});

  // Per vertex when each vertex has one vt (vn) wherever it is used; else per corner, with
  // zeros for corners the file gave none.
  auto distribute = [&](const std::vector<uint32_t>& corner, const auto& values, auto& per_vertex,
                        auto& per_corner) {
    using T = typename std::decay_t<decltype(values)>::value_type;
    std::vector<uint32_t> of(vcount, kNone);
    bool unique = true;
    for (size_t k = 0; k < corner.size() && unique; ++k) {
      uint32_t c = corner[k];
      uint32_t& o = of[mesh.indices[k]];
      if (c == kNone || (o != kNone && o != c)) unique = false;
      o = c;
    }
    if (unique) {
      per_vertex.assign(vcount, T{});
      for (size_t v = 0; v < vcount; ++v)
        if (of[v] != kNone) per_vertex[v] = values[of[v]];
    } else {
      per_corner.resize(corner.size());
      for (size_t k = 0; k < corner.size(); ++k)
        per_corner[k] = corner[k] == kNone ? T{} : values[corner[k]];
    }
  };
  if (has_vt_) distribute(corner_vt_, texcoords_, mesh.uvs, mesh.corner_uvs);
  if (has_vn_) distribute(corner_vn_, normals_, mesh.normals, mesh.corner_normals);

  if (parts_used_) {
    uint32_t faces = uint32_t(mesh.faceCount());
    if (faces > current_.first_face) {
      current_.face_count = faces - current_.first_face;
      doc_.parts.push_back(current_);
    }
  }
  if (library_loaded_) {
    for (size_t m = 0; m < doc_.materials.size(); ++m) {
      if (!material_defined_[m]) {
        doc_.warnings.push_back(fmt::format("{}:{}: material {} is not defined in the libraries",
                                            name_, material_first_use_[m],
                                            quoteToken(doc_.materials[m].name)));
      }
    }
  }
  if (doc_.nonfinite_values > 0) {
    doc_.warnings.push_back(fmt::format("{}:{}: {} non-finite coordinate value(s), the first here",
                                        name_, first_nonfinite_line_, doc_.nonfinite_values));
  }
  if (skipped_elements_ > 0) {
    doc_.warnings.push_back(fmt::format("{}:{}: {} line/point element(s) skipped", name_,
                                        skipped_line_, skipped_elements_));
  }
  if (unknown_count_ > 0) {
    doc_.warnings.push_back(fmt::format("{}:{}: {} line(s) with unknown statements such as {}",
                                        name_, unknown_line_, unknown_count_,
                                        quoteToken(unknown_keyword_)));
  }
  return Status::ok();
}

Expected<MeshDocument> ObjParser::run() {
  doc_.format = Format::kObj;
  const char* p = begin_;
  while (p < end_) {
    ++line_;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', size_t(end_ - p)));
    if (!eol) eol = end_;
    const char* b = skipBlanks(p, eol);
    const char* ke = tokenEnd(b, eol);
    const size_t klen = size_t(ke - b);
    const char* next = eol + (eol < end_ ? 1 : 0);
    if (klen == 0 || *b == '#') {
      p = next;
      continue;
    }
    Status s;
    if (b[0] == 'v' && klen == 1) {
      s = parseVertex(ke, eol);
    } else if (b[0] == 'f' && klen == 1) {
      s = parseFace(ke, eol);
    } else if (b[0] == 'v' && klen == 2 && b[1] == 't') {
      s = parseTexcoord(ke, eol);
    } else if (b[0] == 'v' && klen == 2 && b[1] == 'n') {
      s = parseNormal(ke, eol);
    } else {
      std::string_view key(b, klen);
      if (key == "g" || key == "o") {
        beginPart(std::string(trimmed(ke, eol)), current_.material);
      } else if (key == "usemtl") {
        useMaterial(trimmed(ke, eol));
      } else if (key == "mtllib") {
        loadLibrary(trimmed(ke, eol));
      } else if (key == "l" || key == "p") {
        if (skipped_elements_++ == 0) skipped_line_ = line_;
      } else if (key == "s" || key == "vp" || key == "mg" || key == "cstype" || key == "deg" ||
                 key == "bmat" || key == "step" || key == "curv" || key == "curv2" ||
                 key == "surf" || key == "parm" || key == "trim" || key == "hole" ||
                 key == "scrv" || key == "sp" || key == "end" || key == "con" || key == "lod" ||
                 key == "usemap" || key == "maplib" || key == "bevel" || key == "c_interp" ||
                 key == "d_interp" || key == "shadow_obj" || key == "trace_obj" || key == "ctech" ||
                 key == "stech" || key == "call" || key == "csh") {
        // Known statements without meaning for a polygon mesh.
      } else {
        if (unknown_count_++ == 0) {
          unknown_line_ = line_;
          unknown_keyword_ = std::string(key.substr(0, 32));
        }
      }
    }
    if (!s) return s;
    p = next;
  }
  TESSERA_TRY(finish());
  return std::move(doc_);
}

}  // namespace

Expected<MeshDocument> readObj(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options) {
  return ObjParser(data, name, options).run();
}

Expected<MeshDocument> readObjFile(const std::string& path, const ReadOptions& options) {
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  return readObj(*bytes, path, withLoaderBeside(path, options));
}

}  // namespace tessera::io
