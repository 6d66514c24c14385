// Picking through the scene's bounding volumes, then the mesh BVHs — seed 002 §8. See pick.h.
#include "tessera/scene/pick.h"

#include <algorithm>
#include <cmath>

namespace tessera {

namespace {

bool raySphere(const Ray& r, const Sphere& s, float t_max) {
  // Unit direction: the closest approach of the ray to the centre.
  const Vec3f oc = s.center - r.origin;
  const float along = dot(oc, r.direction);
  const float d2 = lengthSquared(oc) - along * along;
  const float r2 = s.radius * s.radius * 1.0001f + 1e-12f;
  if (d2 > r2) return false;
  const float half = std::sqrt(std::max(0.0f, r2 - d2));
  return along + half >= 0 && along - half <= t_max;
}

bool rayBox(const Ray& r, const Aabb& b, float t_max) {
  float t0 = 0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    const float d = r.direction[a];
    if (d == 0) {
      if (r.origin[a] < b.min[a] || r.origin[a] > b.max[a]) return false;
      continue;
    }
    float n = (b.min[a] - r.origin[a]) / d, f = (b.max[a] - r.origin[a]) / d;
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f * 1.0000005f);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

struct ScenePicker::Impl {
  std::vector<std::unique_ptr<TriangleBvh>> bvh;  // by mesh handle index
  std::vector<const TriangleMesh*> built_for;

  Expected<const TriangleBvh*> bvhOf(const Scene& scene, MeshHandle h) {
    if (bvh.size() <= h.index) bvh.resize(h.index + 1), built_for.resize(h.index + 1, nullptr);
    const TriangleMesh& m = scene.mesh(h).mesh;
    if (!bvh[h.index] || built_for[h.index] != &m) {
      Expected<TriangleBvh> b = TriangleBvh::build(m);
      if (!b) return b.status().withContext(fmt::format("mesh {}", h.index));
      bvh[h.index] = std::make_unique<TriangleBvh>(std::move(b.value()));
      built_for[h.index] = &m;
    }
    return bvh[h.index].get();
  }
};

ScenePicker::ScenePicker() : impl_(std::make_unique<Impl>()) {}
ScenePicker::~ScenePicker() = default;
ScenePicker::ScenePicker(ScenePicker&&) noexcept = default;
ScenePicker& ScenePicker::operator=(ScenePicker&&) noexcept = default;
void ScenePicker::clearCache() {
  impl_->bvh.clear(), impl_->built_for.clear();
}

Expected<std::vector<PickHit>> ScenePicker::pick(const Scene& scene, const Ray& ray_in,
                                                 const PickOptions& options, PickStats* stats) {
  const float len = length(ray_in.direction);
  if (!(len > 0) || !std::isfinite(len) || !std::isfinite(ray_in.origin.x) ||
      !std::isfinite(ray_in.origin.y) || !std::isfinite(ray_in.origin.z))
    return Status::error("pick: the ray needs a finite origin and a non-zero finite direction");
  const Ray ray{ray_in.origin, ray_in.direction * (1.0f / len)};
  PickStats st;
  std::vector<PickHit> hits;
  const SceneArrays a = scene.arrays();
  float t_max = options.max_distance;
  std::vector<RayHit> leaf_hits;
  // Pre-order slots; a node whose bounds the ray misses is skipped with its subtree. Switch and
  // LOD nodes descend into their active child only.
  std::vector<uint32_t> stack;
  if (a.size() > 0) stack.push_back(0);
  while (!stack.empty()) {
    const uint32_t s = stack.back();
    stack.pop_back();
    ++st.nodes_tested;
    const Sphere& sphere = a.world_sphere[s];
    if (sphere.isEmpty() || !raySphere(ray, sphere, t_max) || !rayBox(ray, a.world_box[s], t_max))
      continue;
    const NodeKind kind = a.kind[s];
    if (kind == NodeKind::kGeometry) {
      const NodeId id = a.id[s];
      const MeshHandle mh = scene.meshOf(id);
      if (!mh.valid()) continue;
      Expected<const TriangleBvh*> b = impl_->bvhOf(scene, mh);
      if (!b) return b.status();
      ++st.leaves_cast;
      const Transform& w = a.world[s];
      const Transform inv = w.inverse();
      const Ray local{inv.applyPoint(ray.origin), inv.applyVector(ray.direction)};
      // t along the local ray equals t along the world ray (same parameter), and the world
      // direction is unit, so t is the world distance.
      leaf_hits.clear();
      if (options.all) {
        b.value()->intersectAll(local, 0, t_max, leaf_hits);
      } else {
        const RayHit h = b.value()->intersect(local, 0, t_max);
        if (h.hit()) leaf_hits.push_back(h);
      }
      const TriangleMesh& m = scene.mesh(mh).mesh;
      for (const RayHit& h : leaf_hits) {
        PickHit p;
        p.distance = h.t;
        p.point = ray.at(h.t);
        p.barycentric = {1 - h.u - h.v, h.u, h.v};
        p.node = id;
        p.triangle = h.triangle;
        const uint32_t* idx = m.indices.data() + 3 * size_t(h.triangle);
        Vec3f n;
        if (m.normals.size() == m.positions.size())
          n = m.normals[idx[0]] * p.barycentric.x + m.normals[idx[1]] * p.barycentric.y +
              m.normals[idx[2]] * p.barycentric.z;
        else
          n = cross(m.positions[idx[1]] - m.positions[idx[0]],
                    m.positions[idx[2]] - m.positions[idx[0]]);
        n = w.applyNormal(n);
        const float nl = length(n);
        n = nl > 0 ? n * (1.0f / nl) : Vec3f{0, 0, 0};
        if (dot(n, ray.direction) > 0) n = -n;
        p.normal = n;
        if (m.uvs.size() == m.positions.size())
          p.uv = m.uvs[idx[0]] * p.barycentric.x + m.uvs[idx[1]] * p.barycentric.y +
                 m.uvs[idx[2]] * p.barycentric.z;
        hits.push_back(p);
      }
      if (!options.all && !leaf_hits.empty()) t_max = std::min(t_max, leaf_hits[0].t);
      continue;
    }
    // Children: slots s+1 … in pre-order, each followed by its subtree; pushed, then reversed
    // in place so they are visited in order.
    const uint32_t end = s + a.subtree_size[s];
    if (kind == NodeKind::kSwitch || kind == NodeKind::kLod) {
      uint32_t k = 0, c = s + 1;
      for (; c < end && k < a.active_child[s]; c += a.subtree_size[c]) ++k;
      if (a.active_child[s] != kNoSlot && c < end) stack.push_back(c);
      continue;
    }
    const size_t mark = stack.size();
    for (uint32_t c = s + 1; c < end; c += a.subtree_size[c]) stack.push_back(c);
    std::reverse(stack.begin() + std::ptrdiff_t(mark), stack.end());
  }
  std::sort(hits.begin(), hits.end(), [](const PickHit& x, const PickHit& y) {
    if (x.distance != y.distance) return x.distance < y.distance;
    if (x.node != y.node) return x.node < y.node;
    return x.triangle < y.triangle;
  });
  if (!options.all && hits.size() > 1) hits.resize(1);
  if (stats) *stats = st;
  return hits;
}

Expected<std::vector<PickHit>> ScenePicker::pick(const Scene& scene, const Camera& camera, int x,
                                                 int y, const PickOptions& options,
                                                 PickStats* stats) {
  if (x < 0 || y < 0 || x >= camera.imageWidth() || y >= camera.imageHeight())
    return Status::errorf("pick: pixel ({}, {}) is outside the {}x{} image", x, y,
                          camera.imageWidth(), camera.imageHeight());
  return pick(scene, camera.pickRay(float(x) + 0.5f, float(y) + 0.5f), options, stats);
}

Expected<std::vector<PickHit>> pick(const Scene& scene, const Ray& ray,
                                    const PickOptions& options) {
  ScenePicker p;
  return p.pick(scene, ray, options);
}

Expected<std::vector<PickHit>> pick(const Scene& scene, const Camera& camera, int x, int y,
                                    const PickOptions& options) {
  ScenePicker p;
  return p.pick(scene, camera, x, y, options);
}

}  // namespace tessera
