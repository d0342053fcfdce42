// deflect voxelize SCENE -o OUT.nrrd: one of the scene's surface objects as a
// volume (occupancy with a soft edge, iso-value 0.5 on the surface), written
// as gzip NRRD for a "volume" object's "file" or for other tools.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "core/ascii_lower.h"
#include "scene/json/input_error.h"
#include "scene/scene_loader.h"
#include "volume/nrrd_writer.h"
#include "volume/voxelizer.h"

namespace deflect::cli {
namespace {

struct VoxelizeArgs {
  SceneArgs scene;
  std::string output;
  int object = 0;
  int resolution = 64;
  double softness = 1.5;
  bool quiet = false;
};

int run_voxelize(const VoxelizeArgs& args) {
  const std::filesystem::path output(args.output);
  if (would_overwrite(output, args.scene.scene)) {
    std::cerr << fmt::format("{}: error: the output is the scene file itself; choose another output\n", args.output);
    return kExitUsage;
  }
  if (!std::isfinite(args.softness) || args.softness > 1e6) {
    std::cerr << fmt::format("deflect: error: --softness: must be a finite number of voxels, at most 1e6, got {}\n",
                             args.softness);
    return kExitUsage;
  }
  if (ascii_lower(output.extension().string()) != ".nrrd") {  // any case, as render takes .PNG
    std::cerr << fmt::format("{}: error: the output must be a .nrrd file\n", args.output);
    return kExitUsage;
  }
  if (const int code = check_output_path(args.output, [](const auto&) {})) return code;
  return report_errors([&] {
    const LoadedScene loaded = load_scene(args.scene.scene, args.scene.load_options(/*film_memory=*/false));
    if (const int code = refuse_overwriting_inputs(args.output, loaded)) return code;
    // --object K is /objects/K of the file, where volumes count too.
    const auto& objects = loaded.scene.objects;
    const std::size_t count = objects.size() + loaded.scene.volumes.size();
    if (args.object < 0 || static_cast<std::size_t>(args.object) >= count)
      throw InputError(fmt::format("{}: error: --object {} is out of range: the scene has {} object{}",
                                   args.scene.scene, args.object, count, count == 1 ? "" : "s"));
    const auto chosen = std::find_if(objects.begin(), objects.end(), [&](const SceneObject& o) {
      return o.index == static_cast<std::size_t>(args.object);
    });
    if (chosen == objects.end())
      throw InputError(fmt::format("{}: error: object {} is a volume already; voxelize writes surface objects",
                                   args.scene.scene, args.object));
    const Shape& shape = *chosen->shape;
    if (!shape.has_inside())
      throw InputError(fmt::format("{}: error: object {} is an open mesh (some edges belong to one triangle): it has "
                                   "no inside to voxelize",
                                   args.scene.scene, args.object));
    const Bounds bounds = shape.bounds();
    if (bounds.is_empty() || !std::isfinite(length(bounds.hi - bounds.lo)))
      throw InputError(fmt::format("{}: error: object {} is unbounded (a plane?): the voxelize command needs a bounded "
                                   "shape (a scene's voxelize source can cut one to a region, with \"min\" and \"max\")",
                                   args.scene.scene, args.object));
    VoxelizeSpec spec;
    spec.resolution = args.resolution;
    spec.softness = args.softness;
    try {
      spec.region = voxelize_region(shape, spec.resolution, 2.0 + spec.softness);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: error: object {}: {}", args.scene.scene, args.object, e.what()));
    }
    const GridSize size = voxelize_size(spec);
    const double bytes =
        4.0 * static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
    if (const std::string excess = memory_excess(bytes, args.scene.max_memory,
                                                 fmt::format("a {}x{}x{} volume", size[0], size[1], size[2]));
        !excess.empty())
      throw InputError(fmt::format("{}: error: {} (or lower --resolution)", args.scene.scene, excess));
    const VolumeGrid grid = voxelize(shape, spec);
    write_nrrd(grid, output, fmt::format("object {} of {}", args.object, args.scene.scene));
    if (!args.quiet)
      std::cerr << fmt::format("deflect: wrote {} ({}x{}x{} voxels)\n", args.output, grid.size()[0], grid.size()[1],
                               grid.size()[2]);
    return kExitOk;
  });
}

}  // namespace

Subcommand add_voxelize_command(CLI::App& parent) {
  auto args = std::make_shared<VoxelizeArgs>();
  auto* app = parent.add_subcommand("voxelize", "Write a surface object of a scene as a volume (.nrrd, iso-value 0.5)");
  add_scene_options(*app, args->scene);
  app->add_option("-o,--output", args->output, "Output volume, .nrrd")->required();
  app->add_option("--object", args->object, "Index of the object in the scene's objects (default 0)")
      ->transform(whole_number_from(0, std::numeric_limits<int>::max()));
  app->add_option("--resolution", args->resolution, "Voxels along the longest side (default 64)")
      ->transform(whole_number_from(2, 2048));
  app->add_option("--softness", args->softness, "Width of the soft edge in voxels (default 1.5)")
      ->check(non_negative_number());
  app->add_flag("-q,--quiet", args->quiet, "No summary line");
  return {app, [args] { return run_voxelize(*args); }};
}

}  // namespace deflect::cli
