// deflect warp IN -o OUT --deflector CX,CY,GX,GY,R ... | --scene FILE.json:
// warp a 2-D image through deflectors (docs/warp.md). Output pixel p shows the
// input at T_all(p). Exit codes: 0 ok; 2 usage (options, --deflector texts,
// output extension, --frames range); 1 bad input (scene files, foldover,
// unreadable or oversized images, write failures).
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>
#include <optional>

#include "cli/command.h"
#include "scene/json/input_error.h"
#include "warp/warp_job.h"
#include "warp/warp_limits.h"

namespace deflect::cli {
namespace {

namespace fs = std::filesystem;
using namespace deflect::warp;

struct WarpArgs {
  std::string input, output, scene, filter = "bilinear", border = "clamp";
  std::vector<std::string> deflectors;
  std::optional<int> frames, threads;
  int png_level = 1;
  bool allow_foldover = false, quiet = false;
  std::uint64_t max_memory = default_memory_limit();
};

// Everything that can be checked without reading a file; throws UsageError.
WarpJob usage_checked_job(const WarpArgs& args) {
  WarpJob job;
  job.input = args.input;
  job.output = args.output;
  // Every file the run writes: with --frames, OUT_0000.ext ... (any of them may be the input).
  const std::vector<fs::path> targets =
      args.frames && *args.frames >= 1 && *args.frames <= kMaxFrames ? frame_paths(job.output, *args.frames)
                                                                     : std::vector<fs::path>{job.output};
  for (const fs::path& target : targets)
    for (const std::string& read : {args.input, args.scene})
      if (!read.empty() && would_overwrite(target, read))
        throw UsageError(fmt::format("{}: the output is the {} itself; choose another output", target.string(),
                                     read == args.input ? "input image" : "scene file"));
  const auto format = output_format_for(job.output);
  if (!format)
    throw UsageError(fmt::format("{}: unsupported output format '{}' (use {})", args.output,
                                 fs::path(args.output).extension().string(), kOutputFormatList));
  job.options.filter = *parse_filter(args.filter);  // CLI11 checked the names
  job.options.border = *parse_border(args.border);
  if (job.options.border == Border::Transparent && format->three_or_one)
    throw UsageError(fmt::format("{}: --border transparent needs alpha, which {} cannot hold (use .png, .tif "
                                 "or .exr)",
                                 args.output, format->label));
  if (args.frames) {
    if (*args.frames < 1 || *args.frames > kMaxFrames)
      throw UsageError(fmt::format("--frames {}: must lie in 1..{}", *args.frames, kMaxFrames));
    job.frames = *args.frames;
  }
  if (args.deflectors.empty() && args.scene.empty())
    throw UsageError("no deflectors: give --deflector CX,CY,GX,GY,R (repeatable) or --scene FILE.json");
  int index = 1;
  for (const auto& text : args.deflectors) job.deflectors.push_back(parse_deflector_arg(text, index++));
  job.write.png_level = args.png_level;
  job.max_memory = args.max_memory;
  return job;
}

// The deflectors that made the image, as a scene file would give them.
std::string deflectors_json(const std::vector<WarpDeflector>& deflectors) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : deflectors)
    list.push_back({{"center", {d.deflector.center[0], d.deflector.center[1]}},
                    {"gravity", {d.deflector.gravity[0], d.deflector.gravity[1]}},
                    {"radius", d.deflector.radius}});
  return nlohmann::json{{"deflectors", list}}.dump();
}

int run_warp(const WarpArgs& args, const std::string& command_line) {
  WarpJob job;
  try {
    job = usage_checked_job(args);
  } catch (const UsageError& e) {
    std::cerr << "deflect: error: " << e.what() << "\nRun 'deflect warp --help' for usage.\n";
    return kExitUsage;
  }
  std::optional<tbb::global_control> threads;
  if (args.threads) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(*args.threads));
  return report_errors([&] {
    if (!args.scene.empty()) {
      // The scene's deflectors act first, then the --deflector ones, in order.
      auto from_scene = load_warp_scene(args.scene);
      from_scene.insert(from_scene.end(), job.deflectors.begin(), job.deflectors.end());
      job.deflectors = std::move(from_scene);
    }
    for (const auto& w : check_foldover(job.deflectors, args.allow_foldover)) std::cerr << w << "\n";
    job.write.metadata = provenance(command_line, deflectors_json(job.deflectors));
    const fs::path folder = job.output.has_parent_path() ? job.output.parent_path() : fs::path(".");
    if (!fs::is_directory(folder))
      throw InputError(fmt::format("{}: error: the output folder '{}' {}", args.output, folder.string(),
                                   fs::exists(folder) ? "is not a folder" : "does not exist"));

    const auto start = std::chrono::steady_clock::now();
    WarpReport report;
    try {
      report = run_warp_job(job);
    } catch (const std::bad_alloc&) {
      throw InputError(args.input + ": error: not enough memory to warp this image");
    } catch (const TooManyOverlaps& e) {
      throw InputError(fmt::format("{}: error: /deflectors: {}", args.scene.empty() ? "--deflector" : args.scene,
                                   e.what()));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (report.alpha_added && !args.quiet)
      std::cerr << "deflect: note: added an alpha channel for --border transparent\n";
    if (!args.quiet) {
      const std::string what = report.written.size() == 1
                                   ? report.written[0].string()
                                   : fmt::format("{} frames {} ... {}", report.written.size(),
                                                 report.written.front().string(), report.written.back().string());
      std::cerr << fmt::format("deflect: wrote {} ({}x{}, {} channels) in {:.2f} s\n", what, report.layout.width,
                               report.layout.height, report.layout.channels, seconds);
    }
    return kExitOk;
  });
}

}  // namespace

Subcommand add_warp_command(CLI::App& parent, int argc, char** argv) {
  auto args = std::make_shared<WarpArgs>();
  auto* app = parent.add_subcommand(
      "warp",
      "Warp a 2-D image with deflectors: output pixel p shows the input at T_all(p) (pixel units, origin at the "
      "top-left corner, y down, pixel (i, j) centred at (i + 0.5, j + 0.5))");
  app->add_option("input", args->input, "Input image (PNG, JPEG, TIFF, EXR, ...: anything OpenImageIO reads)")
      ->required();
  app->add_option("-o,--output", args->output, "Output image: .png, .jpg, .tif or .exr")->required();
  app->add_option("--deflector", args->deflectors,
                  "A deflector CX,CY,GX,GY,R in pixels (repeatable; they act in the order given)")
      ->type_name("CX,CY,GX,GY,R")
      ->allow_extra_args(false);
  app->add_option("--scene", args->scene,
                  "JSON file with \"deflectors\": [{\"center\": [x, y], \"gravity\": [gx, gy], \"radius\": r}]; "
                  "they act before any --deflector");
  app->add_option("--filter", args->filter,
                  "bilinear (exact, default), bicubic (Catmull-Rom), supersample or aa (antialiased where the warp "
                  "shrinks)")
      ->check(CLI::IsMember({"bilinear", "bicubic", "supersample", "aa"}));
  app->add_option("--border", args->border,
                  "Samples outside the image: clamp (repeat the edge, default), transparent (alpha 0; adds alpha "
                  "if missing), wrap (tile)")
      ->check(CLI::IsMember({"clamp", "transparent", "wrap"}));
  app->add_option("--frames", args->frames,
                  fmt::format("Write N frames OUT_0000.ext ... with gravity grown from 0 to full (1..{})", kMaxFrames))
      ->transform(whole_number_from(1, kMaxFrames));
  app->add_flag("--allow-foldover", args->allow_foldover,
                "Accept deflectors with |G| >= 0.6495 R (space folds over), with a warning");
  app->add_option("--png-level", args->png_level, "zlib level for PNG output, 0 (none) to 9 (smallest); default 1")
      ->transform(whole_number_from(0, 9));
  add_max_memory_option(*app, args->max_memory);
  app->add_option("--threads", args->threads, "Worker threads, 1 to 1024 (default: all cores)")->transform(thread_count());
  app->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  const std::string command_line = joined_command_line(argc, argv);
  return {app, [args, command_line] { return run_warp(*args, command_line); }};
}

}  // namespace deflect::cli
