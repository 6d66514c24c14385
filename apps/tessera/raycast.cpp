// tessera raycast INPUT — ray casting through the BVH (tessera/spatial/bvh.h, seed 004 "Ray
// casting"): the primary rays of the render camera (one per pixel centre), or with --rays
// incoherent --count N --seed S, N rays from seeded random points inside the bounding box in
// random directions. INPUT is any mesh file (flattened and triangulated).
//
//   camera flags as `render` (--size, --eye/--target/--up, --fovy; default: framed as render)
//   --threads N, --repeat K (K timed casts after 2 warm-up casts; medians reported)
//   -o depth.png   the hit distance per pixel as grey (nearest white, farthest dark; misses black)
//   --json         {"build_ms", "mrays_per_s", "rays", "hits"} (+ "triangles", "ms_median")
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "command.h"
#include "scene_loader.h"
#include "tessera/core/parallel.h"
#include "tessera/raster/pipeline.h"
#include "tessera/raytrace/ray_batch.h"
#include "tessera/spatial/bvh.h"

namespace tessera::cli {
namespace {

struct RaycastOptions {
  std::string input, output, size = "1920x1080", rays = "primary";
  std::vector<float> eye, target, up;
  float fovy = 40;
  int threads = 0, repeat = 0;
  size_t count = 1000000;
  uint64_t seed = 1;
  bool json = false;
};

Image depthImage(const std::vector<float>& t, int w, int h) {
  float lo = std::numeric_limits<float>::infinity(), hi = 0;
  for (float x : t)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  Image img(w, h, 1);
  for (size_t p = 0; p < t.size(); ++p) {
    if (!std::isfinite(t[p])) continue;  // black
    const float s = hi > lo ? (t[p] - lo) / (hi - lo) : 0;
    img.pixels[p] = uint8_t(std::lround(255 - 215 * s));
  }
  return img;
}

int run(const RaycastOptions& o) {
  const auto [width, height] = parseImageSize(o.size, kMaxImageSide);
  if (o.rays != "incoherent" && o.rays != "primary")
    throw UsageError{fmt::format("--rays wants primary or incoherent, not '{}'", o.rays)};
  const bool incoherent = o.rays == "incoherent";
  if (incoherent && !o.output.empty())
    throw UsageError{"-o writes the primary rays' depth image; not with --rays incoherent"};
  auto mesh = loadTriangleMesh(o.input);
  if (!mesh) {
    fmt::print(stderr, "tessera raycast: {}\n", mesh.error());
    return kExitBadInput;
  }
  ThreadLimit limit(o.threads);
  auto bvh = TriangleBvh::build(*mesh);
  if (!bvh) {
    fmt::print(stderr, "tessera raycast: {}: {}\n", o.input, bvh.error());
    return kExitBadInput;
  }
  const double build_ms = bvh->stats().build_ms;
  const Aabb box = bvh->bounds();
  // Framed as `render` frames a mesh: the box centre, the farthest vertex from it.
  Sphere bounds = Sphere::aroundBoxCentre(mesh->positions);
  if (!bounds.isEmpty()) bounds.radius = std::max(1e-6f, bounds.radius);
  std::vector<double> times;
  RayBatchStats st;
  std::vector<float> t;
  const int casts = o.repeat > 0 ? o.repeat + 2 : 1;
  if (incoherent) {
    const std::vector<Ray> rays = randomRays(box, o.count, o.seed);
    std::vector<RayHit> hits(rays.size());
    for (int k = 0; k < casts; ++k) {
      st = castRays(*bvh, rays, hits);
      if (o.repeat == 0 || k >= 2) times.push_back(st.ms);
    }
  } else {
    auto cam = cameraFromFlags(o.eye, o.target, o.up, o.fovy, width, height, bounds);
    if (!cam) {
      fmt::print(stderr, "tessera raycast: {}: {}\n", o.input, cam.error());
      return kExitBadInput;
    }
    for (int k = 0; k < casts; ++k) {
      st = castPrimaryRays(*bvh, *cam, o.output.empty() ? nullptr : &t);
      if (o.repeat == 0 || k >= 2) times.push_back(st.ms);
    }
    if (!o.output.empty())
      if (Status s = writePng(o.output, depthImage(t, width, height)); !s) {
        fmt::print(stderr, "tessera raycast: {}\n", s.message());
        return kExitBadInput;
      }
  }
  const double ms = median(times);
  const double mrays = ms > 0 ? double(st.rays) / (ms * 1e3) : 0;
  if (o.json) {
    nlohmann::ordered_json j;
    j["build_ms"] = build_ms;
    j["mrays_per_s"] = mrays;
    j["rays"] = st.rays;
    j["hits"] = st.hits;
    j["triangles"] = bvh->triangleCount();
    j["ms_median"] = ms;
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print(
        "{} rays, {} hits, {:.2f} Mrays/s ({:.2f} ms); BVH of {} triangles built in {:.2f} ms\n",
        st.rays, st.hits, mrays, ms, bvh->triangleCount(), build_ms);
  }
  return kExitOk;
}

}  // namespace

Action addRaycast(CLI::App& app) {
  auto o = std::make_shared<RaycastOptions>();
  CLI::App* sub = app.add_subcommand("raycast", "Cast primary or random rays through a mesh's BVH");
  sub->add_option("input", o->input, "Mesh file")->required();
  sub->add_option("-o,--output", o->output, "Depth image (PNG) of the primary rays");
  sub->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  addCameraOptions(*sub, o->eye, o->target, o->up, o->fovy);
  sub->add_option("--threads", o->threads, "Threads (0: all)")->check(CLI::Range(0, 1024));
  sub->add_option("--repeat", o->repeat, "K timed casts after 2 warm-up casts")
      ->check(CLI::Range(0, 100000));
  sub->add_option("--rays", o->rays, "primary or incoherent")->capture_default_str();
  sub->add_option("--count", o->count, "--rays incoherent: number of rays")
      ->check(CLI::Range(size_t(1), size_t(1) << 28))
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "--rays incoherent: seed")->capture_default_str();
  sub->add_flag("--json", o->json, "Print {build_ms, mrays_per_s, rays, hits} as JSON");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
