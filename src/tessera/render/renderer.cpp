// The renderer — DESIGN.md "How data flows through a frame", seed 002 §4 (drawing the scene:
// cull, collect the visible leaves, sort by state, draw) and seed 000 "State sorting".
#include "tessera/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tessera/raster/hsr_image.h"
#include "tessera/scene/state_sort.h"

namespace tessera {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

RasterLight toRasterLight(const Light& l, const Transform& world) {
  RasterLight r;
  r.type = l.type;
  r.color = l.color * l.intensity;
  r.direction = normalize(world.rotation * Vec3f{0, 0, -1});
  r.position = world.translation;
  return r;
}

// A key light from above-left behind the camera and a dim fill from the right, for scenes
// without light nodes (camera-relative so any input is lit from the front).
void defaultLights(const Camera& cam, std::vector<RasterLight>& out) {
  const Vec3f right =
      cam.frontFaceWinding() == ImageWinding::kCounterClockwise ? cam.left() : -cam.left();
  RasterLight key;
  key.direction = normalize(cam.direction() * 1.0f + right * 0.6f - cam.up() * 0.8f);
  key.color = {0.85f, 0.85f, 0.82f};
  RasterLight fill;
  fill.direction = normalize(cam.direction() * 1.0f - right * 0.9f + cam.up() * 0.2f);
  fill.color = {0.25f, 0.27f, 0.3f};
  out.push_back(key);
  out.push_back(fill);
}

}  // namespace

const Texture& Renderer::texture(const Scene& scene, TextureHandle handle) {
  CachedTexture& c = textures_[handle.index];
  const Image& im = scene.texture(handle);
  if (c.data != im.pixels.data() || c.width != im.width || c.height != im.height ||
      c.channels != im.channels || c.texture.levels() == 0) {
    c.texture = Texture::fromImage(im);
    c.data = im.pixels.data();
    c.width = im.width;
    c.height = im.height;
    c.channels = im.channels;
  }
  return c.texture;
}

Status Renderer::render(Scene& scene, const Camera& camera, const RenderOptions& options,
                        Image& out, FrameStats* stats) {
  FrameStats fs;
  const auto t_frame = Clock::now();

  auto t0 = Clock::now();
  scene.update(options.time);
  scene.updateBillboards(camera.eye(), camera.up(), camera.direction());
  fs.update_ms = msSince(t0);

  t0 = Clock::now();
  scene.selectLod(camera.eye());
  fs.lod_ms = msSince(t0);

  t0 = Clock::now();
  const SceneArrays arrays = scene.arrays();
  VisibleSet& visible = visible_;
  cullFrustum(arrays, camera.frustum(), visible);
  fs.nodes = uint32_t(arrays.size());
  fs.nodes_visited = visible.stats.nodes_visited;
  fs.nodes_culled = visible.stats.nodes_rejected;
  fs.visible_leaves = uint32_t(visible.size());
  fs.cull_ms = msSince(t0);

  // Lights: every light node's world-space light; per leaf its effective lights, or all of
  // them when none are attached on its path; the default pair when the scene has none.
  t0 = Clock::now();
  lights_.clear();
  std::vector<uint32_t> light_of_node;  // node id → index in lights_, or UINT32_MAX
  for (uint32_t s = 0; s < arrays.size(); ++s) {
    if (arrays.kind[s] != NodeKind::kLight) continue;
    const NodeId id = arrays.id[s];
    if (light_of_node.size() <= id.value) light_of_node.resize(id.value + 1, UINT32_MAX);
    light_of_node[id.value] = uint32_t(lights_.size());
    lights_.push_back(toRasterLight(scene.light(id), arrays.world[s]));
  }
  const size_t scene_lights = lights_.size();
  if (scene_lights == 0) defaultLights(camera, lights_);

  const std::span<const EffectiveState> states = scene.effectiveStates();
  std::vector<DrawItem> items;
  items.reserve(visible.size());
  for (size_t i = 0; i < visible.size(); ++i) {
    const uint32_t s = visible.slots[i];
    const EffectiveState& es = states[s];
    DrawItem it;
    it.mesh = scene.meshOf(visible.ids[i]).index;
    it.material = es.material.valid() ? es.material.index : UINT32_MAX;
    it.texture = es.texture.valid() ? es.texture.index : UINT32_MAX;
    it.shader = uint32_t(options.shading.value_or(es.shading));
    it.depth = dot(arrays.world_sphere[s].center - camera.eye(), camera.direction());
    it.payload = uint32_t(i);
    items.push_back(it);
  }
  sortForRendering(items);

  // Per-call light lists (spans into one pool, filled before any span is taken).
  std::vector<std::pair<uint32_t, uint32_t>> call_lights(items.size(), {0, 0});
  std::vector<RasterLight> pool;
  for (size_t k = 0; k < items.size(); ++k) {
    const EffectiveState& es = states[visible.slots[items[k].payload]];
    if (es.light_count == 0 || scene_lights == 0) continue;
    const uint32_t begin = uint32_t(pool.size());
    for (NodeId l : scene.effectiveLights(es))
      if (l.value < light_of_node.size() && light_of_node[l.value] != UINT32_MAX)
        pool.push_back(lights_[light_of_node[l.value]]);
    call_lights[k] = {begin, uint32_t(pool.size()) - begin};
  }
  calls_.clear();
  calls_.reserve(items.size());
  // Sized once so the texture pointers the draw calls hold stay valid.
  if (textures_.size() < scene.textureCount()) textures_.resize(scene.textureCount());
  for (size_t k = 0; k < items.size(); ++k) {
    const uint32_t s = visible.slots[items[k].payload];
    const NodeId id = visible.ids[items[k].payload];
    const EffectiveState& es = states[s];
    DrawCall c;
    const MeshHandle handle = scene.meshOf(id);
    const MeshResource& resource = scene.mesh(handle);
    c.mesh = &resource.mesh;
    c.world = arrays.world[s];
    if (resource.clod) {
      // Seed 002 §19: the level whose object-space error spans at most clod_pixel_error
      // pixels where the instance is nearest the eye. At distance d a pixel spans
      // (t − b)·d / (n·H) in perspective, (t − b)/H in orthographic; divided by the
      // instance's scale to get object units.
      if (clod_.size() <= id.value) clod_.resize(id.value + 1);
      ClodInstance& inst = clod_[id.value];
      if (inst.mesh != handle.index || !inst.lod) {
        inst.mesh = handle.index;
        inst.lod = std::make_unique<ClodMesh>(resource.clod);
      }
      const Sphere& ws = arrays.world_sphere[s];
      const double span = double(camera.viewportTop()) - camera.viewportBottom();
      double per_pixel = span / camera.imageHeight();
      if (camera.projection() == ProjectionKind::kPerspective) {
        const double d = std::max(double(length(ws.center - camera.eye())) - ws.radius,
                                  double(camera.nearDistance()));
        per_pixel *= d / camera.nearDistance();
      }
      const double scale = std::max(double(c.world.scale), 1e-30);
      ClodMesh& lod = *inst.lod;
      lod.setCollapses(lod.collapsesForError(resource.clod_pixel_error * per_pixel / scale));
      c.mesh = &lod.mesh();
      c.triangle_count = uint32_t(lod.triangleCount());
      ++fs.clod_instances;
      fs.clod_triangles_dropped += resource.mesh.triangleCount() - lod.triangleCount();
    }
    if (es.material.valid()) {
      const Material& m = scene.material(es.material);
      c.material.base_color = m.base_color;
      c.material.specular = m.specular;
      c.material.shininess = m.shininess;
      c.material.alpha_cutout = m.alpha_cutout;
    }
    if (es.texture.valid()) c.material.texture = &texture(scene, es.texture);
    c.shading = options.shading.value_or(es.shading);
    c.cull = options.cull.value_or(es.cull_mode);
    c.depth_test = es.depth_test;
    c.wireframe = options.wireframe || es.wireframe;
    c.wire_overlay = options.wire_overlay;
    if (call_lights[k].second > 0)
      c.lights =
          std::span<const RasterLight>(pool).subspan(call_lights[k].first, call_lights[k].second);
    calls_.push_back(c);
  }
  fs.draw_calls = uint32_t(calls_.size());
  fs.sort_ms = msSince(t0);

  t0 = Clock::now();
  Status st = options.hsr == HsrMethod::kZBuffer && !options.hidden_lines
                  ? raster_.render(camera, calls_, lights_, options.raster, out, &fs.raster)
                  : drawHsr(camera, options, out, fs);
  fs.draw_ms = msSince(t0);
  fs.frame_ms = msSince(t_frame);
  if (stats) *stats = fs;
  return st;
}

Status Renderer::drawHsr(const Camera& camera, const RenderOptions& options, Image& out,
                         FrameStats& fs) {
  if (options.hsr == HsrMethod::kRaycast && !options.hidden_lines) {
    RayCastStats rs;
    TESSERA_TRY(caster_.render(camera, calls_, lights_, options.raster, {}, out, &rs));
    fs.hsr.preprocess_ms = rs.build_ms;
    fs.hsr.draw_ms = rs.trace_ms;
    return Status::ok();
  }
  Expected<HsrScene> scene = buildHsrScene(camera, calls_, lights_, options.raster);
  if (!scene) return scene.status();
  if (options.hidden_lines) {
    hidden_lines_ = appelHiddenLines(*scene);
    HiddenLineDrawOptions draw;
    auto byte = [](float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255)); };
    draw.background = {byte(options.raster.background.x), byte(options.raster.background.y),
                       byte(options.raster.background.z), 255};
    out = drawHiddenLines(hidden_lines_, scene->width, scene->height, draw);
    fs.hsr.draw_ms = hidden_lines_.stats.ms;
    return Status::ok();
  }
  HsrResult r;
  switch (options.hsr) {
    case HsrMethod::kPainter:
      r = hsrPainter(*scene);
      break;
    case HsrMethod::kBsp:
      r = hsrBsp(*scene, &bsp_cache_);
      break;
    case HsrMethod::kScanline:
      r = hsrScanline(*scene);
      break;
    case HsrMethod::kListPriority:
      r = hsrListPriority(*scene, &priority_cache_);
      break;
    case HsrMethod::kWarnock:
      r = hsrWarnock(*scene);
      break;
    case HsrMethod::kZBuffer:
    case HsrMethod::kRaycast:
      r = hsrZBuffer(*scene);
      break;
  }
  out = std::move(r.image);
  fs.hsr = r.stats;
  for (uint32_t v : r.visible) fs.raster.pixels_covered += v != kNoTriangle;
  return Status::ok();
}

}  // namespace tessera
