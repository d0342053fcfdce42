// deflect: render scenes through ray deflectors, map points through the field,
// check scene files.
#include <iostream>

#include "cli/command.h"
#include "core/signal_cleanup.h"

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "deflect: error: " << e.what() << "\nRun 'deflect --help' for usage.\n";
    return kExitUsage;
  }
  for (const Subcommand& c : commands)
    if (*c.app) return c.run();
  return kExitUsage;
}
