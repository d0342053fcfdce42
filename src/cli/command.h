#pragma once
// Each subcommand lives in its own file and registers itself on the app;
// main() only parses and runs the one that was chosen.
// Exit codes: 0 success, 1 bad input (with a clear message), 2 bad usage.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene_loader.h"

namespace deflect::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;  // called after parsing when `app` was chosen
};

// The command line for output metadata, as `deflect ARGS...` with the words a
// shell would read back, less what does not change the output (-o, --threads,
// --max-memory, -q, --write-partial): so the same render writes the same bytes
// whatever the thread count or the file's name.
std::string joined_command_line(int argc, char** argv);

// What every output image says of how it was made: "Software", "deflect:version",
// "deflect:command" and "deflect:scene" (the scene as loaded, compact JSON).
std::vector<std::pair<std::string, std::string>> provenance(const std::string& command_line,
                                                            const std::string& scene_json);

Subcommand add_render_command(CLI::App& parent, int argc, char** argv);
Subcommand add_transform_command(CLI::App& parent);
Subcommand add_validate_command(CLI::App& parent);
Subcommand add_bake_command(CLI::App& parent, int argc, char** argv);  // bake_command.cpp (meshes)
Subcommand add_warp_command(CLI::App& parent, int argc, char** argv);  // warp_command.cpp (2-D images)
Subcommand add_voxelize_command(CLI::App& parent);                     // voxelize_command.cpp (volumes)

// Checks for numeric options that say what is wrong in plain words (CLI11's
// own print their range with 300 digits): "--width: must be from 1 to 65536,
// got 0". Integer options take decimal only, whole, and written any way
// strtod reads ("010" is 10, not CLI11's octal 8; "1e3" is 1000). They
// rewrite the text, so an integer option takes them with ->transform(), not ->check().
const CLI::Validator& positive_whole_number();
CLI::Validator whole_number_from(int lo, int hi);
const CLI::Validator& non_negative_number();
// --threads: 1 to kMaxThreads (TBB's arena crashed at some 70,000).
inline constexpr int kMaxThreads = 1024;
CLI::Validator thread_count();
// --width, --height: 1 to kMaxFilmSide; --spp: 1 to kMaxSpp (the scene file's limits).
CLI::Validator film_side();
CLI::Validator spp_count();

// Options every scene-reading command shares.
struct SceneArgs {
  std::string scene;
  bool allow_foldover = false;
  std::vector<std::string> overrides;
  std::uint64_t max_memory = default_memory_limit();

  // film_memory: false for commands that render nothing (the film is never allocated).
  LoadOptions load_options(bool film_memory = true) const {
    LoadOptions options(allow_foldover, overrides);
    options.max_memory = max_memory;
    options.film_memory = film_memory;
    return options;
  }
};
void add_scene_options(CLI::App& app, SceneArgs& args);
// --max-memory SIZE, parsed into `bytes` (a bad size is a usage error).
void add_max_memory_option(CLI::App& app, std::uint64_t& bytes);

// Checks an output path before any work: `check_format` throws InputError for an
// unknown extension (exit 2); a missing folder is bad input (exit 1). Returns 0
// when the path is usable, else the exit code, after printing the message.
int check_output_path(const std::string& output, const std::function<void(const std::filesystem::path&)>& check_format);
// Whether writing `output` would replace the file `input` (the same file by
// any name): a command must not overwrite what it reads.
bool would_overwrite(const std::filesystem::path& output, const std::filesystem::path& input);
// Says so on stderr, and returns kExitUsage, when `output` is a file the
// loaded scene read (a mesh, a texture, a volume); 0 otherwise.
int refuse_overwriting_inputs(const std::string& output, const LoadedScene& loaded);

// Runs `body`, turning input errors into a message and exit code 1.
int report_errors(const std::function<int()>& body);

// Each warning on its own line of stderr.
void print_warnings(const std::vector<std::string>& warnings);

}  // namespace deflect::cli
