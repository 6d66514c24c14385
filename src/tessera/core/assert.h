// Programmer-error checks (STYLE.md "Errors", channel 1).
//
// TESSERA_ASSERT(cond, "what, with values") is on in Debug builds and in test builds
// (TESSERA_ENABLE_ASSERTS), off otherwise. It is for internal invariants only: bad data from
// outside goes through Status / Expected, never through an assert.
#pragma once

namespace tessera {

// Where a call was written, as std::source_location gives it. Built on the compiler builtins
// that std::source_location itself uses, because clang 14 with libstdc++ 12 (the fuzz build)
// has an empty <source_location>.
struct SourceLocation {
  const char* file = "";
  unsigned line = 0;
  const char* function = "";
  static constexpr SourceLocation current(const char* file = __builtin_FILE(),
                                          unsigned line = __builtin_LINE(),
                                          const char* function = __builtin_FUNCTION()) {
    return {file, line, function};
  }
};

namespace detail {
[[noreturn]] void assertFailed(const char* expr, const char* message,
                               SourceLocation where = SourceLocation::current());
}  // namespace detail

}  // namespace tessera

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
