// P-quadtree construction (seed 001 §4.2, §4.3), LOD selection in parallel and by recursive
// traversal (§5.1, §6 "tree traversing on CPU"), triangulation with moved edge vertices (§5.2).
// See pquadtree.h for the definitions and the proofs the code relies on.
#include "tessera/lod/pquadtree.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <numeric>

#include "tessera/core/parallel.h"

namespace tessera {

namespace {

constexpr double kPi = std::numbers::pi;

// Fan ring positions 1 … 8 relative to the centre, in units of half a node side (header).
constexpr int kRingU[9] = {0, 0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kRingV[9] = {0, -1, -1, 0, 1, 1, 1, 0, -1};

float roundUp(double x) {
  float f = float(x);
  if (double(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

Vec3d toD(const Vec3f& v) {
  return {v.x, v.y, v.z};
}

// The selection test (header), square-root free: error = 0, or error ≤ κD and (|eye − c|² ≥
// 4D² or (error/κ + r)² ≤ |eye − c|²). Bitwise ors and ands keep it branch-free.
struct TestConstants {
  Vec3d eye;
  double inv_kappa = 0, max_error = 0, far2 = 0;
  TestConstants(const LodView& v, double dmax)
      : eye(v.eye), inv_kappa(1 / v.kappa), max_error(v.kappa * dmax), far2(4 * dmax * dmax) {}
};
inline bool passesTest(const Vec4f& s, float error, const TestConstants& k) {
  const double e = error;
  const double dx = k.eye.x - double(s.x), dy = k.eye.y - double(s.y), dz = k.eye.z - double(s.z);
  const double d2 = dx * dx + dy * dy + dz * dz;
  const double a = e * k.inv_kappa + double(s.w);
  return (e == 0) | ((e <= k.max_error) & ((d2 >= k.far2) | (a * a <= d2)));
}

// α + β + θ < π/2 as cos θ > sin(α + β) = sin α cos β + cos α sin β with α + β < π/2, where
// sin β = r/|v|, cos β = √(|v|² − r²)/|v|, cos θ = a·v/|v| (all multiplied through by |v|).
inline bool coneBackFacing(const Vec4f& s, const Vec4f& cone, const Vec2f& sc, const Vec3d& eye) {
  const double vx = double(s.x) - eye.x, vy = double(s.y) - eye.y, vz = double(s.z) - eye.z;
  const double d2 = vx * vx + vy * vy + vz * vz, r = s.w;
  if (!(d2 > r * r)) return false;  // the eye is inside the sphere
  const double q = std::sqrt(d2 - r * r);
  const double sin_a = sc.x, cos_a = sc.y;
  if (!(cos_a * q > sin_a * r)) return false;  // α + β ≥ π/2
  const double axis_dot_v = double(cone.x) * vx + double(cone.y) * vy + double(cone.z) * vz;
  return axis_dot_v > sin_a * q + cos_a * r;
}

// Morton order inside a level block: i in the even bits, j in the odd ones (i, j < 2^16).
inline uint32_t spreadBits(uint32_t x) {
  x &= 0xffff;
  x = (x | (x << 8)) & 0x00ff00ff;
  x = (x | (x << 4)) & 0x0f0f0f0f;
  x = (x | (x << 2)) & 0x33333333;
  x = (x | (x << 1)) & 0x55555555;
  return x;
}
inline uint32_t morton(uint32_t i, uint32_t j) {
  return spreadBits(i) | (spreadBits(j) << 1);
}

// Bits set in a byte (the portable -O2 build has no popcnt instruction).
constexpr std::array<uint8_t, 256> kBitCount = [] {
  std::array<uint8_t, 256> t{};
  for (int i = 0; i < 256; ++i)
    t[size_t(i)] = uint8_t((i & 1) + (i >> 1 & 1) + (i >> 2 & 1) + (i >> 3 & 1) + (i >> 4 & 1) +
                           (i >> 5 & 1) + (i >> 6 & 1) + (i >> 7 & 1));
  return t;
}();

// The two children (a + 2b) of a node touching its side `facing`; the second is the first plus
// kNephewStep[facing].
constexpr uint32_t kSideChildren[4][2] = {{0, 1}, {1, 3}, {2, 3}, {0, 2}};
constexpr uint32_t kNephewStep[4] = {1, 2, 1, 2};

// Union-find with the smallest id as representative.
uint32_t findRoot(std::vector<uint32_t>& p, uint32_t x) {
  while (p[x] != x) {
    p[x] = p[p[x]];
    x = p[x];
  }
  return x;
}
void unite(std::vector<uint32_t>& p, uint32_t a, uint32_t b) {
  a = findRoot(p, a);
  b = findRoot(p, b);
  if (a < b)
    p[b] = a;
  else if (b < a)
    p[a] = b;
}

// Barycentric interpolation of a fan triangle at parameter point (x, y): the triangle's
// parameter vertices q0 q1 q2 (integers, in half-node units) and positions P0 P1 P2. Written as
// P0 + w1 (P1 − P0) + w2 (P2 − P0), so a constant coordinate interpolates exactly.
Vec3d interpolate(double x, double y, int r0, int r1, int r2, const Vec3d P[9]) {
  const double ax = kRingU[r1] - kRingU[r0], ay = kRingV[r1] - kRingV[r0];
  const double bx = kRingU[r2] - kRingU[r0], by = kRingV[r2] - kRingV[r0];
  const double px = x - kRingU[r0], py = y - kRingV[r0];
  const double det = ax * by - ay * bx;
  const double w1 = (px * by - py * bx) / det, w2 = (ax * py - ay * px) / det;
  return P[r0] + (P[r1] - P[r0]) * w1 + (P[r2] - P[r0]) * w2;
}

}  // namespace

// ---- Views ----

Expected<LodView> makeLodView(const Vec3d& eye, double fov_y_radians, int image_height,
                              double pixel_error, bool cone_cull) {
  if (!std::isfinite(eye.x) || !std::isfinite(eye.y) || !std::isfinite(eye.z))
    return Status::error("LOD view: the eye is not finite");
  if (!(fov_y_radians > 0 && fov_y_radians < kPi))
    return Status::errorf("LOD view: field of view {} rad is not in (0, π)", fov_y_radians);
  if (image_height < 1) return Status::errorf("LOD view: image height {} < 1", image_height);
  if (!(pixel_error > 0) || !std::isfinite(pixel_error))
    return Status::errorf("LOD view: pixel error {} must be positive", pixel_error);
  return LodView{eye, pixel_error * 2 * std::tan(fov_y_radians / 2) / image_height, cone_cull};
}

// ---- Topology of the node array ----

uint32_t PQuadtree::node(int chart, int level, int i, int j) const {
  if (chart < 0 || size_t(chart) >= charts_.size() || level < 0 ||
      level >= charts_[size_t(chart)].levels)
    return kNoNode;
  const int n = 1 << level;
  if (i < 0 || j < 0 || i >= n || j >= n) return kNoNode;
  return level_offset_[size_t(level) * charts_.size() + size_t(chart)] +
         morton(uint32_t(i), uint32_t(j));
}

uint32_t PQuadtree::computeNeighbour(uint32_t n, int side, int* facing) const {
  const NodeCoord& c = coord_[n];
  const int count = 1 << c.level;
  int i = c.i, j = c.j;
  switch (side) {
    case kSideBottom:
      --j;
      break;
    case kSideRight:
      ++i;
      break;
    case kSideTop:
      ++j;
      break;
    default:
      --i;
      break;
  }
  if (i >= 0 && j >= 0 && i < count && j < count) {
    *facing = (side + 2) & 3;
    return node(c.chart, c.level, i, j);
  }
  const ChartLink& link = charts_[c.chart].links[size_t(side)];
  *facing = 0;
  if (!link.linked()) return kNoNode;
  // Index along the side: t runs along +u on bottom/top, along +v on right/left.
  const int k = side == kSideBottom || side == kSideTop ? c.i : c.j;
  const int k2 = link.reversed ? count - 1 - k : k;
  int i2 = 0, j2 = 0;
  switch (link.side) {
    case kSideBottom:
      i2 = k2, j2 = 0;
      break;
    case kSideRight:
      i2 = count - 1, j2 = k2;
      break;
    case kSideTop:
      i2 = k2, j2 = count - 1;
      break;
    default:
      i2 = 0, j2 = k2;
      break;
  }
  *facing = link.side;
  return node(link.chart, c.level, i2, j2);
}

uint32_t PQuadtree::neighbour(uint32_t n, int side, int* facing) const {
  int f = 0;
  const uint32_t m = computeNeighbour(n, side, &f);
  if (facing) *facing = f;
  return m;
}

std::array<uint32_t, 2> PQuadtree::nephews(uint32_t n, int side) const {
  const uint32_t first = nephew_[4 * size_t(n) + size_t(side)];
  if (first == kNoNode) return {kNoNode, kNoNode};
  return {first, first + kNephewStep[(facing_[n] >> (2 * side)) & 3]};
}

bool PQuadtree::passes(uint32_t n, const LodView& view) const {
  return passesTest(sphere_[n], error_[n], TestConstants(view, distance_limit_));
}

double PQuadtree::allowedError(uint32_t n, const LodView& view) const {
  const Vec4f& s = sphere_[n];
  const double dx = view.eye.x - double(s.x), dy = view.eye.y - double(s.y),
               dz = view.eye.z - double(s.z);
  double d = std::sqrt(dx * dx + dy * dy + dz * dz) - double(s.w);
  d = d > 0 ? (d < distance_limit_ ? d : distance_limit_) : 0;
  return view.kappa * d;
}

bool PQuadtree::backFacing(uint32_t n, const Vec3d& eye) const {
  return coneBackFacing(sphere_[n], cone_[n], cone_sin_cos_[n], eye);
}

// ---- Construction ----

Expected<PQuadtree> PQuadtree::build(GeometryImage image) {
  TESSERA_TRY(validateGeometryImage(image));
  if (image.links.empty()) image.links.assign(image.charts.size(), {});
  PQuadtree t;
  const size_t nc = image.charts.size();
  t.charts_.resize(nc);
  uint32_t base = 0;
  for (size_t c = 0; c < nc; ++c) {
    ChartInfo& ch = t.charts_[c];
    ch.size = image.charts[c].size;
    ch.levels = std::countr_zero(uint32_t(ch.size - 1));
    ch.base = base;
    ch.links = image.links[c];
    base += uint32_t(ch.size) * uint32_t(ch.size);
    t.levels_ = std::max(t.levels_, ch.levels);
  }
  const size_t samples = base;

  // Samples, flat over the charts.
  t.samples_.resize(samples);
  for (size_t c = 0; c < nc; ++c) {
    Chart& ch = image.charts[c];
    if (ch.normals.empty()) computeChartNormals(ch);
    for (size_t i = 0; i < ch.positions.size(); ++i)
      t.samples_[t.charts_[c].base + i] = {ch.positions[i], ch.normals[i]};
    ch = Chart{};  // free as we go
  }

  // One surface point per class of samples joined by links (the lowest id represents it).
  t.canonical_.resize(samples);
  std::iota(t.canonical_.begin(), t.canonical_.end(), 0u);
  auto sideSample = [&](size_t c, int side, int k) {
    const ChartInfo& ch = t.charts_[c];
    const int n = ch.size;
    int u = 0, v = 0;
    switch (side) {
      case kSideBottom:
        u = k, v = 0;
        break;
      case kSideRight:
        u = n - 1, v = k;
        break;
      case kSideTop:
        u = k, v = n - 1;
        break;
      default:
        u = 0, v = k;
        break;
    }
    return ch.base + uint32_t(v) * uint32_t(n) + uint32_t(u);
  };
  for (size_t c = 0; c < nc; ++c)
    for (int e = 0; e < 4; ++e) {
      const ChartLink& l = t.charts_[c].links[size_t(e)];
      if (!l.linked()) continue;
      const int n = t.charts_[c].size;
      for (int k = 0; k < n; ++k)
        unite(t.canonical_, sideSample(c, e, k),
              sideSample(size_t(l.chart), l.side, l.reversed ? n - 1 - k : k));
    }
  {
    std::vector<uint8_t> shared(samples, 0);
    for (uint32_t s = 0; s < samples; ++s) {
      const uint32_t r = findRoot(t.canonical_, s);
      t.canonical_[s] = r;
      if (r != s) {
        shared[r] = 1;
        t.samples_[r].normal += t.samples_[s].normal;
      }
    }
    for (uint32_t s = 0; s < samples; ++s)
      if (shared[s]) t.samples_[s].normal = normalize(t.samples_[s].normal);
    for (uint32_t s = 0; s < samples; ++s) {
      const uint32_t r = t.canonical_[s];
      if (r != s) {
        t.samples_[s] = t.samples_[r];
      }
    }
  }

  // The LOD atlas layout: level-major, chart by chart inside a level, row-major inside a chart.
  t.level_begin_.assign(size_t(t.levels_) + 1, 0);
  t.level_offset_.assign(size_t(t.levels_) * nc, kNoNode);
  uint64_t count = 0;
  for (int l = 0; l < t.levels_; ++l) {
    t.level_begin_[size_t(l)] = uint32_t(count);
    for (size_t c = 0; c < nc; ++c)
      if (t.charts_[c].levels > l) {
        t.level_offset_[size_t(l) * nc + c] = uint32_t(count);
        count += uint64_t(1) << (2 * l);
      }
  }
  TESSERA_ASSERT(count < kNoNode, "P-quadtree: too many nodes");  // bounded by kMaxAtlasSamples
  t.level_begin_[size_t(t.levels_)] = uint32_t(count);
  const size_t nodes = size_t(count);
  t.sphere_.resize(nodes);
  t.error_.resize(nodes);
  t.cone_.resize(nodes);
  t.cone_sin_cos_.resize(nodes);
  t.parent_.resize(nodes);
  t.coord_.resize(nodes);
  t.leaf_.resize(nodes);
  t.first_child_.resize(nodes);
  t.border_.resize(nodes);
  t.centre_.resize(nodes);
  t.fan_offset_.assign(size_t(t.levels_) * nc, {});
  for (int l = 0; l < t.levels_; ++l)
    for (size_t c = 0; c < nc; ++c) {
      const uint32_t off = t.level_offset_[size_t(l) * nc + c];
      if (off == kNoNode) continue;
      const int side = 1 << l;
      const bool leaf = l == t.charts_[c].levels - 1;
      const int32_t half = int32_t(1) << (t.charts_[c].levels - 1 - l);
      const int32_t stride = t.charts_[c].size;
      for (int r = 0; r < 9; ++r)
        t.fan_offset_[size_t(l) * nc + c][size_t(r)] = (kRingV[r] * stride + kRingU[r]) * half;
      for (int j = 0; j < side; ++j)
        for (int i = 0; i < side; ++i) {
          const uint32_t m = morton(uint32_t(i), uint32_t(j));
          const uint32_t id = off + m;
          t.coord_[id] = {uint16_t(c), uint8_t(l), 0, uint16_t(i), uint16_t(j)};
          t.leaf_[id] = leaf;
          t.border_[id] = uint8_t((j == 0) << kSideBottom | (i == side - 1) << kSideRight |
                                  (j == side - 1) << kSideTop | (i == 0) << kSideLeft);
          t.centre_[id] = t.charts_[c].base + uint32_t((2 * j + 1) * half) * uint32_t(stride) +
                          uint32_t((2 * i + 1) * half);
          t.parent_[id] = l == 0 ? kNoNode : t.level_offset_[size_t(l - 1) * nc + c] + (m >> 2);
          t.first_child_[id] = leaf ? kNoNode : t.level_offset_[size_t(l + 1) * nc + c] + 4 * m;
        }
    }
  t.nephew_.resize(4 * nodes);
  t.facing_.resize(nodes);
  parallelFor(nodes, 4096, [&](size_t b, size_t e) {
    for (size_t id = b; id < e; ++id) {
      uint8_t packed = 0;
      for (int side = 0; side < 4; ++side) {
        int facing = 0;
        const uint32_t m = t.computeNeighbour(uint32_t(id), side, &facing);
        t.nephew_[4 * id + size_t(side)] = m == kNoNode || t.first_child_[m] == kNoNode
                                               ? kNoNode
                                               : t.first_child_[m] + kSideChildren[facing][0];
        packed |= uint8_t(facing << (2 * side));
      }
      t.facing_[id] = packed;
    }
  });

  // Atlas radius R: the nesting margin δ and the distance limit D of the header.
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const SampleData& q : t.samples_) {
    lo = min(lo, toD(q.position));
    hi = max(hi, toD(q.position));
  }
  const Vec3d mid = (lo + hi) * 0.5;
  double atlas_r = 0;
  for (const SampleData& q : t.samples_) atlas_r = std::max(atlas_r, length(toD(q.position) - mid));
  const double margin = std::ldexp(atlas_r, -24);
  t.distance_limit_ = std::ldexp(atlas_r, 20);

  // Each node's own error, radius and normal cone from its samples (parallel; big nodes split
  // their rows too — a max does not depend on the order).
  std::vector<float> own_radius(nodes);
  std::atomic<uint32_t> degenerate_leaf_chart{kNoNode};
  parallelFor(nodes, 64, [&](size_t begin, size_t end) {
    for (size_t id = begin; id < end; ++id) {
      const NodeCoord& c = t.coord_[id];
      const ChartInfo& ch = t.charts_[c.chart];
      const int half = 1 << (ch.levels - 1 - c.level);
      const int s = 2 * half;
      const int u0 = c.i * s, v0 = c.j * s;
      const std::array<uint32_t, 9> fan = t.fanSamples(uint32_t(id));
      Vec3d P[9];
      for (int r = 0; r < 9; ++r) P[r] = toD(t.samples_[fan[size_t(r)]].position);
      bool degenerate = false;
      for (int a = 0; a < 9; ++a)
        for (int b = a + 1; b < 9; ++b) degenerate |= fan[size_t(a)] == fan[size_t(b)];

      // Rows [r0, r1) of the node's (s+1)² samples: max deviation and max distance to centre.
      auto rows = [&](int r0, int r1, double& err, double& rad) {
        for (int b = r0; b < r1; ++b) {
          const double y = double(b - half) / half;
          const uint32_t row = ch.base + uint32_t(v0 + b) * uint32_t(ch.size) + uint32_t(u0);
          for (int a = 0; a <= s; ++a) {
            const double x = double(a - half) / half;
            const Vec3d q = toD(t.samples_[row + uint32_t(a)].position);
            rad = std::max(rad, lengthSquared(q - P[0]));
            // Sector k (side k): the triangle of the centre and side k, with the midpoint
            // 2k+1 active (two triangles, split at the midpoint ray) or moved (one triangle).
            const int k = y <= -std::abs(x) ? 0 : x >= std::abs(y) ? 1 : y >= std::abs(x) ? 2 : 3;
            const int c0 = k == 0 ? 8 : 2 * k, m = 2 * k + 1, c1 = 2 * k + 2;
            const double mx = kRingU[m], my = kRingV[m];
            const bool first = mx * y - my * x <= 0;
            const Vec3d active =
                first ? interpolate(x, y, 0, c0, m, P) : interpolate(x, y, 0, m, c1, P);
            const Vec3d moved = interpolate(x, y, 0, c0, c1, P);
            err = std::max({err, lengthSquared(q - active), lengthSquared(q - moved)});
          }
        }
      };
      double err2 = 0, rad2 = 0;
      if (s >= 128) {
        std::vector<double> row_err(size_t(s) + 1), row_rad(size_t(s) + 1);
        parallelFor(size_t(s) + 1, 16, [&](size_t b0, size_t b1) {
          for (size_t b = b0; b < b1; ++b) {
            double e = 0, r = 0;
            rows(int(b), int(b) + 1, e, r);
            row_err[b] = e;
            row_rad[b] = r;
          }
        });
        err2 = *std::max_element(row_err.begin(), row_err.end());
        rad2 = *std::max_element(row_rad.begin(), row_rad.end());
      } else {
        rows(0, s + 1, err2, rad2);
      }
      t.error_[id] = degenerate ? std::numeric_limits<float>::infinity() : roundUp(std::sqrt(err2));
      if (degenerate && t.leaf_[id]) {
        uint32_t cur = degenerate_leaf_chart.load();
        while (c.chart < cur && !degenerate_leaf_chart.compare_exchange_weak(cur, c.chart)) {
        }
      }
      own_radius[id] = roundUp(std::sqrt(rad2));
      t.sphere_[id] = {float(P[0].x), float(P[0].y), float(P[0].z), own_radius[id]};

      // Normal cone of the twelve triangles the fan can make.
      Vec3d normals[12];
      int count_n = 0;
      auto face = [&](int a, int b, int cc) {
        const Vec3d n = cross(P[b] - P[a], P[cc] - P[a]);
        const double len = length(n);
        if (len > 0) normals[count_n++] = n / len;
      };
      for (int r = 1; r <= 8; ++r) face(0, r, r % 8 + 1);
      for (int k = 0; k < 4; ++k) face(0, k == 0 ? 8 : 2 * k, 2 * k + 2);
      Vec3d sum{0, 0, 0};
      for (int q = 0; q < count_n; ++q) sum += normals[q];
      double alpha = kPi;
      Vec3d axis{0, 0, 0};
      if (count_n > 0 && length(sum) > 1e-6 * count_n) {
        axis = sum / length(sum);
        alpha = 0;
        for (int q = 0; q < count_n; ++q)
          alpha = std::max(alpha, std::acos(std::clamp(dot(axis, normals[q]), -1.0, 1.0)));
        alpha = std::min(kPi, alpha * (1 + 1e-6) + 1e-6);  // conservative
      }
      t.cone_[id] = {float(axis.x), float(axis.y), float(axis.z), float(alpha)};
      t.cone_sin_cos_[id] = {float(std::sin(alpha)), float(std::cos(alpha))};
      if (alpha >= kPi / 2) t.cone_sin_cos_[id] = {1.0f, 0.0f};  // never culled
    }
  });

  if (degenerate_leaf_chart != kNoNode)
    return Status::errorf(
        "P-quadtree: chart {}: a finest node's 3 × 3 samples are not nine distinct surface points "
        "(its links join them); a chart linked to itself needs at least 5 × 5 samples",
        degenerate_leaf_chart.load());

  // Restriction, bottom-up: level l reads the final values of level l + 1 only.
  for (int l = t.levels_ - 2; l >= 0; --l) {
    const size_t b = t.level_begin_[size_t(l)], e = t.level_begin_[size_t(l) + 1];
    parallelFor(e - b, 256, [&](size_t i0, size_t i1) {
      for (size_t id = b + i0; id < b + i1; ++id) {
        if (t.leaf_[id]) continue;
        uint32_t related[12];
        int count_r = 0;
        for (int a = 0; a < 2; ++a)
          for (int bb = 0; bb < 2; ++bb) related[count_r++] = t.child(uint32_t(id), a, bb);
        for (int side = 0; side < 4; ++side)
          for (uint32_t k : t.nephews(uint32_t(id), side))
            if (k != kNoNode) related[count_r++] = k;
        const Vec4f& own = t.sphere_[id];
        double err = t.error_[id], rad = own.w;
        for (int q = 0; q < count_r; ++q) {
          const uint32_t k = related[q];
          err = std::max(err, double(t.error_[k]));
          const Vec4f& s = t.sphere_[k];
          const double dx = double(s.x) - own.x, dy = double(s.y) - own.y, dz = double(s.z) - own.z;
          rad = std::max(rad, std::sqrt(dx * dx + dy * dy + dz * dz) + double(s.w) + margin);
        }
        t.error_[id] = roundUp(err);
        t.sphere_[id].w = roundUp(rad);
      }
    });
  }
  return t;
}

// ---- Selection ----

void selectNodes(const PQuadtree& tree, const LodView& view, std::span<uint8_t> state) {
  TESSERA_ASSERT(state.size() == tree.nodeCount(), "selectNodes: one state byte per node");
  const Vec4f* sphere = tree.sphere_.data();
  const float* error = tree.error_.data();
  const uint32_t* first_child = tree.first_child_.data();
  const uint8_t* leaf = tree.leaf_.data();
  const Vec3d eye = view.eye;
  const TestConstants k(view, tree.distance_limit_);
  const bool cull = view.cone_cull;
  uint8_t* out = state.data();
  auto decide = [&](uint32_t n) -> uint8_t {
    if (!leaf[n] && !passesTest(sphere[n], error[n], k)) return kNodeOff;
    return cull && tree.backFacing(n, eye) ? kNodeCulled : kNodeSelected;
  };
  // Roots: no parent.
  for (size_t c = 0; c < tree.chartCount(); ++c) {
    const uint32_t r = tree.root(int(c));
    out[r] = decide(r);
  }
  // Every other node through its parent: the parent's test (a passing parent makes its four
  // children redundant), then each child's own test. Parents are the nodes of levels < L − 1.
  const size_t parents = tree.levelCount() > 1 ? tree.levelBegin(tree.levelCount() - 1) : 0;
  parallelFor(parents, 2048, [&](size_t begin, size_t end) {
    for (size_t p = begin; p < end; ++p) {
      const uint32_t fc = first_child[p];
      if (fc == kNoNode) continue;
      if (passesTest(sphere[p], error[p], k)) {
        std::memset(out + fc, kNodeOff, 4);
      } else {
        for (uint32_t k = 0; k < 4; ++k) out[fc + k] = decide(fc + k);
      }
    }
  });
}

void selectNodesRecursive(const PQuadtree& tree, const LodView& view, std::span<uint8_t> state) {
  TESSERA_ASSERT(state.size() == tree.nodeCount(), "selectNodesRecursive: one byte per node");
  std::fill(state.begin(), state.end(), uint8_t(kNodeOff));
  // Depth-first with an explicit stack (at most 3 · levels + 1 entries per chart root).
  uint32_t stack[4 * 16];
  for (size_t c = 0; c < tree.chartCount(); ++c) {
    int top = 0;
    stack[top++] = tree.root(int(c));
    while (top > 0) {
      const uint32_t n = stack[--top];
      if (tree.isLeaf(n) || tree.passes(n, view)) {
        state[n] = view.cone_cull && tree.backFacing(n, view.eye) ? kNodeCulled : kNodeSelected;
        continue;
      }
      for (int k = 3; k >= 0; --k) stack[top++] = tree.child(n, k & 1, k >> 1);
    }
  }
}

// ---- Triangulation ----

TriangulateStats LodTriangulator::triangulate(const PQuadtree& tree, std::span<const uint8_t> state,
                                              TriangleMesh& out,
                                              std::vector<uint32_t>* triangle_nodes) {
  TESSERA_ASSERT(state.size() == tree.nodeCount(), "triangulate: one state byte per node");
  if (vertex_.size() < tree.sampleCount()) vertex_.resize(tree.sampleCount());

  // 1. Compact the nodes of the cut (node order): a count per chunk, prefix sums, fill. States
  // are 0, 1, 2, so eight bytes are tested at once: in the cut ⇔ bit 0 or 1 set, culled ⇔ bit 1.
  constexpr uint64_t kOnes = 0x0101010101010101ull;
  auto word = [&](size_t i) {
    uint64_t w;
    std::memcpy(&w, state.data() + i, 8);
    return w;
  };
  constexpr size_t kStateGrain = 16384;
  const size_t state_chunks = chunkCount(state.size(), kStateGrain);
  chunk_counts_.assign(2 * state_chunks + 2, 0);
  parallelFor(state.size(), kStateGrain, [&](size_t b, size_t e) {
    uint32_t n = 0, culled = 0;
    size_t i = b;
    for (; i + 8 <= e; i += 8) {
      const uint64_t w = word(i);
      n += uint32_t((((w | w >> 1) & kOnes) * kOnes) >> 56);
      culled += uint32_t((((w >> 1) & kOnes) * kOnes) >> 56);
    }
    for (; i < e; ++i) {
      n += state[i] != kNodeOff;
      culled += state[i] == kNodeCulled;
    }
    chunk_counts_[2 * (b / kStateGrain)] = n;
    chunk_counts_[2 * (b / kStateGrain) + 1] = culled;
  });
  uint32_t listed = 0, culled = 0;
  for (size_t c = 0; c < state_chunks; ++c) {
    const uint32_t n = chunk_counts_[2 * c];
    chunk_counts_[2 * c] = listed;
    listed += n;
    culled += chunk_counts_[2 * c + 1];
  }
  const bool any_culled = culled > 0;
  if (list_.size() < listed) {
    list_.resize(listed);
    masks_.resize(listed);
    vertex_offset_.resize(listed);
    triangle_offset_.resize(listed);
  }
  parallelFor(state.size(), kStateGrain, [&](size_t b, size_t e) {
    uint32_t k = chunk_counts_[2 * (b / kStateGrain)];
    size_t i = b;
    for (; i + 8 <= e; i += 8) {
      const uint64_t w = word(i);
      for (uint64_t bits = (w | w >> 1) & kOnes; bits != 0; bits &= bits - 1)
        list_[k++] = uint32_t(i + size_t(std::countr_zero(bits) >> 3));
    }
    for (; i < e; ++i)
      if (state[i] != kNodeOff) list_[k++] = uint32_t(i);
  });
  if (any_culled && needed_.size() < tree.sampleCount())
    needed_.resize(tree.sampleCount(), 0);  // invariant between calls: all 0

  // 2. Per node: the active midpoints (a nephew across the side is in the cut) and the owned
  // points (header). Then the vertex count (centre + owned; a culled node has no centre) and the
  // triangle count (4 + active midpoints; none when culled). A culled node owns a point only if
  // a drawn node uses it: drawn nodes mark the points they use but do not own (only when some
  // node is culled), and the culled owners keep just the marked ones (step 2b).
  constexpr size_t kGrain = 256;
  const size_t chunks = chunkCount(listed, kGrain);
  chunk_vertices_.assign(chunks + 1, 0);
  chunk_triangles_.assign(chunks + 1, 0);
  const uint32_t* nephew = tree.nephew_.data();
  const uint8_t* facing = tree.facing_.data();
  const uint8_t* border = tree.border_.data();
  const uint32_t* canonical = tree.canonical_.data();
  const uint32_t* centre = tree.centre_.data();
  const NodeCoord* coord = tree.coord_.data();
  const size_t chart_count = tree.charts_.size();
  uint8_t* needed = needed_.data();
  // Ring position r ↔ bit r − 1. Corners 2, 4, 6, 8 → bits 1, 3, 5, 7; midpoints → 0, 2, 4, 6.
  constexpr uint32_t kCorners = 0b10101010, kMidpoints = 0b01010101;
  constexpr uint32_t kBottomLeft = 1u << 7, kBottomMid = 1u << 0, kLeftMid = 1u << 6;
  constexpr uint32_t kBottomRight = 1u << 1, kRightMid = 1u << 2, kTopRight = 1u << 3;
  constexpr uint32_t kTopMid = 1u << 4, kTopLeft = 1u << 5;
  auto counts = [&](size_t k, uint32_t mask, uint32_t& nv, uint32_t& nt) {
    const bool drawn = state[list_[k]] == kNodeSelected;
    nv += uint32_t(drawn) + kBitCount[mask >> 8];
    nt += drawn ? 4 + kBitCount[mask & kMidpoints] : 0;
  };
  parallelFor(listed, kGrain, [&](size_t b, size_t e) {
    uint32_t nv = 0, nt = 0;
    for (size_t k = b; k < e; ++k) {
      const uint32_t n = list_[k];
      uint32_t used = kCorners;
      const uint8_t faces = facing[n];
      for (int side = 0; side < 4; ++side) {
        const uint32_t first = nephew[4 * size_t(n) + size_t(side)];
        if (first == kNoNode) continue;
        const uint32_t second = first + kNephewStep[(faces >> (2 * side)) & 3];
        // Branch-free: whether a nephew is in the cut is as good as random here.
        used |= uint32_t((state[first] | state[second]) != 0) << (2 * side);
      }
      uint32_t owned = kBottomLeft | (used & (kBottomMid | kLeftMid));
      const uint8_t sides = border[n];
      if (sides != 0) {
        if (sides >> kSideRight & 1) owned |= kBottomRight | (used & kRightMid);
        if (sides >> kSideTop & 1) owned |= kTopLeft | (used & kTopMid);
        if ((sides >> kSideRight & 1) && (sides >> kSideTop & 1)) owned |= kTopRight;
        // A point shared with another chart (or side) is owned through its representative.
        const NodeCoord& c = coord[n];
        const int32_t* offset = tree.fan_offset_[size_t(c.level) * chart_count + c.chart].data();
        for (int r = 1; r <= 8; ++r) {
          const uint32_t raw = uint32_t(int64_t(centre[n]) + offset[r]);
          if (canonical[raw] != raw) owned &= ~(1u << (r - 1));
        }
      }
      masks_[k] = uint16_t(used | owned << 8);
      if (!any_culled) {
        counts(k, masks_[k], nv, nt);
      } else if (state[n] == kNodeSelected) {
        const std::array<uint32_t, 9> fan = tree.fanSamples(n);
        uint8_t scratch = 0;  // the mark of a point not to mark, instead of a branch
        for (int r = 1; r <= 8; ++r) {
          uint8_t* target = ((used & ~owned) >> (r - 1) & 1) ? &needed[fan[size_t(r)]] : &scratch;
          std::atomic_ref<uint8_t>(*target).store(1, std::memory_order_relaxed);
        }
      }
    }
    chunk_vertices_[b / kGrain] = nv;
    chunk_triangles_[b / kGrain] = nt;
  });
  if (any_culled) {  // 2b. Culled owners keep the points drawn nodes use; all nodes count.
    parallelFor(listed, kGrain, [&](size_t b, size_t e) {
      uint32_t nv = 0, nt = 0;
      for (size_t k = b; k < e; ++k) {
        uint32_t mask = masks_[k];
        if (state[list_[k]] == kNodeCulled) {
          const std::array<uint32_t, 9> fan = tree.fanSamples(list_[k]);
          for (int r = 1; r <= 8; ++r)
            if (!needed[fan[size_t(r)]]) mask &= ~(1u << (r + 7));
          masks_[k] = uint16_t(mask);
        }
        counts(k, mask, nv, nt);
      }
      chunk_vertices_[b / kGrain] = nv;
      chunk_triangles_[b / kGrain] = nt;
    });
  }
  uint32_t vertices = 0, triangles = 0;
  for (size_t c = 0; c < chunks; ++c) {
    const uint32_t nv = chunk_vertices_[c], nt = chunk_triangles_[c];
    chunk_vertices_[c] = vertices;
    chunk_triangles_[c] = triangles;
    vertices += nv;
    triangles += nt;
  }

  out.positions.resize(vertices);
  out.normals.resize(vertices);
  out.uvs.clear();
  out.colors.clear();
  out.face_colors.clear();
  out.corner_normals.clear();
  out.corner_uvs.clear();
  out.indices.resize(size_t(triangles) * 3);
  if (triangle_nodes) triangle_nodes->resize(triangles);
  const PQuadtree::SampleData* sample_data = tree.samples_.data();
  Vec3f* out_pos = out.positions.data();
  Vec3f* out_nrm = out.normals.data();
  uint32_t* vertex = vertex_.data();

  // 3. Vertices: every node writes its centre (when drawn) and its owned points at its offset.
  parallelFor(listed, kGrain, [&](size_t b, size_t e) {
    uint32_t vo = chunk_vertices_[b / kGrain], to = chunk_triangles_[b / kGrain];
    for (size_t k = b; k < e; ++k) {
      const std::array<uint32_t, 9> fan = tree.fanSamples(list_[k]);
      const uint32_t mask = masks_[k];
      const bool drawn = state[list_[k]] == kNodeSelected;
      vertex_offset_[k] = vo;
      triangle_offset_[k] = to;
      if (drawn) {
        out_pos[vo] = sample_data[fan[0]].position;
        out_nrm[vo] = sample_data[fan[0]].normal;
        ++vo;
        to += 4 + kBitCount[mask & kMidpoints];
      }
      for (uint32_t bits = mask >> 8; bits != 0; bits &= bits - 1) {
        const uint32_t id = fan[size_t(std::countr_zero(bits) + 1)];
        vertex[id] = vo;
        out_pos[vo] = sample_data[id].position;
        out_nrm[vo] = sample_data[id].normal;
        ++vo;
      }
    }
  });

  // 4. Triangles: each drawn node's fan over its used ring positions at its offset (a moved
  // midpoint drops its triangle and joins its neighbours, the seed's vertex 1 → corner 2); the
  // marks of step 2 are cleared.
  uint32_t* indices = out.indices.data();
  uint32_t* tri_nodes = triangle_nodes ? triangle_nodes->data() : nullptr;
  parallelFor(listed, kGrain, [&](size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) {
      if (state[list_[k]] != kNodeSelected) continue;
      const std::array<uint32_t, 9> fan = tree.fanSamples(list_[k]);
      const uint32_t mask = masks_[k];
      uint32_t ring[9];
      int count = 0;
      for (int r = 1; r <= 8; ++r) {  // branch-free: always write, advance when used
        const bool use = mask >> (r - 1) & 1;
        // An unused midpoint reads its corner's entry instead (in cache; the value is dropped).
        ring[count] = vertex[fan[size_t(use ? r : std::min(r + 1, 8))]];
        count += int(use);
      }
      const uint32_t c = vertex_offset_[k];
      // A cut that is not restricted (a caller's own state bytes) may leave a point unowned.
      TESSERA_ASSERT(std::all_of(ring, ring + count, [&](uint32_t v) { return v < vertices; }),
                     "triangulate: the cut is not restricted (a fan point has no owner)");
      uint32_t* idx = indices + size_t(triangle_offset_[k]) * 3;
      for (int q = 0; q < count; ++q) {
        idx[3 * q] = c;
        idx[3 * q + 1] = ring[q];
        idx[3 * q + 2] = ring[q + 1 < count ? q + 1 : 0];
      }
      if (tri_nodes) std::fill_n(tri_nodes + triangle_offset_[k], count, list_[k]);
      if (any_culled)
        for (int r = 1; r <= 8; ++r)
          if ((mask & ~(mask >> 8)) >> (r - 1) & 1)
            std::atomic_ref<uint8_t>(needed[fan[size_t(r)]]).store(0, std::memory_order_relaxed);
    }
  });
  return {listed - culled, vertices, triangles};
}

TriangleMesh triangulateSelection(const PQuadtree& tree, std::span<const uint8_t> state,
                                  std::vector<uint32_t>* triangle_nodes) {
  LodTriangulator t;
  TriangleMesh mesh;
  t.triangulate(tree, state, mesh, triangle_nodes);
  return mesh;
}

}  // namespace tessera
