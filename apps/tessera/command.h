// Shared pieces of the tessera subcommands: exit codes and how each subcommand plugs in.
//
// Exit status, the same for every subcommand: 0 ok; 1 bad input (stderr names the file and the
// place); 2 usage error (CLI11 prints what was wrong and the usage line).
#pragma once

#include <CLI/CLI.hpp>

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

}  // namespace tessera::cli
