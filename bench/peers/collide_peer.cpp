// Peer benchmark: Tessera's OBB trees (tessera/collision/obb_tree.h: build, the double-recursion
// boolean query, all contacting triangle pairs, minimum distance) against FCL 0.7
// (fcl::BVHModel<fcl::OBBRSSd>) on the same triangles and the same poses, and the boolean query
// against Bullet 3.24 GImpact (btGImpactMeshShape) as a second peer — issue 7 "Speed".
//
//   TESSERA_MESHES=/work/data/meshes build-bench/peer_collide_peer --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true
//
// Meshes (from TESSERA_MESHES, default /work/data/meshes; `bash shared/scripts/get-meshes.sh DIR`
// fetches them): A = armadillo.off moved so that its bounding-box centre is the origin, placed at
// the identity; B = bunny00.off centred the same way and scaled so that its bounding-box diagonal
// equals A's (D). The centring and scaling are done once in float on the TriangleMesh that
// Tessera builds from; FCL gets the same vertices widened to double and the same index triples
// (mesh order), so both libraries hold bit-identical double triangles. Bullet gets the same
// double vertex array (btTriangleIndexVertexArray, PHY_DOUBLE, the same uint32 index triples)
// but computes in float: the Debian build has btScalar = float (its pkg-config cflags carry no
// BT_USE_DOUBLE_PRECISION, and libBulletCollision exports setMargin(float)). Each vertex is read
// and rounded to float on use, which is exact since the doubles are widened floats, so Bullet
// too holds the same triangles; the pose and every product after it are float.
// Poses of B (fixed seed, 10,000): a uniformly random rotation (a unit quaternion from four
// standard normals, normalised) and a translation of length uniform in [0, 1.2 D] in a uniformly
// random direction (three normals, normalised). Tessera gets them as Pose, FCL as Transform3d
// with the same rotation matrix and translation, Bullet as btTransform (the same matrix and
// translation rounded to float).
//   build/armadillo   Tessera: ObbTree::build (mean split, one triangle per leaf) on all
//                     threads (the subtrees below the top four levels in parallel), and
//                     build/armadillo/tessera_1thread the same on one thread;
//                     FCL: beginModel / addSubModel / endModel (its default, mean split, one
//                     triangle per leaf); none with the destructor; wall-clock time
//   boolean           every pose once per iteration, counting the colliding ones: collide()
//                     vs fcl::collide with the default CollisionRequest (boolean, one contact);
//                     boolean/bullet only the first 1,000 poses (GImpact has no early exit: it
//                     collects every overlapping leaf pair and clips every triangle pair, a few
//                     ms per pose; all 10,000 would take ~25 s an iteration): both meshes as
//                     btGImpactMeshShape with margin 0 (set before updateBound, so the leaf
//                     boxes are tight and a contact needs the triangles to meet, not come within
//                     the parts' default 0.1 margin), A at the identity, B at the pose, the
//                     btGImpactCollisionAlgorithm the btCollisionDispatcher finds for the pair
//                     (btGImpactCollisionAlgorithm::registerAlgorithm) made and run once per
//                     pose, as btCollisionWorld::contactPairTest does, but from the dispatcher's
//                     contact-point table (registerAlgorithm fills only that one, and
//                     contactPairTest looks in the closest-points one); the pose collides when
//                     the algorithm reports any contact point
//   distance          the first 500 poses where B does not touch A: minimumDistance() vs
//                     fcl::distance with the default DistanceRequest (exact: rel_err = abs_err
//                     = 0, no nearest points)
//   contacts          the first 500 poses where B touches A, every intersecting triangle pair:
//                     contacts() vs fcl::collide with num_max_contacts = 10^6 and enable_contact
//                     off (FCL then records one Contact per intersecting pair, which is what
//                     contacts() returns); contacts/fcl_points is the same with enable_contact
//                     on (FCL also computes contact points, normal and depth, up to two
//                     contacts per pair), for reference only
// Queries single-threaded, CPU time. After the runs, outside any timing, every query is made once
// by both libraries and the answers compared: boolean disagreements and the collide fraction, the
// worst relative distance difference (tolerance 1e-6), the poses whose contact pair sets differ;
// and Bullet's boolean answer on all 10,000 poses against Tessera's and FCL's (GImpact's
// triangle test clips each triangle by the other's edge planes in float, so it may differ on
// poses where the meshes barely touch; reported, not tuned for). Then a table of medians and
// tessera/peer ratios.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "median_reporter.h"
#include "tessera/collision/obb_tree.h"
#include "tessera/core/parallel.h"
#include "tessera/geometry/aabb.h"
#include "tessera/mesh/io/mesh_io.h"
#include "tessera/mesh/triangulate.h"

#ifdef TESSERA_HAVE_FCL
#include <fcl/config.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#endif

#ifdef TESSERA_HAVE_BULLET
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <BulletCollision/Gimpact/btGImpactCollisionAlgorithm.h>
#include <BulletCollision/Gimpact/btGImpactShape.h>
#include <LinearMath/btScalar.h>
#endif

namespace {

using namespace tessera;

constexpr uint32_t kPoseSeed = 20240707;
constexpr size_t kPoses = 10000;
constexpr double kMaxDistance = 1.2;  // centre distance, in units of the bounding-box diagonal
constexpr size_t kDistancePoses = 500;
constexpr size_t kContactPoses = 500;
constexpr double kDistanceTolerance = 1e-6;  // relative
constexpr size_t kBulletPoses = 1000;        // boolean/bullet: the first ones (see the header)

struct Setup {
  bool ok = false;
  std::string error;
  TriangleMesh a, b;  // centred (and B scaled); what both libraries get
  double diagonal = 0;
  std::vector<Pose> poses;
  ObbTree tree_a, tree_b;
  std::vector<size_t> separate, touching;  // the first kDistancePoses / kContactPoses of each
};

std::string meshPath(const char* name) {
  const char* dir = std::getenv("TESSERA_MESHES");
  return std::string(dir && *dir ? dir : "/work/data/meshes") + "/" + name;
}

Expected<TriangleMesh> loadMesh(const char* name) {
  Expected<io::MeshDocument> doc = io::readMesh(meshPath(name));
  if (!doc)
    return Status::errorf(
        "{} (set TESSERA_MESHES to a folder holding armadillo.off and bunny00.off: bash "
        "shared/scripts/get-meshes.sh DIR gives DIR/meshes)",
        doc.error());
  return triangulate(doc->mesh);
}

double diagonalOf(const TriangleMesh& m) {
  const Aabb box = boundingBox(m.positions);
  return double(length(box.max - box.min));
}

// Moves the bounding-box centre to the origin and scales by `scale` about it, in float.
void centre(TriangleMesh& m, float scale) {
  const Aabb box = boundingBox(m.positions);
  const Vec3f c = (box.min + box.max) * 0.5f;
  for (Vec3f& p : m.positions) p = (p - c) * scale;
}

std::vector<Pose> makePoses(double diagonal) {
  std::mt19937_64 rng(kPoseSeed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0, kMaxDistance * diagonal);
  std::vector<Pose> poses(kPoses);
  for (Pose& p : poses) {
    double w = normal(rng), x = normal(rng), y = normal(rng), z = normal(rng);
    const double n = std::sqrt(w * w + x * x + y * y + z * z);
    w /= n, x /= n, y /= n, z /= n;
    p.rotation =
        Mat3<double>::fromRows({1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                               {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                               {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)});
    Vec3d d{normal(rng), normal(rng), normal(rng)};
    d = normalize(d);
    p.translation = d * uniform(rng);
  }
  return poses;
}

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    Expected<TriangleMesh> a = loadMesh("armadillo.off");
    Expected<TriangleMesh> b = a ? loadMesh("bunny00.off") : Expected<TriangleMesh>(a.status());
    if (!a || !b) {
      s.error = !a ? a.error() : b.error();
      return s;
    }
    s.a = std::move(*a);
    s.b = std::move(*b);
    centre(s.a, 1.0f);
    centre(s.b, float(diagonalOf(s.a) / diagonalOf(s.b)));
    s.diagonal = diagonalOf(s.a);
    s.poses = makePoses(s.diagonal);
    Expected<ObbTree> ta = ObbTree::build(s.a), tb = ObbTree::build(s.b);
    if (!ta || !tb) {
      s.error = !ta ? ta.error() : tb.error();
      return s;
    }
    s.tree_a = std::move(*ta);
    s.tree_b = std::move(*tb);
    const Pose identity;
    for (size_t i = 0; i < s.poses.size(); ++i) {
      const bool hit = collide(s.tree_a, identity, s.tree_b, s.poses[i]);
      std::vector<size_t>& list = hit ? s.touching : s.separate;
      if (list.size() < (hit ? kContactPoses : kDistancePoses)) list.push_back(i);
    }
    s.ok = true;
    return s;
  }();
  return s;
}

bool ready(benchmark::State& state) {
  if (setup().ok) return true;
  state.SkipWithError(setup().error.c_str());
  return false;
}

void queryRate(benchmark::State& state, size_t queries) {
  state.counters["queries/s"] =
      benchmark::Counter(double(queries), benchmark::Counter::kIsIterationInvariantRate);
}

// ---------------------------------------------------------------------------------------------
// Tessera

// threads: 0 = all (the build splits the subtrees below its top levels over the threads).
void bmTesseraBuild(benchmark::State& state, int threads) {
  if (!ready(state)) return;
  const Setup& s = setup();
  const ThreadLimit limit(threads);
  for (auto _ : state) {
    Expected<ObbTree> t = ObbTree::build(s.a);
    benchmark::DoNotOptimize(t->nodes().data());
    state.PauseTiming();  // the destructor is not part of the build
    { Expected<ObbTree> gone = std::move(t); }
    state.ResumeTiming();
  }
  state.counters["triangles"] = double(s.a.triangleCount());
  state.counters["nodes"] = double(s.tree_a.nodes().size());
  queryRate(state, 1);
}

void bmTesseraBoolean(benchmark::State& state) {
  if (!ready(state)) return;
  const Setup& s = setup();
  const Pose identity;
  size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (const Pose& p : s.poses) hits += collide(s.tree_a, identity, s.tree_b, p);
    benchmark::DoNotOptimize(hits);
  }
  state.counters["colliding"] = double(hits);
  queryRate(state, s.poses.size());
}

void bmTesseraDistance(benchmark::State& state) {
  if (!ready(state)) return;
  const Setup& s = setup();
  const Pose identity;
  double sum = 0;
  for (auto _ : state) {
    sum = 0;
    for (size_t i : s.separate)
      sum += minimumDistance(s.tree_a, identity, s.tree_b, s.poses[i]).distance;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["mean_distance"] = sum / double(s.separate.size());
  queryRate(state, s.separate.size());
}

void bmTesseraContacts(benchmark::State& state) {
  if (!ready(state)) return;
  const Setup& s = setup();
  const Pose identity;
  size_t pairs = 0;
  for (auto _ : state) {
    pairs = 0;
    for (size_t i : s.touching) pairs += contacts(s.tree_a, identity, s.tree_b, s.poses[i]).size();
    benchmark::DoNotOptimize(pairs);
  }
  state.counters["pairs"] = double(pairs);
  queryRate(state, s.touching.size());
}

// ---------------------------------------------------------------------------------------------
// FCL

#ifdef TESSERA_HAVE_FCL

using FclModel = fcl::BVHModel<fcl::OBBRSSd>;

struct FclInput {
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
};

FclInput fclInput(const TriangleMesh& m) {
  FclInput in;
  in.vertices.reserve(m.positions.size());
  for (const Vec3f& p : m.positions)
    in.vertices.emplace_back(double(p.x), double(p.y), double(p.z));
  in.triangles.reserve(m.triangleCount());
  for (size_t t = 0; t < m.triangleCount(); ++t)
    in.triangles.emplace_back(m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]);
  return in;
}

std::unique_ptr<FclModel> fclBuild(const FclInput& in) {
  auto model = std::make_unique<FclModel>();
  model->beginModel(int(in.triangles.size()), int(in.vertices.size()));
  model->addSubModel(in.vertices, in.triangles);
  model->endModel();
  return model;
}

fcl::Transform3d fclPose(const Pose& p) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = p.rotation[r][c];
  t.translation() = fcl::Vector3d(p.translation.x, p.translation.y, p.translation.z);
  return t;
}

struct FclSetup {
  FclInput input_a;
  std::unique_ptr<FclModel> a, b;
  std::vector<fcl::Transform3d> poses;
};

const FclSetup& fclSetup() {
  static const FclSetup f = [] {
    FclSetup f;
    const Setup& s = setup();
    if (!s.ok) return f;
    f.input_a = fclInput(s.a);
    f.a = fclBuild(f.input_a);
    f.b = fclBuild(fclInput(s.b));
    f.poses.reserve(s.poses.size());
    for (const Pose& p : s.poses) f.poses.push_back(fclPose(p));
    return f;
  }();
  return f;
}

bool fclCollide(const FclSetup& f, size_t pose) {
  const fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(f.a.get(), fcl::Transform3d::Identity(), f.b.get(), f.poses[pose], request,
                      result) > 0;
}

double fclDistance(const FclSetup& f, size_t pose) {
  const fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  return fcl::distance(f.a.get(), fcl::Transform3d::Identity(), f.b.get(), f.poses[pose], request,
                       result);
}

// The intersecting pairs (A's triangle, B's triangle), sorted and without repeats.
std::vector<std::pair<uint32_t, uint32_t>> fclContacts(const FclSetup& f, size_t pose,
                                                       bool points) {
  const fcl::CollisionRequestd request(1000000, points);
  fcl::CollisionResultd result;
  fcl::collide(f.a.get(), fcl::Transform3d::Identity(), f.b.get(), f.poses[pose], request, result);
  std::vector<std::pair<uint32_t, uint32_t>> out;
  out.reserve(result.numContacts());
  for (size_t i = 0; i < result.numContacts(); ++i) {
    const fcl::Contactd& c = result.getContact(i);
    out.emplace_back(uint32_t(c.b1), uint32_t(c.b2));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void bmFclBuild(benchmark::State& state) {
  if (!ready(state)) return;
  const FclSetup& f = fclSetup();
  for (auto _ : state) {
    std::unique_ptr<FclModel> m = fclBuild(f.input_a);
    benchmark::DoNotOptimize(m.get());
    state.PauseTiming();
    m.reset();
    state.ResumeTiming();
  }
  state.counters["triangles"] = double(f.input_a.triangles.size());
  state.counters["nodes"] = double(f.a->getNumBVs());
  queryRate(state, 1);
}

void bmFclBoolean(benchmark::State& state) {
  if (!ready(state)) return;
  const FclSetup& f = fclSetup();
  size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (size_t i = 0; i < f.poses.size(); ++i) hits += fclCollide(f, i);
    benchmark::DoNotOptimize(hits);
  }
  state.counters["colliding"] = double(hits);
  queryRate(state, f.poses.size());
}

void bmFclDistance(benchmark::State& state) {
  if (!ready(state)) return;
  const Setup& s = setup();
  const FclSetup& f = fclSetup();
  double sum = 0;
  for (auto _ : state) {
    sum = 0;
    for (size_t i : s.separate) sum += fclDistance(f, i);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["mean_distance"] = sum / double(s.separate.size());
  queryRate(state, s.separate.size());
}

void bmFclContacts(benchmark::State& state, bool points) {
  if (!ready(state)) return;
  const Setup& s = setup();
  const FclSetup& f = fclSetup();
  const fcl::CollisionRequestd request(1000000, points);
  fcl::CollisionResultd result;
  size_t contacts = 0;
  for (auto _ : state) {
    contacts = 0;
    for (size_t i : s.touching) {
      result.clear();
      fcl::collide(f.a.get(), fcl::Transform3d::Identity(), f.b.get(), f.poses[i], request, result);
      contacts += result.numContacts();
    }
    benchmark::DoNotOptimize(contacts);
  }
  state.counters[points ? "contacts" : "pairs"] = double(contacts);
  queryRate(state, s.touching.size());
}

// Every query once by both libraries, outside the timing.
std::map<std::string, std::string> compare() {
  std::map<std::string, std::string> out;
  const Setup& s = setup();
  if (!s.ok) return out;
  const FclSetup& f = fclSetup();
  const Pose identity;
  char text[256];

  size_t differ = 0, hits_t = 0, hits_f = 0;
  for (size_t i = 0; i < s.poses.size(); ++i) {
    const bool t = collide(s.tree_a, identity, s.tree_b, s.poses[i]);
    const bool c = fclCollide(f, i);
    hits_t += t, hits_f += c, differ += t != c;
  }
  std::snprintf(text, sizeof text, "%zu of %zu poses differ; collide %.2f%% | %.2f%%", differ,
                s.poses.size(), 100.0 * double(hits_t) / double(s.poses.size()),
                100.0 * double(hits_f) / double(s.poses.size()));
  out["boolean"] = text;
  std::printf("boolean agreement: %s\n", text);

  double worst = 0, worst_witness = 0;
  size_t worst_pose = 0, over = 0;
  for (size_t i : s.separate) {
    const TreeDistance t = minimumDistance(s.tree_a, identity, s.tree_b, s.poses[i]);
    const double c = fclDistance(f, i);
    const double rel = std::abs(t.distance - c) / std::max(std::abs(c), 1e-300);
    if (rel > worst) worst = rel, worst_pose = i;
    over += rel > kDistanceTolerance;
    worst_witness =
        std::max(worst_witness, std::abs(length(t.point_a - t.point_b) - t.distance) / t.distance);
  }
  std::snprintf(text, sizeof text,
                "worst relative difference %.2e (pose %zu), %zu of %zu over %.0e; witness "
                "|pa-pb| vs distance %.1e",
                worst, worst_pose, over, s.separate.size(), kDistanceTolerance, worst_witness);
  out["distance"] = text;
  std::printf("distance agreement: %s\n", text);

  size_t pose_differ = 0, pairs_t = 0, pairs_f = 0, pairs_p = 0, only_t = 0, only_f = 0;
  for (size_t i : s.touching) {
    const auto t = contacts(s.tree_a, identity, s.tree_b, s.poses[i]);
    const auto c = fclContacts(f, i, false);
    pairs_p += fclContacts(f, i, true).size();
    pairs_t += t.size(), pairs_f += c.size();
    std::vector<std::pair<uint32_t, uint32_t>> d;
    std::set_difference(t.begin(), t.end(), c.begin(), c.end(), std::back_inserter(d));
    only_t += d.size();
    const size_t mine = d.size();
    d.clear();
    std::set_difference(c.begin(), c.end(), t.begin(), t.end(), std::back_inserter(d));
    only_f += d.size();
    pose_differ += mine + d.size() > 0;
  }
  std::snprintf(text, sizeof text,
                "%zu of %zu poses differ; pairs %zu | %zu (only tessera %zu, only fcl %zu; "
                "fcl_points pairs %zu)",
                pose_differ, s.touching.size(), pairs_t, pairs_f, only_t, only_f, pairs_p);
  out["contacts"] = text;
  std::printf("contacts agreement: %s\n", text);
  return out;
}

#endif  // TESSERA_HAVE_FCL

// ---------------------------------------------------------------------------------------------
// Bullet GImpact

#ifdef TESSERA_HAVE_BULLET

// One mesh: the double vertices and index triples the btTriangleIndexVertexArray points into
// (it copies nothing), and the GImpact shape over it.
struct BulletMesh {
  std::vector<double> vertices;  // x, y, z per vertex
  std::vector<uint32_t> indices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
  std::unique_ptr<btGImpactMeshShape> shape;
};

void bulletBuild(BulletMesh& out, const TriangleMesh& m) {
  out.vertices.reserve(3 * m.positions.size());
  for (const Vec3f& p : m.positions)
    out.vertices.insert(out.vertices.end(), {double(p.x), double(p.y), double(p.z)});
  out.indices = m.indices;
  btIndexedMesh part;
  part.m_numTriangles = int(m.triangleCount());
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(out.indices.data());
  part.m_triangleIndexStride = 3 * sizeof(uint32_t);
  part.m_numVertices = int(m.positions.size());
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(out.vertices.data());
  part.m_vertexStride = 3 * sizeof(double);
  part.m_vertexType = PHY_DOUBLE;
  out.array = std::make_unique<btTriangleIndexVertexArray>();
  out.array->addIndexedMesh(part, PHY_INTEGER);
  out.shape = std::make_unique<btGImpactMeshShape>(out.array.get());
  out.shape->setMargin(0);  // before updateBound: the leaf boxes are built with the margin
  out.shape->updateBound();
}

btTransform bulletPose(const Pose& p) {
  const auto& r = p.rotation;
  return btTransform(
      btMatrix3x3(btScalar(r[0][0]), btScalar(r[0][1]), btScalar(r[0][2]), btScalar(r[1][0]),
                  btScalar(r[1][1]), btScalar(r[1][2]), btScalar(r[2][0]), btScalar(r[2][1]),
                  btScalar(r[2][2])),
      btVector3(btScalar(p.translation.x), btScalar(p.translation.y), btScalar(p.translation.z)));
}

// The dispatcher and its objects are used by each query (B's transform, the algorithm and its
// manifold from the dispatcher's pools), so the set-up is not const.
struct BulletSetup {
  BulletMesh a, b;
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  btCollisionObject object_a, object_b;
  btDispatcherInfo info;
  std::vector<btTransform> poses;
};

BulletSetup& bulletSetup() {
  static BulletSetup u;
  static const bool built = [] {
    const Setup& s = setup();
    if (!s.ok) return false;
    bulletBuild(u.a, s.a);
    bulletBuild(u.b, s.b);
    u.configuration = std::make_unique<btDefaultCollisionConfiguration>();
    u.dispatcher = std::make_unique<btCollisionDispatcher>(u.configuration.get());
    btGImpactCollisionAlgorithm::registerAlgorithm(u.dispatcher.get());
    u.object_a.setCollisionShape(u.a.shape.get());
    u.object_a.setWorldTransform(btTransform::getIdentity());
    u.object_b.setCollisionShape(u.b.shape.get());
    u.poses.reserve(s.poses.size());
    for (const Pose& p : s.poses) u.poses.push_back(bulletPose(p));
    return true;
  }();
  (void)built;
  return u;
}

// Records whether GImpact reported any contact; the points themselves are not kept (the
// manifold the algorithm attached stays empty).
class BulletHit : public btManifoldResult {
 public:
  using btManifoldResult::btManifoldResult;
  void addContactPoint(const btVector3&, const btVector3&, btScalar) override { hit = true; }
  bool hit = false;
};

// What btCollisionWorld::contactPairTest does, with the contact-point algorithm (GImpact
// registers none for closest points, the table contactPairTest looks in).
bool bulletCollide(BulletSetup& u, size_t pose) {
  u.object_b.setWorldTransform(u.poses[pose]);
  const btCollisionObjectWrapper wa(nullptr, u.object_a.getCollisionShape(), &u.object_a,
                                    u.object_a.getWorldTransform(), -1, -1);
  const btCollisionObjectWrapper wb(nullptr, u.object_b.getCollisionShape(), &u.object_b,
                                    u.object_b.getWorldTransform(), -1, -1);
  btCollisionAlgorithm* algorithm =
      u.dispatcher->findAlgorithm(&wa, &wb, nullptr, BT_CONTACT_POINT_ALGORITHMS);
  BulletHit result(&wa, &wb);
  algorithm->processCollision(&wa, &wb, u.info, &result);
  algorithm->~btCollisionAlgorithm();
  u.dispatcher->freeCollisionAlgorithm(algorithm);
  return result.hit;
}

void bmBulletBoolean(benchmark::State& state) {
  if (!ready(state)) return;
  BulletSetup& u = bulletSetup();
  const size_t n = std::min(kBulletPoses, u.poses.size());
  size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    for (size_t i = 0; i < n; ++i) hits += bulletCollide(u, i);
    benchmark::DoNotOptimize(hits);
  }
  state.counters["colliding"] = double(hits);
  queryRate(state, n);
}

// Bullet's boolean answer on every pose against Tessera's (and FCL's), outside the timing.
void compareBullet(std::map<std::string, std::string>& out) {
  const Setup& s = setup();
  if (!s.ok) return;
  BulletSetup& u = bulletSetup();
  const Pose identity;
  size_t differ_t = 0, hits_b = 0, hits_t = 0;
#ifdef TESSERA_HAVE_FCL
  const FclSetup& f = fclSetup();
  size_t differ_f = 0, hits_f = 0;
#endif
  for (size_t i = 0; i < s.poses.size(); ++i) {
    const bool b = bulletCollide(u, i);
    const bool t = collide(s.tree_a, identity, s.tree_b, s.poses[i]);
    hits_b += b, hits_t += t, differ_t += b != t;
#ifdef TESSERA_HAVE_FCL
    const bool c = fclCollide(f, i);
    hits_f += c, differ_f += b != c;
#endif
  }
  const double n = double(s.poses.size());
  char text[256];
#ifdef TESSERA_HAVE_FCL
  std::snprintf(text, sizeof text,
                "%zu | %zu of %zu poses differ from tessera | fcl; collide %.2f%% (bullet) | "
                "%.2f%% | %.2f%%",
                differ_t, differ_f, s.poses.size(), 100.0 * double(hits_b) / n,
                100.0 * double(hits_t) / n, 100.0 * double(hits_f) / n);
#else
  std::snprintf(text, sizeof text,
                "%zu of %zu poses differ from tessera; collide %.2f%% (bullet) | %.2f%%", differ_t,
                s.poses.size(), 100.0 * double(hits_b) / n, 100.0 * double(hits_t) / n);
#endif
  out["bullet"] = text;
  std::printf("bullet boolean agreement: %s\n", text);
}

#endif  // TESSERA_HAVE_BULLET

// ---------------------------------------------------------------------------------------------

class RatioReporter : public tessera::bench::MedianReporter {
 public:
  void printTable(const std::map<std::string, std::string>& agreement) const {
    const Setup& s = setup();
    std::printf(
        "\nmedians, ms per iteration (wall for builds, CPU for queries) and queries/s, queries on "
        "one thread; A = armadillo (%zu "
        "triangles), B = bunny00 (%zu triangles), %zu poses\n",
        s.a.triangleCount(), s.b.triangleCount(), s.poses.size());
    std::printf("%-20s %8s %10s %10s %12s %12s %9s\n", "benchmark", "queries", "tessera ms",
                "peer ms", "tessera q/s", "peer q/s", "T/P q/s");
    auto q = [](const Row* r) {
      if (!r) return 0.0;
      auto it = r->counters.find("queries/s");
      return it == r->counters.end() ? 0.0 : it->second;
    };
    // Builds: wall ms; queries: CPU ms.
    auto line = [&](const char* label, size_t queries, const std::string& t, const std::string& f) {
      const Row *a = find(t), *b = find(f);
      const double qa = q(a), qb = q(b);
      const bool wall = t.rfind("build/", 0) == 0;
      auto ms = [&](const Row* r) { return r ? (wall ? r->real : r->cpu) : 0; };
      std::printf("%-20s %8zu %10.3f %10.3f %12.5g %12.5g %9.3f\n", label, queries, ms(a), ms(b),
                  qa, qb, qb > 0 ? qa / qb : 0);
    };
    line("build/armadillo", 1, "build/armadillo/tessera", "build/armadillo/fcl");
    line("build (1 thread)", 1, "build/armadillo/tessera_1thread", "build/armadillo/fcl");
    line("boolean", s.poses.size(), "boolean/tessera", "boolean/fcl");
    line("boolean (bullet 1k)", std::min(kBulletPoses, s.poses.size()), "boolean/tessera",
         "boolean/bullet");
    line("distance", s.separate.size(), "distance/tessera", "distance/fcl");
    line("contacts", s.touching.size(), "contacts/tessera", "contacts/fcl");
    line("contacts (points)", s.touching.size(), "contacts/tessera", "contacts/fcl_points");
    const Row *bt = find("build/armadillo/tessera"), *b1 = find("build/armadillo/tessera_1thread"),
              *bf = find("build/armadillo/fcl");
    if (bt && b1 && bf && bf->real > 0)
      std::printf("build wall-time ratio tessera/fcl: %.3f (%d threads), %.3f (1 thread)\n",
                  bt->real / bf->real, hardwareThreads(), b1->real / bf->real);
    std::printf(
        "peer = fcl, or bullet on the bullet line (its first %zu poses; tessera ms there is for "
        "all %zu); T/P q/s = tessera / peer queries per second (> 1: tessera faster)\n",
        std::min(kBulletPoses, s.poses.size()), s.poses.size());
    for (const auto& [k, v] : agreement) std::printf("agreement %-9s %s\n", k.c_str(), v.c_str());
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!setup().ok) std::fprintf(stderr, "note: %s\n", setup().error.c_str());

  auto reg = [](const char* name, auto fn) {
    return benchmark::RegisterBenchmark(name, fn)->Unit(benchmark::kMillisecond);
  };
  // Each Tessera benchmark followed by its FCL peer (and the boolean one by Bullet too).
  // Builds are timed by the wall clock (Tessera's uses the threads; FCL's one).
  reg("build/armadillo/tessera", [](benchmark::State& s) { bmTesseraBuild(s, 0); })->UseRealTime();
  reg("build/armadillo/tessera_1thread", [](benchmark::State& s) {
    bmTesseraBuild(s, 1);
  })->UseRealTime();
#ifdef TESSERA_HAVE_FCL
  reg("build/armadillo/fcl", bmFclBuild)->UseRealTime();
#endif
  reg("boolean/tessera", bmTesseraBoolean);
#ifdef TESSERA_HAVE_FCL
  reg("boolean/fcl", bmFclBoolean);
#endif
#ifdef TESSERA_HAVE_BULLET
  reg("boolean/bullet", bmBulletBoolean);
#endif
  reg("distance/tessera", bmTesseraDistance);
#ifdef TESSERA_HAVE_FCL
  reg("distance/fcl", bmFclDistance);
#endif
  reg("contacts/tessera", bmTesseraContacts);
#ifdef TESSERA_HAVE_FCL
  reg("contacts/fcl", [](benchmark::State& s) { bmFclContacts(s, false); });
  reg("contacts/fcl_points", [](benchmark::State& s) { bmFclContacts(s, true); });
#endif
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  // The agreement pass runs after the timings: Bullet's part of it allocates and frees enough
  // to leave the allocator in a state that slowed the tree builds timed after it (Tessera's
  // 41 → 56 ms on two threads, measured here), which a process that only builds trees never
  // sees. TESSERA_NO_COMPARE=1 skips it (for profiling one benchmark).
  const bool check = std::getenv("TESSERA_NO_COMPARE") == nullptr;
  std::map<std::string, std::string> agreement;
#ifdef TESSERA_HAVE_FCL
  std::printf("peer: FCL %s, fcl::BVHModel<fcl::OBBRSSd>\n", FCL_VERSION);
  if (check) agreement = compare();
#else
  std::fprintf(stderr,
               "note: built without FCL (libfcl-dev, TESSERA_HAVE_FCL); FCL rows skipped\n");
#endif
#ifdef TESSERA_HAVE_BULLET
  std::printf("peer: Bullet %d.%02d, btGImpactMeshShape, margin 0, btScalar = %s\n",
              BT_BULLET_VERSION / 100, BT_BULLET_VERSION % 100,
              sizeof(btScalar) == sizeof(double) ? "double" : "float");
  if (check) compareBullet(agreement);
#else
  std::fprintf(stderr,
               "note: built without Bullet (libbullet-dev, TESSERA_HAVE_BULLET); Bullet row "
               "skipped\n");
#endif

  reporter.printTable(agreement);
  benchmark::Shutdown();
  return 0;
}
