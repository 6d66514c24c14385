// OBJ writer — seed 000 "File Formats", the shared-vertex representation as Wavefront OBJ:
// "v x y z" lines, then "f i j k …" faces with 1-based indices. (The OBJ reader is obj.cpp.)
//
// Texture coordinates and normals are written when the mesh has them: per-corner arrays
// (corner_uvs, corner_normals) give one vt/vn per face corner, per-vertex arrays one per vertex;
// a corner array wins when both exist. Vertex colours use the common "v x y z r g b" extension
// (alpha is dropped). Face colours and materials are not written: they need an .mtl file.
#include <string_view>

#include "tessera/mesh/io/detail/io_common.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {

Expected<std::vector<uint8_t>> writeObj(const PolygonMesh& mesh) {
  TESSERA_TRY(detail::validateForWrite(mesh));
  enum class Source { kNone, kVertex, kCorner };
  const Source uv = !mesh.corner_uvs.empty() ? Source::kCorner
                    : !mesh.uvs.empty()      ? Source::kVertex
                                             : Source::kNone;
  const Source normal = !mesh.corner_normals.empty() ? Source::kCorner
                        : !mesh.normals.empty()      ? Source::kVertex
                                                     : Source::kNone;
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  out.append(std::string_view("# written by Tessera\n"));
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3f& p = mesh.positions[v];
    fmt::format_to(it, "v {} {} {}", p.x, p.y, p.z);
    if (!mesh.colors.empty()) {
      const Vec4f& c = mesh.colors[v];
      fmt::format_to(it, " {} {} {}", c.x, c.y, c.z);
    }
    out.push_back('\n');
  }
  const std::vector<Vec2f>& uvs = uv == Source::kCorner ? mesh.corner_uvs : mesh.uvs;
  for (const Vec2f& t : uvs) fmt::format_to(it, "vt {} {}\n", t.x, t.y);
  const std::vector<Vec3f>& normals =
      normal == Source::kCorner ? mesh.corner_normals : mesh.normals;
  for (const Vec3f& n : normals) fmt::format_to(it, "vn {} {} {}\n", n.x, n.y, n.z);
  for (size_t f = 0; f < mesh.faceCount(); ++f) {
    out.push_back('f');
    for (uint32_t corner = mesh.offsets[f]; corner < mesh.offsets[f + 1]; ++corner) {
      const uint64_t v = uint64_t(mesh.indices[corner]) + 1;
      const uint64_t t = (uv == Source::kCorner ? corner : v - 1) + 1;
      const uint64_t n = (normal == Source::kCorner ? corner : v - 1) + 1;
      if (uv != Source::kNone && normal != Source::kNone) {
        fmt::format_to(it, " {}/{}/{}", v, t, n);
      } else if (uv != Source::kNone) {
        fmt::format_to(it, " {}/{}", v, t);
      } else if (normal != Source::kNone) {
        fmt::format_to(it, " {}//{}", v, n);
      } else {
        fmt::format_to(it, " {}", v);
      }
    }
    out.push_back('\n');
  }
  return detail::toBytes(out);
}

}  // namespace tessera::io
