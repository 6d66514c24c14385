// Peer benchmark: Tessera's OBB trees (tessera/collision/obb_tree.h: build, the double-recursion
// boolean query, all contacting triangle pairs, minimum distance) against FCL 0.7
// (fcl::BVHModel<fcl::OBBRSSd>) on the same triangles and the same poses — issue 7 "Speed".
//
//   TESSERA_MESHES=/work/data/meshes build-bench/peer_collide_peer --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true
//
// Meshes (from TESSERA_MESHES, default /work/data/meshes; `bash shared/scripts/get-meshes.sh DIR`
// fetches them): A = armadillo.off moved so that its bounding-box centre is the origin, placed at
// the identity; B = bunny00.off centred the same way and scaled so that its bounding-box diagonal
// equals A's (D). The centring and scaling are done once in float on the TriangleMesh that
// Tessera builds from; FCL gets the same vertices widened to double and the same index triples
// (mesh order), so both libraries hold bit-identical double triangles.
// Poses of B (fixed seed, 10,000): a uniformly random rotation (a unit quaternion from four
// standard normals, normalised) and a translation of length uniform in [0, 1.2 D] in a uniformly
// random direction (three normals, normalised). Tessera gets them as Pose, FCL as Transform3d
// with the same rotation matrix and translation.
//   build/armadillo   Tessera: ObbTree::build (mean split, one triangle per leaf) on all
//                     threads (the subtrees below the top four levels in parallel), and
//                     build/armadillo/tessera_1thread the same on one thread;
//                     FCL: beginModel / addSubModel / endModel (its default, mean split, one
//                     triangle per leaf); none with the destructor; wall-clock time
//   boolean           every pose once per iteration, counting the colliding ones: collide()
//                     vs fcl::collide with the default CollisionRequest (boolean, one contact)
//   distance          the first 500 poses where B does not touch A: minimumDistance() vs
//                     fcl::distance with the default DistanceRequest (exact: rel_err = abs_err
//                     = 0, no nearest points)
//   contacts          the first 500 poses where B touches A, every intersecting triangle pair:
//                     contacts() vs fcl::collide with num_max_contacts = 10^6 and enable_contact
//                     off (FCL then records one Contact per intersecting pair, which is what
//                     contacts() returns); contacts/fcl_points is the same with enable_contact
//                     on (FCL also computes contact points, normal and depth, up to two
//                     contacts per pair), for reference only
// Queries single-threaded, CPU time. Before the runs, outside any timing, every query is made once
// by both libraries and the answers compared: boolean disagreements and the collide fraction, the
// worst relative distance difference (tolerance 1e-6), the poses whose contact pair sets differ.
// After the runs a table of medians and tessera/fcl ratios.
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

namespace {

using namespace tessera;

constexpr uint32_t kPoseSeed = 20240707;
constexpr size_t kPoses = 10000;
constexpr double kMaxDistance = 1.2;  // centre distance, in units of the bounding-box diagonal
constexpr size_t kDistancePoses = 500;
constexpr size_t kContactPoses = 500;
constexpr double kDistanceTolerance = 1e-6;  // relative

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
                "fcl ms", "tessera q/s", "fcl q/s", "T/F q/s");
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
    line("distance", s.separate.size(), "distance/tessera", "distance/fcl");
    line("contacts", s.touching.size(), "contacts/tessera", "contacts/fcl");
    line("contacts (points)", s.touching.size(), "contacts/tessera", "contacts/fcl_points");
    const Row *bt = find("build/armadillo/tessera"), *b1 = find("build/armadillo/tessera_1thread"),
              *bf = find("build/armadillo/fcl");
    if (bt && b1 && bf && bf->real > 0)
      std::printf("build wall-time ratio tessera/fcl: %.3f (%d threads), %.3f (1 thread)\n",
                  bt->real / bf->real, hardwareThreads(), b1->real / bf->real);
    std::printf("T/F q/s = tessera / fcl queries per second (> 1: tessera faster)\n");
    for (const auto& [k, v] : agreement) std::printf("agreement %-9s %s\n", k.c_str(), v.c_str());
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!setup().ok) std::fprintf(stderr, "note: %s\n", setup().error.c_str());

  std::map<std::string, std::string> agreement;
#ifdef TESSERA_HAVE_FCL
  std::printf("peer: FCL %s, fcl::BVHModel<fcl::OBBRSSd>\n", FCL_VERSION);
  agreement = compare();
#else
  std::fprintf(stderr,
               "note: built without FCL (libfcl-dev, TESSERA_HAVE_FCL); FCL rows skipped\n");
#endif

  auto reg = [](const char* name, auto fn) {
    return benchmark::RegisterBenchmark(name, fn)->Unit(benchmark::kMillisecond);
  };
  // Each Tessera benchmark followed by its FCL peer.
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
  reporter.printTable(agreement);
  benchmark::Shutdown();
  return 0;
}
