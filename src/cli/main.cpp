// deflect: render scenes through ray deflectors, map points through the field,
// check scene files.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "core/signal_cleanup.h"
#include "scene/json/did_you_mean.h"

int main(int argc, char** argv) {
  using namespace deflect::cli;
  // Every command's temporary outputs go with it if Ctrl-C or SIGTERM stops it
  // (render takes the signals over to stop between tiles).
  deflect::install_cleanup_on_signal();
  CLI::App app{"deflect: deform space by bending the rays that render it (Kurzion & Yagel ray deflectors)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("deflect ") + DEFLECT_VERSION);

  const std::vector<Subcommand> commands = {
      add_render_command(app, argc, argv),
      add_transform_command(app),
      add_validate_command(app),
      add_bake_command(app, argc, argv),
      add_warp_command(app, argc, argv),
      add_voxelize_command(app),
  };

  // A first word that names no command is most likely a misspelt one.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const Subcommand& c : commands) names.push_back(c.app->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const auto guess = deflect::closest_match(argv[1], names);
      std::cerr << "deflect: error: unknown command '" << argv[1] << "'"
                << (guess ? "; did you mean '" + *guess + "'?" : std::string()) << "\nRun 'deflect --help' for usage.\n";
      return kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // The command's own help, where the error is in one.
    std::string help = "deflect --help";
    for (const Subcommand& c : commands)
      if (argc > 1 && c.app->get_name() == argv[1]) help = "deflect " + c.app->get_name() + " --help";
    std::cerr << "deflect: error: " << e.what() << "\nRun '" << help << "' for usage.\n";
    return kExitUsage;
  }
  for (const Subcommand& c : commands)
    if (*c.app) {
      const int code = c.run();
      // Results nobody received are no success: transform and validate print
      // theirs, and a full disk behind stdout loses them.
      std::cout.flush();
      if (code == kExitOk && !std::cout) {
        std::cerr << "deflect: error: cannot write to standard output\n";
        return kExitBadInput;
      }
      return code;
    }
  return kExitUsage;
}
