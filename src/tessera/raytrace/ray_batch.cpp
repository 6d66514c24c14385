// Primary and incoherent ray batches — seed 004 "Ray casting". See ray_batch.h.
#include "tessera/raytrace/ray_batch.h"

#include <chrono>
#include <cmath>
#include <numbers>

#include "tessera/core/parallel.h"

namespace tessera {

namespace {

constexpr int kTile = 16;        // primary rays: square tiles of pixels, one work item each
constexpr size_t kChunk = 4096;  // incoherent rays per work item

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// SplitMix64: a tiny generator with a fixed output sequence on every platform.
uint64_t splitmix(uint64_t& s) {
  uint64_t z = (s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
float unit(uint64_t& s) {
  return float(splitmix(s) >> 40) * (1.0f / float(1 << 24));
}

// A perspective camera's ray generator in plain numbers (Camera::pickRay's).
PinholeRays pinholeOf(const Camera& cam) {
  PinholeRays c;
  c.width = float(cam.imageWidth()), c.height = float(cam.imageHeight());
  c.l = cam.viewportLeft(), c.r = cam.viewportRight();
  c.b = cam.viewportBottom(), c.t = cam.viewportTop();
  c.left = cam.left(), c.up = cam.up(), c.eye = cam.eye();
  c.dir_near = cam.direction() * cam.nearDistance();
  return c;
}

// The rays of pixels (x0 + i, y0 + j), i < nx, j < ny (nx · ny ≤ 16, row-major) into `p`:
// for a perspective camera (`pinhole` set) by pickRay's formulas written out over the lanes
// (the same floats), otherwise by pickRay itself; prepared.
void primaryPacket(const Camera& cam, const PinholeRays* pinhole, int x0, int y0, int nx, int ny,
                   RayPacket16& p) {
  if (pinhole) {
    p.setPinhole(*pinhole, x0, y0, nx, ny);
    return;
  }
  p.count = nx * ny;
  for (int k = 0; k < p.count; ++k)
    p.set(k, cam.pickRay(float(x0 + k % nx) + 0.5f, float(y0 + k / nx) + 0.5f));
  p.prepare();
}

}  // namespace

RayBatchStats castPrimaryRays(const TriangleBvh& bvh, const Camera& camera,
                              std::vector<float>* t_out) {
  const auto start = std::chrono::steady_clock::now();
  const int w = camera.imageWidth(), h = camera.imageHeight();
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  const size_t tiles = size_t(tiles_x) * tiles_y;
  if (t_out) t_out->assign(size_t(w) * h, std::numeric_limits<float>::infinity());
  std::vector<uint64_t> tile_hits(tiles, 0);
  const PinholeRays perspective = pinholeOf(camera);
  const PinholeRays* pinhole =
      camera.projection() == ProjectionKind::kPerspective ? &perspective : nullptr;
  parallelFor(tiles, 1, [&](size_t begin, size_t end) {
    for (size_t tile = begin; tile < end; ++tile) {
      const int x0 = int(tile % size_t(tiles_x)) * kTile, y0 = int(tile / size_t(tiles_x)) * kTile;
      const int x1 = std::min(w, x0 + kTile), y1 = std::min(h, y0 + kTile);
      uint64_t hits = 0;
      // 4 × 4 packets (TriangleBvh::intersect(RayPacket16): the same hits as single rays).
      RayPacket16 packet;
      RayHit hit[16];
      for (int by = y0; by < y1; by += 4)
        for (int bx = x0; bx < x1; bx += 4) {
          const int nx = std::min(x1, bx + 4) - bx, ny = std::min(y1, by + 4) - by;
          primaryPacket(camera, pinhole, bx, by, nx, ny, packet);
          bvh.intersect(packet, hit);
          int k = 0;
          for (int y = by; y < std::min(y1, by + 4); ++y)
            for (int x = bx; x < std::min(x1, bx + 4); ++x, ++k) {
              hits += hit[k].hit();
              if (t_out) (*t_out)[size_t(y) * w + x] = hit[k].t;
            }
        }
      tile_hits[tile] = hits;
    }
  });
  RayBatchStats s;
  s.rays = uint64_t(w) * h;
  for (uint64_t n : tile_hits) s.hits += n;
  s.ms = msSince(start);
  return s;
}

RayBatchStats castRays(const TriangleBvh& bvh, std::span<const Ray> rays, std::span<RayHit> hits) {
  const auto start = std::chrono::steady_clock::now();
  const size_t n = std::min(rays.size(), hits.size());
  std::vector<uint64_t> chunk_hits(chunkCount(n, kChunk), 0);
  parallelFor(n, kChunk, [&](size_t begin, size_t end) {
    uint64_t count = 0;
    for (size_t i = begin; i < end; ++i) {
      hits[i] = bvh.intersect(PreparedRay(rays[i]), 0, std::numeric_limits<float>::infinity());
      count += hits[i].hit();
    }
    chunk_hits[begin / kChunk] = count;
  });
  RayBatchStats s;
  s.rays = n;
  for (uint64_t c : chunk_hits) s.hits += c;
  s.ms = msSince(start);
  return s;
}

std::vector<Ray> randomRays(const Aabb& box, size_t count, uint64_t seed) {
  std::vector<Ray> rays(count);
  uint64_t s = seed;
  const Vec3f lo = box.isEmpty() ? Vec3f{0, 0, 0} : box.min;
  const Vec3f ext = box.isEmpty() ? Vec3f{0, 0, 0} : box.extent();
  for (Ray& r : rays) {
    r.origin = {lo.x + ext.x * unit(s), lo.y + ext.y * unit(s), lo.z + ext.z * unit(s)};
    const float z = 2 * unit(s) - 1, phi = 2 * std::numbers::pi_v<float> * unit(s);
    const float rho = std::sqrt(std::max(0.0f, 1 - z * z));
    r.direction = {rho * std::cos(phi), rho * std::sin(phi), z};
  }
  return rays;
}

}  // namespace tessera
