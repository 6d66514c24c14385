#include "tessera/core/assert.h"

#include <cstdio>
#include <cstdlib>

namespace tessera::detail {

void assertFailed(const char* expr, const char* message, std::source_location where) {
  std::fprintf(stderr, "%s:%u: %s: assertion '%s' failed: %s\n", where.file_name(),
               static_cast<unsigned>(where.line()), where.function_name(), expr, message);
  std::abort();
}

}  // namespace tessera::detail
