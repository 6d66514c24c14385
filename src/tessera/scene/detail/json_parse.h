// Parsing a JSON document with an error that names the file and says where (for the JSON scene
// loader and `tessera draw2d`). Header-only: included by .cpp files that link nlohmann_json.
#pragma once

#include <nlohmann/json.hpp>

#include <exception>
#include <string>
#include <string_view>

#include "tessera/core/error.h"

namespace tessera::detail {

// "name: invalid JSON: parse error at line 1, column 5: …" (nlohmann's "[json.exception…] "
// prefix dropped); numbers too large for a double are reported the same way.
inline Expected<nlohmann::json> parseJsonDocument(std::string_view text, const std::string& name) {
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const std::exception& e) {
    std::string what = e.what();
    if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    return Status::errorf("{}: invalid JSON: {}", name, what);
  }
}

}  // namespace tessera::detail
