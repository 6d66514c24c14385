// The .tsc container: header, section table, CRC-32 per section — seed 002 §7. Layout in
// tsc_container.h.
#include "tessera/scene/detail/tsc_container.h"

#include <algorithm>

#include "tessera/scene/detail/tsc_bytes.h"

namespace tessera::detail {

std::string_view sectionName(SectionId id) {
  switch (id) {
    case SectionId::kStrings:
      return "strings";
    case SectionId::kMeshes:
      return "meshes";
    case SectionId::kTextures:
      return "textures";
    case SectionId::kMaterials:
      return "materials";
    case SectionId::kRenderStates:
      return "render_states";
    case SectionId::kControllers:
      return "controllers";
    case SectionId::kNodes:
      return "nodes";
    case SectionId::kTopLevel:
      return "top_level";
  }
  return "unknown";
}

std::vector<uint8_t> writeContainer(std::span<const SectionBytes> sections) {
  ByteWriter w;
  w.bytes(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>("TSC\0"), 4));
  w.u16(kTscVersionMajor);
  w.u16(kTscVersionMinor);
  w.u32(0);  // flags
  w.u32(uint32_t(sections.size()));
  uint32_t offset = uint32_t(kTscHeaderSize + kTscTableEntrySize * sections.size() + 4);
  for (const auto& s : sections) {
    w.u32(uint32_t(s.id));
    w.u32(offset);
    w.u32(uint32_t(s.bytes.size()));
    w.u32(crc32(s.bytes));
    offset += uint32_t(s.bytes.size());
  }
  w.u32(crc32(w.data()));
  for (const auto& s : sections) w.bytes(s.bytes);
  return std::move(w.data());
}

Expected<std::vector<SectionView>> readContainer(std::span<const uint8_t> data,
                                                 const std::string& file) {
  auto headerError = [&](size_t at, const std::string& what) {
    return Status::errorf("{}: header at byte {}: {}", file, at, what);
  };
  if (data.size() < kTscHeaderSize) {
    return headerError(data.size(), fmt::format("truncated: a .tsc file has at least {} bytes, "
                                                "this one {}",
                                                kTscHeaderSize, data.size()));
  }
  if (data[0] != 'T' || data[1] != 'S' || data[2] != 'C' || data[3] != 0)
    return headerError(0, "not a .tsc file (magic is not \"TSC\\0\")");
  ByteReader r(data, file, "header", 0);
  r.bytes(4);
  uint16_t major = r.u16();
  uint16_t minor = r.u16();
  if (major != kTscVersionMajor || minor > kTscVersionMinor) {
    return headerError(
        4, fmt::format("version {}.{} is not supported (this build reads {}.0 to "
                       "{}.{})",
                       major, minor, kTscVersionMajor, kTscVersionMajor, kTscVersionMinor));
  }
  uint32_t flags = r.u32();
  if (flags != 0) return headerError(8, fmt::format("unknown flags 0x{:08x}", flags));
  uint32_t n = r.u32();
  if (n == 0 || n > kMaxSections)
    return headerError(12, fmt::format("section count {} is not in 1..{}", n, kMaxSections));
  const size_t table_end = kTscHeaderSize + kTscTableEntrySize * n;
  if (data.size() < table_end + 4) {
    return headerError(data.size(), fmt::format("truncated: the table of {} sections ends at "
                                                "byte {}, the file has {} bytes",
                                                n, table_end + 4, data.size()));
  }
  uint32_t header_crc = uint32_t(data[table_end]) | uint32_t(data[table_end + 1]) << 8 |
                        uint32_t(data[table_end + 2]) << 16 | uint32_t(data[table_end + 3]) << 24;
  if (crc32(data.first(table_end)) != header_crc) {
    return headerError(table_end, fmt::format("CRC mismatch of header and section table (stored "
                                              "0x{:08x}, computed 0x{:08x})",
                                              header_crc, crc32(data.first(table_end))));
  }
  std::vector<SectionView> out(kSectionIdCount);
  std::vector<bool> seen(kSectionIdCount, false);
  size_t expected_offset = table_end + 4;
  for (uint32_t i = 0; i < n; ++i) {
    const size_t at = kTscHeaderSize + kTscTableEntrySize * i;
    uint32_t id = r.u32(), offset = r.u32(), size = r.u32(), crc = r.u32();
    if (id < 1 || id > kSectionIdCount)
      return headerError(at, fmt::format("table entry {}: unknown section id {}", i, id));
    auto sid = SectionId(id);
    std::string_view name = sectionName(sid);
    if (seen[id - 1])
      return headerError(at, fmt::format("table entry {}: section '{}' appears twice", i, name));
    seen[id - 1] = true;
    // Sections follow the table back to back: the canonical layout writeContainer makes.
    if (offset != expected_offset) {
      return headerError(at + 4, fmt::format("table entry {}: section '{}' starts at byte {}, "
                                             "expected {}",
                                             i, name, offset, expected_offset));
    }
    if (uint64_t(offset) + size > data.size()) {
      return Status::errorf(
          "{}: section '{}' at byte {}: truncated: the section has {} bytes, "
          "the file ends after {}",
          file, name, offset, size, data.size() > offset ? data.size() - offset : 0);
    }
    auto bytes = data.subspan(offset, size);
    uint32_t computed = crc32(bytes);
    if (computed != crc) {
      return Status::errorf(
          "{}: section '{}' at byte {}: CRC mismatch (stored 0x{:08x}, "
          "computed 0x{:08x}): the section is corrupted",
          file, name, offset, crc, computed);
    }
    out[id - 1] = {sid, true, offset, bytes};
    expected_offset = size_t(offset) + size;
  }
  if (expected_offset != data.size()) {
    return headerError(expected_offset, fmt::format("{} bytes after the last section",
                                                    data.size() - expected_offset));
  }
  return out;
}

}  // namespace tessera::detail
