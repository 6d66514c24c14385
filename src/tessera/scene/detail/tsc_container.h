// The .tsc container — seed 002 §7 (streaming of scene graphs; byte order): a header, a
// section table and sections, each section checked by a CRC-32.
//
//   offset  size  field
//   0       4     magic "TSC\0"
//   4       2     version major (kTscVersionMajor; a reader refuses other majors)
//   6       2     version minor (kTscVersionMinor; older minors are read, newer refused)
//   8       4     flags (0; any set bit is refused: nothing optional exists yet)
//   12      4     section count n (1..kMaxSections)
//   16      16·n  table: id u32, offset u32, size u32, crc32 u32 (of the section's bytes)
//   16+16n  4     crc32 of bytes [0, 16 + 16n) (header and table)
//   ...           sections, in table order, back to back, no padding
//
// All integers little-endian. Section ids are the SectionId values below; each appears at most
// once, sections lie inside the file after the table and do not overlap. The reader checks the
// header, the table and every CRC before any section is parsed, so a flipped byte is reported
// as a CRC mismatch naming its section rather than as whatever the parse would trip over.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/core/error.h"

namespace tessera::detail {

inline constexpr uint16_t kTscVersionMajor = 1;
inline constexpr uint16_t kTscVersionMinor = 0;
inline constexpr uint32_t kMaxSections = 64;
inline constexpr size_t kTscHeaderSize = 16;
inline constexpr size_t kTscTableEntrySize = 16;

enum class SectionId : uint32_t {
  kStrings = 1,
  kMeshes = 2,
  kTextures = 3,
  kMaterials = 4,
  kRenderStates = 5,
  kControllers = 6,
  kNodes = 7,
  kTopLevel = 8,
};
inline constexpr uint32_t kSectionIdCount = 8;

// "strings", "meshes", ..., or "unknown".
std::string_view sectionName(SectionId id);

struct SectionBytes {
  SectionId id;
  std::vector<uint8_t> bytes;
};

// Assembles header, table and sections (in the order given).
std::vector<uint8_t> writeContainer(std::span<const SectionBytes> sections);

struct SectionView {
  SectionId id{};
  bool present = false;
  size_t offset = 0;  // in the file
  std::span<const uint8_t> bytes;
};

// Parses and checks header and table, verifies every CRC; returns the sections indexed by id
// (entry id − 1; a missing section has empty bytes and offset 0). Errors name `file`, "header"
// or the section, and the byte offset.
Expected<std::vector<SectionView>> readContainer(std::span<const uint8_t> data,
                                                 const std::string& file);

}  // namespace tessera::detail
