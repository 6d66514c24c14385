// Ray casting against Embree 3.13 (libembree-dev), both in one run on the same rays — the
// speed goal of issue 5. Meshes: armadillo (52k), bunny00 (75k), armadillo subdivided twice
// (832k; bench/peers/subdivide.h). 1920×1080 primary rays through the pixel centres of the
// camera `tessera raycast` uses (the mesh framed as `render` frames it, vfov 40°), and 1M
// incoherent rays (tessera::randomRays: random points in the box, random directions).
// Embree: RTC_BUILD_QUALITY_MEDIUM, rtcIntersect1 per ray, and rtcIntersect16 over 4×4 pixel
// blocks; Tessera: TriangleBvh with single rays. 1 and 2 threads (tbb::global_control for
// both). Medians of 5 runs each; prints a table and the ratios (Tessera time / Embree time:
// below 1 means Tessera is faster).
//
//   TESSERA_MESHES=/work/data/meshes build-bench/peer_raycast_peer
#include <embree3/rtcore.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "subdivide.h"
#include "tessera/core/parallel.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/triangulate.h"
#include "tessera/raytrace/ray_batch.h"
#include "tessera/render/framing.h"
#include "tessera/spatial/bvh.h"

using namespace tessera;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
constexpr int kRuns = 5;

struct EmbreeScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~EmbreeScene() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

void buildEmbree(const TriangleMesh& m, EmbreeScene& e) {
  if (e.scene) rtcReleaseScene(e.scene);
  if (!e.device) e.device = rtcNewDevice(nullptr);
  e.scene = rtcNewScene(e.device);
  rtcSetSceneBuildQuality(e.scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry g = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_MEDIUM);
  float* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
  for (size_t i = 0; i < m.positions.size(); ++i)
    v[3 * i] = m.positions[i].x, v[3 * i + 1] = m.positions[i].y, v[3 * i + 2] = m.positions[i].z;
  unsigned* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangleCount()));
  std::copy(m.indices.begin(), m.indices.end(), idx);
  rtcCommitGeometry(g);
  rtcAttachGeometry(e.scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(e.scene);
}

void setRay(RTCRayHit& rh, const Ray& r) {
  rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
  rh.ray.dir_x = r.direction.x, rh.ray.dir_y = r.direction.y, rh.ray.dir_z = r.direction.z;
  rh.ray.tnear = 0, rh.ray.tfar = INFINITY, rh.ray.mask = ~0u, rh.ray.flags = 0, rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
}

// Primary rays with rtcIntersect1, 16×16 tiles over the threads; returns hits.
uint64_t embreePrimary1(const EmbreeScene& e, const Camera& cam) {
  const int w = cam.imageWidth(), h = cam.imageHeight();
  const int tx = (w + 15) / 16, ty = (h + 15) / 16;
  std::vector<uint64_t> hits(size_t(tx) * ty, 0);
  tbb::parallel_for(0, tx * ty, [&](int tile) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    const int x0 = (tile % tx) * 16, y0 = (tile / tx) * 16;
    for (int y = y0; y < std::min(h, y0 + 16); ++y)
      for (int x = x0; x < std::min(w, x0 + 16); ++x) {
        RTCRayHit rh;
        setRay(rh, cam.pickRay(float(x) + 0.5f, float(y) + 0.5f));
        rtcIntersect1(e.scene, &ctx, &rh);
        hits[size_t(tile)] += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      }
  });
  uint64_t n = 0;
  for (uint64_t c : hits) n += c;
  return n;
}

// Primary rays with rtcIntersect16 over 4×4 pixel blocks.
uint64_t embreePrimary16(const EmbreeScene& e, const Camera& cam) {
  const int w = cam.imageWidth(), h = cam.imageHeight();
  const int tx = (w + 15) / 16, ty = (h + 15) / 16;
  std::vector<uint64_t> hits(size_t(tx) * ty, 0);
  tbb::parallel_for(0, tx * ty, [&](int tile) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const int x0 = (tile % tx) * 16, y0 = (tile / tx) * 16;
    for (int by = y0; by < std::min(h, y0 + 16); by += 4)
      for (int bx = x0; bx < std::min(w, x0 + 16); bx += 4) {
        alignas(64) RTCRayHit16 p;
        alignas(64) int valid[16];
        for (int k = 0; k < 16; ++k) {
          const int x = bx + (k & 3), y = by + (k >> 2);
          valid[k] = x < w && y < h ? -1 : 0;
          const Ray r = cam.pickRay(float(x) + 0.5f, float(y) + 0.5f);
          p.ray.org_x[k] = r.origin.x, p.ray.org_y[k] = r.origin.y, p.ray.org_z[k] = r.origin.z;
          p.ray.dir_x[k] = r.direction.x, p.ray.dir_y[k] = r.direction.y;
          p.ray.dir_z[k] = r.direction.z;
          p.ray.tnear[k] = 0, p.ray.tfar[k] = INFINITY, p.ray.mask[k] = ~0u;
          p.ray.flags[k] = 0, p.ray.time[k] = 0;
          p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, e.scene, &ctx, &p);
        for (int k = 0; k < 16; ++k)
          hits[size_t(tile)] += valid[k] && p.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      }
  });
  uint64_t n = 0;
  for (uint64_t c : hits) n += c;
  return n;
}

uint64_t embreeRays(const EmbreeScene& e, const std::vector<Ray>& rays) {
  const size_t chunks = (rays.size() + 4095) / 4096;
  std::vector<uint64_t> hits(chunks, 0);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (size_t i = c * 4096; i < std::min(rays.size(), (c + 1) * 4096); ++i) {
      RTCRayHit rh;
      setRay(rh, rays[i]);
      rtcIntersect1(e.scene, &ctx, &rh);
      hits[c] += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
  });
  uint64_t n = 0;
  for (uint64_t c : hits) n += c;
  return n;
}

Camera framing(const TriangleMesh& m) {
  return frameBounds(Sphere::aroundBoxCentre(m.positions), 1920, 1080, 40).value();
}

template <typename F>
double timed(F&& f) {
  std::vector<double> t;
  for (int k = 0; k < kRuns + 1; ++k) {
    const auto s = Clock::now();
    f();
    if (k > 0) t.push_back(msSince(s));  // the first run warms caches and thread pools
  }
  return median(t);
}

}  // namespace

int main() {
  const char* dir = std::getenv("TESSERA_MESHES");
  const std::string root = dir ? dir : "/work/data/meshes";
  std::vector<std::pair<std::string, TriangleMesh>> meshes;
  for (const char* name : {"armadillo", "bunny00"}) {
    auto doc = io::readMesh(root + "/" + name + ".off");
    if (!doc) {
      std::fprintf(stderr, "%s\n", doc.status().message().c_str());
      return 1;
    }
    meshes.emplace_back(name, triangulate(doc->mesh));
  }
  meshes.emplace_back("armadillo832k", bench::subdivide(bench::subdivide(meshes[0].second)));
  std::printf(
      "Embree %d.%d.%d, RTC_BUILD_QUALITY_MEDIUM; medians of %d runs; ratio = Tessera "
      "time / Embree time\n",
      RTC_VERSION_MAJOR, RTC_VERSION_MINOR, RTC_VERSION_PATCH, kRuns);
  std::printf("%-14s %3s | %9s %9s %6s | %9s %9s %9s %6s | %9s %9s %6s\n", "mesh", "thr", "build E",
              "build T", "ratio", "prim E1", "prim E16", "prim T", "ratio", "incoh E1", "incoh T",
              "ratio");
  std::printf("%-14s %3s | %9s %9s %6s | %9s %9s %9s %6s | %9s %9s %6s\n", "", "", "ms", "ms", "",
              "Mrays/s", "Mrays/s", "Mrays/s", "vs best", "Mrays/s", "Mrays/s", "");
  for (const auto& [name, m] : meshes) {
    const Camera cam = framing(m);
    const std::vector<Ray> rays = randomRays(Aabb::fromPoints(m.positions), 1000000, 1);
    for (int threads : {1, 2}) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(threads));
      ThreadLimit limit(threads);
      EmbreeScene e;
      const double build_e = timed([&] { buildEmbree(m, e); });
      TriangleBvh bvh;
      const double build_t = timed([&] { bvh = TriangleBvh::build(m).value(); });
      uint64_t he1 = 0, he16 = 0, ht = 0, hie = 0, hit = 0;
      const double prim_e1 = timed([&] { he1 = embreePrimary1(e, cam); });
      const double prim_e16 = timed([&] { he16 = embreePrimary16(e, cam); });
      const double prim_t = timed([&] { ht = castPrimaryRays(bvh, cam).hits; });
      std::vector<RayHit> hits(rays.size());
      const double inc_e = timed([&] { hie = embreeRays(e, rays); });
      const double inc_t = timed([&] { hit = castRays(bvh, rays, hits).hits; });
      const double n = 1920.0 * 1080.0;
      const double best_e = std::min(prim_e1, prim_e16);
      std::printf("%-14s %3d | %9.1f %9.1f %6.2f | %9.2f %9.2f %9.2f %6.2f | %9.2f %9.2f %6.2f\n",
                  name.c_str(), threads, build_e, build_t, build_t / build_e, n / prim_e1 / 1e3,
                  n / prim_e16 / 1e3, n / prim_t / 1e3, prim_t / best_e, 1e3 / inc_e, 1e3 / inc_t,
                  inc_t / inc_e);
      if (he1 != ht || he16 != ht || hie != hit)
        std::printf(
            "  hits differ: primary Embree %llu / %llu, Tessera %llu; incoherent %llu vs "
            "%llu\n",
            (unsigned long long)he1, (unsigned long long)he16, (unsigned long long)ht,
            (unsigned long long)hie, (unsigned long long)hit);
    }
  }
  return 0;
}
