// Resolving the files a mesh document refers to (an OBJ's material library, a glTF's external
// buffers) relative to the document's directory. See ReadOptions::load_resource.
//
// Only regular files are read: a document naming /dev/zero or a FIFO must not make the reader
// allocate without bound or block.
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>

#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {

ResourceLoader directoryResourceLoader(std::string directory) {
  return [dir = std::move(directory)](const std::string& uri) -> Expected<std::vector<uint8_t>> {
    if (uri.empty()) return Status::error("empty file name");
    std::filesystem::path path(uri);
    if (path.is_relative() && !dir.empty()) path = std::filesystem::path(dir) / path;
    std::error_code ec;
    auto status = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
      return Status::errorf("{}: not a regular file", path.string());
    }
    return readFileBytes(path.string());
  };
}

ReadOptions withLoaderBeside(const std::string& path, ReadOptions options) {
  if (!options.load_resource)
    options.load_resource =
        directoryResourceLoader(std::filesystem::path(path).parent_path().string());
  return options;
}

}  // namespace tessera::io
