// Helpers the reader tests share: text as bytes, and an exact check of an error message.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <string>

#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io::testing {

inline std::span<const uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

// The read failed with exactly `what` (file, place and reason).
inline ::testing::AssertionResult failsWith(const Expected<MeshDocument>& r,
                                            const std::string& what) {
  if (r) return ::testing::AssertionFailure() << "read succeeded, expected: " << what;
  if (r.error() != what)
    return ::testing::AssertionFailure() << "message\n  " << r.error() << "\nexpected\n  " << what;
  return ::testing::AssertionSuccess();
}

using Reader = Expected<MeshDocument> (*)(std::span<const uint8_t>, const std::string&,
                                          const ReadOptions&);

// Reads `text` with one reader, as the file `name`, strict or not.
inline Expected<MeshDocument> readWith(Reader reader, const std::string& text,
                                       const std::string& name, bool strict) {
  ReadOptions options;
  options.strict = strict;
  return reader(bytes(text), name, options);
}

}  // namespace tessera::io::testing
