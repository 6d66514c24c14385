// libFuzzer harness for the height-map readers (src/tessera/lod/geometry_image.cpp) — seed 001
// §3.1 (geometry images from height fields). Inputs starting "P" go to the binary PGM reader,
// others to the ESRI ASCII grid reader. A map that reads must have width × height finite values
// (PGM: in [0, 1]) and survive encodePgm → readPgm at 16 bits within half a step. A small square
// 2^m + 1 map is also built into a P-quadtree (seed 001 §4.2), selected for a fixed view with
// both selections (§5.1, which must agree) and triangulated (§5.2, indices in range, no
// degenerate triangles).
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "tessera/lod/geometry_image.h"
#include "tessera/lod/pquadtree.h"

namespace {

void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  const std::span<const uint8_t> bytes(data, size);
  // Small limits keep each run fast; the limits themselves are part of what is tested.
  constexpr int64_t kLimit = int64_t(1) << 20;
  const bool pgm = size > 0 && data[0] == 'P';
  auto map = pgm ? readPgm(bytes, "fuzz.pgm", kLimit) : readAsciiGrid(bytes, "fuzz.asc", kLimit);
  if (!map) {
    require(!map.error().empty());
    return 0;
  }
  require(map->width >= 1 && map->height >= 1);
  require(map->values.size() == size_t(map->width) * size_t(map->height));
  for (float v : map->values) {
    require(std::isfinite(v));
    if (pgm) require(v >= 0 && v <= 1);
  }
  if (pgm) {
    auto back = readPgm(encodePgm(*map, 65535), "fuzz-rt.pgm", kLimit);
    require(back.hasValue() && back->width == map->width && back->height == map->height);
    for (size_t i = 0; i < map->values.size(); ++i)
      require(std::abs(back->values[i] - map->values[i]) <= 0.5f / 65535 + 1e-7f);
  }
  if (map->width == map->height && isPowerOfTwoPlusOne(map->width) && map->width <= 65) {
    auto image = heightFieldImage(*map, {1.0, pgm ? 8.0 : 1.0});
    require(image.hasValue());
    auto tree = PQuadtree::build(std::move(*image));
    require(tree.hasValue());
    auto view = makeLodView({3.0, 20.0, 40.0}, 1.0, 480, 1.0, true);
    require(view.hasValue());
    std::vector<uint8_t> a(tree->nodeCount()), b(tree->nodeCount());
    selectNodes(*tree, *view, a);
    selectNodesRecursive(*tree, *view, b);
    require(a == b);
    const TriangleMesh mesh = triangulateSelection(*tree, a);
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
      const uint32_t* v = &mesh.indices[3 * t];
      require(v[0] < mesh.positions.size() && v[1] < mesh.positions.size() &&
              v[2] < mesh.positions.size());
      require(v[0] != v[1] && v[1] != v[2] && v[0] != v[2]);
    }
  }
  return 0;
}
