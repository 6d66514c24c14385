// tessera collide A B — collision queries between two meshes with OBB trees (seed 002 §10:
// OBB trees and their double recursion; src/tessera/collision/collide.h). A is at the
// identity; a pose places B by x_world = R(q) · x_B + t with q = (w, x, y, z) normalised.
//
//   --pose "qw,qx,qy,qz,tx,ty,tz"   one pose (default: the identity)
//   --poses FILE --out FILE          one `idx qw qx qy qz tx ty tz` per line (`#` lines and
//                                    blank lines ignored); writes one `idx result` line per pose
//   --mode boolean|contacts|distance|penetration
//                                    result: 1/0, the number of contacting triangle pairs, the
//                                    minimum distance (0 for colliding poses), or the penetration
//                                    depth estimate (collision/penetration.h; 0 when apart)
//   --tree obb|aabb                  the bounding-volume tree (default obb)
//   --threads N, --json              {"build_ms", "queries", "queries_per_s", "colliding"}
//
// Exit 1 for a bad mesh file or pose file (the message names the file and line), 2 for bad
// flags.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "scene_loader.h"
#include "tessera/collision/collide.h"
#include "tessera/core/parallel.h"
#include "tessera/core/quat.h"

namespace tessera::cli {
namespace {

struct CollideOptions {
  std::string a, b;
  std::string pose;
  std::string poses, out;
  std::string mode = "boolean";
  std::string tree = "obb";
  int threads = 0;
  bool json = false;
};

struct IndexedPose {
  long long idx = 0;
  Pose pose;
};

// Seven numbers → a pose; false with a reason when they are not finite or q is zero.
bool makePose(const double v[7], Pose& pose, std::string& why) {
  for (int i = 0; i < 7; ++i)
    if (!std::isfinite(v[i])) {
      why = "a value is not finite";
      return false;
    }
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
  if (!(n > 1e-12)) {
    why = "the quaternion is zero";
    return false;
  }
  const Quat<double> q{v[0] / n, v[1] / n, v[2] / n, v[3] / n};
  pose.rotation = q.toMatrix();
  pose.translation = {v[4], v[5], v[6]};
  return true;
}

Pose parsePoseFlag(const std::string& text) {
  double v[7];
  char rest = 0;
  const int n = std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2],
                            &v[3], &v[4], &v[5], &v[6], &rest);
  Pose pose;
  std::string why;
  if (n != 7) throw UsageError{fmt::format("--pose wants qw,qx,qy,qz,tx,ty,tz, not '{}'", text)};
  if (!makePose(v, pose, why)) throw UsageError{fmt::format("--pose '{}': {}", text, why)};
  return pose;
}

Expected<std::vector<IndexedPose>> readPoses(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::errorf("{}: cannot open the pose file", path);
  std::vector<IndexedPose> poses;
  std::string line;
  for (long long number = 1; std::getline(in, line); ++number) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    IndexedPose p;
    double v[7];
    s >> p.idx;
    for (double& x : v) s >> x;
    std::string extra;
    if (!s || (s >> extra))
      return Status::errorf("{}:{}: want `idx qw qx qy qz tx ty tz`, got '{}'", path, number,
                            line.substr(0, 120));
    std::string why;
    if (!makePose(v, p.pose, why)) return Status::errorf("{}:{}: {}", path, number, why);
    poses.push_back(p);
  }
  return poses;
}

std::string formatDistance(double d) {
  return fmt::format("{:.9g}", d);
}

int run(const CollideOptions& o) {
  if (o.mode != "boolean" && o.mode != "contacts" && o.mode != "distance" &&
      o.mode != "penetration")
    throw UsageError{
        fmt::format("--mode wants boolean, contacts, distance or penetration, not '{}'", o.mode)};
  if (o.tree != "obb" && o.tree != "aabb")
    throw UsageError{fmt::format("--tree wants obb or aabb, not '{}'", o.tree)};
  if (!o.poses.empty() && !o.pose.empty())
    throw UsageError{"--pose and --poses exclude each other"};
  if (!o.out.empty() && o.poses.empty()) throw UsageError{"--out needs --poses"};
  ThreadLimit limit(o.threads);
  std::vector<IndexedPose> poses;
  if (!o.poses.empty()) {
    auto p = readPoses(o.poses);
    if (!p) {
      std::fprintf(stderr, "tessera collide: %s\n", p.status().message().c_str());
      return kExitBadInput;
    }
    poses = std::move(*p);
  } else {
    poses.push_back({0, o.pose.empty() ? Pose{} : parsePoseFlag(o.pose)});
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  ObbTree trees[2];
  const std::string* paths[2] = {&o.a, &o.b};
  for (int k = 0; k < 2; ++k) {
    auto mesh = loadTriangleMesh(*paths[k]);
    if (!mesh) {
      std::fprintf(stderr, "tessera collide: %s\n", mesh.status().message().c_str());
      return kExitBadInput;
    }
    ObbTreeOptions tree_options;
    tree_options.axis_aligned = o.tree == "aabb";
    auto tree = ObbTree::build(*mesh, tree_options);
    if (!tree) {
      std::fprintf(stderr, "tessera collide: %s: %s\n", paths[k]->c_str(),
                   tree.status().message().c_str());
      return kExitBadInput;
    }
    trees[k] = std::move(*tree);
  }
  const double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const CollideQuery query = o.mode == "boolean"    ? CollideQuery::kBoolean
                             : o.mode == "contacts" ? CollideQuery::kContacts
                             : o.mode == "distance" ? CollideQuery::kDistance
                                                    : CollideQuery::kPenetration;
  // Each pose's result in its own slot: the output does not depend on the thread count.
  std::vector<double> result(poses.size());
  const auto t1 = Clock::now();
  parallelFor(poses.size(), 16, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const CollideResult r = collide(trees[0], {}, trees[1], poses[i].pose, {query});
      switch (query) {
        case CollideQuery::kBoolean:
          result[i] = r.colliding ? 1 : 0;
          break;
        case CollideQuery::kContacts:
          result[i] = double(r.pairs.size());
          break;
        case CollideQuery::kDistance:
          result[i] = r.distance.distance;
          break;
        case CollideQuery::kPenetration:
          result[i] = r.penetration.depth;
          break;
      }
    }
  });
  const double query_s = std::chrono::duration<double>(Clock::now() - t1).count();
  size_t colliding = 0;
  for (double r : result) colliding += o.mode == "distance" ? r == 0 : r > 0;
  auto text = [&](size_t i) {
    return o.mode == "distance" || o.mode == "penetration" ? formatDistance(result[i])
                                                           : fmt::format("{}", result[i]);
  };
  if (!o.poses.empty()) {
    std::string lines;
    for (size_t i = 0; i < poses.size(); ++i)
      lines += fmt::format("{} {}\n", poses[i].idx, text(i));
    if (o.out.empty()) {
      std::fputs(lines.c_str(), stdout);
    } else {
      std::ofstream out(o.out, std::ios::binary);
      out << lines;
      if (!out) {
        std::fprintf(stderr, "tessera collide: %s: cannot write\n", o.out.c_str());
        return kExitBadInput;
      }
    }
  }
  if (o.json) {
    std::printf(
        "{\"build_ms\": %.3f, \"queries\": %zu, \"queries_per_s\": %.1f, \"colliding\": %zu}\n",
        build_ms, poses.size(), query_s > 0 ? double(poses.size()) / query_s : 0.0, colliding);
  } else if (o.poses.empty()) {
    std::printf("%s %s\n", o.mode == "boolean" ? "colliding" : o.mode.c_str(), text(0).c_str());
  }
  return kExitOk;
}

}  // namespace

Action addCollide(CLI::App& app) {
  auto o = std::make_shared<CollideOptions>();
  CLI::App* sub = app.add_subcommand("collide", "Collision queries between two meshes (OBB trees)");
  sub->add_option("A", o->a, "Mesh at the identity")->required()->check(CLI::ExistingFile);
  sub->add_option("B", o->b, "Mesh placed by the pose")->required()->check(CLI::ExistingFile);
  sub->add_option("--pose", o->pose, "B's pose qw,qx,qy,qz,tx,ty,tz");
  sub->add_option("--poses", o->poses, "File of `idx qw qx qy qz tx ty tz` lines")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Results, one `idx result` line per pose");
  sub->add_option("--mode", o->mode, "boolean, contacts, distance or penetration");
  sub->add_option("--tree", o->tree, "Bounding-volume tree: obb or aabb");
  sub->add_option("--threads", o->threads, "Threads (0: all)")->check(CLI::Range(0, 1024));
  sub->add_flag("--json", o->json, "Print build time and query rate as JSON");
  return [o] { return run(*o); };
}

}  // namespace tessera::cli
