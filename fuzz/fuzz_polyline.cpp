// libFuzzer harness for the polyline text reader (src/tessera/lod/polyline.cpp) and the line
// mesh decimation behind `tessera lod polyline` — seed 002 §18. A file that parses must hold
// finite points, enough of them, write and read back bit-exact, reduce to every level, and the
// dynamic LOD must come back to the full-detail edge array after going all the way down.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "tessera/lod/polyline.h"

namespace {
void require(bool ok) {
  if (!ok) __builtin_trap();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tessera;
  auto parsed = parsePolylineText(std::span<const uint8_t>(data, size), "fuzz.txt");
  if (!parsed) {
    require(!parsed.error().empty());
    return 0;
  }
  const PolylineText& p = *parsed;
  require(p.dimension == 2 || p.dimension == 3);
  require(p.points.size() >= (p.closed ? 3u : 2u));
  for (const Vec3d& q : p.points) {
    require(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z));
    require(p.dimension == 3 || q.z == 0);
  }
  const std::string text = writePolylineText(p);
  auto back = parsePolylineText(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()),
      "fuzz-rt.txt");
  require(back.hasValue());
  require(back->closed == p.closed && back->dimension == p.dimension);
  require(back->points.size() == p.points.size());
  require(std::memcmp(back->points.data(), p.points.data(), p.points.size() * sizeof(Vec3d)) == 0);

  auto r = reducePolyline(p.points, p.closed);
  require(r.hasValue());
  const size_t n = r->vertexCount();
  require(r->minVertexCount() == (p.closed ? 3u : 2u));
  require(r->edges.size() == (p.closed ? 2 * n : 2 * n - 2));
  DynamicLineMesh d(*r);
  const std::vector<uint32_t> full(d.edges().begin(), d.edges().end());
  while (d.decrease()) {
    require(d.edgeCount() == r->edgeCount(d.vertexCount()));
    if (n <= 256)
      for (uint32_t v : d.edges()) require(v < d.vertexCount());
  }
  require(d.vertexCount() == r->minVertexCount());
  d.setVertexCount(n);
  require(std::vector<uint32_t>(d.edges().begin(), d.edges().end()) == full);
  const size_t keep = 2 + size % 7;
  auto kept = reducePolylineText(p, keep);
  require(kept.hasValue() == (keep >= r->minVertexCount()));
  if (kept) require(kept->polyline.points.size() == std::min(keep, n));
  return 0;
}
