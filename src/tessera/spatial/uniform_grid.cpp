// Uniform grid and its 3D-DDA — seed 000 "Optimization structures"; Amanatides and Woo (1987).
// See uniform_grid.h.
#include "tessera/spatial/uniform_grid.h"

#include <algorithm>
#include <cmath>

namespace tessera {

namespace {

constexpr float kRelativeBuildPad = 1.0f / 4096;  // 2⁻¹² of the largest extent
constexpr float kAbsoluteBuildPadUlps = 64;       // and 64 ε of the largest |coordinate|

// Cell counts near n / items_per_cell with near-cubic cells (uniform_grid.h "Resolution").
Vec3i targetResolution(const Vec3d& ext, size_t n, const UniformGridOptions& o) {
  const double target =
      std::clamp(std::ceil(double(n) / double(o.items_per_cell)), 1.0, double(o.max_cells));
  bool active[3] = {ext.x > 0, ext.y > 0, ext.z > 0};
  double side = 0;
  for (int iteration = 0; iteration < 3; ++iteration) {
    int k = 0;
    double product = 1;
    for (int a = 0; a < 3; ++a)
      if (active[a]) ++k, product *= ext[a];
    if (k == 0) return {1, 1, 1};
    side = std::pow(product / target, 1.0 / k);
    bool changed = false;
    for (int a = 0; a < 3; ++a)
      if (active[a] && ext[a] < side) active[a] = false, changed = true;
    if (!changed) break;
  }
  Vec3i dims{1, 1, 1};
  for (int a = 0; a < 3; ++a)
    if (active[a] && side > 0)
      dims[a] = int(std::clamp(std::round(ext[a] / side), 1.0, double(o.max_cells)));
  return dims;
}

uint64_t product(const Vec3i& d) {
  return uint64_t(d.x) * uint64_t(d.y) * uint64_t(d.z);
}

void halveLargest(Vec3i& d) {
  const int a = d.x >= d.y && d.x >= d.z ? 0 : (d.y >= d.z ? 1 : 2);
  d[a] = (d[a] + 1) / 2;
}

}  // namespace

Expected<UniformGrid> UniformGrid::build(const TriangleMesh& mesh,
                                         const UniformGridOptions& options) {
  Expected<MeshItems> items = meshItems(mesh, "uniform grid");
  if (!items) return items.status();
  return make(std::move(items->boxes), std::move(items->triangles), options);
}

Expected<UniformGrid> UniformGrid::build(std::span<const Aabb> boxes,
                                         const UniformGridOptions& options) {
  if (boxes.size() > kMaxSpatialItems)
    return Status::errorf("uniform grid: {} boxes, at most {} are supported", boxes.size(),
                          kMaxSpatialItems);
  return make(std::vector<Aabb>(boxes.begin(), boxes.end()), {}, options);
}

int UniformGrid::cellCoordinate(float v, int a) const {
  const float f = (v - bounds_.min[a]) * inv_cell_size_[a];
  if (!(f >= 0)) return 0;  // below, or NaN
  if (f >= float(dims_[a])) return dims_[a] - 1;
  return std::min(int(f), dims_[a] - 1);
}

std::span<const uint32_t> UniformGrid::cell(int x, int y, int z) const {
  const size_t c = cellIndex(x, y, z);
  return {refs_.data() + offsets_[c], offsets_[c + 1] - offsets_[c]};
}

Expected<UniformGrid> UniformGrid::make(std::vector<Aabb> boxes, std::vector<Triangle3> triangles,
                                        const UniformGridOptions& o) {
  if (!(o.items_per_cell > 0) || !std::isfinite(o.items_per_cell))
    return Status::errorf("uniform grid: items_per_cell must be positive and finite, got {}",
                          o.items_per_cell);
  if (o.max_cells == 0) return Status::errorf("uniform grid: max_cells must be ≥ 1, got 0");
  if (!(o.max_duplication >= 1))
    return Status::errorf("uniform grid: max_duplication must be ≥ 1, got {}", o.max_duplication);

  UniformGrid grid;
  grid.boxes_ = std::move(boxes);
  grid.triangles_ = std::move(triangles);
  std::vector<uint32_t> ids;
  for (size_t i = 0; i < grid.boxes_.size(); ++i)
    if (isStorable(grid.boxes_[i])) {
      ids.push_back(uint32_t(i));
      grid.bounds_.extend(grid.boxes_[i]);
    }
  grid.skipped_ = grid.boxes_.size() - ids.size();
  if (ids.empty()) return grid;

  const Vec3f ext = grid.bounds_.extent();
  grid.scene_abs_ = detail::maxAbsCoordinate(grid.bounds_);
  grid.build_pad_ =
      std::max(kRelativeBuildPad * maxComponent(ext),
               kAbsoluteBuildPadUlps * std::numeric_limits<float>::epsilon() * grid.scene_abs_);
  const uint64_t stored = ids.size();
  const uint64_t budget = std::max<uint64_t>(
      stored, uint64_t(std::min(double(o.max_duplication) * double(stored), double(UINT32_MAX))));

  // In double: the extent of finite coordinates can exceed the largest float.
  const Vec3d ext_d = vecCast<double>(grid.bounds_.max) - vecCast<double>(grid.bounds_.min);
  grid.dims_ = targetResolution(ext_d, ids.size(), o);
  while (product(grid.dims_) > o.max_cells) halveLargest(grid.dims_);
  // The index range of an item's grown box, per axis.
  const auto range = [&](const Aabb& b, int lo[3], int hi[3]) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = grid.cellCoordinate(b.min[a] - grid.build_pad_, a);
      hi[a] = grid.cellCoordinate(b.max[a] + grid.build_pad_, a);
    }
  };
  for (;;) {
    for (int a = 0; a < 3; ++a) {
      grid.cell_size_[a] = ext[a] / float(grid.dims_[a]);
      grid.inv_cell_size_[a] = ext[a] > 0 ? float(grid.dims_[a]) / ext[a] : 0.0f;
    }
    uint64_t references = 0;
    for (uint32_t id : ids) {
      int lo[3], hi[3];
      range(grid.boxes_[id], lo, hi);
      references +=
          uint64_t(hi[0] - lo[0] + 1) * uint64_t(hi[1] - lo[1] + 1) * uint64_t(hi[2] - lo[2] + 1);
    }
    if (references <= budget || product(grid.dims_) == 1) break;
    halveLargest(grid.dims_);
  }

  // Counting sort into compressed rows; ids ascend, so every cell's list does.
  grid.offsets_.assign(product(grid.dims_) + 1, 0);
  const auto forEachCell = [&](uint32_t id, auto&& f) {
    int lo[3], hi[3];
    range(grid.boxes_[id], lo, hi);
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) f(grid.cellIndex(x, y, z));
  };
  for (uint32_t id : ids) forEachCell(id, [&](size_t c) { ++grid.offsets_[c + 1]; });
  for (size_t c = 1; c < grid.offsets_.size(); ++c) grid.offsets_[c] += grid.offsets_[c - 1];
  grid.refs_.resize(grid.offsets_.back());
  std::vector<uint32_t> fill(grid.offsets_.begin(), grid.offsets_.end() - 1);
  for (uint32_t id : ids) forEachCell(id, [&](size_t c) { grid.refs_[fill[c]++] = id; });
  return grid;
}

void UniformGrid::overlapping(const Aabb& query, std::vector<uint32_t>& out) const {
  out.clear();
  if (offsets_.empty() || !query.overlaps(bounds_)) return;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = cellCoordinate(query.min[a], a);
    hi[a] = cellCoordinate(query.max[a], a);
  }
  for (int z = lo[2]; z <= hi[2]; ++z)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int x = lo[0]; x <= hi[0]; ++x)
        for (uint32_t id : cell(x, y, z))
          if (boxes_[id].overlaps(query)) out.push_back(id);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

std::vector<uint32_t> UniformGrid::overlapping(const Aabb& query) const {
  std::vector<uint32_t> out;
  overlapping(query, out);
  return out;
}

// Amanatides–Woo over [t0, t1]: `visit(items, exit)` gets each cell's items and the t where
// the ray leaves the cell, nearest cell first, and returns true to stop. The next boundary's t
// on each axis is recomputed from the boundary's coordinate min + i · size (no accumulated
// tMax += tDelta), so it is within rounding of the exact crossing however long the walk.
template <typename Visit>
void UniformGrid::walk(const detail::PaddedRay& r, float t0, float t1, Visit&& visit) const {
  int cell_at[3], step[3];
  float next[3];
  for (int a = 0; a < 3; ++a) {
    cell_at[a] = cellCoordinate(r.origin[a] + r.direction[a] * t0, a);
    step[a] = r.direction[a] > 0 ? 1 : (r.direction[a] < 0 ? -1 : 0);
  }
  // t of the boundary to the next cell along axis a; +∞ when the ray leaves the grid there.
  const auto boundary = [&](int a) {
    const int n = cell_at[a] + step[a];
    if (step[a] == 0 || n < 0 || n >= dims_[a]) return std::numeric_limits<float>::infinity();
    const int b = step[a] > 0 ? n : cell_at[a];
    return (bounds_.min[a] + float(b) * cell_size_[a] - r.origin[a]) * r.inv_direction[a];
  };
  for (int a = 0; a < 3; ++a) next[a] = boundary(a);
  // Each step moves one axis one cell towards its end: at most Σ (dims − 1) steps.
  const size_t limit = size_t(dims_.x) + size_t(dims_.y) + size_t(dims_.z);
  for (size_t i = 0; i < limit; ++i) {
    const float exit = std::min({next[0], next[1], next[2], t1});
    if (visit(cell(cell_at[0], cell_at[1], cell_at[2]), exit) || exit >= t1) return;
    const int a = next[0] <= next[1] && next[0] <= next[2] ? 0 : (next[1] <= next[2] ? 1 : 2);
    cell_at[a] += step[a];
    next[a] = boundary(a);
  }
}

std::optional<MeshHit> UniformGrid::closestHit(const Ray& ray, float t_max) const {
  TESSERA_ASSERT(offsets_.empty() || hasTriangles(), "UniformGrid::closestHit on a grid of boxes");
  detail::PaddedRay r;
  float t0, t1;
  if (offsets_.empty() || !hasTriangles() || !detail::padRay(ray, t_max, scene_abs_, r) ||
      !detail::clipPadded(r, bounds_.min, bounds_.max, t0, t1))
    return std::nullopt;
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  std::optional<MeshHit> best;
  walk(r, t0, t1, [&](std::span<const uint32_t> items, float exit) {
    for (uint32_t id : items)
      detail::offerStoredTriangle(r, line, triangles_[id], boxes_[id], id, best);
    return best && best->t <= exit;  // the hit lies in a cell walked so far
  });
  return best;
}

bool UniformGrid::anyHit(const Ray& ray, float t_max) const {
  TESSERA_ASSERT(offsets_.empty() || hasTriangles(), "UniformGrid::anyHit on a grid of boxes");
  detail::PaddedRay r;
  float t0, t1;
  if (offsets_.empty() || !hasTriangles() || !detail::padRay(ray, t_max, scene_abs_, r) ||
      !detail::clipPadded(r, bounds_.min, bounds_.max, t0, t1))
    return false;
  const LinearT<float> line = detail::rayLinear(ray, t_max);
  bool hit = false;
  walk(r, t0, t1, [&](std::span<const uint32_t> items, float) {
    for (uint32_t id : items)
      if (detail::testStoredTriangle(r, line, triangles_[id], boxes_[id])) return hit = true;
    return false;
  });
  return hit;
}

}  // namespace tessera
