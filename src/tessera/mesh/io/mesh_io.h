// Mesh file reading and writing — seed 000 "File formats" (face sets: STL, VRML; shared
// vertex: OFF, OBJ, VRML) plus PLY and glTF 2.0.
//
// Every reader parses from memory (the fuzzers call exactly that) and returns
// Expected<MeshDocument>. Errors name the file and the place: "name:LINE: ..." for text formats,
// "name: byte OFFSET: ..." for binary ones, then what is wrong. Readers never trust a count in a
// header: before reserving memory for N elements they check that the rest of the file can hold N of
// them.
#pragma once

#include <cstdint>
#include <functional>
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

// Returns the bytes of a file that a document refers to by `uri` (an OBJ's mtllib, a glTF's
// external buffer), or an error naming it. The readers call it only when it is set; without it
// external references are refused (a warning for OBJ material libraries, an error for glTF
// buffers), which is what in-memory input from an untrusted source and the fuzzers want.
using ResourceLoader = std::function<Expected<std::vector<uint8_t>>(const std::string& uri)>;

struct ReadOptions {
  // Reject NaN/Inf coordinates instead of reporting them as a warning (`--strict`).
  bool strict = false;
  // Resolves external files (see ResourceLoader); readMesh(path), readObjFile and readGltfFile
  // set it to directoryResourceLoader(the file's directory) when it is empty.
  ResourceLoader load_resource;
};

// A loader that reads `uri` relative to `directory` (an absolute uri is used as it is).
ResourceLoader directoryResourceLoader(std::string directory);
// `options` with load_resource set to read beside the file at `path`, unless it is already set.
ReadOptions withLoaderBeside(const std::string& path, ReadOptions options);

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
// Parts are stored once in their own coordinates; nodes instance them. readGltf lists nodes
// in pre-order (a parent before its children), so world transforms take one forward pass.
struct DocumentNode {
  std::string name;
  int32_t parent = -1;
  Mat4f local = Mat4f::identity();
  std::vector<int32_t> parts;
  int32_t camera = -1;  // index into MeshDocument::cameras, or -1
};

// A camera of the file (glTF 2.0 "cameras"), looking down the node's −z with +y up. Values as
// the file gives them, checked finite and positive: yfov in (0, π), znear > 0, zfar > znear or
// 0 for an infinite far plane, aspect 0 when the file leaves it to the viewport.
struct DocumentCamera {
  std::string name;
  bool orthographic = false;
  float yfov = 0, aspect = 0;  // perspective
  float xmag = 0, ymag = 0;    // orthographic half-extents
  float znear = 0, zfar = 0;
};

struct MeshDocument {
  PolygonMesh mesh;
  Format format = Format::kUnknown;
  std::vector<Material> materials;
  std::vector<MeshPart> parts;      // may be empty (the whole mesh is one part)
  std::vector<DocumentNode> nodes;  // empty unless the file has a hierarchy
  std::vector<DocumentCamera> cameras;
  uint64_t nonfinite_values = 0;      // NaN/Inf coordinates seen (kept; rejected if strict)
  std::vector<std::string> warnings;  // non-fatal findings, each naming the place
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

// OBJ and glTF from a file path: material libraries and external buffers are read relative to
// the file's directory (unless options.load_resource is set).
Expected<MeshDocument> readObjFile(const std::string& path, const ReadOptions& options = {});
Expected<MeshDocument> readGltfFile(const std::string& path, const ReadOptions& options = {});

// Instances every part under every node with the node's world transform (parent ∘ … ∘ local)
// into one mesh: positions by the matrix, normals by its inverse transpose (renormalized), face
// winding reversed under a mirroring transform (det < 0) so that outward stays outward. Parts
// no node instances are dropped; one output part per (node, part). A document without nodes is
// returned as it is. Fails only when the result would need more than 2^32 - 1 vertices/indices.
Expected<MeshDocument> flattenDocument(const MeshDocument& document);

struct WriteOptions {
  bool ascii = false;  // STL and PLY: ascii instead of binary
};

// Writes OFF, OBJ, STL or PLY, chosen by `format` (kStlAscii/kStlBinary, kPlyAscii/kPly*Endian).
Status writeMesh(const std::string& path, const PolygonMesh& mesh, Format format);
// Format from the extension, ascii/binary from options.
Status writeMesh(const std::string& path, const PolygonMesh& mesh,
                 const WriteOptions& options = {});
// Serialises to memory (round-trip tests and fuzzers use it).
Expected<std::vector<uint8_t>> writeMeshToMemory(const PolygonMesh& mesh, Format format);

// The per-format writers (mesh in, file bytes out). Each checks the mesh first (indices in range,
// faces of ≥ 3 vertices, attribute sizes) and returns an error naming what is wrong.
// OFF: "[ST][C][N]OFF" header as the attributes require; colours as decimals in [0, 1].
Expected<std::vector<uint8_t>> writeOff(const PolygonMesh& mesh);
// OBJ: v (with "r g b" when coloured), vt, vn and f v/vt/vn; per-corner uv/normals win over
// per-vertex ones. Face colours and materials are not written (they need an .mtl file).
Expected<std::vector<uint8_t>> writeObj(const PolygonMesh& mesh);
// STL: polygons are fan-triangulated (face f gives triangles (f0, fi, fi+1)); facet normals are
// computed from the triangle (zero for a degenerate one); attributes are dropped.
Expected<std::vector<uint8_t>> writeStl(const PolygonMesh& mesh, bool ascii);
// PLY: `format` is kPlyAscii, kPlyBinaryLittleEndian or kPlyBinaryBigEndian. float x y z
// [nx ny nz] [uchar red green blue alpha] [float u v]; faces "list uchar int vertex_indices"
// ("list uint int" when a face has more than 255 vertices) [uchar red green blue alpha].
Expected<std::vector<uint8_t>> writePly(const PolygonMesh& mesh, Format format);

// Reads a whole file into memory; the error names the file.
Expected<std::vector<uint8_t>> readFileBytes(const std::string& path);

}  // namespace tessera::io
