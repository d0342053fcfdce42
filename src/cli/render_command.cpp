// deflect render SCENE -o OUT: the image, written atomically (temporary file, then rename).
#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include "cli/command.h"
#include "image/image_writer.h"
#include "render/interrupt.h"
#include "render/progress.h"
#include "render/renderer.h"
#include "scene/json/input_error.h"
#include "scene/scene_loader.h"

namespace deflect::cli {
namespace {

struct RenderArgs {
  SceneArgs scene;
  std::string output;
  std::optional<int> width, height, spp, threads;
  bool quiet = false;
  bool write_partial = false;
};

const char* signal_name(int signal) {
  return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : signal == SIGHUP ? "SIGHUP" : "a signal";
}

int run_render(const RenderArgs& args, const std::string& command_line) {
  const std::filesystem::path output(args.output);
  if (const int code = check_output_path(args.output, [](const auto& p) { (void)image_format_for(p); })) return code;
  if (would_overwrite(output, args.scene.scene)) {
    std::cerr << args.output << ": error: the output is the scene file itself; choose another output\n";
    return kExitUsage;
  }
  install_interrupt_handlers();
  return report_errors([&] {
    LoadOptions options = args.scene.load_options();
    options.film_width = args.width;
    options.film_height = args.height;
    options.film_spp = args.spp;
    const LoadedScene loaded = load_scene(args.scene.scene, options);
    print_warnings(loaded.warnings);
    if (const int code = refuse_overwriting_inputs(args.output, loaded)) return code;

    RenderOptions render_options;
    render_options.threads = args.threads.value_or(0);
    render_options.progress = !args.quiet && ProgressBar::stderr_is_terminal();
    render_options.keep_partial = args.write_partial;
    const auto start = std::chrono::steady_clock::now();
    RenderStats stats;
    const Image image = render(loaded.scene, render_options, &stats);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto made = provenance(command_line, loaded.json);
    std::map<std::string, std::string> metadata(made.begin(), made.end());
    // Nothing finished: an empty image would only replace an earlier output.
    if (stats.interrupted_by != 0 && stats.pixels_done == 0) {
      std::cerr << fmt::format("deflect: interrupted before any pixel was finished; nothing written{}\n",
                               std::filesystem::exists(output) ? fmt::format(" ({} is as it was)", args.output) : "");
      return 128 + stats.interrupted_by;
    }
    if (stats.interrupted_by != 0)
      metadata["deflect:partial"] = fmt::format("interrupted by {} after {} of {} tiles of 16x16 pixels; the pixels "
                                                "not rendered are transparent black",
                                                signal_name(stats.interrupted_by), stats.tiles_done, stats.tiles_total);
    write_image_atomically(image, output, metadata);
    if (stats.interrupted_by != 0) {
      std::cerr << fmt::format("deflect: interrupted: wrote the partial image {} ({} of {} tiles)\n", args.output,
                               stats.tiles_done, stats.tiles_total);
      return 128 + stats.interrupted_by;
    }
    if (stats.truncated_rays > 0)
      std::cerr << fmt::format(
          "deflect: warning: {} rays reached the limit of {} flattening pieces (max_pieces_per_ray); their "
          "curves may stray beyond the tolerance\n",
          stats.truncated_rays, loaded.scene.max_pieces_per_ray);
    if (!args.quiet)
      std::cerr << fmt::format("deflect: wrote {} ({}x{}, {} spp) in {:.2f} s\n", args.output, image.width,
                               image.height, loaded.scene.film.spp, seconds);
    return kExitOk;
  });
}

}  // namespace

Subcommand add_render_command(CLI::App& parent, int argc, char** argv) {
  auto args = std::make_shared<RenderArgs>();
  auto* app = parent.add_subcommand(
      "render", "Render a scene (.png: 8-bit sRGB RGBA, alpha = coverage; .exr: linear float RGBA)");
  add_scene_options(*app, args->scene);
  app->add_option("-o,--output", args->output, "Output image, .png or .exr")->required();
  app->add_option("--width", args->width, "Override film/width (pixels)")->transform(film_side());
  app->add_option("--height", args->height, "Override film/height (pixels)")->transform(film_side());
  app->add_option("--spp", args->spp, "Override film/spp (samples per pixel)")->transform(spp_count());
  app->add_option("--threads", args->threads, "Worker threads, 1 to 1024 (default: all cores)")->transform(thread_count());
  app->add_flag("-q,--quiet", args->quiet, "No progress bar and no summary line");
  app->add_flag("--write-partial", args->write_partial,
                "On Ctrl-C or SIGTERM, write the pixels finished so far (marked \"deflect:partial\" in the file's "
                "metadata) instead of nothing");
  const std::string command_line = joined_command_line(argc, argv);
  return {app, [args, command_line] { return run_render(*args, command_line); }};
}

}  // namespace deflect::cli
