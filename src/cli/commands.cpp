#include "cli/commands.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "image/image_writer.h"
#include "render/progress.h"
#include "render/renderer.h"
#include "scene/json/input_error.h"
#include "scene/scene_loader.h"

namespace deflect::cli {
namespace {

LoadOptions load_options(const CommonArgs& common) {
  return {common.allow_foldover, common.overrides};
}

void print_warnings(const LoadedScene& loaded) {
  for (const auto& w : loaded.warnings) std::cerr << w << "\n";
}

std::string lowercase_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

int run_render(const RenderArgs& args, int argc, char** argv) {
  const std::filesystem::path output(args.output);
  const std::string ext = lowercase_extension(output);
  if (ext != ".png" && ext != ".exr") {
    std::cerr << fmt::format("deflect: error: {}: unsupported output format '{}' (use .png or .exr)\n",
                             args.output, ext);
    return kExitUsage;
  }
  const std::filesystem::path folder = output.has_parent_path() ? output.parent_path() : ".";
  if (!std::filesystem::is_directory(folder)) {
    std::cerr << fmt::format("deflect: error: {}: the output folder '{}' does not exist\n", args.output,
                             folder.string());
    return kExitBadInput;
  }

  LoadOptions options = load_options(args.common);
  if (args.width) options.overrides.push_back(fmt::format("film/width={}", *args.width));
  if (args.height) options.overrides.push_back(fmt::format("film/height={}", *args.height));
  if (args.spp) options.overrides.push_back(fmt::format("film/spp={}", *args.spp));
  try {
    const LoadedScene loaded = load_scene(args.scene, options);
    print_warnings(loaded);
    RenderOptions render_options;
    render_options.threads = args.threads.value_or(0);
    render_options.progress = !args.quiet && ProgressBar::stderr_is_terminal();
    const auto start = std::chrono::steady_clock::now();
    RenderStats stats;
    const Image image = render(loaded.scene, render_options, &stats);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::string command_line;
    for (int k = 0; k < argc; ++k) {
      if (k > 0) command_line += ' ';
      command_line += argv[k];
    }
    write_image_atomically(image, output,
                           {{"Software", std::string("deflect ") + DEFLECT_VERSION},
                            {"deflect:command", command_line},
                            {"deflect:scene", loaded.json}});
    if (stats.truncated_rays > 0)
      std::cerr << fmt::format(
          "deflect: warning: {} rays reached the limit of {} flattening pieces; their curves may be "
          "coarser than the tolerance\n",
          stats.truncated_rays, loaded.scene.max_pieces_per_ray);
    if (!args.quiet)
      std::cerr << fmt::format("deflect: wrote {} ({}x{}, {} spp) in {:.2f} s\n", args.output,
                               image.width, image.height, loaded.scene.film.spp, seconds);
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "deflect: error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

int run_transform(const TransformArgs& args) {
  try {
    const LoadedScene loaded = load_scene(args.scene, load_options(args.common));
    print_warnings(loaded);
    const DeflectorField& field = loaded.scene.field;
    std::string line;
    std::string out;
    for (int line_number = 1; std::getline(std::cin, line); ++line_number) {
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;  // blank lines and comments
      std::istringstream in(line);
      Vec3 p;
      std::string extra;
      if (!(in >> p[0] >> p[1] >> p[2]) || (in >> extra) || !std::isfinite(p[0]) || !std::isfinite(p[1]) ||
          !std::isfinite(p[2])) {
        std::cout << out << std::flush;
        std::cerr << fmt::format("<stdin>:{}:{}: error: expected three finite numbers 'x y z', got '{}'\n",
                                 line_number, first + 1, line.substr(first));
        return kExitBadInput;
      }
      const Vec3 q = args.inverse ? field.inverse(p) : field.transform(p);
      out += fmt::format("{:.17g} {:.17g} {:.17g}\n", q[0], q[1], q[2]);
      if (out.size() > (1u << 16)) {
        std::cout << out;
        out.clear();
      }
    }
    std::cout << out << std::flush;
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
}

int run_validate(const ValidateArgs& args) {
  try {
    const LoadedScene loaded = load_scene(args.scene, load_options(args.common));
    print_warnings(loaded);
    const Scene& s = loaded.scene;
    double strongest = 0;
    for (const auto& d : s.field.deflectors()) strongest = std::max(strongest, d.strength());
    const Tolerance tol = s.flattening_tolerance();
    std::cout << fmt::format("{}: valid\n", args.scene)
              << fmt::format("  camera      {} at ({:g}, {:g}, {:g})\n",
                             s.camera.type == Camera::Type::Perspective ? "perspective" : "orthographic",
                             s.camera.position[0], s.camera.position[1], s.camera.position[2])
              << fmt::format("  film        {}x{}, {} spp\n", s.film.width, s.film.height, s.film.spp)
              << fmt::format("  objects     {}\n", s.objects.size())
              << fmt::format("  lights      {}\n", s.lights.size())
              << fmt::format("  deflectors  {} (strongest |G|/R = {:.4f}, bound 0.6495)\n", s.field.size(),
                             strongest)
              << (s.tolerance ? fmt::format("  tolerance   {:g} world units\n", tol.absolute)
                              : fmt::format("  tolerance   default: a quarter pixel footprint\n"));
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace deflect::cli
