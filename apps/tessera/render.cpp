// tessera render [INPUT] -o OUT.png — the main job: renders a mesh file (auto-framed, a
// thumbnail), a glTF, a JSON scene or a .tsc scene with the software rasterizer (no GPU, no
// display). No INPUT renders the embedded default scene. Seed 002 §1 (camera), §4 (drawing the
// scene); seed 004 (the rasterizer).
//
// Camera: --eye/--target/--up/--fovy when given (near/far from the bounds unless --near/--far),
// otherwise the scene's bounding sphere framed to fill ~60% of the image height from +Z turned
// 30° about +y and raised 20° (render/framing.h). --repeat K renders K timed frames after 2
// warm-up frames (the scene loaded once); --json prints the medians and per-stage times.
// --turntable N writes N frames orbiting the model, OUT_0000.png … (a progress bar on a tty).
// --scene-camera looks through the scene's first camera node instead.
//
// --terrain renders a view-dependent terrain instead of INPUT (seed 001, src/tessera/lod/
// pquadtree.h): a --terrain-size² height field (diamond-square from --seed, or --heightmap FILE),
// its P-quadtree selected for the render camera at --pixel-error pixels (normal-cone culling on)
// and triangulated, per frame for a turntable. Without --eye the camera looks across the terrain
// from above (eye c + (0, 0.35 W, 0.75 W), target c + (0, 0, −0.15 W), as `tessera lod terrain`).
//
// --hsr zbuffer|painter|bsp|scanline|raycast|listpriority|warnock picks the hidden-surface
// method (seed 004; render/renderer.h): zbuffer is the rasterizer, raycast the ray caster with
// the same shading, the others draw flat-shaded polygons. --hidden-line appel draws the
// visible lines instead (PNG), and writes them as SVG too (--svg FILE, default OUT with .svg).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "scene_loader.h"
#include "tessera/core/image.h"
#include "tessera/core/parallel.h"
#include "tessera/core/progress.h"
#include "tessera/lod/pquadtree.h"
#include "tessera/render/default_scene.h"
#include "tessera/render/framing.h"
#include "tessera/render/renderer.h"

namespace tessera::cli {
namespace {

struct RenderCliOptions {
  std::string input;
  std::string output;
  std::string size = "1280x720";
  std::vector<float> eye, target, up;
  float fovy = kDefaultFovYDegrees;
  std::optional<float> near, far;
  std::string shading = "phong";
  std::string cull = "back";
  bool wireframe = false;
  bool wire_overlay = false;
  std::vector<int> background{255, 255, 255};
  int threads = 0;
  int repeat = 0;
  int turntable = 0;
  bool json = false;
  bool no_simd = false;
  bool scene_camera = false;
  bool terrain = false;
  int terrain_size = 513;
  uint64_t seed = 1;
  std::string heightmap;
  double pixel_error = 1;
  std::string hsr = "zbuffer";
  std::string hidden_line;
  std::string svg;
};

// The terrain of --terrain: its P-quadtree, and the mesh selected for one camera.
struct TerrainLod {
  PQuadtree tree;
  LodTriangulator triangulator;
  std::vector<uint8_t> state;
  Sphere bounds;
  Aabb box;

  // A one-node scene holding the terrain refined for `camera` (the camera's eye, vertical field
  // of view and image height set the screen-space error bound).
  Expected<Scene> sceneFor(const Camera& camera, double pixel_error) {
    const double fov = 2 * std::atan((double(camera.viewportTop()) - camera.viewportBottom()) /
                                     (2 * double(camera.nearDistance())));
    const Vec3f e = camera.eye();
    auto view = makeLodView({e.x, e.y, e.z}, fov, camera.imageHeight(), pixel_error, true);
    if (!view) return view.status();
    selectNodes(tree, *view, state);
    TriangleMesh mesh;
    triangulator.triangulate(tree, state, mesh);
    Scene scene;
    auto node = scene.addGeometry(scene.root(), scene.addMesh(std::move(mesh)), {});
    if (!node) return node.status();
    return scene;
  }
};

Expected<std::unique_ptr<TerrainLod>> buildTerrain(const RenderCliOptions& o) {
  if (!isPowerOfTwoPlusOne(o.terrain_size) || o.terrain_size > 4097)
    throw UsageError{
        fmt::format("--terrain-size must be 2^m + 1 in [3, 4097] (e.g. 257, 513, 1025), not {}",
                    o.terrain_size)};
  TerrainOptions to;
  to.size = o.terrain_size;
  to.seed = o.seed;
  to.heightmap = o.heightmap;
  auto image = makeTerrain(to);
  if (!image) return image.status();
  auto tree = PQuadtree::build(std::move(*image));
  if (!tree) return tree.status();
  auto t = std::make_unique<TerrainLod>();
  t->tree = std::move(*tree);
  t->state.resize(t->tree.nodeCount());
  for (size_t s = 0; s < t->tree.sampleCount(); ++s) t->box.extend(t->tree.position(uint32_t(s)));
  const Vec3f c = t->box.center();
  float r = 0;
  for (size_t s = 0; s < t->tree.sampleCount(); ++s)
    r = std::max(r, length(t->tree.position(uint32_t(s)) - c));
  t->bounds = {c, r};
  return t;
}

Vec3f vec3(const std::vector<float>& v, const char* name) {
  if (v.size() != 3) throw UsageError{fmt::format("{}: expected x,y,z", name)};
  for (float c : v)
    if (!std::isfinite(c)) throw UsageError{fmt::format("{}: {} is not finite", name, c)};
  return {v[0], v[1], v[2]};
}

// The first camera node of the scene (pre-order), seeing the image's aspect; --near/--far
// override its planes.
Expected<Camera> sceneCamera(const Scene& scene, int width, int height, std::optional<float> near,
                             std::optional<float> far) {
  const SceneArrays a = scene.arrays();
  for (uint32_t s = 0; s < a.size(); ++s) {
    if (a.kind[s] != NodeKind::kCamera) continue;
    const CameraNodeParams& p = scene.camera(a.id[s]);
    auto frame = scene.cameraFrame(a.id[s]);
    if (!frame) return frame.status();
    const float n = near.value_or(p.near), f = far.value_or(p.far);
    if (!(n > 0 && n < f))
      return Status::errorf("--scene-camera: near {} and far {} need 0 < near < far", n, f);
    Camera c = Camera::perspective(p.fov_y, float(width) / float(height), n, f);
    // Screen +x is the camera's right: the unmirrored (left-handed) frame of camera.h.
    c.setFrame(frame->eye, frame->right, frame->up, frame->direction);
    c.setImageSize(width, height);
    return c;
  }
  return Status::error("--scene-camera: the scene has no camera node");
}

std::string framePath(const std::string& out, int frame) {
  const size_t dot = out.rfind('.');
  const bool ext = dot != std::string::npos && out.find('/', dot) == std::string::npos;
  const std::string stem = ext ? out.substr(0, dot) : out;
  return fmt::format("{}_{:04d}{}", stem, frame, ext ? out.substr(dot) : ".png");
}

int run(const RenderCliOptions& o) {
  // Plain ints, not a structured binding: clang 14 cannot capture those in the lambda below.
  const std::pair<int, int> size = parseImageSize(o.size, kMaxImageSide);
  const int width = size.first, height = size.second;
  if (!o.eye.empty() != !o.target.empty()) throw UsageError{"--eye and --target go together"};
  if (o.near && o.far && !(*o.near < *o.far))
    throw UsageError{fmt::format("--near {} must be less than --far {}", *o.near, *o.far)};
  if (o.terrain && !o.input.empty())
    throw UsageError{"--terrain renders a generated terrain and takes no INPUT"};
  if (!o.terrain && (!o.heightmap.empty())) throw UsageError{"--heightmap needs --terrain"};

  // The scene (for --terrain: made per frame from the camera, see below).
  Scene scene;
  std::unique_ptr<TerrainLod> terrain;
  if (o.terrain) {
    auto t = buildTerrain(o);
    if (!t) {
      fmt::print(stderr, "tessera render: {}\n", t.error());
      return kExitBadInput;
    }
    terrain = std::move(*t);
  } else if (o.input.empty()) {
    scene = makeDefaultScene();
  } else {
    auto loaded = loadAny(o.input, /*add_normals=*/true);
    if (!loaded) {
      fmt::print(stderr, "tessera render: {}\n", loaded.error());
      return kExitBadInput;
    }
    scene = std::move(loaded->scene);
  }
  scene.update();
  const Sphere bounds = terrain ? terrain->bounds : scene.worldSphere(scene.root());

  // The camera (for frame k of a turntable).
  auto cameraFor = [&](int frame) -> Expected<Camera> {
    if (o.scene_camera) return sceneCamera(scene, width, height, o.near, o.far);
    if (terrain && o.eye.empty() && o.turntable == 0) {
      const Vec3f c = terrain->box.center();
      const float w = std::max(terrain->box.extent().x, terrain->box.extent().z);
      const Vec3f up = o.up.empty() ? Vec3f{0, 1, 0} : vec3(o.up, "--up");
      return cameraFromLookAt(c + Vec3f{0, 0.35f * w, 0.75f * w}, c + Vec3f{0, 0, -0.15f * w}, up,
                              o.fovy, width, height, o.near, o.far, bounds);
    }
    if (!o.eye.empty()) {
      const Vec3f up = o.up.empty() ? Vec3f{0, 1, 0} : vec3(o.up, "--up");
      return cameraFromLookAt(vec3(o.eye, "--eye"), vec3(o.target, "--target"), up, o.fovy, width,
                              height, o.near, o.far, bounds);
    }
    FramingOptions f;
    f.near = o.near;
    f.far = o.far;
    // The default scene has its own fitted view (its ground plane would dominate the bounds).
    if (o.input.empty() && !terrain && !o.near && !o.far && o.fovy == kDefaultFovYDegrees)
      return defaultSceneCamera(width, height, frame, std::max(1, o.turntable));
    if (o.turntable > 0)
      return turntableCamera(bounds, frame, o.turntable, width, height, o.fovy, f);
    return frameBounds(bounds, width, height, o.fovy, f);
  };

  RenderOptions ro;
  ro.shading = o.shading == "flat"      ? Shading::kFlat
               : o.shading == "gouraud" ? Shading::kGouraud
                                        : Shading::kPhong;
  ro.cull = o.cull == "none" ? CullMode::kNone : CullMode::kBack;
  ro.wireframe = o.wireframe;
  ro.wire_overlay = o.wire_overlay;
  ro.raster.background = {float(o.background[0]) / 255, float(o.background[1]) / 255,
                          float(o.background[2]) / 255};
  ro.raster.simd = !o.no_simd;
  {
    auto method = parseHsrMethod(o.hsr);
    if (!method) throw UsageError{fmt::format("--hsr: {}", method.error())};
    ro.hsr = *method;
  }
  if (!o.hidden_line.empty() && o.hidden_line != "appel")
    throw UsageError{fmt::format("--hidden-line wants appel, not '{}'", o.hidden_line)};
  ro.hidden_lines = !o.hidden_line.empty();
  if (ro.hidden_lines && o.turntable > 0) throw UsageError{"--hidden-line takes one frame"};

  ThreadLimit limit(o.threads);
  Renderer renderer;
  Image image;
  FrameStats stats;

  if (o.turntable > 0) {
    Progress progress("render turntable", uint64_t(o.turntable));
    for (int k = 0; k < o.turntable; ++k) {
      auto cam = cameraFor(k);
      if (!cam) {
        fmt::print(stderr, "tessera render: {}\n", cam.error());
        return kExitBadInput;
      }
      if (terrain) {  // refined for this frame's camera
        auto s = terrain->sceneFor(*cam, o.pixel_error);
        if (!s) {
          fmt::print(stderr, "tessera render: {}\n", s.error());
          return kExitBadInput;
        }
        scene = std::move(*s);
      }
      if (Status st = renderer.render(scene, *cam, ro, image, &stats); !st) {
        fmt::print(stderr, "tessera render: {}\n", st.message());
        return kExitBadInput;
      }
      const std::string path = framePath(o.output, k);
      if (Status st = writePng(path, image); !st) {
        fmt::print(stderr, "tessera render: {}\n", st.message());
        return kExitBadInput;
      }
      progress.advance();
    }
    progress.finish();
    if (!o.json)
      fmt::print("wrote {} frames {} … {}\n", o.turntable, framePath(o.output, 0),
                 framePath(o.output, o.turntable - 1));
    return kExitOk;
  }

  auto cam = cameraFor(0);
  if (!cam) {
    fmt::print(stderr, "tessera render: {}\n", cam.error());
    return kExitBadInput;
  }
  if (terrain) {
    auto s = terrain->sceneFor(*cam, o.pixel_error);
    if (!s) {
      fmt::print(stderr, "tessera render: {}\n", s.error());
      return kExitBadInput;
    }
    scene = std::move(*s);
  }
  std::vector<double> times;
  const int frames = o.repeat > 0 ? o.repeat + 2 : 1;
  for (int k = 0; k < frames; ++k) {
    if (Status st = renderer.render(scene, *cam, ro, image, &stats); !st) {
      fmt::print(stderr, "tessera render: {}\n", st.message());
      return kExitBadInput;
    }
    if (o.repeat == 0 || k >= 2) times.push_back(stats.frame_ms);
  }
  if (Status st = writePng(o.output, image); !st) {
    fmt::print(stderr, "tessera render: {}\n", st.message());
    return kExitBadInput;
  }
  if (ro.hidden_lines) {
    std::string svg = o.svg;
    if (svg.empty()) {
      const size_t dot = o.output.find_last_of('.');
      svg = (dot == std::string::npos ? o.output : o.output.substr(0, dot)) + ".svg";
    }
    std::FILE* f = std::fopen(svg.c_str(), "wb");
    const std::string text = hiddenLinesSvg(renderer.hiddenLines(), width, height);
    if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
      if (f) std::fclose(f);
      fmt::print(stderr, "tessera render: cannot write {}\n", svg);
      return kExitBadInput;
    }
    std::fclose(f);
  }
  const RasterStats& r = stats.raster;
  if (o.json) {
    nlohmann::ordered_json j;
    j["frame_ms_median"] = median(times);
    j["frame_ms_min"] = *std::min_element(times.begin(), times.end());
    j["triangles"] = r.triangles_submitted;
    j["pixels_covered"] = r.pixels_covered;
    j["stages"] = {{"update_ms", stats.update_ms}, {"lod_ms", stats.lod_ms},
                   {"cull_ms", stats.cull_ms},     {"sort_ms", stats.sort_ms},
                   {"vertex_ms", r.vertex_ms},     {"setup_ms", r.setup_ms},
                   {"raster_ms", r.raster_ms}};
    j["frames"] = times.size();
    j["width"] = width;
    j["height"] = height;
    j["nodes_visited"] = stats.nodes_visited;
    j["nodes_culled"] = stats.nodes_culled;
    j["draw_calls"] = stats.draw_calls;
    j["triangles_rejected"] = r.triangles_rejected;
    j["triangles_clipped"] = r.triangles_clipped;
    j["triangles_backface_culled"] = r.triangles_culled;
    j["triangles_rasterized"] = r.triangles_rasterized;
    j["pixels_shaded"] = r.pixels_shaded;
    j["hsr"] = o.hidden_line.empty() ? o.hsr : "appel";
    if (ro.hsr != HsrMethod::kZBuffer || ro.hidden_lines)
      j["hsr_stats"] = {{"preprocess_ms", stats.hsr.preprocess_ms},
                        {"draw_ms", stats.hsr.draw_ms},
                        {"memory_bytes", stats.hsr.memory_bytes},
                        {"pixels_written", stats.hsr.pixels_written},
                        {"splits", stats.hsr.splits}};
    fmt::print("{}\n", j.dump());
  } else if (ro.hidden_lines || ro.hsr != HsrMethod::kZBuffer) {
    fmt::print("{}: {}x{}, {} ({} draw calls), {:.2f} ms per frame\n", o.output, width, height,
               ro.hidden_lines ? "visible lines by Appel's method" : "--hsr " + o.hsr,
               stats.draw_calls, median(times));
  } else {
    fmt::print(
        "{}: {}x{}, {} triangles ({} culled, {} clipped, {} rasterized), {} pixels "
        "covered, {:.2f} ms per frame\n",
        o.output, width, height, r.triangles_submitted, r.triangles_culled, r.triangles_clipped,
        r.triangles_rasterized, r.pixels_covered, median(times));
  }
  return kExitOk;
}

}  // namespace

Action addRender(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "render", "Render a mesh, glTF, JSON or .tsc scene to PNG (no input: the default scene)");
  sub->add_option("input", o->input, "Mesh file, .gltf/.glb, .json scene or .tsc scene");
  sub->add_option("-o,--output", o->output, "Output PNG")->required();
  sub->add_option("--size", o->size, "Image size WxH")->capture_default_str();
  addCameraOptions(*sub, o->eye, o->target, o->up, o->fovy);
  sub->add_option("--near", o->near, "Near plane distance (default from bounds)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--far", o->far, "Far plane distance (default from bounds)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--shading", o->shading, "flat, gouraud or phong")
      ->check(CLI::IsMember({"flat", "gouraud", "phong"}))
      ->capture_default_str();
  sub->add_option("--cull", o->cull, "Back-face culling: back or none")
      ->check(CLI::IsMember({"back", "none"}))
      ->capture_default_str();
  sub->add_flag("--wireframe", o->wireframe, "Draw triangle edges only");
  sub->add_flag("--wire-overlay", o->wire_overlay, "Draw triangle edges over the shading");
  sub->add_option("--background", o->background, "Background r,g,b (0-255)")
      ->delimiter(',')
      ->expected(3)
      ->check(CLI::Range(0, 255));
  sub->add_option("--threads", o->threads, "Threads (0: all)")->check(CLI::Range(0, 1024));
  sub->add_option("--repeat", o->repeat, "Render K timed frames after 2 warm-up frames")
      ->check(CLI::Range(0, 100000));
  sub->add_option("--turntable", o->turntable, "Write N frames around the model")
      ->check(CLI::Range(1, 100000));
  sub->add_flag("--json", o->json, "Print timings and counts as JSON");
  sub->add_flag("--no-simd", o->no_simd, "Use the scalar raster path (same image)");
  sub->add_flag("--scene-camera", o->scene_camera,
                "Look through the scene's first camera node (JSON \"camera\", glTF cameras)")
      ->excludes("--eye")
      ->excludes("--turntable");
  sub->add_flag("--terrain", o->terrain,
                "Render a view-dependent terrain (P-quadtree, seed 001) instead of INPUT")
      ->excludes("--scene-camera");
  sub->add_option("--terrain-size", o->terrain_size, "--terrain: height-field side, 2^m + 1")
      ->capture_default_str();
  sub->add_option("--seed", o->seed, "--terrain: seed of the diamond-square generator")
      ->capture_default_str();
  sub->add_option("--heightmap", o->heightmap,
                  "--terrain: height map (binary PGM or ESRI ASCII grid), resampled");
  sub->add_option("--hsr", o->hsr,
                  "Hidden-surface method: zbuffer, painter, bsp, scanline, raycast, listpriority "
                  "or warnock")
      ->capture_default_str();
  sub->add_option("--hidden-line", o->hidden_line,
                  "Draw the visible lines instead (appel: quantitative invisibility)");
  sub->add_option("--svg", o->svg, "--hidden-line: the SVG file (default: OUT with .svg)");
  sub->add_option("--pixel-error", o->pixel_error, "--terrain: screen-space error, pixels")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
