// PLY reader and writer (ascii, binary little and big endian). PLY is not in the seeds; it is
// a shared-vertex format in the sense of seed 000 "File Formats" (a vertex element, then faces
// as index lists) with a self-describing header of elements and typed properties.
//
// Header: "ply", "format ascii|binary_little_endian|binary_big_endian 1.0", then "element NAME
// COUNT" each followed by its "property TYPE NAME" / "property list COUNT_TYPE ITEM_TYPE NAME"
// lines, "comment"/"obj_info" lines anywhere, and "end_header". Types: char uchar short ushort
// int uint float double and int8 uint8 int16 uint16 int32 uint32 float32 float64.
//
// What is kept: vertex x y z, nx ny nz, red green blue alpha (integers scaled by the type's
// maximum, floats as they are), u v / s t / texture_u texture_v; face vertex_indices (or
// vertex_index) and red green blue alpha. Every other element and property, lists included, is
// read past by its declared type (so unknown data never desynchronises the reader).
//
// Bounds: every element's minimum size (binary: the bytes of its scalars and list counts, plus
// three indices for the face list; ascii: two bytes per number) times its count is checked
// against the bytes after the header before anything is reserved; each list count is checked
// against the bytes left before it is read. Speed: float32 x y z vertices are copied as blocks
// and "list uchar int" triangles take a branch-light loop; everything else takes the general
// path, a switch per property.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/mesh/io/detail/io_common.h"
#include "tessera/mesh/io/detail/text_cursor.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using detail::quoteToken;
using detail::TextCursor;

enum class Scalar : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

size_t scalarSize(Scalar t) {
  switch (t) {
    case Scalar::kInt8:
    case Scalar::kUint8:
      return 1;
    case Scalar::kInt16:
    case Scalar::kUint16:
      return 2;
    case Scalar::kInt32:
    case Scalar::kUint32:
    case Scalar::kFloat32:
      return 4;
    case Scalar::kFloat64:
      return 8;
  }
  return 1;
}
bool isIntegral(Scalar t) {
  return t != Scalar::kFloat32 && t != Scalar::kFloat64;
}
// The value an integer colour channel is divided by to land in [0, 1].
double colorMax(Scalar t) {
  switch (t) {
    case Scalar::kInt8:
      return 127.0;
    case Scalar::kUint8:
      return 255.0;
    case Scalar::kInt16:
      return 32767.0;
    case Scalar::kUint16:
      return 65535.0;
    case Scalar::kInt32:
      return 2147483647.0;
    case Scalar::kUint32:
      return 4294967295.0;
    default:
      return 1.0;
  }
}

std::optional<Scalar> scalarFromName(std::string_view s) {
  struct Entry {
    std::string_view name;
    Scalar type;
  };
  static constexpr Entry kTable[] = {
      {"char", Scalar::kInt8},      {"int8", Scalar::kInt8},       {"uchar", Scalar::kUint8},
      {"uint8", Scalar::kUint8},    {"short", Scalar::kInt16},     {"int16", Scalar::kInt16},
      {"ushort", Scalar::kUint16},  {"uint16", Scalar::kUint16},   {"int", Scalar::kInt32},
      {"int32", Scalar::kInt32},    {"uint", Scalar::kUint32},     {"uint32", Scalar::kUint32},
      {"float", Scalar::kFloat32},  {"float32", Scalar::kFloat32}, {"double", Scalar::kFloat64},
      {"float64", Scalar::kFloat64}};
  for (const Entry& e : kTable)
    if (e.name == s) return e.type;
  return std::nullopt;
}

enum class Role : uint8_t {
  kNone,
  kX,
  kY,
  kZ,
  kNx,
  kNy,
  kNz,
  kRed,
  kGreen,
  kBlue,
  kAlpha,
  kU,
  kV,
  kIndices,
};

enum class Kind : uint8_t { kOther, kVertex, kFace };

struct Property {
  std::string name;
  Scalar type = Scalar::kFloat32;
  bool is_list = false;
  Scalar count_type = Scalar::kUint8;
  Role role = Role::kNone;
  double divisor = 1;  // colour channels: the integer type's maximum
};

struct Element {
  std::string name;
  uint64_t count = 0;
  size_t line = 0;
  Kind kind = Kind::kOther;
  std::vector<Property> props;
};

Role vertexRole(std::string_view n) {
  if (n == "x") return Role::kX;
  if (n == "y") return Role::kY;
  if (n == "z") return Role::kZ;
  if (n == "nx") return Role::kNx;
  if (n == "ny") return Role::kNy;
  if (n == "nz") return Role::kNz;
  if (n == "red" || n == "diffuse_red") return Role::kRed;
  if (n == "green" || n == "diffuse_green") return Role::kGreen;
  if (n == "blue" || n == "diffuse_blue") return Role::kBlue;
  if (n == "alpha") return Role::kAlpha;
  if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") return Role::kU;
  if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") return Role::kV;
  return Role::kNone;
}
Role faceRole(std::string_view n) {
  if (n == "vertex_indices" || n == "vertex_index") return Role::kIndices;
  if (n == "red") return Role::kRed;
  if (n == "green") return Role::kGreen;
  if (n == "blue") return Role::kBlue;
  if (n == "alpha") return Role::kAlpha;
  return Role::kNone;
}
bool isColorRole(Role r) {
  return r == Role::kRed || r == Role::kGreen || r == Role::kBlue || r == Role::kAlpha;
}

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && TextCursor::isSpace(line[i])) ++i;
    size_t b = i;
    while (i < line.size() && !TextCursor::isSpace(line[i])) ++i;
    if (i > b) words.push_back(line.substr(b, i - b));
  }
  return words;
}

// Where a value goes. Shared by the ascii and binary paths, so both keep the same semantics.
class Sink {
 public:
  explicit Sink(PolygonMesh& mesh) : m_(mesh) {}

  void beginVertices(const Element& e) {
    bool normals = false, colors = false, uvs = false;
    for (const Property& p : e.props) {
      normals = normals || p.role == Role::kNx || p.role == Role::kNy || p.role == Role::kNz;
      colors = colors || isColorRole(p.role);
      uvs = uvs || p.role == Role::kU || p.role == Role::kV;
    }
    detail::reserveOutput(m_.positions, e.count);
    m_.positions.assign(e.count, Vec3f{});
    if (normals) m_.normals.assign(e.count, Vec3f{});
    if (colors) m_.colors.assign(e.count, Vec4f{0, 0, 0, 1});
    if (uvs) m_.uvs.assign(e.count, Vec2f{});
  }
  void beginFaces(const Element& e) {
    for (const Property& p : e.props)
      if (isColorRole(p.role) && m_.face_colors.empty())
        m_.face_colors.assign(e.count, Vec4f{0, 0, 0, 1});
  }

  void vertexValue(const Property& p, uint64_t i, double v) {
    switch (p.role) {
      case Role::kX:
        m_.positions[i].x = float(v);
        break;
      case Role::kY:
        m_.positions[i].y = float(v);
        break;
      case Role::kZ:
        m_.positions[i].z = float(v);
        break;
      case Role::kNx:
        m_.normals[i].x = float(v);
        break;
      case Role::kNy:
        m_.normals[i].y = float(v);
        break;
      case Role::kNz:
        m_.normals[i].z = float(v);
        break;
      case Role::kRed:
        m_.colors[i].x = float(v / p.divisor);
        break;
      case Role::kGreen:
        m_.colors[i].y = float(v / p.divisor);
        break;
      case Role::kBlue:
        m_.colors[i].z = float(v / p.divisor);
        break;
      case Role::kAlpha:
        m_.colors[i].w = float(v / p.divisor);
        break;
      case Role::kU:
        m_.uvs[i].x = float(v);
        break;
      case Role::kV:
        m_.uvs[i].y = float(v);
        break;
      default:
        break;
    }
  }
  void faceValue(const Property& p, uint64_t i, double v) {
    switch (p.role) {
      case Role::kRed:
        m_.face_colors[i].x = float(v / p.divisor);
        break;
      case Role::kGreen:
        m_.face_colors[i].y = float(v / p.divisor);
        break;
      case Role::kBlue:
        m_.face_colors[i].z = float(v / p.divisor);
        break;
      case Role::kAlpha:
        m_.face_colors[i].w = float(v / p.divisor);
        break;
      default:
        break;
    }
  }

 private:
  PolygonMesh& m_;
};

// ---- value sources: the same element walk reads ascii tokens or binary bytes ----

enum class Got : uint8_t { kOk, kEnd, kBad };

class BinarySource {
 public:
  BinarySource(std::span<const uint8_t> file, size_t pos, bool big_endian, const std::string& name)
      : base_(file.data()), size_(file.size()), pos_(pos), big_(big_endian), name_(name) {}

  Got scalar(Scalar t, double& v) {
    size_t n = scalarSize(t);
    if (size_ - pos_ < n) return Got::kEnd;
    v = load(t, base_ + pos_, big_);
    pos_ += n;
    return Got::kOk;
  }
  // Can `count` values of type t still follow?
  bool canHold(uint64_t count, Scalar t) const { return count <= (size_ - pos_) / scalarSize(t); }
  uint64_t room() const { return size_ - pos_; }  // bytes
  void skip(uint64_t count, Scalar t) { pos_ += size_t(count) * scalarSize(t); }

  std::string where() const { return fmt::format("{}: byte {}", name_, pos_); }
  std::string whereAt(size_t pos) const { return fmt::format("{}: byte {}", name_, pos); }
  // A cheap place to name later: the byte offset.
  size_t mark() const { return pos_; }
  size_t pos() const { return pos_; }
  void setPos(size_t pos) { pos_ = pos; }
  size_t left() const { return size_ - pos_; }
  const uint8_t* data() const { return base_; }
  bool bigEndian() const { return big_; }

  static double load(Scalar t, const uint8_t* p, bool big) {
    switch (t) {
      case Scalar::kInt8:
        return double(int8_t(*p));
      case Scalar::kUint8:
        return double(*p);
      case Scalar::kInt16:
        return double(detail::load<int16_t>(p, big));
      case Scalar::kUint16:
        return double(detail::load<uint16_t>(p, big));
      case Scalar::kInt32:
        return double(detail::load<int32_t>(p, big));
      case Scalar::kUint32:
        return double(detail::load<uint32_t>(p, big));
      case Scalar::kFloat32:
        return double(detail::load<float>(p, big));
      case Scalar::kFloat64:
        return detail::load<double>(p, big);
    }
    return 0;
  }

 private:
  const uint8_t* base_;
  size_t size_;
  size_t pos_;
  bool big_;
  const std::string& name_;
};

class AsciiSource {
 public:
  explicit AsciiSource(TextCursor& cursor) : c_(cursor) {}

  Got scalar(Scalar t, double& v) {
    std::string_view tok = c_.token(0);
    if (tok.empty()) return Got::kEnd;
    last_ = tok;
    if (t == Scalar::kFloat32) {
      auto f = TextCursor::parseNumber<float>(tok);
      if (!f) return Got::kBad;
      v = double(*f);  // parsed as float directly: no double rounding
      return Got::kOk;
    }
    if (isIntegral(t)) {
      if (auto i = TextCursor::parseNumber<int64_t>(tok)) {
        v = double(*i);
        return Got::kOk;
      }
    }
    auto d = TextCursor::parseNumber<double>(tok);
    if (!d) return Got::kBad;
    if (isIntegral(t) && !(std::isfinite(*d) && *d == std::floor(*d))) return Got::kBad;
    v = *d;
    return Got::kOk;
  }
  bool canHold(uint64_t count, Scalar) const { return count <= c_.remaining() / 2 + 1; }
  uint64_t room() const { return (c_.remaining() + 1) / 2; }  // numbers, two bytes each
  void skip(uint64_t, Scalar) {}  // ascii lists are read value by value (see skipList)
  std::string where() const { return fmt::format("{}:{}", c_.name(), c_.line()); }
  std::string whereAt(size_t line) const { return fmt::format("{}:{}", c_.name(), line); }
  // A cheap place to name later: the line of the next token.
  size_t mark() {
    c_.skipWhitespace(0);
    return c_.line();
  }
  std::string_view lastToken() const { return last_; }

 private:
  TextCursor& c_;
  std::string_view last_;
};

// ---- the reader ----

class PlyReader {
 public:
  PlyReader(std::span<const uint8_t> data, const std::string& name, const ReadOptions& options)
      : data_(data), name_(name), options_(options), c_(data, name), sink_(doc_.mesh) {}

  Expected<MeshDocument> read() {
    TESSERA_TRY(readHeader());
    TESSERA_TRY(checkCounts());
    if (format_ == Format::kPlyAscii) {
      AsciiSource src(c_);
      for (const Element& e : elements_) TESSERA_TRY(readElement(src, e));
    } else {
      BinarySource src(data_, data_start_, format_ == Format::kPlyBinaryBigEndian, name_);
      for (const Element& e : elements_) TESSERA_TRY(readBinaryElement(src, e));
    }
    tally_.finish(doc_);
    doc_.format = format_;
    return std::move(doc_);
  }

 private:
  template <typename... Args>
  Status headerError(size_t line, fmt::format_string<Args...> format, Args&&... args) const {
    return Status::error(fmt::format("{}:{}: ", name_, line) +
                         fmt::format(format, std::forward<Args>(args)...));
  }

  // ---- header ----
  Status readHeader() {
    std::string_view magic = c_.readLine();
    if (magic != "ply")
      return Status::errorf("{}:1: not a PLY file: the first line is not 'ply'", name_);
    Element* current = nullptr;
    bool have_format = false;
    size_t end_line = 0;
    for (;;) {
      if (c_.atEnd()) return c_.errorAtLine("truncated file: the header has no 'end_header'");
      const size_t line = c_.line();
      std::string_view text = c_.readLine();
      std::vector<std::string_view> w = splitWords(text);
      if (w.empty()) continue;
      const std::string_view key = w[0];
      if (key == "comment" || key == "obj_info") continue;
      if (key == "end_header") {
        end_line = line;
        break;
      }
      if (key == "format") {
        if (w.size() < 2) return headerError(line, "'format' needs a type");
        if (w[1] == "ascii") {
          format_ = Format::kPlyAscii;
        } else if (w[1] == "binary_little_endian") {
          format_ = Format::kPlyBinaryLittleEndian;
        } else if (w[1] == "binary_big_endian") {
          format_ = Format::kPlyBinaryBigEndian;
        } else {
          return headerError(line, "unknown PLY format {}", quoteToken(w[1]));
        }
        have_format = true;
      } else if (key == "element") {
        if (w.size() != 3) return headerError(line, "'element' needs a name and a count");
        if (w[2].starts_with('-'))
          return headerError(line, "negative element count {}", quoteToken(w[2]));
        auto count = TextCursor::parseNumber<uint64_t>(w[2]);
        if (!count)
          return headerError(line, "non-numeric token {} as element count", quoteToken(w[2]));
        Element e;
        e.name = std::string(w[1]);
        e.count = *count;
        e.line = line;
        if (e.name == "vertex") e.kind = Kind::kVertex;
        if (e.name == "face") e.kind = Kind::kFace;
        for (const Element& other : elements_) {
          if (e.kind != Kind::kOther && other.name == e.name)
            return headerError(line, "a second '{}' element", e.name);
        }
        elements_.push_back(std::move(e));
        current = &elements_.back();
      } else if (key == "property") {
        if (!current) return headerError(line, "'property' before any 'element'");
        Property p;
        if (w.size() >= 2 && w[1] == "list") {
          if (w.size() != 5)
            return headerError(line, "'property list' needs a count type, an item type and a name");
          auto ct = scalarFromName(w[2]);
          auto it = scalarFromName(w[3]);
          if (!ct || !isIntegral(*ct))
            return headerError(line, "list count type {} is not an integer type", quoteToken(w[2]));
          if (!it) return headerError(line, "unknown property type {}", quoteToken(w[3]));
          p.is_list = true;
          p.count_type = *ct;
          p.type = *it;
          p.name = std::string(w[4]);
        } else {
          if (w.size() != 3) return headerError(line, "'property' needs a type and a name");
          auto t = scalarFromName(w[1]);
          if (!t) return headerError(line, "unknown property type {}", quoteToken(w[1]));
          p.type = *t;
          p.name = std::string(w[2]);
        }
        if (current->kind == Kind::kVertex) p.role = p.is_list ? Role::kNone : vertexRole(p.name);
        if (current->kind == Kind::kFace) {
          p.role = faceRole(p.name);
          if (p.role == Role::kIndices && !p.is_list)
            return headerError(line, "face property '{}' must be a list", p.name);
          if (p.role != Role::kIndices && p.is_list) p.role = Role::kNone;
        }
        if (isColorRole(p.role) && isIntegral(p.type)) p.divisor = colorMax(p.type);
        current->props.push_back(std::move(p));
      } else {
        return headerError(line, "unknown header keyword {}", quoteToken(key));
      }
    }
    if (!have_format) return headerError(end_line, "the header has no 'format' line");
    data_start_ = size_t(c_.position() - reinterpret_cast<const char*>(data_.data()));
    for (const Element& e : elements_) {
      if (e.kind == Kind::kVertex) {
        if (e.count > std::numeric_limits<uint32_t>::max())
          return Status::errorf("{}:{}: {} vertices are more than 32-bit indices address", name_,
                                e.line, e.count);
        bool x = false, y = false, z = false;
        for (const Property& p : e.props) {
          x = x || p.role == Role::kX;
          y = y || p.role == Role::kY;
          z = z || p.role == Role::kZ;
        }
        if (!(x && y && z) && e.count > 0)
          return Status::errorf("{}:{}: element 'vertex' has no x, y and z properties", name_,
                                e.line);
        vertex_count_ = e.count;
      }
      if (e.kind == Kind::kFace && e.count > 0) {
        int lists = 0;
        for (const Property& p : e.props) lists += p.role == Role::kIndices;
        if (lists != 1)
          return Status::errorf("{}:{}: element 'face' needs one vertex_indices list, it has {}",
                                name_, e.line, lists);
      }
      if (e.name == "tristrips" && e.count > 0)
        doc_.warnings.push_back(
            fmt::format("{}:{}: element 'tristrips' is not read", name_, e.line));
    }
    return Status::ok();
  }

  // The least an element can occupy: binary bytes, or ascii numbers. A face list counts as
  // three items, the fewest a valid face has.
  static uint64_t minimumSize(const Element& e, bool binary) {
    uint64_t size = 0;
    for (const Property& p : e.props) {
      if (!p.is_list) {
        size += binary ? scalarSize(p.type) : 1;
      } else {
        size += binary ? scalarSize(p.count_type) : 1;
        if (p.role == Role::kIndices) size += binary ? 3 * scalarSize(p.type) : 3;
      }
    }
    return size;
  }

  Status checkCounts() const {
    const bool binary = format_ != Format::kPlyAscii;
    const uint64_t left = data_.size() - data_start_;
    // ascii: two bytes per number, the last one needing no separator.
    const uint64_t budget = binary ? left : (left + 1) / 2;
    uint64_t total = 0;
    for (const Element& e : elements_) {
      uint64_t size = minimumSize(e, binary);
      if (size == 0) continue;
      if (e.count > (budget - total) / size) {
        return Status::errorf(
            "{}:{}: header count larger than the file can hold: element '{}' declares {} items "
            "of at least {} {}, but only {} bytes follow the header{}",
            name_, e.line, e.name, e.count, size, binary ? "bytes" : "numbers", left,
            total == 0 ? std::string()
            : binary   ? fmt::format(", {} after the elements before it", budget - total)
                       : fmt::format(", room for {} numbers after the elements before it",
                                     budget - total));
      }
      total += e.count * size;
    }
    return Status::ok();
  }

  // ---- the general element walk (ascii always, binary when no fast path applies) ----
  template <typename Source>
  Status readElement(Source& src, const Element& e) {
    if (e.props.empty()) return Status::ok();
    TESSERA_TRY(checkRoom(src, e));
    if (e.kind == Kind::kVertex) sink_.beginVertices(e);
    if (e.kind == Kind::kFace) {
      sink_.beginFaces(e);
      doc_.mesh.offsets.reserve(e.count + 1);
      doc_.mesh.indices.reserve(3 * e.count);
    }
    PolygonMesh& m = doc_.mesh;
    for (uint64_t i = 0; i < e.count; ++i) {
      size_t vertex_mark = 0;
      for (const Property& p : e.props) {
        if (e.kind == Kind::kVertex && p.role == Role::kX) vertex_mark = src.mark();
        if (!p.is_list) {
          double v = 0;
          TESSERA_TRY(value(src, p.type, v, e, i, p));
          if (e.kind == Kind::kVertex) sink_.vertexValue(p, i, v);
          if (e.kind == Kind::kFace) sink_.faceValue(p, i, v);
          continue;
        }
        const size_t count_mark = src.mark();
        double count_value = 0;
        TESSERA_TRY(value(src, p.count_type, count_value, e, i, p));
        if (count_value < 0) {
          return Status::errorf("{}: negative list count {} in property '{}' of {} {}",
                                src.whereAt(count_mark), count_value, p.name, e.name, i);
        }
        // ≤ 2^62 before the conversion (an ascii count may be any integer-valued number).
        const uint64_t n = count_value < 0x1p62 ? uint64_t(count_value) : uint64_t(1) << 62;
        if (!src.canHold(n, p.type)) {
          return Status::errorf(
              "{}: truncated file: list count {} in property '{}' of {} {} is larger than the "
              "rest of the file can hold",
              src.whereAt(count_mark), n, p.name, e.name, i);
        }
        if (p.role != Role::kIndices) {
          if constexpr (std::is_same_v<Source, BinarySource>) {
            src.skip(n, p.type);
          } else {
            for (uint64_t k = 0; k < n; ++k) {
              double ignored;
              TESSERA_TRY(value(src, p.type, ignored, e, i, p));
            }
          }
          continue;
        }
        if (n < 3) {
          return Status::errorf("{}: face {} has {} vertices (a face needs at least 3)",
                                src.whereAt(count_mark), i, n);
        }
        if (m.indices.size() + n > std::numeric_limits<uint32_t>::max())
          return Status::errorf("{}: more indices than 32-bit offsets address", src.where());
        for (uint64_t k = 0; k < n; ++k) {
          const size_t index_mark = src.mark();
          double v = 0;
          TESSERA_TRY(value(src, p.type, v, e, i, p));
          if (!(v >= 0 && v < double(vertex_count_)) || v != std::floor(v)) {
            return Status::errorf(
                "{}: face {} has vertex index {} out of range (the file has {} "
                "vertices)",
                src.whereAt(index_mark), i, v, vertex_count_);
          }
          m.indices.push_back(uint32_t(v));
        }
        m.offsets.push_back(uint32_t(m.indices.size()));
      }
      if (e.kind == Kind::kVertex) {
        if (int bad = detail::nonfiniteCount(m.positions[i]))
          TESSERA_TRY(tally_.add(uint64_t(bad), i, src.whereAt(vertex_mark), options_.strict));
      }
    }
    return Status::ok();
  }

  // checkCounts assumed every element before this one was as small as it can be; lists make
  // them longer, so before an element is read its minimum is checked against what is left.
  template <typename Source>
  Status checkRoom(Source& src, const Element& e) const {
    constexpr bool binary = std::is_same_v<Source, BinarySource>;
    const uint64_t size = minimumSize(e, binary);
    if (size > 0 && e.count > src.room() / size) {
      return Status::errorf(
          "{}: truncated file: element '{}' declares {} items of at least {} "
          "{}, the rest of the file holds {}",
          src.where(), e.name, e.count, size, binary ? "bytes" : "numbers", src.room());
    }
    return Status::ok();
  }

  template <typename Source>
  Status value(Source& src, Scalar t, double& v, const Element& e, uint64_t i, const Property& p) {
    Got got = src.scalar(t, v);
    if (got == Got::kOk) return Status::ok();
    if (got == Got::kEnd) {
      return Status::errorf("{}: truncated file: {} {} of {} ends before property '{}'",
                            src.where(), e.name, i, e.count, p.name);
    }
    if constexpr (std::is_same_v<Source, AsciiSource>) {
      return Status::errorf("{}: non-numeric token {} in property '{}' of {} {}", src.where(),
                            quoteToken(src.lastToken()), p.name, e.name, i);
    }
    return Status::errorf("{}: bad value in property '{}' of {} {}", src.where(), p.name, e.name,
                          i);
  }

  // ---- binary ----
  Status readBinaryElement(BinarySource& src, const Element& e) {
    if (e.props.empty()) return Status::ok();
    TESSERA_TRY(checkRoom(src, e));
    bool fixed = true;
    size_t stride = 0;
    for (const Property& p : e.props) {
      fixed = fixed && !p.is_list;
      stride += scalarSize(p.type);
    }
    if (fixed) return readFixedElement(src, e, stride);
    if (e.kind == Kind::kFace && e.props.size() == 1 && e.props[0].count_type == Scalar::kUint8 &&
        (e.props[0].type == Scalar::kInt32 || e.props[0].type == Scalar::kUint32)) {
      return src.bigEndian() ? readTriangleList<true>(src, e) : readTriangleList<false>(src, e);
    }
    return readElement(src, e);
  }

  // Elements without lists: count × stride bytes (checked in checkCounts), read column by
  // column. float32 x y z at consecutive offsets are copied 12 bytes at a time (the whole
  // block when the vertex is nothing else).
  Status readFixedElement(BinarySource& src, const Element& e, size_t stride) {
    const size_t start = src.pos();
    const uint8_t* base = src.data() + start;
    const uint64_t n = e.count;
    const bool big = src.bigEndian();
    if (e.kind == Kind::kVertex) sink_.beginVertices(e);
    if (e.kind == Kind::kFace) sink_.beginFaces(e);  // faces without lists: colours only
    size_t offset = 0;
    std::optional<size_t> xyz;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const Property& p = e.props[k];
      if (e.kind == Kind::kVertex && p.role == Role::kX && k + 2 < e.props.size() &&
          e.props[k + 1].role == Role::kY && e.props[k + 2].role == Role::kZ &&
          p.type == Scalar::kFloat32 && e.props[k + 1].type == Scalar::kFloat32 &&
          e.props[k + 2].type == Scalar::kFloat32) {
        xyz = offset;
      }
      offset += scalarSize(p.type);
    }
    offset = 0;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const Property& p = e.props[k];
      const size_t here = offset;
      offset += scalarSize(p.type);
      if (p.role == Role::kNone || e.kind == Kind::kOther) continue;
      if (xyz && here >= *xyz && here < *xyz + 12) continue;
      const uint8_t* col = base + here;
      if (e.kind == Kind::kVertex) {
        for (uint64_t i = 0; i < n; ++i)
          sink_.vertexValue(p, i, BinarySource::load(p.type, col + i * stride, big));
      } else if (e.kind == Kind::kFace) {
        for (uint64_t i = 0; i < n; ++i)
          sink_.faceValue(p, i, BinarySource::load(p.type, col + i * stride, big));
      }
    }
    if (xyz) copyPositions(base + *xyz, n, stride, big);
    if (e.kind == Kind::kVertex) {
      // One pass over the floats; the place is computed only for the first bad vertex.
      const std::vector<Vec3f>& pos = doc_.mesh.positions;
      const bool any_bad =
          detail::countNonfinite(reinterpret_cast<const float*>(pos.data()), 3 * pos.size()) > 0;
      for (uint64_t i = 0; any_bad && i < n; ++i) {
        if (int bad = detail::nonfiniteCount(pos[i]))
          TESSERA_TRY(
              tally_.add(uint64_t(bad), i, src.whereAt(start + i * stride), options_.strict));
      }
    }
    src.setPos(start + size_t(n) * stride);
    return Status::ok();
  }

  void copyPositions(const uint8_t* p, uint64_t n, size_t stride, bool big) {
    Vec3f* out = doc_.mesh.positions.data();
    static_assert(sizeof(Vec3f) == 12);
    const bool swap = big != (std::endian::native == std::endian::big);
    if (!swap && stride == 12) {
      if (n > 0) std::memcpy(out, p, size_t(n) * 12);
      return;
    }
    for (uint64_t i = 0; i < n; ++i) {
      std::memcpy(&out[i], p + i * stride, 12);
      if (swap) {
        out[i].x = detail::byteSwap(out[i].x);
        out[i].y = detail::byteSwap(out[i].y);
        out[i].z = detail::byteSwap(out[i].z);
      }
    }
  }

  // "property list uchar int|uint vertex_indices" as the face's only property: triangles are a
  // 13-byte record read without the general walk; other sizes go the longer way in the same loop.
  template <bool kBig>
  Status readTriangleList(BinarySource& src, const Element& e) {
    PolygonMesh& m = doc_.mesh;
    const bool is_signed = e.props[0].type == Scalar::kInt32;
    const uint8_t* const file = src.data();
    const uint8_t* p = file + src.pos();
    const uint8_t* const end = p + src.left();
    const uint64_t nf = e.count;
    const uint32_t nv = uint32_t(vertex_count_);
    detail::reserveOutput(m.offsets, nf + 1);
    detail::reserveOutput(m.indices, 3 * nf);
    m.offsets.resize(nf + 1);
    m.indices.resize(3 * nf);  // checkCounts: each face has ≥ 13 bytes in the file
    uint32_t* offsets = m.offsets.data();
    uint32_t* out = m.indices.data();
    size_t used = 0, capacity = m.indices.size();
    offsets[0] = 0;
    auto at = [&](const uint8_t* q) { return src.whereAt(size_t(q - file)); };
    auto badIndex = [&](const uint8_t* q, uint64_t f) {
      uint32_t raw = detail::load<uint32_t>(q, kBig);
      int64_t shown = is_signed ? int64_t(int32_t(raw)) : int64_t(raw);
      return Status::errorf(
          "{}: face {} has vertex index {} out of range (the file has {} "
          "vertices)",
          at(q), f, shown, nv);
    };
    for (uint64_t f = 0; f < nf; ++f) {
      if (p >= end) {
        return Status::errorf("{}: truncated file: face {} of {} is missing", at(p), f, nf);
      }
      const uint32_t n = *p;
      if (n == 3 && end - p >= 13) [[likely]] {
        uint32_t a = detail::load<uint32_t>(p + 1, kBig);
        uint32_t b = detail::load<uint32_t>(p + 5, kBig);
        uint32_t c = detail::load<uint32_t>(p + 9, kBig);
        if ((a >= nv) | (b >= nv) | (c >= nv)) [[unlikely]] {
          return badIndex(p + 1 + 4 * (a < nv ? (b < nv ? 2 : 1) : 0), f);
        }
        if (used + 3 > capacity) [[unlikely]] {
          capacity = 2 * capacity + 3;
          m.indices.resize(capacity);
          out = m.indices.data();
        }
        out[used] = a;
        out[used + 1] = b;
        out[used + 2] = c;
        used += 3;
        p += 13;
      } else {
        if (n < 3) {
          return Status::errorf("{}: face {} has {} vertices (a face needs at least 3)", at(p), f,
                                n);
        }
        if (size_t(end - p - 1) < 4 * size_t(n)) {
          return Status::errorf("{}: truncated file: face {} needs {} bytes, {} are left", at(p), f,
                                1 + 4 * n, end - p);
        }
        if (used + n > capacity) {
          capacity = 2 * capacity + n;  // bounded: ≥ 4 bytes of file per index so far
          m.indices.resize(capacity);
          out = m.indices.data();
        }
        ++p;
        for (uint32_t k = 0; k < n; ++k, p += 4) {
          uint32_t v = detail::load<uint32_t>(p, kBig);
          if (v >= nv) return badIndex(p, f);
          out[used++] = v;
        }
      }
      if (used > std::numeric_limits<uint32_t>::max())
        return Status::errorf("{}: more indices than 32-bit offsets address", at(p));
      offsets[f + 1] = uint32_t(used);
    }
    m.indices.resize(used);
    src.setPos(size_t(p - file));
    return Status::ok();
  }

  std::span<const uint8_t> data_;
  const std::string& name_;
  const ReadOptions& options_;
  TextCursor c_;
  MeshDocument doc_;
  Sink sink_;
  Format format_ = Format::kUnknown;
  std::vector<Element> elements_;
  size_t data_start_ = 0;
  uint64_t vertex_count_ = 0;
  detail::NonfiniteTally tally_;
};

// ---- writer ----

uint8_t toByte(float c) {
  if (!(c > 0)) return 0;  // also NaN
  if (c >= 1) return 255;
  return uint8_t(std::lround(c * 255.0f));
}

}  // namespace

Expected<MeshDocument> readPly(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options) {
  return PlyReader(data, name, options).read();
}

Expected<std::vector<uint8_t>> writePly(const PolygonMesh& mesh, Format format) {
  if (format != Format::kPlyAscii && format != Format::kPlyBinaryLittleEndian &&
      format != Format::kPlyBinaryBigEndian)
    return Status::error("writePly: the format is not a PLY format");
  TESSERA_TRY(detail::validateForWrite(mesh));
  const bool ascii = format == Format::kPlyAscii;
  const bool big = format == Format::kPlyBinaryBigEndian;
  const bool normals = !mesh.normals.empty(), colors = !mesh.colors.empty();
  const bool uvs = !mesh.uvs.empty(), face_colors = !mesh.face_colors.empty();
  const size_t nv = mesh.positions.size(), nf = mesh.faceCount();
  uint32_t max_face = 0;
  for (size_t f = 0; f < nf; ++f) max_face = std::max(max_face, mesh.faceSize(f));
  const bool wide_count = max_face > 255;
  const bool wide_index = nv > size_t(std::numeric_limits<int32_t>::max());

  fmt::memory_buffer head;
  auto line = [&head](std::string_view s) {
    head.append(s);
    head.push_back('\n');
  };
  line("ply");
  line(ascii ? "format ascii 1.0"
       : big ? "format binary_big_endian 1.0"
             : "format binary_little_endian 1.0");
  line("comment written by Tessera");
  fmt::format_to(std::back_inserter(head), "element vertex {}\n", nv);
  line("property float x\nproperty float y\nproperty float z");
  if (normals) line("property float nx\nproperty float ny\nproperty float nz");
  if (colors)
    line("property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha");
  if (uvs) line("property float u\nproperty float v");
  fmt::format_to(std::back_inserter(head), "element face {}\n", nf);
  fmt::format_to(std::back_inserter(head), "property list {} {} vertex_indices\n",
                 wide_count ? "uint" : "uchar", wide_index ? "uint" : "int");
  if (face_colors)
    line("property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha");
  line("end_header");

  if (ascii) {
    fmt::memory_buffer& out = head;
    auto it = std::back_inserter(out);
    for (size_t v = 0; v < nv; ++v) {
      const Vec3f& p = mesh.positions[v];
      fmt::format_to(it, "{} {} {}", p.x, p.y, p.z);
      if (normals)
        fmt::format_to(it, " {} {} {}", mesh.normals[v].x, mesh.normals[v].y, mesh.normals[v].z);
      if (colors) {
        const Vec4f& c = mesh.colors[v];
        fmt::format_to(it, " {} {} {} {}", toByte(c.x), toByte(c.y), toByte(c.z), toByte(c.w));
      }
      if (uvs) fmt::format_to(it, " {} {}", mesh.uvs[v].x, mesh.uvs[v].y);
      out.push_back('\n');
    }
    for (size_t f = 0; f < nf; ++f) {
      fmt::format_to(it, "{}", mesh.faceSize(f));
      for (uint32_t i : mesh.face(f)) fmt::format_to(it, " {}", i);
      if (face_colors) {
        const Vec4f& c = mesh.face_colors[f];
        fmt::format_to(it, " {} {} {} {}", toByte(c.x), toByte(c.y), toByte(c.z), toByte(c.w));
      }
      out.push_back('\n');
    }
    return detail::toBytes(out);
  }

  std::vector<uint8_t> out;
  const size_t vertex_bytes = 12 + (normals ? 12 : 0) + (colors ? 4 : 0) + (uvs ? 8 : 0);
  out.reserve(head.size() + nv * vertex_bytes + nf * (1 + 12 + (face_colors ? 4 : 0)) +
              (mesh.indices.size() - std::min(mesh.indices.size(), 3 * nf)) * 4);
  detail::appendBytes(out, head.data(), head.size());
  const bool swap = big != (std::endian::native == std::endian::big);
  if (!swap && vertex_bytes == 12) {
    detail::appendBytes(out, mesh.positions.data(), nv * 12);
  } else {
    for (size_t v = 0; v < nv; ++v) {
      const Vec3f& p = mesh.positions[v];
      for (float x : {p.x, p.y, p.z}) detail::append(out, x, big);
      if (normals)
        for (float x : {mesh.normals[v].x, mesh.normals[v].y, mesh.normals[v].z})
          detail::append(out, x, big);
      if (colors) {
        const Vec4f& c = mesh.colors[v];
        for (float x : {c.x, c.y, c.z, c.w}) out.push_back(toByte(x));
      }
      if (uvs)
        for (float x : {mesh.uvs[v].x, mesh.uvs[v].y}) detail::append(out, x, big);
    }
  }
  for (size_t f = 0; f < nf; ++f) {
    const uint32_t n = mesh.faceSize(f);
    if (wide_count) {
      detail::append(out, n, big);
    } else {
      out.push_back(uint8_t(n));
    }
    for (uint32_t i : mesh.face(f)) detail::append(out, i, big);
    if (face_colors) {
      const Vec4f& c = mesh.face_colors[f];
      for (float x : {c.x, c.y, c.z, c.w}) out.push_back(toByte(x));
    }
  }
  return out;
}

}  // namespace tessera::io
