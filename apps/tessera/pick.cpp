// tessera pick INPUT --pixel x,y — what is under a pixel (tessera/scene/pick.h, seed 002 §8):
// the ray through the pixel centre of the render camera, tested down the scene's bounding
// volumes and then through each mesh's BVH. INPUT: anything `render` reads.
//
//   camera flags as `render` (--size, --eye/--target/--up, --fovy; default: framed as render)
//   --all     every hit along the ray (default: the nearest)
//   --json    {"hits": [{"distance", "point", "normal", "barycentric", "uv", "node", "name",
//             "triangle"}, …]}
// Exit status 0 whether or not something was hit; 1 for a bad file; 2 for a pixel outside.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "command.h"
#include "scene_loader.h"
#include "tessera/raster/pipeline.h"
#include "tessera/scene/pick.h"

namespace tessera::cli {
namespace {

struct PickCliOptions {
  std::string input, size = "1280x720";
  std::vector<int> pixel;
  std::vector<float> eye, target, up;
  float fovy = 40;
  bool all = false, json = false;
};

int run(const PickCliOptions& o) {
  const auto [width, height] = parseImageSize(o.size, kMaxImageSide);
  if (o.pixel.size() != 2) throw UsageError{"--pixel wants x,y"};
  const int px = o.pixel[0], py = o.pixel[1];
  if (px < 0 || py < 0 || px >= width || py >= height)
    throw UsageError{
        fmt::format("--pixel {},{} is outside the {}x{} image", px, py, width, height)};
  auto loaded = loadAny(o.input);
  if (!loaded) {
    fmt::print(stderr, "tessera pick: {}\n", loaded.error());
    return kExitBadInput;
  }
  Scene& scene = loaded->scene;
  scene.update();
  auto cam = cameraFromFlags(o.eye, o.target, o.up, o.fovy, width, height,
                             scene.worldSphere(scene.root()));
  if (!cam) {
    fmt::print(stderr, "tessera pick: {}: {}\n", o.input, cam.error());
    return kExitBadInput;
  }
  PickOptions po;
  po.all = o.all;
  auto hits = pick(scene, *cam, px, py, po);
  if (!hits) {
    fmt::print(stderr, "tessera pick: {}: {}\n", o.input, hits.error());
    return kExitBadInput;
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["hits"] = nlohmann::json::array();
    for (const PickHit& h : *hits) {
      nlohmann::ordered_json e;
      e["distance"] = h.distance;
      e["point"] = {h.point.x, h.point.y, h.point.z};
      e["normal"] = {h.normal.x, h.normal.y, h.normal.z};
      e["barycentric"] = {h.barycentric.x, h.barycentric.y, h.barycentric.z};
      e["uv"] = {h.uv.x, h.uv.y};
      e["node"] = h.node.value;
      e["name"] = scene.name(h.node);
      e["triangle"] = h.triangle;
      j["hits"].push_back(e);
    }
    fmt::print("{}\n", j.dump());
    return kExitOk;
  }
  if (hits->empty()) fmt::print("pixel {},{}: nothing\n", px, py);
  for (const PickHit& h : *hits)
    fmt::print(
        "pixel {},{}: node {} '{}' triangle {} at distance {:.6g}, point ({:.6g}, {:.6g}, "
        "{:.6g}), normal ({:.4f}, {:.4f}, {:.4f})\n",
        px, py, h.node.value, scene.name(h.node), h.triangle, h.distance, h.point.x, h.point.y,
        h.point.z, h.normal.x, h.normal.y, h.normal.z);
  return kExitOk;
}

}  // namespace

Action addPick(CLI::App& app) {
  auto o = std::make_shared<PickCliOptions>();
  CLI::App* sub = app.add_subcommand("pick", "What is under a pixel: hits along its ray");
  sub->add_option("input", o->input, "Mesh file, .gltf/.glb, .json scene or .tsc scene")
      ->required();
  sub->add_option("--pixel", o->pixel, "Pixel x,y")->delimiter(',')->expected(2)->required();
  sub->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  addCameraOptions(*sub, o->eye, o->target, o->up, o->fovy);
  sub->add_flag("--all", o->all, "Every hit along the ray, sorted by distance");
  sub->add_flag("--json", o->json, "Print the hits as JSON");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
