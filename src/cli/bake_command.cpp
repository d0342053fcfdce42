// deflect bake SCENE -o OUT.(obj|ply): each mesh as it appears in the deformed
// space (T_all^-1 of it), refined to the scene's tolerance, written atomically.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "mesh/bake_scene.h"
#include "mesh/mesh_shape.h"
#include "mesh/mesh_writer.h"
#include "scene/json/input_error.h"
#include "scene/scene_loader.h"

namespace deflect::cli {
namespace {

struct BakeArgs {
  SceneArgs scene;
  std::string output;
  std::size_t max_triangles = 4'000'000;
  bool quiet = false;
};

int run_bake(const BakeArgs& args, const std::string& command_line) {
  const std::filesystem::path output(args.output);
  if (const int code = check_output_path(args.output, [](const auto& p) { (void)mesh_format_for(p); })) return code;
  if (would_overwrite(output, args.scene.scene)) {
    std::cerr << args.output << ": error: the output is the scene file itself; choose another output\n";
    return kExitUsage;
  }
  return report_errors([&] {
    const LoadedScene loaded = load_scene(args.scene.scene, args.scene.load_options(/*film_memory=*/false));
    print_warnings(loaded.warnings);
    if (const int code = refuse_overwriting_inputs(args.output, loaded)) return code;
    const auto start = std::chrono::steady_clock::now();
    SceneBakeStats stats;
    const std::vector<NamedMesh> meshes = bake_scene(loaded.scene, args.max_triangles, &stats);
    if (meshes.empty()) {
      std::cerr << fmt::format("{}: error: the scene has no meshes to bake (objects of \"type\": \"mesh\")\n",
                               args.scene.scene);
      return kExitBadInput;
    }
    // The material library and textures an OBJ brings along must not replace inputs either.
    const std::vector<std::filesystem::path> sidecars = texture_files_for(output, meshes);
    for (const std::filesystem::path& sidecar : sidecars)
      if (const int code = refuse_overwriting_inputs(sidecar.string(), loaded)) return code;
    write_meshes_atomically(meshes, output,
                            {fmt::format("deflect {}", DEFLECT_VERSION), "deflect:command " + command_line,
                             "deflect:scene " + loaded.json},
                            PositionTolerance{loaded.scene.flattening_tolerance(), loaded.scene.camera.position});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (mesh_format_for(output) == MeshFormat::Ply && has_textures(meshes))
      std::cerr << "deflect: warning: PLY holds no textures (write .obj to keep them); textured surfaces show "
                   "their materials' colours in the baked file\n";
    // Only meshes have triangles to write; what else the scene holds is not in the file.
    std::vector<std::string> others, left_out;
    for (const SceneObject& o : loaded.scene.objects)
      if (!dynamic_cast<const MeshShape*>(o.shape.get())) others.push_back(fmt::format("/objects/{}", o.index));
    if (!others.empty())
      left_out.push_back(fmt::format("{} ({})", others.size() == 1 ? "an object" : fmt::format("{} objects", others.size()),
                                     fmt::join(others, ", ")));
    if (const std::size_t n = loaded.scene.volumes.size(); n > 0)
      left_out.push_back(n == 1 ? "a volume" : fmt::format("{} volumes", n));
    if (!left_out.empty())
      std::cerr << fmt::format("deflect: warning: bake writes meshes only; {} left out\n", fmt::join(left_out, " and "));
    if (stats.budget_reached)
      std::cerr << fmt::format(
          "deflect: warning: refinement stopped at the budget of {} triangles (--max-triangles); the baked "
          "surface may stray beyond the tolerance in places\n",
          args.max_triangles);
    if (!args.quiet)
      std::cerr << fmt::format("deflect: wrote {}{} ({} mesh{}, {} -> {} triangles) in {:.2f} s\n", args.output,
                               sidecars.empty() ? ""
                                                : fmt::format(" with {} and {} texture{}", sidecars[0].string(),
                                                              sidecars.size() - 1, sidecars.size() == 2 ? "" : "s"),
                               stats.meshes, stats.meshes == 1 ? "" : "es", stats.input_triangles,
                               stats.output_triangles, seconds);
    return kExitOk;
  });
}

}  // namespace

Subcommand add_bake_command(CLI::App& parent, int argc, char** argv) {
  auto args = std::make_shared<BakeArgs>();
  auto* app = parent.add_subcommand(
      "bake", "Write each mesh as it appears in the deformed space (.obj or .ply), refined to the scene's tolerance");
  add_scene_options(*app, args->scene);
  app->add_option("-o,--output", args->output, "Output mesh, .obj or .ply")->required();
  app->add_option("--max-triangles", args->max_triangles,
                  "Budget for the refined meshes, all together (default 4000000)")
      ->transform(positive_whole_number());
  app->add_flag("-q,--quiet", args->quiet, "No summary line");
  const std::string command_line = joined_command_line(argc, argv);
  return {app, [args, command_line] { return run_bake(*args, command_line); }};
}

}  // namespace deflect::cli
