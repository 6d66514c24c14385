// OFF reader and writer — seed 000 "File Formats", the shared-vertex representation: a vertex
// list [x y z] followed by faces given as index lists into it.
//
// Grammar (Geomview's, as found in the wild):
//   [ST][C][N][4][n]OFF [NV NF NE]     keyword; the counts may follow on the same line
//   [Ndim]                             only for nOFF (3 is the only dimension accepted)
//   NV NF NE                           NE is optional and ignored
//   x y z [w] [nx ny nz] [r g b [a]] [s t]          one vertex per line
//   n i0 … i(n-1) [r g b [a] | colormap-index]      one face per line
// '#' starts a comment anywhere. Vertices and faces are line-oriented: values after the required
// ones on the same line are the colour (vertex: needed with C, ignored without; face: optional).
// A colour written with integers is 0..255, with decimals 0..1 (Geomview's rule). 4OFF
// coordinates are homogeneous and divided by w. Binary OFF is rejected with a clear message.
//
// Bounds: before reserving memory the header counts are checked against the bytes left, at
// two bytes per number ("0 " is the shortest a number can be written).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "tessera/mesh/io/detail/io_common.h"
#include "tessera/mesh/io/detail/text_cursor.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using detail::quoteToken;
using detail::TextCursor;

constexpr Vec4f kDefaultColor{1, 1, 1, 1};
constexpr int kMaxLineValues = 8;  // more trailing values than this on a line is an error

struct OffHeader {
  bool st = false;
  bool color = false;
  bool normal = false;
  bool homogeneous = false;
  bool ndim = false;
};

// "[ST][C][N][4][n]OFF": each prefix at most once; the usual order is not enforced.
bool parseOffKeyword(std::string_view keyword, OffHeader& header) {
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF") return false;
  std::string_view prefix = keyword.substr(0, keyword.size() - 3);
  while (!prefix.empty()) {
    if (prefix.starts_with("ST") && !header.st) {
      header.st = true;
      prefix.remove_prefix(2);
      continue;
    }
    bool* flag = nullptr;
    switch (prefix[0]) {
      case 'C':
        flag = &header.color;
        break;
      case 'N':
        flag = &header.normal;
        break;
      case '4':
        flag = &header.homogeneous;
        break;
      case 'n':
        flag = &header.ndim;
        break;
      default:
        return false;
    }
    if (*flag) return false;
    *flag = true;
    prefix.remove_prefix(1);
  }
  return true;
}

bool looksDecimal(std::string_view token) {
  return token.find_first_of(".eEnNiI") != std::string_view::npos;
}

class OffReader {
 public:
  OffReader(std::span<const uint8_t> data, const std::string& name, const ReadOptions& options)
      : c_(data, name), options_(options) {}

  Expected<MeshDocument> read() {
    TESSERA_TRY(readHeader());
    TESSERA_TRY(readVertices());
    TESSERA_TRY(readFaces());
    tally_.finish(doc_);
    doc_.format = Format::kOff;
    return std::move(doc_);
  }

 private:
  Status readHeader() {
    std::string_view keyword = c_.word();
    if (!parseOffKeyword(keyword, header_)) {
      return c_.errorAtLine("expected an OFF header keyword ('OFF', 'COFF', 'NOFF', ...), found {}",
                            quoteToken(keyword));
    }
    TextCursor::Mark after_keyword = c_.mark();
    if (detail::equalsNoCase(c_.wordOnLine(), "binary"))
      return c_.errorAtLine("binary OFF is not supported (convert it to ascii OFF)");
    c_.reset(after_keyword);
    if (header_.ndim) {
      int64_t dim = 0;
      TESSERA_TRY(readCount(dim, "the dimension of nOFF"));
      if (dim != 3) return c_.errorAtLine("nOFF dimension {} is not supported (only 3)", dim);
    }
    int64_t nv = 0, nf = 0;
    TESSERA_TRY(readCount(nv, "the vertex count"));
    TESSERA_TRY(readCount(nf, "the face count"));
    // NE is optional: read it only when it is on the counts line.
    c_.skipBlanks();
    if (!c_.atLineEnd()) {
      int64_t ne = 0;
      TESSERA_TRY(readCount(ne, "the edge count"));
    }
    // A vertex needs 3 numbers (+3 normal, +3 colour, +1 w, +2 texture), a face at least 4,
    // each at least two bytes ("0 "); the last number needs no separator. Saturating
    // arithmetic: a count near 2^63 must not wrap around to a small size.
    const uint64_t left = c_.remaining() + 1;
    const uint64_t per_vertex = 3 + (header_.homogeneous ? 1 : 0) + (header_.normal ? 3 : 0) +
                                (header_.color ? 3 : 0) + (header_.st ? 2 : 0);
    const uint64_t need = detail::addSaturated(detail::mulSaturated(2 * per_vertex, uint64_t(nv)),
                                               detail::mulSaturated(8, uint64_t(nf)));
    if (need > left) {
      return c_.errorAtLine(
          "header count larger than the file can hold: {} vertices and {} faces need at least {} "
          "bytes, {} are left",
          nv, nf, need, left - 1);
    }
    nv_ = uint64_t(nv);
    nf_ = uint64_t(nf);
    return Status::ok();
  }

  Status readCount(int64_t& out, const char* what) {
    std::string_view t = c_.word();
    if (t.empty()) return c_.errorAtLine("truncated file: expected {}", what);
    auto v = TextCursor::parseNumber<int64_t>(t);
    if (!v)
      return c_.errorAtLine("non-numeric token {} where {} was expected", quoteToken(t), what);
    if (*v < 0) return c_.errorAtLine("negative count {} for {}", *v, what);
    out = *v;
    return Status::ok();
  }

  Status readFloat(float& out, uint64_t vertex, const char* what) {
    std::string_view t = c_.word();
    if (t.empty()) {
      return c_.errorAtLine("truncated file: expected {} vertices, found {} (missing {})", nv_,
                            vertex, what);
    }
    auto v = TextCursor::parseNumber<float>(t);
    if (!v) {
      return c_.errorAtLine("non-numeric token {} where vertex {} {} was expected", quoteToken(t),
                            vertex, what);
    }
    out = *v;
    return Status::ok();
  }

  // The values left on the current line (up to a comment), for colours and texture coordinates.
  Status readRestOfLine(std::string_view (&values)[kMaxLineValues], int& count, const char* what,
                        uint64_t index) {
    count = 0;
    for (;;) {
      c_.skipBlanks();
      if (c_.atLineEnd()) break;
      std::string_view t = c_.wordOnLine();
      if (t.empty()) break;  // a '\f' or '\v' stops words and blanks alike
      if (count == kMaxLineValues)
        return c_.errorAtLine("too many values on the line of {} {}", what, index);
      if (!TextCursor::parseNumber<float>(t))
        return c_.errorAtLine("non-numeric token {} on the line of {} {}", quoteToken(t), what,
                              index);
      values[count++] = t;
    }
    return Status::ok();
  }

  static Vec4f parseColor(const std::string_view* values, int count) {
    bool decimal = false;
    for (int i = 0; i < count; ++i) decimal = decimal || looksDecimal(values[i]);
    const float divisor = decimal ? 1.0f : 255.0f;
    Vec4f color = kDefaultColor;
    for (int i = 0; i < count; ++i) color[i] = *TextCursor::parseNumber<float>(values[i]) / divisor;
    return color;
  }

  Status readVertices() {
    PolygonMesh& m = doc_.mesh;
    m.positions.resize(nv_);
    if (header_.normal) m.normals.resize(nv_);
    if (header_.color) m.colors.resize(nv_);
    if (header_.st) m.uvs.resize(nv_);
    std::string_view rest[kMaxLineValues];
    for (uint64_t v = 0; v < nv_; ++v) {
      Vec3f p;
      TESSERA_TRY(readFloat(p.x, v, "x"));
      TESSERA_TRY(readFloat(p.y, v, "y"));
      TESSERA_TRY(readFloat(p.z, v, "z"));
      if (header_.homogeneous) {
        float w = 1;
        TESSERA_TRY(readFloat(w, v, "w"));
        p = Vec3f{p.x / w, p.y / w, p.z / w};
      }
      m.positions[v] = p;
      if (int bad = detail::nonfiniteCount(p))
        TESSERA_TRY(tally_.add(uint64_t(bad), v, place(), options_.strict));
      if (header_.normal) {
        Vec3f& n = m.normals[v];
        TESSERA_TRY(readFloat(n.x, v, "nx"));
        TESSERA_TRY(readFloat(n.y, v, "ny"));
        TESSERA_TRY(readFloat(n.z, v, "nz"));
      }
      if (!header_.color && !header_.st) {
        c_.skipLine();  // extra values on a plain vertex line are ignored
        continue;
      }
      int count = 0;
      TESSERA_TRY(readRestOfLine(rest, count, "vertex", v));
      int color_count = count - (header_.st ? 2 : 0);
      if (header_.color && color_count != 3 && color_count != 4) {
        return c_.errorAtLine("vertex {} has {} colour values (expected 3 or 4{})", v,
                              std::max(color_count, 0), header_.st ? " before s t" : "");
      }
      if (!header_.color && color_count < 0)
        return c_.errorAtLine("vertex {} is missing its texture coordinates s t", v);
      if (header_.color) m.colors[v] = parseColor(rest, color_count);
      if (header_.st) {
        m.uvs[v] = Vec2f{*TextCursor::parseNumber<float>(rest[count - 2]),
                         *TextCursor::parseNumber<float>(rest[count - 1])};
      }
    }
    return Status::ok();
  }

  Status readFaces() {
    PolygonMesh& m = doc_.mesh;
    m.offsets.reserve(nf_ + 1);
    m.indices.reserve(3 * nf_);
    std::string_view rest[kMaxLineValues];
    for (uint64_t f = 0; f < nf_; ++f) {
      std::string_view t = c_.word();
      if (t.empty()) return c_.errorAtLine("truncated file: expected {} faces, found {}", nf_, f);
      auto n = TextCursor::parseNumber<int64_t>(t);
      if (!n) {
        return c_.errorAtLine("non-numeric token {} where the vertex count of face {} was expected",
                              quoteToken(t), f);
      }
      if (*n < 3) return c_.errorAtLine("face {} has {} vertices (a face needs at least 3)", f, *n);
      if (uint64_t(*n) > c_.remaining() / 2 + 1 ||
          m.indices.size() + uint64_t(*n) > std::numeric_limits<uint32_t>::max()) {
        return c_.errorAtLine(
            "truncated file: face {} declares {} vertices, more than the rest "
            "of the file holds",
            f, *n);
      }
      for (int64_t k = 0; k < *n; ++k) {
        t = c_.word();
        if (t.empty()) {
          return c_.errorAtLine("truncated file: face {} ends after {} of its {} indices", f, k,
                                *n);
        }
        auto index = TextCursor::parseNumber<int64_t>(t);
        if (!index) {
          return c_.errorAtLine("non-numeric token {} where an index of face {} was expected",
                                quoteToken(t), f);
        }
        if (*index < 0 || uint64_t(*index) >= nv_) {
          return c_.errorAtLine(
              "face {} has vertex index {} out of range (the file has {} "
              "vertices)",
              f, *index, nv_);
        }
        m.indices.push_back(uint32_t(*index));
      }
      m.offsets.push_back(uint32_t(m.indices.size()));
      int count = 0;
      TESSERA_TRY(readRestOfLine(rest, count, "face", f));
      if (count == 3 || count == 4) {
        if (m.face_colors.empty()) m.face_colors.assign(f, kDefaultColor);
        m.face_colors.push_back(parseColor(rest, count));
      } else if (count == 0 || count == 1) {  // no colour, or a colormap index (ignored)
        if (!m.face_colors.empty()) m.face_colors.push_back(kDefaultColor);
      } else {
        return c_.errorAtLine("face {} is followed by {} values (a colour has 3 or 4)", f, count);
      }
    }
    return Status::ok();
  }

  std::string place() const { return fmt::format("{}:{}", c_.name(), c_.line()); }

  TextCursor c_;
  const ReadOptions& options_;
  OffHeader header_;
  uint64_t nv_ = 0;
  uint64_t nf_ = 0;
  MeshDocument doc_;
  detail::NonfiniteTally tally_;
};

}  // namespace

Expected<MeshDocument> readOff(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options) {
  return OffReader(data, name, options).read();
}

Expected<std::vector<uint8_t>> writeOff(const PolygonMesh& mesh) {
  TESSERA_TRY(detail::validateForWrite(mesh));
  const bool st = !mesh.uvs.empty(), color = !mesh.colors.empty(), normal = !mesh.normals.empty();
  fmt::memory_buffer out;
  auto text = [&out](std::string_view s) { out.append(s); };
  text(st ? "ST" : "");
  text(color ? "C" : "");
  text(normal ? "N" : "");
  text("OFF\n");
  fmt::format_to(std::back_inserter(out), "{} {} 0\n", mesh.positions.size(), mesh.faceCount());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3f& p = mesh.positions[v];
    fmt::format_to(std::back_inserter(out), "{} {} {}", p.x, p.y, p.z);
    if (normal) {
      const Vec3f& n = mesh.normals[v];
      fmt::format_to(std::back_inserter(out), " {} {} {}", n.x, n.y, n.z);
    }
    if (color) {
      for (int i = 0; i < 4; ++i) {
        text(" ");
        detail::appendDecimal(out, mesh.colors[v][i]);
      }
    }
    if (st) fmt::format_to(std::back_inserter(out), " {} {}", mesh.uvs[v].x, mesh.uvs[v].y);
    text("\n");
  }
  for (size_t f = 0; f < mesh.faceCount(); ++f) {
    fmt::format_to(std::back_inserter(out), "{}", mesh.faceSize(f));
    for (uint32_t i : mesh.face(f)) fmt::format_to(std::back_inserter(out), " {}", i);
    if (!mesh.face_colors.empty()) {
      for (int i = 0; i < 4; ++i) {
        text(" ");
        detail::appendDecimal(out, mesh.face_colors[f][i]);
      }
    }
    text("\n");
  }
  return detail::toBytes(out);
}

}  // namespace tessera::io
