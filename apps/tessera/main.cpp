// tessera — the command line of the Tessera engine core. One file per subcommand.
#include <cstdio>
#include <vector>

#include "command.h"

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
