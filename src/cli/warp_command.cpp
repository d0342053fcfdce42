// deflect warp: work in progress; replaced by the full command.
#include <iostream>

#include "cli/command.h"

namespace deflect::cli {

Subcommand add_warp_command(CLI::App& parent, int, char**) {
  auto* app = parent.add_subcommand("warp", "Warp a 2-D image with deflectors (not available yet)");
  app->allow_extras();
  return {app, [] {
            std::cerr << "deflect: error: 'warp' is not available in this build yet\n";
            return kExitUsage;
          }};
}

}  // namespace deflect::cli
