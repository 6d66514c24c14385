// The single collide() entry point (src/tessera/collision/collide.h): each query kind returns
// what the individual query returns, and threads querying the same trees at once get the
// answers of one thread (the trees are shared read-only).
#include "tessera/collision/collide.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>
#include <vector>

#include "tessera/core/quat.h"
#include "tessera/mesh/generators.h"

namespace tessera {
namespace {

std::vector<Pose> randomPoses(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Pose> poses(n);
  for (Pose& p : poses) {
    const Quat<double> q =
        Quat<double>::fromAxisAngle(normalize(Vec3d{u(rng), u(rng), u(rng) + 1e-3}), 3.2 * u(rng));
    p = {q.toMatrix(), Vec3d{u(rng), u(rng), u(rng)} * 1.8};
  }
  return poses;
}

TEST(Collide, EachQueryEqualsItsOwnFunction) {
  const ObbTree a = *ObbTree::build(*torus(1, 0.3f, 24, 10));
  const ObbTree b = *ObbTree::build(*sphere(0.7f, 16, 10));
  int colliding = 0;
  for (const Pose& pb : randomPoses(120, 3)) {
    const bool hit = collide(a, {}, b, pb);
    colliding += hit;
    EXPECT_EQ(collide(a, {}, b, pb, {CollideQuery::kBoolean}).colliding, hit);
    const CollideResult c = collide(a, {}, b, pb, {CollideQuery::kContacts});
    EXPECT_EQ(c.colliding, hit);
    EXPECT_EQ(c.pairs, contacts(a, {}, b, pb));
    const CollideResult d = collide(a, {}, b, pb, {CollideQuery::kDistance});
    EXPECT_EQ(d.colliding, hit);
    EXPECT_EQ(d.distance.distance, minimumDistance(a, {}, b, pb).distance);
    const CollideResult p = collide(a, {}, b, pb, {CollideQuery::kPenetration});
    EXPECT_EQ(p.colliding, hit);
    EXPECT_EQ(p.penetration.depth, penetration(a, {}, b, pb).depth);
  }
  EXPECT_GT(colliding, 10);
  EXPECT_LT(colliding, 110);
}

TEST(Collide, ConcurrentQueriesOnSharedTreesMatchOneThread) {
  const ObbTree a = *ObbTree::build(*torus(1, 0.3f, 32, 12));
  const ObbTree b = *ObbTree::build(*sphere(0.7f, 20, 12));
  const std::vector<Pose> poses = randomPoses(400, 4);
  auto run = [&](size_t begin, size_t step, std::vector<double>& out) {
    for (size_t i = begin; i < poses.size(); i += step) {
      const CollideResult r = collide(a, {}, b, poses[i], {CollideQuery::kDistance});
      out[i] = r.distance.distance + (collide(a, {}, b, poses[i]) ? 1000 : 0);
    }
  };
  std::vector<double> one(poses.size()), many(poses.size());
  run(0, 1, one);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < 4; ++t) threads.emplace_back(run, t, 4, std::ref(many));
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(one, many);
}

}  // namespace
}  // namespace tessera
