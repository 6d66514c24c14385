// tessera — the command line of the Tessera engine core. One file per subcommand.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "command.h"
#include "tessera/render/framing.h"

namespace tessera::cli {

std::pair<int, int> parseImageSize(const std::string& text, int max_side) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > max_side || h > max_side)
    throw UsageError{
        fmt::format("--size wants WxH with sides 1..{} (e.g. 640x480), not '{}'", max_side, text)};
  return {w, h};
}

void addCameraOptions(CLI::App& sub, std::vector<float>& eye, std::vector<float>& target,
                      std::vector<float>& up, float& fovy) {
  sub.add_option("--eye", eye, "Eye position x,y,z")->delimiter(',')->expected(3);
  sub.add_option("--target", target, "Point looked at x,y,z")->delimiter(',')->expected(3);
  sub.add_option("--up", up, "Up hint x,y,z (default 0,1,0)")->delimiter(',')->expected(3);
  sub.add_option("--fovy", fovy, "Vertical field of view, degrees")
      ->check(CLI::Range(0.01f, 179.0f))
      ->capture_default_str();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

Expected<Camera> cameraFromFlags(const std::vector<float>& eye, const std::vector<float>& target,
                                 const std::vector<float>& up, float fovy, int width, int height,
                                 const Sphere& bounds) {
  if (eye.empty() != target.empty()) throw UsageError{"--eye and --target go together"};
  auto vec = [](const std::vector<float>& v, const char* name) {
    for (float c : v)
      if (!std::isfinite(c)) throw UsageError{fmt::format("{}: {} is not finite", name, c)};
    return Vec3f{v[0], v[1], v[2]};
  };
  if (eye.empty()) return frameBounds(bounds, width, height, fovy);
  const Vec3f u = up.empty() ? Vec3f{0, 1, 0} : vec(up, "--up");
  return cameraFromLookAt(vec(eye, "--eye"), vec(target, "--target"), u, fovy, width, height, {},
                          {}, bounds);
}

}  // namespace tessera::cli

int main(int argc, char** argv) {
  using namespace tessera::cli;
  CLI::App app{"tessera: a 3D engine core that needs no GPU", "tessera"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tessera 0.1.0");
  std::vector<std::pair<CLI::App*, Action>> commands;
  auto add = [&](Action (*adder)(CLI::App&)) {
    size_t before = app.get_subcommands({}).size();
    Action action = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(action));
  };
  add(addInfo);
  add(addConvert);
  add(addGenerate);
  add(addScene);
  add(addBench);
  add(addRender);
  add(addDraw2d);
  add(addCollide);
  add(addLod);
  add(addSimplify);
  add(addRaycast);
  add(addPick);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);  // prints help, version or the usage error
    return code == 0 ? kExitOk : kExitUsage;
  }
  for (auto& [sub, action] : commands) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (const UsageError& e) {
      std::fprintf(stderr, "tessera %s: %s\n", sub->get_name().c_str(), e.message.c_str());
      std::fprintf(stderr, "Run with --help for more information.\n");
      return kExitUsage;
    }
  }
  return kExitUsage;
}
