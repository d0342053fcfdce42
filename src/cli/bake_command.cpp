// deflect bake: work in progress; replaced by the full command.
#include <iostream>

#include "cli/command.h"

namespace deflect::cli {

Subcommand add_bake_command(CLI::App& parent, int, char**) {
  auto* app = parent.add_subcommand("bake", "Write each mesh as it appears in the deformed space (.obj or .ply) (not available yet)");
  app->allow_extras();
  return {app, [] {
            std::cerr << "deflect: error: 'bake' is not available in this build yet\n";
            return kExitUsage;
          }};
}

}  // namespace deflect::cli
