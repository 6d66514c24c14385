// VRML 2.0 (VRML97) reader for IndexedFaceSet geometry — seed 000 "File Formats": VRML as both
// a face set and a shared-vertex format (a Coordinate point list [x y z] and coordIndex face
// lists, each face ended by -1).
//
// The file is parsed into a small node graph (pools per node kind; DEF names bound after their
// node is complete, so USE can only name an earlier node and the graph has no cycles), then the
// graph is walked from the top-level nodes with the accumulated Transform matrices and every
// Shape with an IndexedFaceSet becomes one MeshPart. Known nodes: Group, Transform, Anchor,
// Billboard, Collision, Switch (whichChoice), LOD (first level), Shape, Appearance, Material,
// ImageTexture, IndexedFaceSet, Coordinate, Normal, TextureCoordinate, Color. Any other node,
// PROTO, EXTERNPROTO and ROUTE is skipped by balanced braces and brackets (a warning names the
// skipped node types).
//
// Hostile files: parsing recursion is bounded (kMaxDepth nested nodes, an error beyond); the
// walk too, since USE can stack one subtree on another; and because USE can instance a subtree
// exponentially many times over, the nodes visited plus the vertices and indices instantiated
// are capped at a multiple of the file size (an error names the limit).
//
// Normals and texture coordinates become per-corner arrays, then per-vertex ones when every
// vertex got one value wherever it is used. Per-vertex colours are kept per vertex (the first
// value wins where a colorIndex gives a vertex two; a warning says so); per-face colours go to
// face_colors. A Transform is T·C·R·SR·S·SR⁻¹·C⁻¹ (VRML97 §6.52); normals map by the inverse
// transpose; faces are reversed where ccw is FALSE or the transform mirrors, so that the output
// is counter-clockwise throughout.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "tessera/core/quat.h"
#include "tessera/mesh/io/detail/number_scan.h"
#include "tessera/mesh/io/detail/text_cursor.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using detail::quoteToken;

constexpr int kMaxDepth = 256;

enum class Tok { kEnd, kWord, kString, kOpenBrace, kCloseBrace, kOpenBracket, kCloseBracket };

struct Token {
  Tok kind = Tok::kEnd;
  std::string_view text;
  size_t line = 0;
};

// VRML lexical rules: ',' is white space, '#' starts a comment, { } [ ] are tokens of their own,
// strings are "..." with \" and \\ escapes; everything else is a word (numbers included).
class Lexer {
 public:
  Lexer(const char* p, const char* end) : p_(p), end_(end) {}

  const Token& peek() {
    if (!has_) {
      tok_ = scan();
      has_ = true;
    }
    return tok_;
  }
  Token next() {
    peek();
    has_ = false;
    return tok_;
  }
  size_t line() const { return has_ ? tok_.line : line_; }
  bool unterminatedString() const { return bad_string_; }

 private:
  static bool isSeparator(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',' || c == '\f' || c == '\v' ||
           c == '{' || c == '}' || c == '[' || c == ']' || c == '"' || c == '#';
  }
  Token scan() {
    for (;;) {
      while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == ',' || *p_ == '\f' ||
                           *p_ == '\v' || *p_ == '\n')) {
        if (*p_ == '\n') ++line_;
        ++p_;
      }
      if (p_ < end_ && *p_ == '#') {
        while (p_ < end_ && *p_ != '\n') ++p_;
        continue;
      }
      break;
    }
    Token t;
    t.line = line_;
    if (p_ >= end_) return t;
    const char* b = p_;
    switch (*p_) {
      case '{':
        ++p_;
        t.kind = Tok::kOpenBrace;
        break;
      case '}':
        ++p_;
        t.kind = Tok::kCloseBrace;
        break;
      case '[':
        ++p_;
        t.kind = Tok::kOpenBracket;
        break;
      case ']':
        ++p_;
        t.kind = Tok::kCloseBracket;
        break;
      case '"': {
        ++p_;
        b = p_;
        while (p_ < end_ && *p_ != '"') {
          if (*p_ == '\\' && p_ + 1 < end_) ++p_;
          if (*p_ == '\n') ++line_;
          ++p_;
        }
        t.kind = Tok::kString;
        t.text = {b, size_t(p_ - b)};
        if (p_ >= end_) {
          bad_string_ = true;
          t.kind = Tok::kEnd;
          return t;
        }
        ++p_;  // closing quote
        return t;
      }
      default:
        while (p_ < end_ && !isSeparator(*p_)) ++p_;
        t.kind = Tok::kWord;
        break;
    }
    t.text = {b, size_t(p_ - b)};
    return t;
  }

  const char* p_;
  const char* end_;
  size_t line_ = 1;
  Token tok_;
  bool has_ = false;
  bool bad_string_ = false;
};

// ---- the node graph ----------------------------------------------------------------------

enum class Kind : uint8_t {
  kGroup,
  kShape,
  kAppearance,
  kMaterial,
  kTexture,
  kFaceSet,
  kCoordinate,
  kNormal,
  kTexCoord,
  kColor,
};

std::string_view kindName(Kind k) {
  switch (k) {
    case Kind::kGroup:
      return "grouping";
    case Kind::kShape:
      return "Shape";
    case Kind::kAppearance:
      return "Appearance";
    case Kind::kMaterial:
      return "Material";
    case Kind::kTexture:
      return "ImageTexture";
    case Kind::kFaceSet:
      return "IndexedFaceSet";
    case Kind::kCoordinate:
      return "Coordinate";
    case Kind::kNormal:
      return "Normal";
    case Kind::kTexCoord:
      return "TextureCoordinate";
    case Kind::kColor:
      return "Color";
  }
  return "?";
}

struct Node {
  Kind kind;
  uint32_t payload;  // index into the pool of its kind
  uint32_t line;
};

struct Group {
  int32_t transform = -1;  // index into transforms_, or -1 (identity)
  int32_t pick = -1;       // Switch/LOD: the one child shown; -1 all, -2 none
  std::vector<int32_t> children;
};
struct Shape {
  int32_t appearance = -1, geometry = -1;
};
struct Appearance {
  int32_t material = -1, texture = -1;
};
struct MaterialNode {
  Vec3f diffuse{0.8f, 0.8f, 0.8f};
  float transparency = 0;
};
struct FaceSet {
  int32_t coord = -1, normal = -1, texcoord = -1, color = -1;
  std::vector<int32_t> coord_index, normal_index, texcoord_index, color_index;
  std::vector<uint32_t> face_lines;  // line of each face's first coordIndex entry
  size_t normal_index_line = 0, texcoord_index_line = 0, color_index_line = 0;
  bool ccw = true, color_per_vertex = true, normal_per_vertex = true;
};
struct ValueArray {  // Coordinate.point, Normal.vector, TextureCoordinate.point, Color.color
  std::vector<float> values;
  size_t line = 0;
};

Vec3f narrow(const Vec3d& v) {
  auto f = [](double d) {
    constexpr double kMax = double(std::numeric_limits<float>::max());
    if (d > kMax) return std::numeric_limits<float>::infinity();
    if (d < -kMax) return -std::numeric_limits<float>::infinity();
    return float(d);
  };
  return {f(v.x), f(v.y), f(v.z)};
}

class VrmlParser {
 public:
  VrmlParser(std::span<const uint8_t> data, const std::string& name, const ReadOptions& options)
      : begin_(reinterpret_cast<const char*>(data.data())),
        end_(begin_ + data.size()),
        lex_(begin_, end_),
        name_(name),
        options_(options),
        budget_(std::max<uint64_t>(uint64_t(1) << 20, 64 * uint64_t(data.size()))) {}

  Expected<MeshDocument> run();

 private:
  template <typename... Args>
  Status errorAt(size_t line, fmt::format_string<Args...> format, Args&&... args) const {
    return Status::error(fmt::format("{}:{}: ", name_, line) +
                         fmt::format(format, std::forward<Args>(args)...));
  }
  Status unexpected(const Token& t, std::string_view expected) const {
    if (t.kind == Tok::kEnd) {
      if (lex_.unterminatedString()) return errorAt(t.line, "unterminated string");
      return errorAt(t.line, "unexpected end of file; expected {}", expected);
    }
    std::string_view text = t.text;
    if (t.kind == Tok::kOpenBrace) text = "{";
    if (t.kind == Tok::kCloseBrace) text = "}";
    if (t.kind == Tok::kOpenBracket) text = "[";
    if (t.kind == Tok::kCloseBracket) text = "]";
    return errorAt(t.line, "expected {}, got {}", expected, quoteToken(text));
  }

  // Parsing.
  Status parseStatement(int depth, int32_t& out);
  Status parseNodeBody(std::string_view type, size_t line, int depth, int32_t& out);
  Status skipBalanced(const Token& open);
  Status skipValue(int depth);
  Status skipProto(const Token& keyword);
  Status expect(Tok kind, std::string_view what);
  Status parseNumbers(double* out, int n);
  Status parseBool(bool& out);
  Status parseFloatArray(int components, ValueArray& out, bool coordinates);
  Status parseIntArray(std::vector<int32_t>& out, std::vector<uint32_t>* face_lines);
  Status parseString(std::string& out);
  Status parseSFNode(int depth, int32_t& out);
  Status parseMFNode(int depth, std::vector<int32_t>& out);
  Status expectKind(int32_t node, Kind kind, std::string_view field, size_t line) const;

  // Walking the graph.
  Status emit(int32_t node, const Mat4d& world, int depth);
  Status emitShape(int32_t node, const Shape& shape, const Mat4d& world);
  int32_t materialFor(int32_t appearance);
  void finish();

  const char* begin_;
  const char* end_;
  Lexer lex_;
  const std::string& name_;
  const ReadOptions& options_;
  uint64_t budget_;
  uint64_t emitted_ = 0;

  std::vector<Node> nodes_;
  std::vector<Group> groups_;
  std::vector<Mat4d> transforms_;
  std::vector<Shape> shapes_;
  std::vector<Appearance> appearances_;
  std::vector<MaterialNode> materials_;
  std::vector<std::string> textures_;
  std::vector<FaceSet> facesets_;
  std::vector<ValueArray> arrays_;
  std::unordered_map<std::string, int32_t> defs_;
  std::unordered_map<int32_t, std::string> node_names_;
  std::set<std::string, std::less<>> skipped_defs_;
  std::set<std::string, std::less<>> skipped_types_;
  std::vector<int32_t> roots_;

  MeshDocument doc_;
  std::map<int32_t, int32_t> material_of_appearance_;
  size_t first_nonfinite_line_ = 0;
  size_t color_conflict_line_ = 0;
  size_t shapes_without_faces_ = 0;
};

Status VrmlParser::expect(Tok kind, std::string_view what) {
  Token t = lex_.next();
  if (t.kind != kind) return unexpected(t, what);
  return Status::ok();
}

Status VrmlParser::parseNumbers(double* out, int n) {
  for (int i = 0; i < n; ++i) {
    Token t = lex_.next();
    if (t.kind != Tok::kWord) return unexpected(t, "a number");
    float f;
    const char* e = t.text.data() + t.text.size();
    if (detail::scanFloat(t.text.data(), e, f) != e) {
      return errorAt(t.line, "non-numeric token {}", quoteToken(t.text));
    }
    out[i] = f;
  }
  return Status::ok();
}

Status VrmlParser::parseBool(bool& out) {
  Token t = lex_.next();
  if (t.kind == Tok::kWord && t.text == "TRUE") {
    out = true;
  } else if (t.kind == Tok::kWord && t.text == "FALSE") {
    out = false;
  } else {
    return unexpected(t, "TRUE or FALSE");
  }
  return Status::ok();
}

// MFFloat-like fields: "[ v v v, v v v ]" or a single unbracketed value of `components` numbers.
Status VrmlParser::parseFloatArray(int components, ValueArray& out, bool coordinates) {
  out.values.clear();
  out.line = lex_.peek().line;
  auto one = [&](const Token& t) -> Status {
    float f;
    const char* e = t.text.data() + t.text.size();
    if (detail::scanFloat(t.text.data(), e, f) != e) {
      return errorAt(t.line, "non-numeric token {}", quoteToken(t.text));
    }
    if (coordinates && !std::isfinite(f)) {
      if (options_.strict) return errorAt(t.line, "non-finite coordinate {}", quoteToken(t.text));
      if (doc_.nonfinite_values++ == 0) first_nonfinite_line_ = t.line;
    }
    out.values.push_back(f);
    return Status::ok();
  };
  if (lex_.peek().kind == Tok::kOpenBracket) {
    lex_.next();
    for (;;) {
      Token t = lex_.next();
      if (t.kind == Tok::kCloseBracket) break;
      if (t.kind != Tok::kWord) return unexpected(t, "a number or ']'");
      TESSERA_TRY(one(t));
    }
  } else {
    for (int i = 0; i < components; ++i) {
      Token t = lex_.next();
      if (t.kind != Tok::kWord) return unexpected(t, "a number");
      TESSERA_TRY(one(t));
    }
  }
  if (out.values.size() % size_t(components) != 0) {
    return errorAt(out.line, "{} numbers, not a multiple of {}", out.values.size(), components);
  }
  return Status::ok();
}

Status VrmlParser::parseIntArray(std::vector<int32_t>& out, std::vector<uint32_t>* face_lines) {
  out.clear();
  if (face_lines) face_lines->clear();
  bool face_start = true;
  auto one = [&](const Token& t) -> Status {
    int64_t v = 0;
    const char* e = t.text.data() + t.text.size();
    if (detail::scanInt(t.text.data(), e, v) != e) {
      std::string_view digits = t.text.substr(t.text[0] == '-' || t.text[0] == '+');
      if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos) {
        return errorAt(t.line, "integer {} is out of range", quoteToken(t.text));
      }
      return errorAt(t.line, "non-numeric token {} (expected an integer)", quoteToken(t.text));
    }
    if (v < std::numeric_limits<int32_t>::min() || v > std::numeric_limits<int32_t>::max()) {
      return errorAt(t.line, "integer {} is out of range", quoteToken(t.text));
    }
    if (face_lines && face_start && v != -1) face_lines->push_back(uint32_t(t.line));
    face_start = v == -1;
    out.push_back(int32_t(v));
    return Status::ok();
  };
  if (lex_.peek().kind == Tok::kOpenBracket) {
    lex_.next();
    for (;;) {
      Token t = lex_.next();
      if (t.kind == Tok::kCloseBracket) break;
      if (t.kind != Tok::kWord) return unexpected(t, "an integer or ']'");
      TESSERA_TRY(one(t));
    }
  } else {
    Token t = lex_.next();
    if (t.kind != Tok::kWord) return unexpected(t, "an integer");
    TESSERA_TRY(one(t));
  }
  return Status::ok();
}

Status VrmlParser::parseString(std::string& out) {
  // SFString or MFString: the first string is kept (an ImageTexture url list is ordered by
  // preference).
  if (lex_.peek().kind == Tok::kOpenBracket) {
    lex_.next();
    bool first = true;
    for (;;) {
      Token t = lex_.next();
      if (t.kind == Tok::kCloseBracket) break;
      if (t.kind != Tok::kString) return unexpected(t, "a string or ']'");
      if (first) out = std::string(t.text);
      first = false;
    }
    return Status::ok();
  }
  Token t = lex_.next();
  if (t.kind != Tok::kString) return unexpected(t, "a string");
  out = std::string(t.text);
  return Status::ok();
}

Status VrmlParser::parseSFNode(int depth, int32_t& out) {
  return parseStatement(depth + 1, out);
}

Status VrmlParser::parseMFNode(int depth, std::vector<int32_t>& out) {
  if (lex_.peek().kind == Tok::kOpenBracket) {
    lex_.next();
    for (;;) {
      if (lex_.peek().kind == Tok::kCloseBracket) {
        lex_.next();
        break;
      }
      int32_t child = -1;
      TESSERA_TRY(parseStatement(depth + 1, child));
      if (child >= 0) out.push_back(child);
    }
    return Status::ok();
  }
  int32_t child = -1;
  TESSERA_TRY(parseStatement(depth + 1, child));
  if (child >= 0) out.push_back(child);
  return Status::ok();
}

// Skips a { } or [ ] block whose opening token was just read, by counting (no recursion);
// DEF names inside are remembered so a later USE of one is skipped rather than an error.
Status VrmlParser::skipBalanced(const Token& open) {
  std::vector<Tok> closers{open.kind == Tok::kOpenBrace ? Tok::kCloseBrace : Tok::kCloseBracket};
  bool after_def = false;
  while (!closers.empty()) {
    Token t = lex_.next();
    switch (t.kind) {
      case Tok::kEnd:
        if (lex_.unterminatedString()) return errorAt(t.line, "unterminated string");
        return errorAt(open.line, "unexpected end of file inside the block opened here");
      case Tok::kOpenBrace:
        closers.push_back(Tok::kCloseBrace);
        break;
      case Tok::kOpenBracket:
        closers.push_back(Tok::kCloseBracket);
        break;
      case Tok::kCloseBrace:
      case Tok::kCloseBracket:
        if (t.kind != closers.back()) {
          return errorAt(t.line, "mismatched '{}'", t.kind == Tok::kCloseBrace ? '}' : ']');
        }
        closers.pop_back();
        break;
      case Tok::kWord:
        if (after_def) skipped_defs_.emplace(t.text);
        after_def = t.text == "DEF";
        continue;
      default:
        break;
    }
    after_def = false;
  }
  return Status::ok();
}

// PROTO name [ interface ] { body } / EXTERNPROTO name [ interface ] url(s).
Status VrmlParser::skipProto(const Token& keyword) {
  Token name = lex_.next();
  if (name.kind != Tok::kWord) return unexpected(name, "a prototype name");
  Token open = lex_.next();
  if (open.kind != Tok::kOpenBracket) return unexpected(open, "'[' (the prototype interface)");
  TESSERA_TRY(skipBalanced(open));
  if (keyword.text == "PROTO") {
    Token body = lex_.next();
    if (body.kind != Tok::kOpenBrace) return unexpected(body, "'{' (the prototype body)");
    return skipBalanced(body);
  }
  std::string url;
  return parseString(url);
}

// The value of a field we do not interpret: a bracketed list, a string, a node, or a run of
// numbers and TRUE/FALSE (SFVec3f and the like are unbracketed).
Status VrmlParser::skipValue(int depth) {
  const Token& t = lex_.peek();
  switch (t.kind) {
    case Tok::kOpenBracket: {
      Token open = lex_.next();
      return skipBalanced(open);
    }
    case Tok::kString:
      lex_.next();
      return Status::ok();
    case Tok::kWord:
      break;
    default:
      return unexpected(lex_.next(), "a field value");
  }
  char c = t.text[0];
  bool numeric = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
  if (!numeric && t.text != "TRUE" && t.text != "FALSE") {
    int32_t ignored = -1;
    return parseStatement(depth + 1, ignored);  // a node, DEF, USE or NULL
  }
  while (lex_.peek().kind == Tok::kWord) {
    std::string_view w = lex_.peek().text;
    char d = w[0];
    if ((d >= '0' && d <= '9') || d == '-' || d == '+' || d == '.' || w == "TRUE" || w == "FALSE") {
      lex_.next();
    } else {
      break;
    }
  }
  return Status::ok();
}

Status VrmlParser::expectKind(int32_t node, Kind kind, std::string_view field, size_t line) const {
  if (node < 0 || nodes_[size_t(node)].kind == kind) return Status::ok();
  return errorAt(line, "field {} needs a {} node, got a {} node", field, kindName(kind),
                 kindName(nodes_[size_t(node)].kind));
}

// A node statement: [DEF name] Type { body } | USE name | NULL. `out` is the node, or -1 for
// NULL and skipped nodes.
Status VrmlParser::parseStatement(int depth, int32_t& out) {
  out = -1;
  if (depth > kMaxDepth) {
    return errorAt(lex_.line(), "nodes nested deeper than {} levels", kMaxDepth);
  }
  Token t = lex_.next();
  if (t.kind != Tok::kWord) return unexpected(t, "a node");
  if (t.text == "NULL") return Status::ok();
  if (t.text == "USE") {
    Token n = lex_.next();
    if (n.kind != Tok::kWord) return unexpected(n, "a node name after USE");
    auto it = defs_.find(std::string(n.text));
    if (it != defs_.end()) {
      out = it->second;
      return Status::ok();
    }
    if (skipped_defs_.count(n.text)) return Status::ok();
    return errorAt(n.line, "USE of undefined node name {}", quoteToken(n.text));
  }
  std::string def;
  if (t.text == "DEF") {
    Token n = lex_.next();
    if (n.kind != Tok::kWord) return unexpected(n, "a node name after DEF");
    def = std::string(n.text);
    t = lex_.next();
    if (t.kind != Tok::kWord) return unexpected(t, "a node type");
  }
  Token open = lex_.next();
  if (open.kind != Tok::kOpenBrace) return unexpected(open, "'{'");
  TESSERA_TRY(parseNodeBody(t.text, t.line, depth, out));
  if (!def.empty()) {
    if (out >= 0) {
      defs_[def] = out;
      node_names_[out] = def;
    } else {
      defs_.erase(def);
      skipped_defs_.insert(def);
    }
  }
  return Status::ok();
}

Status VrmlParser::parseNodeBody(std::string_view type, size_t line, int depth, int32_t& out) {
  Kind kind;
  bool is_transform = false;
  int pick = -1;  // 0 = LOD (first level), 1 = Switch
  if (type == "Transform") {
    kind = Kind::kGroup;
    is_transform = true;
  } else if (type == "Group" || type == "Anchor" || type == "Billboard" || type == "Collision") {
    kind = Kind::kGroup;
  } else if (type == "LOD") {
    kind = Kind::kGroup;
    pick = 0;
  } else if (type == "Switch") {
    kind = Kind::kGroup;
    pick = 1;
  } else if (type == "Shape") {
    kind = Kind::kShape;
  } else if (type == "Appearance") {
    kind = Kind::kAppearance;
  } else if (type == "Material") {
    kind = Kind::kMaterial;
  } else if (type == "ImageTexture") {
    kind = Kind::kTexture;
  } else if (type == "IndexedFaceSet") {
    kind = Kind::kFaceSet;
  } else if (type == "Coordinate") {
    kind = Kind::kCoordinate;
  } else if (type == "Normal") {
    kind = Kind::kNormal;
  } else if (type == "TextureCoordinate") {
    kind = Kind::kTexCoord;
  } else if (type == "Color") {
    kind = Kind::kColor;
  } else {
    if (skipped_types_.size() < 16) skipped_types_.emplace(type.substr(0, 32));
    Token open{Tok::kOpenBrace, "{", line};
    return skipBalanced(open);
  }

  // Field values by node kind.
  Group group;
  Shape shape;
  Appearance appearance;
  MaterialNode material;
  std::string texture;
  FaceSet faces;
  ValueArray array;
  double translation[3] = {0, 0, 0}, scale[3] = {1, 1, 1}, center[3] = {0, 0, 0};
  double rotation[4] = {0, 0, 1, 0}, scale_orientation[4] = {0, 0, 1, 0};
  int64_t which_choice = -1;

  for (;;) {
    Token f = lex_.next();
    if (f.kind == Tok::kCloseBrace) break;
    if (f.kind != Tok::kWord) return unexpected(f, "a field name or '}'");
    std::string_view field = f.text;
    if (field == "ROUTE") {
      for (int i = 0; i < 3; ++i) TESSERA_TRY(expect(Tok::kWord, "a ROUTE part"));
      continue;
    }
    if (field == "PROTO" || field == "EXTERNPROTO") {
      TESSERA_TRY(skipProto(f));
      continue;
    }
    bool handled = true;
    switch (kind) {
      case Kind::kGroup:
        if (field == "children" || (pick == 0 && field == "level") ||
            (pick == 1 && field == "choice")) {
          TESSERA_TRY(parseMFNode(depth, group.children));
        } else if (pick == 1 && field == "whichChoice") {
          Token v = lex_.next();
          const char* e = v.text.data() + v.text.size();
          if (v.kind != Tok::kWord || detail::scanInt(v.text.data(), e, which_choice) != e) {
            return unexpected(v, "an integer");
          }
        } else if (is_transform && field == "translation") {
          TESSERA_TRY(parseNumbers(translation, 3));
        } else if (is_transform && field == "scale") {
          TESSERA_TRY(parseNumbers(scale, 3));
        } else if (is_transform && field == "center") {
          TESSERA_TRY(parseNumbers(center, 3));
        } else if (is_transform && field == "rotation") {
          TESSERA_TRY(parseNumbers(rotation, 4));
        } else if (is_transform && field == "scaleOrientation") {
          TESSERA_TRY(parseNumbers(scale_orientation, 4));
        } else {
          handled = false;
        }
        break;
      case Kind::kShape:
        if (field == "appearance") {
          TESSERA_TRY(parseSFNode(depth, shape.appearance));
          TESSERA_TRY(expectKind(shape.appearance, Kind::kAppearance, field, f.line));
        } else if (field == "geometry") {
          TESSERA_TRY(parseSFNode(depth, shape.geometry));
          TESSERA_TRY(expectKind(shape.geometry, Kind::kFaceSet, field, f.line));
        } else {
          handled = false;
        }
        break;
      case Kind::kAppearance:
        if (field == "material") {
          TESSERA_TRY(parseSFNode(depth, appearance.material));
          TESSERA_TRY(expectKind(appearance.material, Kind::kMaterial, field, f.line));
        } else if (field == "texture") {
          TESSERA_TRY(parseSFNode(depth, appearance.texture));
          TESSERA_TRY(expectKind(appearance.texture, Kind::kTexture, field, f.line));
        } else {
          handled = false;
        }
        break;
      case Kind::kMaterial:
        if (field == "diffuseColor") {
          double c[3];
          TESSERA_TRY(parseNumbers(c, 3));
          material.diffuse = {float(c[0]), float(c[1]), float(c[2])};
        } else if (field == "transparency") {
          double t;
          TESSERA_TRY(parseNumbers(&t, 1));
          material.transparency = float(t);
        } else {
          handled = false;
        }
        break;
      case Kind::kTexture:
        if (field == "url") {
          TESSERA_TRY(parseString(texture));
        } else {
          handled = false;
        }
        break;
      case Kind::kFaceSet:
        if (field == "coord") {
          TESSERA_TRY(parseSFNode(depth, faces.coord));
          TESSERA_TRY(expectKind(faces.coord, Kind::kCoordinate, field, f.line));
        } else if (field == "normal") {
          TESSERA_TRY(parseSFNode(depth, faces.normal));
          TESSERA_TRY(expectKind(faces.normal, Kind::kNormal, field, f.line));
        } else if (field == "texCoord") {
          TESSERA_TRY(parseSFNode(depth, faces.texcoord));
          TESSERA_TRY(expectKind(faces.texcoord, Kind::kTexCoord, field, f.line));
        } else if (field == "color") {
          TESSERA_TRY(parseSFNode(depth, faces.color));
          TESSERA_TRY(expectKind(faces.color, Kind::kColor, field, f.line));
        } else if (field == "coordIndex") {
          TESSERA_TRY(parseIntArray(faces.coord_index, &faces.face_lines));
        } else if (field == "normalIndex") {
          faces.normal_index_line = f.line;
          TESSERA_TRY(parseIntArray(faces.normal_index, nullptr));
        } else if (field == "texCoordIndex") {
          faces.texcoord_index_line = f.line;
          TESSERA_TRY(parseIntArray(faces.texcoord_index, nullptr));
        } else if (field == "colorIndex") {
          faces.color_index_line = f.line;
          TESSERA_TRY(parseIntArray(faces.color_index, nullptr));
        } else if (field == "ccw") {
          TESSERA_TRY(parseBool(faces.ccw));
        } else if (field == "colorPerVertex") {
          TESSERA_TRY(parseBool(faces.color_per_vertex));
        } else if (field == "normalPerVertex") {
          TESSERA_TRY(parseBool(faces.normal_per_vertex));
        } else {
          handled = false;
        }
        break;
      case Kind::kCoordinate:
      case Kind::kNormal:
        if ((kind == Kind::kCoordinate && field == "point") ||
            (kind == Kind::kNormal && field == "vector")) {
          TESSERA_TRY(parseFloatArray(3, array, true));
        } else {
          handled = false;
        }
        break;
      case Kind::kTexCoord:
        if (field == "point") {
          TESSERA_TRY(parseFloatArray(2, array, true));
        } else {
          handled = false;
        }
        break;
      case Kind::kColor:
        if (field == "color") {
          TESSERA_TRY(parseFloatArray(3, array, false));
        } else {
          handled = false;
        }
        break;
    }
    if (!handled) TESSERA_TRY(skipValue(depth));
  }

  uint32_t payload = 0;
  switch (kind) {
    case Kind::kGroup:
      if (is_transform) {
        // local = T · C · R · SR · S · SR⁻¹ · C⁻¹: linear part A = R·SR·S·SRᵀ, offset T + C − A·C.
        auto rot = [](const double* r) {
          return Quat<double>::fromAxisAngle({r[0], r[1], r[2]}, r[3]).toMatrix();
        };
        Mat3d sr = rot(scale_orientation);
        Mat3d a =
            rot(rotation) * sr * Mat3d::diagonal({scale[0], scale[1], scale[2]}) * transpose(sr);
        Vec3d c{center[0], center[1], center[2]};
        Vec3d t = Vec3d{translation[0], translation[1], translation[2]} + c - a * c;
        group.transform = int32_t(transforms_.size());
        transforms_.push_back(Mat4d::affine(a, t));
      }
      if (pick == 0) group.pick = group.children.empty() ? -2 : 0;
      if (pick == 1) {
        group.pick = (which_choice < 0 || uint64_t(which_choice) >= group.children.size())
                         ? -2
                         : int32_t(which_choice);
      }
      payload = uint32_t(groups_.size());
      groups_.push_back(std::move(group));
      break;
    case Kind::kShape:
      payload = uint32_t(shapes_.size());
      shapes_.push_back(shape);
      break;
    case Kind::kAppearance:
      payload = uint32_t(appearances_.size());
      appearances_.push_back(appearance);
      break;
    case Kind::kMaterial:
      payload = uint32_t(materials_.size());
      materials_.push_back(material);
      break;
    case Kind::kTexture:
      payload = uint32_t(textures_.size());
      textures_.push_back(std::move(texture));
      break;
    case Kind::kFaceSet:
      payload = uint32_t(facesets_.size());
      facesets_.push_back(std::move(faces));
      break;
    default:
      payload = uint32_t(arrays_.size());
      arrays_.push_back(std::move(array));
      break;
  }
  out = int32_t(nodes_.size());
  nodes_.push_back(Node{kind, payload, uint32_t(line)});
  return Status::ok();
}

int32_t VrmlParser::materialFor(int32_t appearance) {
  if (appearance < 0) return -1;
  if (auto it = material_of_appearance_.find(appearance); it != material_of_appearance_.end()) {
    return it->second;
  }
  const Appearance& a = appearances_[nodes_[size_t(appearance)].payload];
  Material m;
  if (a.material >= 0) {
    const MaterialNode& mn = materials_[nodes_[size_t(a.material)].payload];
    m.base_color = Vec4f{mn.diffuse, 1.0f - mn.transparency};
    if (auto n = node_names_.find(a.material); n != node_names_.end()) m.name = n->second;
  }
  if (m.name.empty()) {
    if (auto n = node_names_.find(appearance); n != node_names_.end()) m.name = n->second;
  }
  if (m.name.empty()) m.name = fmt::format("material {}", doc_.materials.size());
  if (a.texture >= 0) m.base_color_texture = textures_[nodes_[size_t(a.texture)].payload];
  int32_t index = int32_t(doc_.materials.size());
  doc_.materials.push_back(std::move(m));
  material_of_appearance_.emplace(appearance, index);
  return index;
}

Status VrmlParser::emit(int32_t node, const Mat4d& world, int depth) {
  const Node& n = nodes_[size_t(node)];
  if (depth > kMaxDepth) {
    return errorAt(n.line, "nodes nested deeper than {} levels (counting USE)", kMaxDepth);
  }
  // Every visit counts: USE can make exponentially many visits of groups with no shape.
  if (++emitted_ > budget_) {
    return errorAt(n.line,
                   "USE instancing visits more than {} nodes, vertices and indices (64 "
                   "per file byte)",
                   budget_);
  }
  if (n.kind == Kind::kShape) return emitShape(node, shapes_[n.payload], world);
  if (n.kind != Kind::kGroup) return Status::ok();
  const Group& g = groups_[n.payload];
  const Mat4d w = g.transform >= 0 ? world * transforms_[size_t(g.transform)] : world;
  if (g.pick == -2) return Status::ok();
  if (g.pick >= 0) return emit(g.children[size_t(g.pick)], w, depth + 1);
  for (int32_t c : g.children) TESSERA_TRY(emit(c, w, depth + 1));
  return Status::ok();
}

Status VrmlParser::emitShape(int32_t node, const Shape& shape, const Mat4d& world) {
  if (shape.geometry < 0) {
    ++shapes_without_faces_;
    return Status::ok();
  }
  const Node& gnode = nodes_[size_t(shape.geometry)];
  const FaceSet& fs = facesets_[gnode.payload];
  if (fs.coord < 0) {
    doc_.warnings.push_back(
        fmt::format("{}:{}: IndexedFaceSet without coord skipped", name_, gnode.line));
    return Status::ok();
  }
  const std::vector<float>& pts = arrays_[nodes_[size_t(fs.coord)].payload].values;
  const size_t npoints = pts.size() / 3;
  emitted_ += npoints + fs.coord_index.size();
  if (emitted_ > budget_) {
    return errorAt(gnode.line,
                   "USE instancing visits more than {} nodes, vertices and indices (64 per "
                   "file byte)",
                   budget_);
  }
  auto& mesh = doc_.mesh;
  if (uint64_t(mesh.positions.size()) + npoints >= std::numeric_limits<uint32_t>::max() ||
      uint64_t(mesh.indices.size()) + fs.coord_index.size() >=
          std::numeric_limits<uint32_t>::max()) {
    return errorAt(gnode.line, "more than 2^32 - 1 vertices or indices");
  }

  const Mat3d a = world.upper3();
  const double det = determinant(a);
  const Mat3d normal_matrix =
      Mat3d::fromRows(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1])) *
      (det < 0 ? -1.0 : 1.0);
  const bool reverse = (det < 0) != !fs.ccw;

  const uint32_t base = uint32_t(mesh.positions.size());
  for (size_t i = 0; i < npoints; ++i) {
    Vec4d h = world * Vec4d(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2], 1.0);
    mesh.positions.push_back(narrow(h.xyz()));
  }

  // Optional attribute sources, each validated where it is used.
  const std::vector<float>* nrm =
      fs.normal >= 0 ? &arrays_[nodes_[size_t(fs.normal)].payload].values : nullptr;
  const std::vector<float>* tex =
      fs.texcoord >= 0 ? &arrays_[nodes_[size_t(fs.texcoord)].payload].values : nullptr;
  const std::vector<float>* col =
      fs.color >= 0 ? &arrays_[nodes_[size_t(fs.color)].payload].values : nullptr;
  const bool corner_normals = nrm != nullptr;
  const bool corner_uvs = tex != nullptr;
  const bool vertex_colors = col && fs.color_per_vertex;
  const bool face_colors = col && !fs.color_per_vertex;
  if (corner_normals) mesh.corner_normals.resize(mesh.indices.size(), Vec3f{});
  if (corner_uvs) mesh.corner_uvs.resize(mesh.indices.size(), Vec2f{});
  if (vertex_colors) mesh.colors.resize(base + npoints, Vec4f{1, 1, 1, 1});
  if (face_colors) mesh.face_colors.resize(mesh.faceCount(), Vec4f{1, 1, 1, 1});
  std::vector<uint8_t> color_set(vertex_colors ? npoints : 0, 0);

  // Per-corner lookups: index list `idx` (parallel to coordIndex) or coordIndex itself.
  auto cornerIndex = [&](const std::vector<int32_t>& idx, size_t k, size_t count,
                         std::string_view what, size_t line, int32_t& out) -> Status {
    const bool own = !idx.empty();
    if (own && k >= idx.size()) {
      return errorAt(line, "{} has {} entries, fewer than coordIndex ({})", what, idx.size(),
                     fs.coord_index.size());
    }
    int32_t i = own ? idx[k] : fs.coord_index[k];
    if (i < 0 || size_t(i) >= count) {
      return errorAt(line, "{} {} at entry {} is out of range ({} values)",
                     own ? what : std::string_view("coordIndex"), i, k, count);
    }
    out = i;
    return Status::ok();
  };
  auto faceIndex = [&](const std::vector<int32_t>& idx, size_t f, size_t count,
                       std::string_view what, size_t line, int32_t& out) -> Status {
    const bool own = !idx.empty();
    if (own && f >= idx.size()) {
      return errorAt(line, "{} has {} entries, fewer than the {} faces", what, idx.size(), f + 1);
    }
    int32_t i = own ? idx[f] : int32_t(std::min<size_t>(f, size_t(INT32_MAX)));
    if (i < 0 || size_t(i) >= count) {
      return errorAt(line, "{} {} for face {} is out of range ({} values)",
                     own ? what : std::string_view("face"), i, f, count);
    }
    out = i;
    return Status::ok();
  };

  const uint32_t first_face = uint32_t(mesh.faceCount());
  const std::vector<int32_t>& ci = fs.coord_index;
  size_t face = 0;
  std::vector<size_t> corners;  // coordIndex positions of the current face
  for (size_t k = 0; k <= ci.size(); ++k) {
    if (k < ci.size() && ci[k] != -1) {
      corners.push_back(k);
      continue;
    }
    if (corners.empty()) continue;  // "-1 -1" or a trailing -1
    const size_t line = face < fs.face_lines.size() ? fs.face_lines[face] : gnode.line;
    if (corners.size() < 3) {
      return errorAt(line, "face has {} vertices; a face needs at least 3", corners.size());
    }
    if (reverse) std::reverse(corners.begin() + 1, corners.end());
    for (size_t c : corners) {
      int32_t v = ci[c];
      if (v < 0 || size_t(v) >= npoints) {
        return errorAt(line, "coordIndex {} is out of range (the Coordinate has {} points)", v,
                       npoints);
      }
      mesh.indices.push_back(base + uint32_t(v));
      if (corner_normals) {
        int32_t ni;
        if (fs.normal_per_vertex) {
          TESSERA_TRY(cornerIndex(fs.normal_index, c, nrm->size() / 3, "normalIndex",
                                  fs.normal_index_line ? fs.normal_index_line : line, ni));
        } else {
          TESSERA_TRY(faceIndex(fs.normal_index, face, nrm->size() / 3, "normalIndex",
                                fs.normal_index_line ? fs.normal_index_line : line, ni));
        }
        const float* nv = nrm->data() + 3 * size_t(ni);
        Vec3d nd = normal_matrix * Vec3d{nv[0], nv[1], nv[2]};
        mesh.corner_normals.push_back(narrow(normalize(nd)));
      }
      if (corner_uvs) {
        int32_t ti;
        TESSERA_TRY(cornerIndex(fs.texcoord_index, c, tex->size() / 2, "texCoordIndex",
                                fs.texcoord_index_line ? fs.texcoord_index_line : line, ti));
        mesh.corner_uvs.push_back({(*tex)[2 * size_t(ti)], (*tex)[2 * size_t(ti) + 1]});
      }
      if (vertex_colors) {
        int32_t cc;
        TESSERA_TRY(cornerIndex(fs.color_index, c, col->size() / 3, "colorIndex",
                                fs.color_index_line ? fs.color_index_line : line, cc));
        Vec4f rgba{(*col)[3 * size_t(cc)], (*col)[3 * size_t(cc) + 1], (*col)[3 * size_t(cc) + 2],
                   1};
        Vec4f& dst = mesh.colors[base + uint32_t(v)];
        if (!color_set[size_t(v)]) {
          dst = rgba;
          color_set[size_t(v)] = 1;
        } else if (!(dst == rgba) && color_conflict_line_ == 0) {
          color_conflict_line_ = line;
        }
      }
    }
    mesh.offsets.push_back(uint32_t(mesh.indices.size()));
    if (face_colors) {
      int32_t cc;
      TESSERA_TRY(faceIndex(fs.color_index, face, col->size() / 3, "colorIndex",
                            fs.color_index_line ? fs.color_index_line : line, cc));
      mesh.face_colors.push_back(
          {(*col)[3 * size_t(cc)], (*col)[3 * size_t(cc) + 1], (*col)[3 * size_t(cc) + 2], 1});
    }
    corners.clear();
    ++face;
  }

  MeshPart part;
  if (auto n = node_names_.find(node); n != node_names_.end()) {
    part.name = n->second;
  } else if (auto g = node_names_.find(shape.geometry); g != node_names_.end()) {
    part.name = g->second;
  } else {
    part.name = fmt::format("shape {}", doc_.parts.size());
  }
  part.first_face = first_face;
  part.face_count = uint32_t(mesh.faceCount()) - first_face;
  part.material = materialFor(shape.appearance);
  doc_.parts.push_back(std::move(part));
  return Status::ok();
}

// Per-corner arrays become per-vertex ones when every vertex has one value (bit for bit)
// wherever it is used; a mesh read from a shared-vertex file usually qualifies.
template <typename T>
void collapseCorners(const PolygonMesh& mesh, std::vector<T>& corner, std::vector<T>& vertex) {
  if (corner.empty()) return;
  const size_t n = mesh.vertexCount();
  std::vector<T> value(n, T{});
  std::vector<uint8_t> set(n, 0);
  for (size_t k = 0; k < mesh.indices.size(); ++k) {
    uint32_t v = mesh.indices[k];
    if (!set[v]) {
      value[v] = corner[k];
      set[v] = 1;
    } else if (std::memcmp(&value[v], &corner[k], sizeof(T)) != 0) {
      return;
    }
  }
  vertex = std::move(value);
  corner.clear();
}

void VrmlParser::finish() {
  auto& mesh = doc_.mesh;
  if (!mesh.corner_normals.empty()) mesh.corner_normals.resize(mesh.indices.size(), Vec3f{});
  if (!mesh.corner_uvs.empty()) mesh.corner_uvs.resize(mesh.indices.size(), Vec2f{});
  if (!mesh.colors.empty()) mesh.colors.resize(mesh.vertexCount(), Vec4f{1, 1, 1, 1});
  if (!mesh.face_colors.empty()) mesh.face_colors.resize(mesh.faceCount(), Vec4f{1, 1, 1, 1});
  collapseCorners(mesh, mesh.corner_normals, mesh.normals);
  collapseCorners(mesh, mesh.corner_uvs, mesh.uvs);

  if (!skipped_types_.empty()) {
    std::string list;
    for (const auto& t : skipped_types_) list += (list.empty() ? "" : ", ") + t;
    doc_.warnings.push_back(fmt::format("{}: skipped nodes of type {}", name_, list));
  }
  if (shapes_without_faces_ > 0) {
    doc_.warnings.push_back(fmt::format("{}: {} Shape(s) without IndexedFaceSet geometry skipped",
                                        name_, shapes_without_faces_));
  }
  if (color_conflict_line_ > 0) {
    doc_.warnings.push_back(
        fmt::format("{}:{}: colorIndex gives a vertex two colours; the first is kept", name_,
                    color_conflict_line_));
  }
  if (doc_.nonfinite_values > 0) {
    doc_.warnings.push_back(fmt::format("{}:{}: {} non-finite coordinate value(s), the first here",
                                        name_, first_nonfinite_line_, doc_.nonfinite_values));
  }
}

Expected<MeshDocument> VrmlParser::run() {
  doc_.format = Format::kVrml;
  // The header line "#VRML V2.0 utf8" is required: it is also how VRML 1.0 is told apart.
  std::string_view head(begin_, std::min<size_t>(size_t(end_ - begin_), 64));
  head = head.substr(0, head.find('\n'));
  if (head.rfind("#VRML V1.0", 0) == 0) {
    return errorAt(1, "VRML 1.0 is not supported (only VRML 2.0 / VRML97)");
  }
  if (head.rfind("#VRML V2.0", 0) != 0) {
    return errorAt(1, "not a VRML 2.0 file (the first line must be '#VRML V2.0 utf8')");
  }
  for (;;) {
    const Token& t = lex_.peek();
    if (t.kind == Tok::kEnd) {
      if (lex_.unterminatedString()) return errorAt(t.line, "unterminated string");
      break;
    }
    if (t.kind == Tok::kWord && t.text == "ROUTE") {
      lex_.next();
      for (int i = 0; i < 3; ++i) TESSERA_TRY(expect(Tok::kWord, "a ROUTE part"));
      continue;
    }
    if (t.kind == Tok::kWord && (t.text == "PROTO" || t.text == "EXTERNPROTO")) {
      Token k = lex_.next();
      TESSERA_TRY(skipProto(k));
      continue;
    }
    int32_t node = -1;
    TESSERA_TRY(parseStatement(0, node));
    if (node >= 0) roots_.push_back(node);
  }
  for (int32_t r : roots_) TESSERA_TRY(emit(r, Mat4d::identity(), 0));
  finish();
  return std::move(doc_);
}

}  // namespace

Expected<MeshDocument> readVrml(std::span<const uint8_t> data, const std::string& name,
                                const ReadOptions& options) {
  return VrmlParser(data, name, options).run();
}

}  // namespace tessera::io
