// Helpers the OFF, PLY, STL and OBJ readers and writers share: endian-aware loads and stores,
// shortest round-trip float text, the non-finite coordinate policy (DESIGN.md "Errors": NaN/Inf
// coordinates are counted and reported, rejected in strict mode) and the check a writer makes
// before it trusts a mesh handed to it.
#pragma once

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <compare>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "tessera/core/error.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera::io::detail {

template <typename T>
inline T byteSwap(T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  if constexpr (sizeof(T) == 1) {
    return value;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, uint16_t,
                                 std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>;
    static_assert(sizeof(U) == sizeof(T));
    U u;
    std::memcpy(&u, &value, sizeof(T));
    if constexpr (sizeof(T) == 2) u = __builtin_bswap16(u);
    if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
    if constexpr (sizeof(T) == 8) u = __builtin_bswap64(u);
    std::memcpy(&value, &u, sizeof(T));
    return value;
  }
}

// Loads a T stored little- or big-endian at p (unaligned).
template <typename T>
inline T load(const uint8_t* p, bool big_endian) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) value = byteSwap(value);
  return value;
}
template <typename T>
inline T loadLE(const uint8_t* p) {
  return load<T>(p, false);
}

template <typename T>
inline void append(std::vector<uint8_t>& out, T value, bool big_endian) {
  if (big_endian != (std::endian::native == std::endian::big)) value = byteSwap(value);
  const auto* b = reinterpret_cast<const uint8_t*>(&value);
  out.insert(out.end(), b, b + sizeof(T));
}
inline void appendBytes(std::vector<uint8_t>& out, const void* data, size_t size) {
  const auto* b = static_cast<const uint8_t*>(data);
  out.insert(out.end(), b, b + size);
}

// Shortest decimal text that reads back as the same float ("0.1", "1e-07", "nan", "-inf").
inline void appendFloat(fmt::memory_buffer& out, float v) {
  fmt::format_to(std::back_inserter(out), "{}", v);
}
// Same, but always with a '.' or exponent so a reader can tell it from an integer ("1.0").
// OFF colours need this: integers there mean 0..255, decimals 0..1.
inline void appendDecimal(fmt::memory_buffer& out, float v) {
  size_t start = out.size();
  appendFloat(out, v);
  for (size_t i = start; i < out.size(); ++i) {
    char c = out[i];
    if (c == '.' || c == 'e' || c == 'n' || c == 'i') return;  // decimal, nan, inf
  }
  out.append(std::string_view(".0"));
}
inline std::vector<uint8_t> toBytes(const fmt::memory_buffer& text) {
  return std::vector<uint8_t>(text.data(), text.data() + text.size());
}

// Size arithmetic on counts from a file: saturates at UINT64_MAX instead of wrapping around.
inline uint64_t mulSaturated(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}
inline uint64_t addSaturated(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

// NaN/Inf values among n floats: exponent bits all ones. Branch-free, so it vectorizes;
// readers run it over whole arrays and look for the place only when it is not zero.
inline uint64_t countNonfinite(const float* values, size_t n) {
  uint64_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    uint32_t bits;
    std::memcpy(&bits, values + i, 4);
    count += (bits & 0x7f800000u) == 0x7f800000u;
  }
  return count;
}

// A random-access iterator over the values f(0), f(1), …, f(n−1), so a vector can be built by
// assign(first, last) — allocated once and written once, without the zero-fill of resize().
template <typename F>
class GeneratingIterator {
 public:
  using iterator_category = std::random_access_iterator_tag;
  using value_type = std::invoke_result_t<const F&, size_t>;
  using difference_type = std::ptrdiff_t;
  using pointer = void;
  using reference = value_type;

  GeneratingIterator(const F* f, size_t k) : f_(f), k_(k) {}
  value_type operator*() const { return (*f_)(k_); }
  value_type operator[](difference_type d) const { return (*f_)(size_t(difference_type(k_) + d)); }
  GeneratingIterator& operator++() {
    ++k_;
    return *this;
  }
  GeneratingIterator operator++(int) {
    GeneratingIterator t = *this;
    ++k_;
    return t;
  }
  GeneratingIterator& operator--() {
    --k_;
    return *this;
  }
  GeneratingIterator operator--(int) {
    GeneratingIterator t = *this;
    --k_;
    return t;
  }
  GeneratingIterator& operator+=(difference_type d) {
    k_ = size_t(difference_type(k_) + d);
    return *this;
  }
  GeneratingIterator& operator-=(difference_type d) { return *this += -d; }
  friend GeneratingIterator operator+(GeneratingIterator a, difference_type d) { return a += d; }
  friend GeneratingIterator operator+(difference_type d, GeneratingIterator a) { return a += d; }
  friend GeneratingIterator operator-(GeneratingIterator a, difference_type d) { return a -= d; }
  friend difference_type operator-(const GeneratingIterator& a, const GeneratingIterator& b) {
    return difference_type(a.k_) - difference_type(b.k_);
  }
  friend bool operator==(const GeneratingIterator& a, const GeneratingIterator& b) {
    return a.k_ == b.k_;
  }
  friend auto operator<=>(const GeneratingIterator& a, const GeneratingIterator& b) {
    return a.k_ <=> b.k_;
  }

 private:
  const F* f_;
  size_t k_;
};

// Reserves room for the n elements of a large, still empty output array. On Linux it first asks
// for transparent huge pages (MADV_HUGEPAGE) on the untouched allocation: the page faults of
// fresh 4 KiB pages cost more than the parsing itself (measured here: 36 MB of new memory takes
// 20 ms to fault in, 5 ms in 2 MiB pages; a binary STL reader writes 52 MB per 50 MB read).
// The advice is only a hint; where huge pages are off it does nothing.
template <typename T>
void reserveOutput(std::vector<T>& v, size_t n) {
  const bool fresh = v.empty() && v.capacity() < n;
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  const size_t bytes = v.capacity() * sizeof(T);
  if (fresh && bytes >= 2 * kHuge) {
    const uintptr_t b = (reinterpret_cast<uintptr_t>(v.data()) + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t e = (reinterpret_cast<uintptr_t>(v.data()) + bytes) & ~(kHuge - 1);
    if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
  }
#else
  (void)fresh;
#endif
}

// Fills `out` with f(0) … f(n−1).
template <typename T, typename F>
void assignGenerated(std::vector<T>& out, size_t n, const F& f) {
  reserveOutput(out, n);
  out.assign(GeneratingIterator<F>(&f, 0), GeneratingIterator<F>(&f, n));
}

inline int nonfiniteCount(const Vec3f& p) {
  return int(!std::isfinite(p.x)) + int(!std::isfinite(p.y)) + int(!std::isfinite(p.z));
}

// Records non-finite coordinates for MeshDocument::nonfinite_values and its warning. `place`
// is the reader's "name:LINE" or "name: byte OFFSET" prefix of the first offending vertex.
class NonfiniteTally {
 public:
  // Returns an error in strict mode, else counts. `count` is the number of non-finite values.
  Status add(uint64_t count, uint64_t vertex, const std::string& place, bool strict) {
    if (count == 0) return Status::ok();
    if (strict)
      return Status::errorf(
          "{}: vertex {} has a non-finite coordinate (NaN or Inf), rejected in "
          "strict mode",
          place, vertex);
    if (total_ == 0) {
      first_place_ = place;
      first_vertex_ = vertex;
    }
    total_ += count;
    return Status::ok();
  }
  uint64_t total() const { return total_; }
  void finish(MeshDocument& doc) const {
    doc.nonfinite_values += total_;
    if (total_ > 0)
      doc.warnings.push_back(fmt::format(
          "{}: vertex {} has a non-finite coordinate (NaN or Inf); {} non-finite value(s) in all",
          first_place_, first_vertex_, total_));
  }

 private:
  uint64_t total_ = 0;
  uint64_t first_vertex_ = 0;
  std::string first_place_;
};

// STL sniffing (stl.cpp), shared with readMeshFromMemory: does 84 + 50·n equal the size, and
// does the text start with "solid" (after white space, any case)?
bool stlSizeMatchesBinary(std::span<const uint8_t> data);
bool stlStartsWithSolid(std::span<const uint8_t> data);

// A writer's check of a mesh it did not read itself: offsets well formed, faces of at least
// three vertices, indices in range and attribute arrays of the right sizes. O(indices).
inline Status validateForWrite(const PolygonMesh& mesh) {
  const size_t nv = mesh.positions.size();
  if (mesh.offsets.empty() || mesh.offsets.front() != 0 ||
      mesh.offsets.back() != mesh.indices.size())
    return Status::error("cannot write mesh: face offsets do not match the index array");
  for (size_t f = 0; f + 1 < mesh.offsets.size(); ++f) {
    if (mesh.offsets[f + 1] < mesh.offsets[f] + 3)
      return Status::errorf("cannot write mesh: face {} has fewer than 3 vertices", f);
  }
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= nv)
      return Status::errorf("cannot write mesh: index {} (value {}) is out of range ({} vertices)",
                            i, mesh.indices[i], nv);
  }
  auto sized = [](size_t n, size_t want) { return n == 0 || n == want; };
  if (!sized(mesh.normals.size(), nv) || !sized(mesh.uvs.size(), nv) ||
      !sized(mesh.colors.size(), nv))
    return Status::error("cannot write mesh: a per-vertex attribute array has the wrong size");
  if (!sized(mesh.face_colors.size(), mesh.faceCount()))
    return Status::error("cannot write mesh: face_colors has the wrong size");
  if (!sized(mesh.corner_normals.size(), mesh.indices.size()) ||
      !sized(mesh.corner_uvs.size(), mesh.indices.size()))
    return Status::error("cannot write mesh: a per-corner attribute array has the wrong size");
  return Status::ok();
}

}  // namespace tessera::io::detail
