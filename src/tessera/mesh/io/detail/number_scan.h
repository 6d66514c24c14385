// Number scanning over raw character ranges for the hot loops of the text readers (OBJ, VRML),
// which walk [p, end) pointers themselves instead of cutting tokens first. Locale-free
// (std::from_chars), never reads past `end`, never allocates.
#pragma once

#include <charconv>
#include <cstdint>
#include <limits>
#include <system_error>

namespace tessera::io::detail {

// Parses the longest float at the start of [p, end): an optional '+' (strtod accepts it,
// from_chars does not), then what from_chars accepts ("1", "-1.5e3", ".5", "inf", "nan").
// Returns the end of the number, or nullptr if there is none. A literal outside the float
// range becomes ±inf (overflow) or ±0 (underflow) as strtod would give it, so that the caller
// can count it as non-finite rather than reject the file.
inline const char* scanFloat(const char* p, const char* end, float& out) {
  const char* b = p;
  if (b < end && *b == '+') {
    ++b;
    if (b < end && (*b == '-' || *b == '+')) return nullptr;
  }
  auto [ptr, ec] = std::from_chars(b, end, out);
  if (ec == std::errc()) return ptr;
  if (ec != std::errc::result_out_of_range) return nullptr;
  // Out of float range: decide with a wider type, without a float-cast overflow (UB).
  long double wide = 0;
  auto [wptr, wec] = std::from_chars(b, ptr, wide);
  bool negative = *b == '-';
  if (wec == std::errc()) {
    long double mag = negative ? -wide : wide;
    if (mag > static_cast<long double>(std::numeric_limits<float>::max())) {
      out = negative ? -std::numeric_limits<float>::infinity()
                     : std::numeric_limits<float>::infinity();
    } else {
      out = static_cast<float>(wide);  // in range: rounds (to a subnormal or zero)
    }
    return ptr;
  }
  // Beyond long double too: the sign of the exponent tells overflow from underflow.
  bool negative_exponent = false;
  for (const char* q = b; q < ptr; ++q) {
    if ((*q == 'e' || *q == 'E') && q + 1 < ptr && q[1] == '-') negative_exponent = true;
  }
  float mag = negative_exponent ? 0.0f : std::numeric_limits<float>::infinity();
  out = negative ? -mag : mag;
  return ptr;
}

// Parses an optionally signed decimal integer at the start of [p, end) into int64, failing
// (nullptr) on no digits or on a value beyond ±2^62 (any index that large is out of range for
// every caller, so it need not be represented exactly).
inline const char* scanInt(const char* p, const char* end, int64_t& out) {
  bool negative = false;
  if (p < end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  if (p >= end || unsigned(*p - '0') > 9) return nullptr;
  constexpr int64_t kLimit = int64_t(1) << 62;
  int64_t v = 0;
  while (p < end && unsigned(*p - '0') <= 9) {
    const int digit = *p - '0';
    if (v > (kLimit - digit) / 10) return nullptr;  // checked before it can overflow
    v = v * 10 + digit;
    ++p;
  }
  out = negative ? -v : v;
  return p;
}

}  // namespace tessera::io::detail
