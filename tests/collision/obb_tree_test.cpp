// OBB fitting and OBB trees (src/tessera/geometry/obb_fit.cpp, src/tessera/collision/obb_tree.cpp):
// the Jacobi eigen-decomposition against A v = λ v; fitted boxes hold their points; every tree
// node's box holds its triangles; and tree-versus-tree boolean and contact queries equal the
// all-pairs triangle test at random poses, for both split rules and several leaf sizes.
#include "tessera/collision/obb_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "tessera/core/parallel.h"
#include "tessera/core/quat.h"
#include "tessera/geometry/distance.h"
#include "tessera/geometry/obb_fit.h"
#include "tessera/geometry/separating_axis.h"
#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

bool holds(const Obbd& box, const Vec3d& p, double tol = 1e-9) {
  const Vec3d q = box.toLocal(p);
  return std::abs(q.x) <= box.extent.x + tol && std::abs(q.y) <= box.extent.y + tol &&
         std::abs(q.z) <= box.extent.z + tol;
}

TEST(ObbFit, JacobiEigenvectorsSatisfyAvEqualsLambdaV) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    Mat3<double> a;
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) a[r][c] = a[c][r] = (trial % 7 == 0 && r != c) ? 0 : u(rng);
    if (trial % 11 == 0) a[1][1] = a[0][0];  // repeated eigenvalues
    Vec3d values;
    Mat3<double> v;
    symmetricEigen(a, values, v);
    EXPECT_GE(values[0], values[1]);
    EXPECT_GE(values[1], values[2]);
    for (int i = 0; i < 3; ++i) {
      const Vec3d av = a * v[i], lv = v[i] * values[i];
      EXPECT_NEAR(length(av - lv), 0, 1e-9) << trial;
      EXPECT_NEAR(length(v[i]), 1, 1e-12);
    }
    EXPECT_NEAR(dot(v[0], v[1]), 0, 1e-12);
    EXPECT_NEAR(dot(cross(v[0], v[1]), v[2]), 1, 1e-12);  // right-handed
  }
}

TEST(ObbFit, BoxHoldsItsPointsAndFollowsAnElongatedCloud) {
  std::mt19937 rng(8);
  std::normal_distribution<double> g(0, 1);
  const Vec3d dir = normalize(Vec3d{1, 2, -0.5});
  std::vector<Vec3d> pts;
  for (int i = 0; i < 500; ++i)
    pts.push_back(dir * (10 * g(rng)) + Vec3d{g(rng), g(rng), g(rng)} * 0.1);
  const Obbd box = fitObb(pts);
  for (const Vec3d& p : pts) EXPECT_TRUE(holds(box, p));
  EXPECT_GT(std::abs(dot(box.axis[0], dir)), 0.999);
  // Degenerate sets: one point, collinear points.
  const std::vector<Vec3d> one{{1, 2, 3}};
  const Obbd b1 = fitObb(one);
  EXPECT_TRUE(holds(b1, {1, 2, 3}));
  EXPECT_EQ(b1.extent, (Vec3d{0, 0, 0}));
  EXPECT_TRUE(fitObb(std::vector<Vec3d>{}).isEmpty());
}

// Within the radius of the rectangle (the distance bound of minimumDistance relies on it).
bool holds(const Rssd& r, const Vec3d& p, double tol = 1e-9) {
  const Vec3d d = p - r.center;
  const double x = std::max(0.0, std::abs(dot(d, r.axis[0])) - r.length[0]);
  const double y = std::max(0.0, std::abs(dot(d, r.axis[1])) - r.length[1]);
  const double z = dot(d, r.axis[2]);
  return std::sqrt(x * x + y * y + z * z) <= r.radius + tol;
}

Pose randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Quat<double> q =
      Quat<double>::fromAxisAngle(normalize(Vec3d{u(rng), u(rng), u(rng) + 1e-3}), 3.2 * u(rng));
  return {q.toMatrix(), Vec3d{u(rng), u(rng), u(rng)} * spread};
}

Triangle3d placed(const Triangle3d& t, const Pose& p) {
  Triangle3d o;
  for (int i = 0; i < 3; ++i) o.v[i] = p.rotation * t.v[i] + p.translation;
  return o;
}

TEST(ObbTree, EveryNodeHoldsItsTrianglesAndLeavesPartitionTheMesh) {
  const TriangleMesh m = *torus(1, 0.35f, 40, 16);
  for (ObbSplit split : {ObbSplit::kMean, ObbSplit::kMedian}) {
    for (uint32_t leaf : {1u, 4u}) {
      for (bool aligned : {false, true}) {
        const ObbTree tree = *ObbTree::build(m, {split, leaf, aligned});
        if (aligned) {  // an AABB tree's boxes are the coordinate axes, in some cyclic order
          for (const ObbTree::Node& n : tree.nodes())
            for (const Vec3d& axis : n.box.axis)
              ASSERT_EQ(std::abs(axis.x) + std::abs(axis.y) + std::abs(axis.z), 1.0);
        }
        std::vector<int> seen(m.triangleCount(), 0);
        // Walk down from the root, checking every descendant triangle against each box.
        std::vector<uint32_t> stack{0};
        while (!stack.empty()) {
          const ObbTree::Node& n = tree.nodes()[stack.back()];
          stack.pop_back();
          if (n.isLeaf()) {
            ASSERT_LE(n.count, leaf);
            for (uint32_t i = n.first; i < n.first + n.count; ++i) {
              ++seen[tree.triangleId(i)];
              for (const Vec3d& v : tree.triangles()[i].v) {
                ASSERT_TRUE(holds(n.box, v));
                ASSERT_TRUE(holds(n.rss(), v));
              }
            }
            continue;
          }
          // The children's triangles are inside this node's box too.
          std::vector<uint32_t> sub{n.child, n.child + 1};
          while (!sub.empty()) {
            const ObbTree::Node& c = tree.nodes()[sub.back()];
            sub.pop_back();
            if (c.isLeaf()) {
              for (uint32_t i = c.first; i < c.first + c.count; ++i)
                for (const Vec3d& v : tree.triangles()[i].v) {
                  ASSERT_TRUE(holds(n.box, v));
                  ASSERT_TRUE(holds(n.rss(), v));
                }
            } else {
              sub.push_back(c.child);
              sub.push_back(c.child + 1);
            }
          }
          stack.push_back(n.child);
          stack.push_back(n.child + 1);
        }
        for (int s : seen) ASSERT_EQ(s, 1);
      }
    }
  }
}

TEST(ObbTree, BooleanAndContactsEqualAllPairsTriangleTests) {
  const TriangleMesh a = *torus(1, 0.3f, 24, 10);
  const TriangleMesh b = *sphere(0.8f, 14, 8);
  std::mt19937 rng(21);
  int colliding = 0;
  for (ObbSplit split : {ObbSplit::kMean, ObbSplit::kMedian}) {
    for (uint32_t leaf : {1u, 3u}) {
      const bool aligned = leaf == 3;  // the AABB tree with one of the leaf sizes
      const ObbTree ta = *ObbTree::build(a, {split, leaf, aligned});
      const ObbTree tb = *ObbTree::build(b, {split, leaf, aligned});
      for (int trial = 0; trial < 150; ++trial) {
        const Pose pa = randomPose(rng, 0.3), pb = randomPose(rng, 2.2);
        // Brute force over all triangle pairs, in world space.
        std::vector<std::pair<uint32_t, uint32_t>> ref;
        for (uint32_t i = 0; i < a.triangleCount(); ++i) {
          Triangle3d t;
          for (int k = 0; k < 3; ++k) {
            const Vec3f& p = a.positions[a.indices[3 * i + k]];
            t.v[k] = {p.x, p.y, p.z};
          }
          const Triangle3d wa = placed(t, pa);
          for (uint32_t j = 0; j < b.triangleCount(); ++j) {
            Triangle3d s;
            for (int k = 0; k < 3; ++k) {
              const Vec3f& p = b.positions[b.indices[3 * j + k]];
              s.v[k] = {p.x, p.y, p.z};
            }
            if (testIntersection(wa, placed(s, pb))) ref.emplace_back(i, j);
          }
        }
        const auto got = contacts(ta, pa, tb, pb);
        // The tree tests triangles in a's frame, brute force in world space: rounding may
        // differ on exactly touching pairs, which random poses do not produce.
        ASSERT_EQ(got, ref) << "trial " << trial;
        ASSERT_EQ(collide(ta, pa, tb, pb), !ref.empty()) << "trial " << trial;
        colliding += !ref.empty();
      }
    }
  }
  EXPECT_GT(colliding, 100);  // a good share of the 600 poses collide
  EXPECT_LT(colliding, 550);
}

// The branch-and-bound distance equals the minimum over all triangle pairs, its witnesses
// lie on the named triangles and realise it, and it is 0 exactly when the meshes collide.
TEST(ObbTree, MinimumDistanceEqualsAllPairsMinimum) {
  const TriangleMesh a = *torus(1, 0.3f, 12, 6);
  const TriangleMesh b = *sphere(0.6f, 8, 5);
  auto tri = [](const TriangleMesh& m, uint32_t i, const Pose& p) {
    Triangle3d t;
    for (int k = 0; k < 3; ++k) {
      const Vec3f& q = m.positions[m.indices[3 * i + k]];
      t.v[k] = p.rotation * Vec3d{q.x, q.y, q.z} + p.translation;
    }
    return t;
  };
  std::mt19937 rng(77);
  int touching = 0;
  for (int variant = 0; variant < 4; ++variant) {
    // Mean and median splits, one and two triangles per leaf, OBB and AABB trees.
    const ObbTreeOptions options{variant % 2 ? ObbSplit::kMedian : ObbSplit::kMean,
                                 variant < 2 ? 1u : 2u, variant == 3};
    const ObbTree ta = *ObbTree::build(a, options);
    const ObbTree tb = *ObbTree::build(b, options);
    for (int trial = 0; trial < 50; ++trial) {
      const Pose pa = randomPose(rng, 0.2), pb = randomPose(rng, 3.0);
      double ref = std::numeric_limits<double>::infinity();
      for (uint32_t i = 0; i < a.triangleCount(); ++i)
        for (uint32_t j = 0; j < b.triangleCount(); ++j)
          ref = std::min(ref, distance(tri(a, i, pa), tri(b, j, pb)).distance);
      const TreeDistance d = minimumDistance(ta, pa, tb, pb);
      ASSERT_NEAR(d.distance, ref, 1e-9) << "trial " << trial;
      EXPECT_NEAR(length(d.point_a - d.point_b), d.distance, 1e-9);
      // The witnesses lie on the triangles the result names.
      EXPECT_NEAR(distance(d.point_a, tri(a, d.triangle_a, pa)).distance, 0, 1e-9);
      EXPECT_NEAR(distance(d.point_b, tri(b, d.triangle_b, pb)).distance, 0, 1e-9);
      EXPECT_EQ(d.distance == 0, collide(ta, pa, tb, pb)) << "trial " << trial;
      touching += d.distance == 0;
    }
  }
  EXPECT_GT(touching, 10);
  EXPECT_LT(touching, 150);
  const TreeDistance none =
      minimumDistance(*ObbTree::build(TriangleMesh{}), {}, *ObbTree::build(b), {});
  EXPECT_TRUE(std::isinf(none.distance));
}

// Large meshes are built in parallel below the top levels: the nodes are the same bits on one
// thread and on all of them, and every node still holds its triangles.
TEST(ObbTree, BuildIsTheSameOnAnyThreadCount) {
  const TriangleMesh m = *sphere(1.0f, 120, 80);  // 19,040 triangles: above the parallel size
  ASSERT_GE(m.triangleCount(), 4096u);
  for (uint32_t leaf : {1u, 3u}) {  // 3: the subtrees' ranges are closed up after the build
    auto build = [&](int threads) {
      const ThreadLimit limit(threads);
      return *ObbTree::build(m, {ObbSplit::kMean, leaf});
    };
    const ObbTree one = build(1), all = build(0);
    ASSERT_EQ(one.nodes().size(), all.nodes().size());
    if (leaf == 1)
      ASSERT_EQ(one.nodes().size(), 2 * m.triangleCount() - 1);
    else
      ASSERT_LT(one.nodes().size(), m.triangleCount());
    for (size_t i = 0; i < one.nodes().size(); ++i) {
      const ObbTree::Node &x = one.nodes()[i], &y = all.nodes()[i];
      ASSERT_EQ(std::memcmp(&x.box, &y.box, sizeof x.box), 0) << "node " << i;
      ASSERT_EQ(x.rect[0], y.rect[0]);
      ASSERT_EQ(x.rect[1], y.rect[1]);
      ASSERT_EQ(x.rect_offset[0], y.rect_offset[0]);
      ASSERT_EQ(x.rect_offset[1], y.rect_offset[1]);
      ASSERT_EQ(x.first, y.first);
      ASSERT_EQ(x.count, y.count);
      ASSERT_EQ(x.child, y.child);
    }
    // Every leaf triangle is held by the boxes on its path, and each appears once.
    std::vector<int> seen(m.triangleCount(), 0);
    std::vector<std::pair<uint32_t, std::vector<uint32_t>>> stack{{0, {}}};
    while (!stack.empty()) {
      auto [index, path] = stack.back();
      stack.pop_back();
      const ObbTree::Node& n = all.nodes()[index];
      path.push_back(index);
      if (!n.isLeaf()) {
        stack.push_back({n.child, path});
        stack.push_back({n.child + 1, path});
        continue;
      }
      for (uint32_t i = n.first; i < n.first + n.count; ++i) {
        ++seen[all.triangleId(i)];
        for (uint32_t p : path)
          for (const Vec3d& v : all.triangles()[i].v) ASSERT_TRUE(holds(all.nodes()[p].box, v));
      }
    }
    for (int c : seen) ASSERT_EQ(c, 1);
  }
}

TEST(ObbTree, BadMeshesGiveErrors) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 5};
  auto bad = ObbTree::build(m);
  ASSERT_FALSE(bad.hasValue());
  EXPECT_NE(bad.status().message().find("vertex 5"), std::string::npos);
  m.indices = {0, 1, 2};
  m.positions[1].x = std::numeric_limits<float>::quiet_NaN();
  auto nan = ObbTree::build(m);
  ASSERT_FALSE(nan.hasValue());
  EXPECT_NE(nan.status().message().find("not finite"), std::string::npos);
  m.indices = {0, 1};
  EXPECT_FALSE(ObbTree::build(m).hasValue());
  EXPECT_TRUE(ObbTree::build(TriangleMesh{})->empty());
  EXPECT_FALSE(collide(*ObbTree::build(TriangleMesh{}), {}, *ObbTree::build(TriangleMesh{}), {}));
}

}  // namespace
}  // namespace tessera
