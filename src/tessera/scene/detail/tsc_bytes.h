// Little-endian byte writing and bounds-checked reading for the .tsc scene format — seed 002 §7
// ("Cross-platform support requires handling issues such as byte order, floating point
// representation, and size of things such as Boolean type and enumerated types").
//
// Every value is stored by explicit shifts, least significant byte first; floats by their IEEE
// bit pattern (std::bit_cast), so NaN payloads survive and save → load → save is byte-identical.
// Booleans and enums are one byte each. Nothing is ever copied as a struct, so no padding or
// host layout reaches a file.
//
// The reader is sticky: the first failure is kept and every later read returns zero, so a
// section loader can read a record and check once. Counts are never trusted: `count()` checks a
// count against the bytes left in the section before anyone allocates for it.
#pragma once

#include <fmt/format.h>

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"

namespace tessera::detail {

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), the one
// zlib and PNG use: crc32("123456789") = 0xCBF43926.
inline uint32_t crc32(std::span<const uint8_t> data) {
  static constexpr auto kTable = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (uint8_t b : data) c = kTable[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

class ByteWriter {
 public:
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) {
    for (int i = 0; i < 2; ++i) out_.push_back(uint8_t(v >> (8 * i)));
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(uint8_t(v >> (8 * i)));
  }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void vec2(const Vec2f& v) {
    f32(v.x);
    f32(v.y);
  }
  void vec3(const Vec3f& v) {
    f32(v.x);
    f32(v.y);
    f32(v.z);
  }
  void vec4(const Vec4f& v) {
    f32(v.x);
    f32(v.y);
    f32(v.z);
    f32(v.w);
  }
  void bytes(std::span<const uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  // Overwrites 4 bytes at `at` (a table entry written before its value was known).
  void patch32(size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) out_[at + size_t(i)] = uint8_t(v >> (8 * i));
  }
  size_t size() const { return out_.size(); }
  std::vector<uint8_t>& data() { return out_; }

 private:
  std::vector<uint8_t> out_;
};

class ByteReader {
 public:
  // `data` is one section; `base` its offset in the file, so messages give file offsets.
  ByteReader(std::span<const uint8_t> data, std::string_view file, std::string_view section,
             size_t base)
      : data_(data), file_(file), section_(section), base_(base) {}

  bool ok() const { return status_.isOk(); }
  const Status& status() const { return status_; }
  size_t remaining() const { return data_.size() - pos_; }
  // File offset of the next byte to read (for messages about the field about to be read).
  size_t offset() const { return base_ + pos_; }

  // Records an error at file offset `at` unless one is recorded already; returns it.
  template <typename... Args>
  Status failAt(size_t at, fmt::format_string<Args...> format, Args&&... args) {
    if (status_) {
      status_ = Status::error(fmt::format("{}: section '{}' at byte {}: {}", file_, section_, at,
                                          fmt::format(format, std::forward<Args>(args)...)));
    }
    return status_;
  }

  uint8_t u8() {
    if (!need(1, "a byte")) return 0;
    return data_[pos_++];
  }
  uint16_t u16() {
    if (!need(2, "a 16-bit integer")) return 0;
    uint16_t v = uint16_t(data_[pos_] | (data_[pos_ + 1] << 8));
    pos_ += 2;
    return v;
  }
  uint32_t u32() {
    if (!need(4, "a 32-bit integer")) return 0;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(data_[pos_ + size_t(i)]) << (8 * i);
    pos_ += 4;
    return v;
  }
  float f32() { return std::bit_cast<float>(u32()); }
  bool boolean() {
    size_t at = offset();
    uint8_t b = u8();
    if (b > 1) failAt(at, "boolean byte is {}, expected 0 or 1", b);
    return b == 1;
  }
  Vec2f vec2() {
    Vec2f v;
    v.x = f32();
    v.y = f32();
    return v;
  }
  Vec3f vec3() {
    Vec3f v;
    v.x = f32();
    v.y = f32();
    v.z = f32();
    return v;
  }
  Vec4f vec4() {
    Vec4f v;
    v.x = f32();
    v.y = f32();
    v.z = f32();
    v.w = f32();
    return v;
  }
  // A count of elements of at least `element_size` bytes each: fails (returning 0) when the
  // section cannot hold that many, so callers may reserve `count` elements after it returns.
  uint32_t count(size_t element_size, std::string_view what) {
    size_t at = offset();
    uint32_t n = u32();
    if (!ok()) return 0;
    if (element_size > 0 && uint64_t(n) * element_size > remaining()) {
      failAt(at, "{} count {} needs {} bytes but the section has {} left", what, n,
             uint64_t(n) * element_size, remaining());
      return 0;
    }
    return n;
  }
  // `size` raw bytes (a view into the input, valid as long as it is).
  std::span<const uint8_t> bytes(size_t size) {
    if (!need(size, "bytes")) return {};
    auto s = data_.subspan(pos_, size);
    pos_ += size;
    return s;
  }
  // Fails if bytes are left over (a section must be read exactly).
  void expectEnd() {
    if (ok() && remaining() != 0) failAt(offset(), "{} unexpected bytes at the end", remaining());
  }

 private:
  bool need(size_t n, std::string_view what) {
    if (!ok()) return false;
    if (remaining() < n) {
      failAt(offset(), "truncated: need {} for {}, {} left", n, what, remaining());
      return false;
    }
    return true;
  }

  std::span<const uint8_t> data_;
  std::string_view file_;
  std::string_view section_;
  size_t base_ = 0;
  size_t pos_ = 0;
  Status status_;
};

}  // namespace tessera::detail
