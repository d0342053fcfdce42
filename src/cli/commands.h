#pragma once
// The subcommands of the deflect executable; each returns the process exit code.
#include <optional>
#include <string>
#include <vector>

namespace deflect::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

struct CommonArgs {
  bool allow_foldover = false;
  std::vector<std::string> overrides;
};

struct RenderArgs {
  std::string scene, output;
  std::optional<int> width, height, spp, threads;
  bool quiet = false;
  CommonArgs common;
};

struct TransformArgs {
  std::string scene;
  bool inverse = false;
  CommonArgs common;
};

struct ValidateArgs {
  std::string scene;
  CommonArgs common;
};

int run_render(const RenderArgs& args, int argc, char** argv);
int run_transform(const TransformArgs& args);
int run_validate(const ValidateArgs& args);

}  // namespace deflect::cli
