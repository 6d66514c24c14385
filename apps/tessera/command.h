// Shared pieces of the tessera subcommands: exit codes and how each subcommand plugs in.
//
// Exit status, the same for every subcommand: 0 ok; 1 bad input (stderr names the file and the
// place); 2 usage error (CLI11 prints what was wrong and the usage line).
#pragma once

#include <CLI/CLI.hpp>

#include "tessera/core/error.h"
#include "tessera/geometry/sphere.h"
#include "tessera/scene/camera.h"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace tessera::cli {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;

// A usage error found after parsing (a value CLI11 cannot check, e.g. an impossible {p,q}).
struct UsageError {
  std::string message;
};

// "WxH" with each side in 1..max_side (--size of render and draw2d); UsageError otherwise.
std::pair<int, int> parseImageSize(const std::string& text, int max_side);

// The camera flags `render`, `lod terrain` (and their followers) share: --eye, --target, --up
// (x,y,z each) and --fovy (vertical, degrees, its default shown).
void addCameraOptions(CLI::App& sub, std::vector<float>& eye, std::vector<float>& target,
                      std::vector<float>& up, float& fovy);

// The median of timings (0 for none; the mean of the middle two for an even count).
double median(std::vector<double> v);

// The camera of a subcommand that views one mesh or scene with the render camera flags: with
// --eye/--target a look-at camera (near/far from `bounds`), else the bounds framed as `render`
// frames them (render/framing.h). UsageError for --eye without --target or a non-finite value.
Expected<Camera> cameraFromFlags(const std::vector<float>& eye, const std::vector<float>& target,
                                 const std::vector<float>& up, float fovy, int width, int height,
                                 const Sphere& bounds);

// Each subcommand adds itself to the app and returns the action to run when it was chosen.
// The action returns the exit status; it may throw UsageError.
using Action = std::function<int()>;
Action addInfo(CLI::App& app);
Action addConvert(CLI::App& app);
Action addGenerate(CLI::App& app);
Action addScene(CLI::App& app);
Action addBench(CLI::App& app);
Action addRender(CLI::App& app);
Action addDraw2d(CLI::App& app);
Action addCollide(CLI::App& app);
Action addLod(CLI::App& app);
Action addSimplify(CLI::App& app);
Action addRaycast(CLI::App& app);
Action addPick(CLI::App& app);

}  // namespace tessera::cli
