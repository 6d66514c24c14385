// STL reader and writer, ascii and binary — seed 000 "File Formats", the face-set
// representation: every face carries its own corners [x3i y3i z3i] [x3i+1 …] [x3i+2 …].
//
// The reader keeps it a face set: one vertex per triangle corner (3 per facet), faces
// (3i, 3i+1, 3i+2). Welding equal positions into shared vertices is a separate step
// (mesh welding, `tessera convert --weld`). Facet normals are dropped: PolygonMesh has no
// per-face normals and they follow from the corners.
//
// Binary or ascii is decided by the contents, whatever the first bytes say: many binary files
// start with "solid" too. A file is binary when 84 + 50·n equals its size (n = the count at byte
// 80), unless it starts with "solid", is text throughout and parses as ascii. Otherwise a file
// starting with "solid" is ascii; a non-text file that fails as ascii is judged as binary, whose
// error (truncated, with the byte offset) is the better report.
//
// Ascii grammar (keywords case-insensitive; several solids may follow each other):
//   solid [name]  { facet normal ni nj nk  outer loop  vertex x y z (≥ 3 times)  endloop
//   endfacet }  endsolid [name]
// A loop with more than three vertices is kept as one polygon.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "tessera/mesh/io/detail/io_common.h"
#include "tessera/mesh/io/detail/text_cursor.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {
namespace {

using detail::equalsNoCase;
using detail::quoteToken;
using detail::TextCursor;

constexpr size_t kHeaderBytes = 84;
constexpr size_t kTriangleBytes = 50;

bool startsWithSolid(std::span<const uint8_t> data) {
  size_t i = 0;
  while (i < data.size() && TextCursor::isSpace(char(data[i]))) ++i;
  if (data.size() - i < 5) return false;
  return equalsNoCase(std::string_view(reinterpret_cast<const char*>(data.data() + i), 5), "solid");
}

bool isText(std::span<const uint8_t> data) {
  for (uint8_t b : data)
    if (b >= 0x7f || (b < 0x20 && !TextCursor::isSpace(char(b)))) return false;
  return true;
}

// Fills the face-set topology: faces (3i, 3i+1, 3i+2) over 3·n corner vertices.
void triangleTopology(PolygonMesh& m, size_t n) {
  detail::assignGenerated(m.indices, 3 * n, [](size_t i) { return uint32_t(i); });
  detail::assignGenerated(m.offsets, n + 1, [](size_t i) { return uint32_t(3 * i); });
}

Expected<MeshDocument> readBinary(std::span<const uint8_t> data, const std::string& name,
                                  const ReadOptions& options) {
  if (data.size() < kHeaderBytes) {
    return Status::errorf(
        "{}: byte {}: truncated file: a binary STL needs an 84-byte header, the "
        "file has {} bytes",
        name, data.size(), data.size());
  }
  const uint32_t n = detail::loadLE<uint32_t>(data.data() + 80);
  const uint64_t need = kHeaderBytes + uint64_t(kTriangleBytes) * n;
  MeshDocument doc;
  doc.format = Format::kStlBinary;
  if (data.size() < need) {
    const uint64_t complete = (data.size() - kHeaderBytes) / kTriangleBytes;
    return Status::errorf(
        "{}: byte {}: truncated file: the header declares {} triangles ({} "
        "bytes), the file has {} bytes",
        name, kHeaderBytes + complete * kTriangleBytes, n, need, data.size());
  }
  if (uint64_t(n) * 3 > std::numeric_limits<uint32_t>::max()) {
    return Status::errorf("{}: byte 80: {} triangles are more than 32-bit indices address", name,
                          n);
  }
  if (data.size() > need) {
    doc.warnings.push_back(fmt::format("{}: byte {}: {} bytes after the last triangle ignored",
                                       name, need, data.size() - need));
  }
  PolygonMesh& m = doc.mesh;
  // Corner k of the file: triangle k / 3, after its 12-byte normal, 12 bytes per corner. The
  // copy also flags NaN/Inf (exponent bits all ones), so clean files take one pass.
  const uint8_t* corners = data.data() + kHeaderBytes + 12;
  uint32_t nonfinite = 0;
  detail::assignGenerated(m.positions, 3 * size_t(n), [corners, &nonfinite](size_t k) {
    uint32_t bits[3];
    std::memcpy(bits, corners + (k / 3) * kTriangleBytes + (k % 3) * 12, 12);
    if constexpr (std::endian::native == std::endian::big)
      for (uint32_t& b : bits) b = detail::byteSwap(b);
    nonfinite |= ((bits[0] & 0x7f800000u) == 0x7f800000u) |
                 ((bits[1] & 0x7f800000u) == 0x7f800000u) |
                 ((bits[2] & 0x7f800000u) == 0x7f800000u);
    Vec3f v;
    std::memcpy(&v, bits, 12);
    return v;
  });
  static_assert(sizeof(Vec3f) == 12);
  triangleTopology(m, n);
  detail::NonfiniteTally tally;
  for (size_t v = 0; nonfinite && v < m.positions.size(); ++v) {
    if (int bad = detail::nonfiniteCount(m.positions[v])) {
      std::string place = fmt::format("{}: byte {}", name,
                                      kHeaderBytes + (v / 3) * kTriangleBytes + 12 + (v % 3) * 12);
      TESSERA_TRY(tally.add(uint64_t(bad), v, place, options.strict));
    }
  }
  tally.finish(doc);
  return doc;
}

class AsciiStlReader {
 public:
  AsciiStlReader(std::span<const uint8_t> data, const std::string& name, const ReadOptions& options)
      : c_(data, name), options_(options) {}

  Expected<MeshDocument> read() {
    doc_.format = Format::kStlAscii;
    std::string_view t = c_.token(0);
    if (!equalsNoCase(t, "solid"))
      return c_.errorAtLine("expected 'solid', found {}", quoteToken(t));
    for (;;) {
      TESSERA_TRY(readSolid());
      t = c_.token(0);
      if (t.empty()) break;
      if (!equalsNoCase(t, "solid"))
        return c_.errorAtLine("expected 'solid' or the end of the file, found {}", quoteToken(t));
    }
    tally_.finish(doc_);
    return std::move(doc_);
  }

 private:
  Status readSolid() {
    MeshPart part;
    part.name = std::string(trim(c_.readLine()));
    part.first_face = uint32_t(doc_.mesh.faceCount());
    for (;;) {
      std::string_view t = c_.token(0);
      if (t.empty()) return c_.errorAtLine("truncated file: 'endsolid' is missing");
      if (equalsNoCase(t, "endsolid")) {
        c_.skipLine();
        break;
      }
      if (!equalsNoCase(t, "facet"))
        return c_.errorAtLine("expected 'facet' or 'endsolid', found {}", quoteToken(t));
      TESSERA_TRY(readFacet());
    }
    part.face_count = uint32_t(doc_.mesh.faceCount()) - part.first_face;
    doc_.parts.push_back(std::move(part));
    return Status::ok();
  }

  Status expect(std::string_view keyword) {
    std::string_view t = c_.token(0);
    if (t.empty()) return c_.errorAtLine("truncated file: expected '{}'", keyword);
    if (!equalsNoCase(t, keyword))
      return c_.errorAtLine("expected '{}', found {}", keyword, quoteToken(t));
    return Status::ok();
  }

  Status number(float& out, const char* what) {
    std::string_view t = c_.token(0);
    if (t.empty()) return c_.errorAtLine("truncated file: expected {}", what);
    auto v = TextCursor::parseNumber<float>(t);
    if (!v)
      return c_.errorAtLine("non-numeric token {} where {} was expected", quoteToken(t), what);
    out = *v;
    return Status::ok();
  }

  Status readFacet() {
    PolygonMesh& m = doc_.mesh;
    const size_t facet = m.faceCount();
    TESSERA_TRY(expect("normal"));
    float normal[3];
    for (float& x : normal) TESSERA_TRY(number(x, "a facet normal component"));
    TESSERA_TRY(expect("outer"));
    TESSERA_TRY(expect("loop"));
    size_t corners = 0;
    for (;;) {
      std::string_view t = c_.token(0);
      if (t.empty()) return c_.errorAtLine("truncated file: facet {} has no 'endloop'", facet);
      if (equalsNoCase(t, "endloop")) break;
      if (!equalsNoCase(t, "vertex"))
        return c_.errorAtLine("expected 'vertex' or 'endloop', found {}", quoteToken(t));
      Vec3f p;
      TESSERA_TRY(number(p.x, "a vertex x"));
      TESSERA_TRY(number(p.y, "a vertex y"));
      TESSERA_TRY(number(p.z, "a vertex z"));
      if (m.positions.size() >= std::numeric_limits<uint32_t>::max())
        return c_.errorAtLine("more vertices than 32-bit indices address");
      if (int bad = detail::nonfiniteCount(p)) {
        TESSERA_TRY(tally_.add(uint64_t(bad), m.positions.size(),
                               fmt::format("{}:{}", c_.name(), c_.line()), options_.strict));
      }
      m.indices.push_back(uint32_t(m.positions.size()));
      m.positions.push_back(p);
      ++corners;
    }
    if (corners < 3) {
      return c_.errorAtLine("facet {} has {} vertices (a face needs at least 3)", facet, corners);
    }
    m.offsets.push_back(uint32_t(m.indices.size()));
    return expect("endfacet");
  }

  static std::string_view trim(std::string_view s) {
    while (!s.empty() && TextCursor::isSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && TextCursor::isSpace(s.back())) s.remove_suffix(1);
    return s;
  }

  TextCursor c_;
  const ReadOptions& options_;
  MeshDocument doc_;
  detail::NonfiniteTally tally_;
};

Vec3f facetNormal(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f u = b - a, v = c - a;
  const Vec3f n{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
  const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (!(len > 0) || !std::isfinite(len)) return Vec3f{0, 0, 0};
  return Vec3f{n.x / len, n.y / len, n.z / len};
}

}  // namespace

bool detail::stlSizeMatchesBinary(std::span<const uint8_t> data) {
  if (data.size() < kHeaderBytes) return false;
  const uint32_t n = detail::loadLE<uint32_t>(data.data() + 80);
  return kHeaderBytes + uint64_t(kTriangleBytes) * n == data.size();
}

bool detail::stlStartsWithSolid(std::span<const uint8_t> data) {
  return startsWithSolid(data);
}

Expected<MeshDocument> readStl(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options) {
  const bool solid = startsWithSolid(data);
  if (detail::stlSizeMatchesBinary(data)) {
    // Binary by size. Only a pure-text file that starts with "solid" and parses as ascii is
    // taken for ascii despite the size match (a coincidence of its bytes 80..83).
    if (solid && isText(data)) {
      auto ascii = AsciiStlReader(data, name, options).read();
      if (ascii) return ascii;
    }
    return readBinary(data, name, options);
  }
  if (solid) {
    auto ascii = AsciiStlReader(data, name, options).read();
    if (ascii || isText(data) || data.size() < kHeaderBytes) return ascii;
    return readBinary(data, name, options);
  }
  return readBinary(data, name, options);
}

Expected<std::vector<uint8_t>> writeStl(const PolygonMesh& mesh, bool ascii) {
  TESSERA_TRY(detail::validateForWrite(mesh));
  const size_t triangles = mesh.triangleCount();
  if (triangles > std::numeric_limits<uint32_t>::max())
    return Status::errorf("cannot write STL: {} triangles do not fit a 32-bit count", triangles);
  const std::vector<Vec3f>& pos = mesh.positions;
  // Fan triangulation: face (v0 … vk) gives (v0, vi, vi+1) for i = 1 … k−1.
  auto forEachTriangle = [&](auto&& emit) {
    for (size_t f = 0; f < mesh.faceCount(); ++f) {
      std::span<const uint32_t> face = mesh.face(f);
      for (size_t i = 1; i + 1 < face.size(); ++i)
        emit(pos[face[0]], pos[face[i]], pos[face[i + 1]]);
    }
  };
  if (ascii) {
    fmt::memory_buffer out;
    auto it = std::back_inserter(out);
    out.append(std::string_view("solid tessera\n"));
    forEachTriangle([&](const Vec3f& a, const Vec3f& b, const Vec3f& c) {
      Vec3f n = facetNormal(a, b, c);
      fmt::format_to(it, "  facet normal {} {} {}\n    outer loop\n", n.x, n.y, n.z);
      for (const Vec3f* v : {&a, &b, &c})
        fmt::format_to(it, "      vertex {} {} {}\n", v->x, v->y, v->z);
      out.append(std::string_view("    endloop\n  endfacet\n"));
    });
    out.append(std::string_view("endsolid tessera\n"));
    return detail::toBytes(out);
  }
  std::vector<uint8_t> out(kHeaderBytes + kTriangleBytes * triangles);
  // The header must not start with "solid": some readers would take the file for ascii.
  constexpr std::string_view kHeader = "binary STL written by Tessera";
  std::memset(out.data(), ' ', 80);
  std::memcpy(out.data(), kHeader.data(), kHeader.size());
  const uint32_t count = uint32_t(triangles);
  uint8_t* p = out.data() + 80;
  auto store = [](uint8_t*& q, float x) {
    if constexpr (std::endian::native == std::endian::big) x = detail::byteSwap(x);
    std::memcpy(q, &x, 4);
    q += 4;
  };
  {
    uint32_t c = count;
    if constexpr (std::endian::native == std::endian::big) c = detail::byteSwap(c);
    std::memcpy(p, &c, 4);
    p += 4;
  }
  forEachTriangle([&](const Vec3f& a, const Vec3f& b, const Vec3f& c) {
    Vec3f n = facetNormal(a, b, c);
    for (const Vec3f* v : std::initializer_list<const Vec3f*>{&n, &a, &b, &c}) {
      store(p, v->x);
      store(p, v->y);
      store(p, v->z);
    }
    p += 2;  // attribute byte count, zero
  });
  return out;
}

}  // namespace tessera::io
