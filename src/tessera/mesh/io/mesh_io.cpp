// Mesh file dispatch — seed 000 "File Formats": which reader a file goes to (face set: STL,
// VRML; shared vertex: OFF, OBJ, VRML; plus PLY and glTF 2.0, which are not in the seeds), file
// bytes in and out, and the writers chosen by format.
//
// Contents decide before the name does: "ply" + newline, the glTF-binary magic "glTF",
// "#VRML V2.0", a binary STL whose size is 84 + 50·n, text starting with "solid", an OFF
// keyword ("OFF", "COFF", "NOFF", … after comments), a JSON object for .gltf. Only when none of
// these match does the extension hint choose (OBJ has no signature).
#include "tessera/mesh/io/mesh_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "tessera/mesh/io/detail/io_common.h"
#include "tessera/mesh/io/detail/text_cursor.h"

namespace tessera::io {
namespace {

std::string_view asText(std::span<const uint8_t> data) {
  return {reinterpret_cast<const char*>(data.data()), data.size()};
}

// The first word after white space and '#' comment lines ends in "OFF" with only
// [ST][C][N][4][n] before it.
bool looksLikeOff(std::span<const uint8_t> data) {
  const std::string dummy;
  detail::TextCursor c(data.first(std::min<size_t>(data.size(), 4096)), dummy);
  std::string_view w = c.word();
  if (w.size() < 3 || w.size() > 8 || !w.ends_with("OFF")) return false;
  return w.substr(0, w.size() - 3).find_first_not_of("STCN4n") == std::string_view::npos;
}

bool looksLikeJson(std::span<const uint8_t> data) {
  for (uint8_t b : data) {
    if (detail::TextCursor::isSpace(char(b))) continue;
    return b == '{';
  }
  return false;
}

Format sniff(std::span<const uint8_t> data) {
  std::string_view t = asText(data);
  if (t.starts_with("ply\n") || t.starts_with("ply\r\n")) return Format::kPlyAscii;
  if (t.starts_with("glTF")) return Format::kGlb;
  if (t.starts_with("#VRML V2.0")) return Format::kVrml;
  if (detail::stlSizeMatchesBinary(data)) return Format::kStlBinary;
  if (detail::stlStartsWithSolid(data)) return Format::kStlAscii;
  if (looksLikeOff(data)) return Format::kOff;
  if (looksLikeJson(data)) return Format::kGltf;
  return Format::kUnknown;
}

}  // namespace

std::string_view formatName(Format format) {
  switch (format) {
    case Format::kUnknown:
      return "unknown";
    case Format::kOff:
      return "off";
    case Format::kObj:
      return "obj";
    case Format::kStlAscii:
      return "stl-ascii";
    case Format::kStlBinary:
      return "stl-binary";
    case Format::kPlyAscii:
      return "ply-ascii";
    case Format::kPlyBinaryLittleEndian:
      return "ply-binary-le";
    case Format::kPlyBinaryBigEndian:
      return "ply-binary-be";
    case Format::kGltf:
      return "gltf";
    case Format::kGlb:
      return "glb";
    case Format::kVrml:
      return "vrml";
  }
  return "unknown";
}

Format formatFromExtension(std::string_view path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of("/\\");
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return Format::kUnknown;
  std::string ext(path.substr(dot + 1));
  for (char& ch : ext)
    if (ch >= 'A' && ch <= 'Z') ch = char(ch - 'A' + 'a');
  if (ext == "off") return Format::kOff;
  if (ext == "obj") return Format::kObj;
  if (ext == "stl") return Format::kStlBinary;
  if (ext == "ply") return Format::kPlyBinaryLittleEndian;
  if (ext == "gltf") return Format::kGltf;
  if (ext == "glb") return Format::kGlb;
  if (ext == "wrl" || ext == "vrml") return Format::kVrml;
  return Format::kUnknown;
}

Expected<std::vector<uint8_t>> readFileBytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::errorf("{}: cannot open: {}", path, std::strerror(errno));
  std::vector<uint8_t> bytes;
  uint8_t chunk[1 << 16];
  for (;;) {
    const size_t got = std::fread(chunk, 1, sizeof chunk, f);
    bytes.insert(bytes.end(), chunk, chunk + got);
    if (got < sizeof chunk) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) return Status::errorf("{}: cannot read: {}", path, std::strerror(err));
  return bytes;
}

Expected<MeshDocument> readMeshFromMemory(std::span<const uint8_t> data, const std::string& name,
                                          Format hint, const ReadOptions& options) {
  Format format = sniff(data);
  if (format == Format::kUnknown) format = hint;
  switch (format) {
    case Format::kOff:
      return readOff(data, name, options);
    case Format::kObj:
      return readObj(data, name, options);
    case Format::kStlAscii:
    case Format::kStlBinary:
      return readStl(data, name, options);
    case Format::kPlyAscii:
    case Format::kPlyBinaryLittleEndian:
    case Format::kPlyBinaryBigEndian:
      return readPly(data, name, options);
    case Format::kGltf:
    case Format::kGlb:
      return readGltf(data, name, options);
    case Format::kVrml:
      return readVrml(data, name, options);
    case Format::kUnknown:
      break;
  }
  return Status::errorf(
      "{}: unknown mesh format (the contents match no known format and the "
      "extension names none; known: .off .obj .stl .ply .gltf .glb .wrl)",
      name);
}

Expected<MeshDocument> readMesh(const std::string& path, const ReadOptions& options) {
  auto bytes = readFileBytes(path);
  if (!bytes) return bytes.status();
  return readMeshFromMemory(*bytes, path, formatFromExtension(path),
                            withLoaderBeside(path, options));
}

Expected<std::vector<uint8_t>> writeMeshToMemory(const PolygonMesh& mesh, Format format) {
  switch (format) {
    case Format::kOff:
      return writeOff(mesh);
    case Format::kObj:
      return writeObj(mesh);
    case Format::kStlAscii:
      return writeStl(mesh, true);
    case Format::kStlBinary:
      return writeStl(mesh, false);
    case Format::kPlyAscii:
    case Format::kPlyBinaryLittleEndian:
    case Format::kPlyBinaryBigEndian:
      return writePly(mesh, format);
    default:
      break;
  }
  return Status::errorf("writing {} is not supported (OFF, OBJ, STL and PLY are)",
                        formatName(format));
}

Status writeMesh(const std::string& path, const PolygonMesh& mesh, Format format) {
  auto bytes = writeMeshToMemory(mesh, format);
  if (!bytes) return bytes.status().withContext(path);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status::errorf("{}: cannot create: {}", path, std::strerror(errno));
  const size_t put = bytes->empty() ? 0 : std::fwrite(bytes->data(), 1, bytes->size(), f);
  const int write_err = errno;
  const bool closed = std::fclose(f) == 0;
  if (put != bytes->size() || !closed)
    return Status::errorf("{}: cannot write: {}", path, std::strerror(write_err));
  return Status::ok();
}

Status writeMesh(const std::string& path, const PolygonMesh& mesh, const WriteOptions& options) {
  Format format = formatFromExtension(path);
  switch (format) {
    case Format::kStlBinary:
      if (options.ascii) format = Format::kStlAscii;
      break;
    case Format::kPlyBinaryLittleEndian:
      if (options.ascii) format = Format::kPlyAscii;
      break;
    case Format::kOff:
    case Format::kObj:
      break;
    default:
      return Status::errorf("{}: cannot write this format (use .off, .obj, .stl or .ply)", path);
  }
  return writeMesh(path, mesh, format);
}

}  // namespace tessera::io
