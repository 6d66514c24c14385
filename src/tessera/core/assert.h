// Programmer-error checks (STYLE.md "Errors", channel 1).
//
// TESSERA_ASSERT(cond, "what, with values") is on in Debug builds and in test builds
// (TESSERA_ENABLE_ASSERTS), off otherwise. It is for internal invariants only: bad data from
// outside goes through Status / Expected, never through an assert.
#pragma once

#include <source_location>

namespace tessera::detail {
[[noreturn]] void assertFailed(const char* expr, const char* message,
                               std::source_location where = std::source_location::current());
}  // namespace tessera::detail

#if !defined(NDEBUG) || defined(TESSERA_ENABLE_ASSERTS)
#define TESSERA_ASSERT(cond, message)                               \
  do {                                                              \
    if (!(cond)) ::tessera::detail::assertFailed(#cond, (message)); \
  } while (false)
#else
#define TESSERA_ASSERT(cond, message) \
  do {                                \
    (void)sizeof(cond);               \
  } while (false)
#endif
