// The ray-casting renderer — seed 004 "Ray casting". See ray_caster.h.
#include "tessera/raytrace/ray_caster.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tessera/core/parallel.h"
#include "tessera/raster/detail/shading.h"

namespace tessera {

namespace {

constexpr int kTile = 16;       // pixels per tile side: one parallel work item
constexpr int kMaxLayers = 16;  // transparent surfaces composited along one primary ray

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

struct RayCaster::Impl {
  // One BVH per distinct (mesh, primitive, triangle range).
  struct Cached {
    const TriangleMesh* mesh = nullptr;
    Primitive primitive = Primitive::kTriangles;
    size_t vertices = 0, indices = 0;
    uint32_t first_requested = 0, count_requested = 0;  // the call's fields (the cache key)
    size_t first = 0, count = 0;                        // clamped to the primitive's triangles
    std::vector<uint32_t> list;  // the triangles' indices (first..first+count of the call)
    TriangleBvh bvh;
  };
  std::vector<std::unique_ptr<Cached>> cache;

  Expected<const Cached*> bvhOf(const DrawCall& call, double& build_ms) {
    // Looked up by the call's own fields, so a cached call costs no primitive expansion.
    for (const auto& c : cache)
      if (c->mesh == call.mesh && c->primitive == call.primitive &&
          c->vertices == call.mesh->positions.size() && c->indices == call.mesh->indices.size() &&
          c->first_requested == call.first_triangle && c->count_requested == call.triangle_count)
        return c.get();
    std::vector<uint32_t> storage;
    const std::span<const uint32_t> all = drawCallTriangles(call, storage);
    const size_t total = all.size() / 3;
    const size_t first = std::min<size_t>(call.first_triangle, total);
    const size_t count = std::min<size_t>(call.triangle_count, total - first);
    auto c = std::make_unique<Cached>();
    c->mesh = call.mesh;
    c->primitive = call.primitive;
    c->vertices = call.mesh->positions.size();
    c->indices = call.mesh->indices.size();
    c->first_requested = call.first_triangle, c->count_requested = call.triangle_count;
    c->first = first, c->count = count;
    c->list.assign(all.begin() + 3 * first, all.begin() + 3 * (first + count));
    const auto start = std::chrono::steady_clock::now();
    Expected<TriangleBvh> bvh = TriangleBvh::build(call.mesh->positions, c->list);
    if (!bvh) return bvh.status();
    c->bvh = std::move(bvh.value());
    build_ms += msSince(start);
    cache.push_back(std::move(c));
    return cache.back().get();
  }
};

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {}
RayCaster::~RayCaster() = default;
void RayCaster::clearCache() {
  impl_->cache.clear();
}

Status RayCaster::render(const Camera& camera, std::span<const DrawCall> calls,
                         std::span<const RasterLight> lights, const RasterOptions& raster,
                         const RayCastOptions& options, Image& out, RayCastStats* stats) {
  const int width = camera.imageWidth(), height = camera.imageHeight();
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide)
    return Status::errorf("image size {}x{} is outside 1..{}", width, height, kMaxImageSide);
  RayCastStats st;
  std::vector<const Impl::Cached*> bvhs(calls.size());
  std::vector<BvhInstance> instances;
  std::vector<uint32_t> instance_call;
  for (size_t c = 0; c < calls.size(); ++c) {
    if (!calls[c].mesh) return Status::errorf("draw call {} has no mesh", c);
    Expected<const Impl::Cached*> b = impl_->bvhOf(calls[c], st.build_ms);
    if (!b) return b.status().withContext(fmt::format("draw call {}", c));
    bvhs[c] = b.value();
    if (bvhs[c]->bvh.triangleCount() == 0) continue;
    instances.push_back({&bvhs[c]->bvh, calls[c].world, uint32_t(c)});
  }
  Expected<InstanceBvh> tlas = InstanceBvh::build(instances);
  if (!tlas) return tlas.status();
  const auto trace_start = std::chrono::steady_clock::now();

  out = Image(width, height, 4);
  const size_t pixels = size_t(width) * height;
  buffers_.call.assign(pixels, kNoHit);
  buffers_.triangle.assign(pixels, kNoHit);
  const bool reversed = camera.depthRange() == DepthRange::kReversed;
  buffers_.depth.assign(pixels, reversed ? 0.0f : 1.0f);
  const bool perspective = camera.projection() == ProjectionKind::kPerspective;
  const Mat4f view_projection = camera.viewProjectionMatrix();
  const Vec3f eye = camera.eye(), view_dir = camera.direction();
  const uint8_t bg[4] = {
      toByte(raster.background.x), toByte(raster.background.y), toByte(raster.background.z),
      uint8_t(std::lround(std::clamp(raster.background_alpha, 0.0f, 1.0f) * 255))};
  std::vector<ShadeContext> contexts(calls.size());
  for (size_t c = 0; c < calls.size(); ++c) {
    ShadeContext& s = contexts[c];
    s.material = &calls[c].material;
    s.lights = calls[c].lights.empty() ? lights : calls[c].lights;
    s.ambient = raster.ambient;
    s.eye = eye;
    s.view_dir = view_dir;
    s.perspective = perspective;
  }
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  const size_t tiles = size_t(tiles_x) * tiles_y;
  std::vector<uint64_t> tile_hits(tiles, 0), tile_shadow(tiles, 0);
  const InstanceBvh& top = tlas.value();
  parallelFor(tiles, 1, [&](size_t begin, size_t end) {
    std::vector<RasterLight> visible;  // the lights a shaded point sees (shadows), reused
    for (size_t tile = begin; tile < end; ++tile) {
      const int x0 = int(tile % size_t(tiles_x)) * kTile, y0 = int(tile / size_t(tiles_x)) * kTile;
      const int x1 = std::min(width, x0 + kTile), y1 = std::min(height, y0 + kTile);
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const size_t pix = size_t(y) * width + x;
          uint8_t* px = out.at(x, y);
          const Ray ray = camera.pickRay(float(x) + 0.5f, float(y) + 0.5f);
          // The colour of hit h (the rasterizer's shading of its material).
          auto shadeHit = [&](const InstanceHit& h) {
            const uint32_t c = instances[h.instance].id;
            const DrawCall& call = calls[c];
            const TriangleMesh& m = *call.mesh;
            const uint32_t* idx = bvhs[c]->list.data() + 3 * size_t(h.hit.triangle);
            const Vec3f p = ray.at(h.hit.t);
            if (call.material.base_color.w >= 1 && buffers_.call[pix] == kNoHit) {
              // The nearest opaque surface, as a z-buffer keeps it.
              buffers_.call[pix] = c;
              buffers_.triangle[pix] = uint32_t(bvhs[c]->first) + h.hit.triangle;
              const Vec4f clip = view_projection * Vec4f{p.x, p.y, p.z, 1};
              buffers_.depth[pix] = clip.z / clip.w;
            }
            const Vec3f w0 = call.world.applyPoint(m.positions[idx[0]]);
            const Vec3f w1 = call.world.applyPoint(m.positions[idx[1]]);
            const Vec3f w2 = call.world.applyPoint(m.positions[idx[2]]);
            const Vec3f face = normalizeOrZero(cross(w1 - w0, w2 - w0));
            const Vec3f to_eye = perspective ? eye - p : -view_dir;
            const bool front = dot(face, to_eye) >= 0;
            const float b1 = h.hit.u, b2 = h.hit.v, b0 = 1 - b1 - b2;
            const bool smooth = m.normals.size() == m.positions.size();
            const Shading shading = smooth ? call.shading : Shading::kFlat;
            const ShadeContext& sc = contexts[c];
            // The rasterizer's formulas: flat (face normal towards the eye, lit at the centroid),
            // Gouraud (lit per vertex, interpolated), Phong (interpolated normal, turned for
            // back faces, lit at the point).
            auto shadeWith = [&](const ShadeContext& ctx) {
              if (shading == Shading::kFlat) return shadeFlat(ctx, w0, w1, w2);
              if (shading == Shading::kGouraud) {
                const Vec3f wp[3] = {w0, w1, w2};
                Vec3f c3[3];
                for (int k = 0; k < 3; ++k)
                  c3[k] =
                      shade(ctx, wp[k], normalizeOrZero(call.world.applyNormal(m.normals[idx[k]])));
                return c3[0] * b0 + c3[1] * b1 + c3[2] * b2;
              }
              const Vec3f n = call.world.applyNormal(m.normals[idx[0]]) * b0 +
                              call.world.applyNormal(m.normals[idx[1]]) * b1 +
                              call.world.applyNormal(m.normals[idx[2]]) * b2;
              const Vec3f un = normalizeOrZero(n);
              return shade(ctx, p, front ? un : -un);
            };
            Vec3f rgb = shadeWith(sc);
            if (options.shadows && !sc.lights.empty()) {
              // Lit by the lights the point sees (shadow rays leave from just off the surface).
              const Vec3f off = (front ? face : -face) * (1e-4f * std::max(1.0f, length(p - eye)));
              visible.clear();
              for (const RasterLight& l : sc.lights) {
                const bool dir = l.type == LightType::kDirectional;
                const Vec3f to = dir ? -l.direction : l.position - p;
                ++tile_shadow[tile];
                if (!top.occluded({p + off, to}, 0,
                                  dir ? std::numeric_limits<float>::infinity() : 1.0f))
                  visible.push_back(l);
              }
              if (visible.size() != sc.lights.size()) {
                ShadeContext lit = sc;
                lit.lights = visible;
                rgb = shadeWith(lit);
              }
            }
            return rgb;
          };
          // Front to back through transparent surfaces (material alpha < 1), each composited
          // over what lies behind it, up to kMaxLayers; opaque scenes take one ray.
          InstanceHit h = top.intersect(ray, 0);
          if (h.instance == kNoHit) {
            std::copy(bg, bg + 4, px);
            continue;
          }
          ++tile_hits[tile];
          Vec3f rgb{0, 0, 0};
          float transmit = 1;
          for (int layer = 0;; ++layer) {
            const float alpha =
                std::clamp(calls[instances[h.instance].id].material.base_color.w, 0.0f, 1.0f);
            rgb = rgb + shadeHit(h) * (transmit * alpha);
            transmit *= 1 - alpha;
            if (alpha >= 1 || layer + 1 == kMaxLayers) break;
            h = top.intersect(ray, std::nextafter(h.hit.t, std::numeric_limits<float>::infinity()));
            if (h.instance == kNoHit) {
              rgb = rgb + raster.background * transmit;
              break;
            }
          }
          px[0] = toByte(rgb.x), px[1] = toByte(rgb.y), px[2] = toByte(rgb.z), px[3] = 255;
        }
    }
  });
  st.trace_ms = msSince(trace_start);
  st.rays = pixels;
  for (size_t t = 0; t < tiles; ++t) st.hits += tile_hits[t], st.rays += tile_shadow[t];
  if (stats) *stats = st;
  return Status::ok();
}

}  // namespace tessera
