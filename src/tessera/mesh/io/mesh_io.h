// Mesh file reading and writing — seed 000 "File formats" (face sets: STL, VRML; shared
// vertex: OFF, OBJ, VRML) plus PLY and glTF 2.0.
//
// Every reader parses from memory (the fuzzers call exactly that) and returns Expected<MeshDocument>.
// Errors name the file and the place: "name:LINE: ..." for text formats, "name: byte OFFSET: ..."
// for binary ones, then what is wrong. Readers never trust a count in a header: before reserving
// memory for N elements they check that the rest of the file can hold N of them.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/mat.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera::io {

enum class Format {
  kUnknown,
  kOff,
  kObj,
  kStlAscii,
  kStlBinary,
  kPlyAscii,
  kPlyBinaryLittleEndian,
  kPlyBinaryBigEndian,
  kGltf,
  kGlb,
  kVrml,
};

// Short lower-case name used by `tessera info` ("off", "stl-binary", "ply-ascii", ...).
std::string_view formatName(Format format);
// Format from a file name's extension (".stl" gives kStlBinary; writers pick ascii by option).
Format formatFromExtension(std::string_view path);

struct ReadOptions {
  // Reject NaN/Inf coordinates instead of reporting them as a warning (`--strict`).
  bool strict = false;
};

struct Material {
  std::string name;
  Vec4f base_color{1, 1, 1, 1};
  std::string base_color_texture;  // path or URI as the file names it, or empty
};

// A named run of faces: an OBJ group/object, a glTF primitive, a VRML shape.
struct MeshPart {
  std::string name;
  uint32_t first_face = 0;
  uint32_t face_count = 0;
  int32_t material = -1;  // index into MeshDocument::materials, or -1
};

// A node of a file's hierarchy (glTF): local transform, parent, the parts it instances.
// Parts are stored once in their own coordinates; nodes instance them.
struct DocumentNode {
  std::string name;
  int32_t parent = -1;
  Mat4f local = Mat4f::identity();
  std::vector<int32_t> parts;
};

struct MeshDocument {
  PolygonMesh mesh;
  Format format = Format::kUnknown;
  std::vector<Material> materials;
  std::vector<MeshPart> parts;       // may be empty (the whole mesh is one part)
  std::vector<DocumentNode> nodes;   // empty unless the file has a hierarchy
  uint64_t nonfinite_values = 0;     // NaN/Inf coordinates seen (kept; rejected if strict)
  std::vector<std::string> warnings; // non-fatal findings, each naming the place
};

// Reads a file, the format from its contents where they tell (PLY, glTF-binary, STL
// ascii/binary by size check, VRML header) and otherwise from the extension.
Expected<MeshDocument> readMesh(const std::string& path, const ReadOptions& options = {});
// Same from memory; `name` is used in messages, `hint` when the contents do not tell.
Expected<MeshDocument> readMeshFromMemory(std::span<const uint8_t> data, const std::string& name,
                                          Format hint, const ReadOptions& options = {});

// The per-format readers (memory in, document out). `name` appears in error messages.
Expected<MeshDocument> readOff(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options = {});
Expected<MeshDocument> readObj(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options = {});
Expected<MeshDocument> readStl(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options = {});
Expected<MeshDocument> readPly(std::span<const uint8_t> data, const std::string& name,
                               const ReadOptions& options = {});
Expected<MeshDocument> readGltf(std::span<const uint8_t> data, const std::string& name,
                                const ReadOptions& options = {});
Expected<MeshDocument> readVrml(std::span<const uint8_t> data, const std::string& name,
                                const ReadOptions& options = {});

struct WriteOptions {
  bool ascii = false;  // STL and PLY: ascii instead of binary
};

// Writes OFF, OBJ, STL or PLY, chosen by `format` (kStlAscii/kStlBinary, kPlyAscii/kPly*Endian).
Status writeMesh(const std::string& path, const PolygonMesh& mesh, Format format);
// Format from the extension, ascii/binary from options.
Status writeMesh(const std::string& path, const PolygonMesh& mesh, const WriteOptions& options = {});
// Serialises to memory (round-trip tests and fuzzers use it).
Expected<std::vector<uint8_t>> writeMeshToMemory(const PolygonMesh& mesh, Format format);

// Reads a whole file into memory; the error names the file.
Expected<std::vector<uint8_t>> readFileBytes(const std::string& path);

}  // namespace tessera::io
