#include "tessera/core/assert.h"

#include <cstdio>
#include <cstdlib>

namespace tessera::detail {

void assertFailed(const char* expr, const char* message, SourceLocation where) {
  std::fprintf(stderr, "%s:%u: %s: assertion '%s' failed: %s\n", where.file, where.line,
               where.function, expr, message);
  std::abort();
}

}  // namespace tessera::detail
