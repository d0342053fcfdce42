// deflect validate SCENE: check a scene and print a summary; exit 0 or 1.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command.h"
#include "mesh/mesh_shape.h"
#include "scene/deflector_bounds.h"
#include "scene/scene_loader.h"

namespace deflect::cli {
namespace {

// One line per mesh object: what was read, and whether the file's colours and textures show.
std::string mesh_lines(const Scene& s) {
  std::string out;
  for (std::size_t k = 0; k < s.objects.size(); ++k) {
    const auto* shape = dynamic_cast<const MeshShape*>(s.objects[k].shape.get());
    if (!shape) continue;
    const TriangleMesh& m = shape->mesh();
    const std::string shows =
        m.has_textures() ? fmt::format("{} texture{}{}", m.textures.size(), m.textures.size() == 1 ? "" : "s",
                                       m.has_colors() ? " and the file's colours" : "")
        : m.has_colors() ? "the file's colours"
                         : "the material's colour";
    out += fmt::format("  mesh        /objects/{}: {} triangles, {} vertices, {}\n", s.objects[k].index, m.triangle_count(),
                       m.positions.size(), shows);
  }
  return out;
}

int run_validate(const SceneArgs& args) {
  return report_errors([&] {
    const LoadedScene loaded = load_scene(args.scene, args.load_options());
    print_warnings(loaded.warnings);
    const Scene& s = loaded.scene;
    double strongest = 0;
    for (const auto& d : s.field.deflectors()) strongest = std::max(strongest, d.strength());
    const StrengthText text = strength_text(strongest);
    std::cout << fmt::format("{}: valid\n", args.scene)
              << fmt::format("  camera      {} at ({:g}, {:g}, {:g})\n",
                             s.camera.type == Camera::Type::Perspective ? "perspective" : "orthographic",
                             s.camera.position[0], s.camera.position[1], s.camera.position[2])
              << fmt::format("  film        {}x{}, {} spp\n", s.film.width, s.film.height, s.film.spp)
              << fmt::format("  objects     {}\n", s.objects.size() + s.volumes.size()) << mesh_lines(s)
              << (s.volumes.empty() ? std::string() : fmt::format("  volumes     {}\n", s.volumes.size()))
              << fmt::format("  lights      {}\n", s.lights.size())
              << (s.field.empty() ? std::string("  deflectors  0\n")
                                  : fmt::format("  deflectors  {} (strongest |G|/R = {}, bound {})\n",
                                                s.field.size(), text.strength, text.bound))
              << (s.tolerance ? fmt::format("  tolerance   {:g} world units\n", *s.tolerance)
                              : std::string("  tolerance   default: an eighth of a pixel's footprint\n"));
    return kExitOk;
  });
}

}  // namespace

Subcommand add_validate_command(CLI::App& parent) {
  auto args = std::make_shared<SceneArgs>();
  auto* app = parent.add_subcommand("validate", "Check a scene file and print a summary; exit 0 if valid, 1 if not");
  add_scene_options(*app, *args);
  return {app, [args] { return run_validate(*args); }};
}

}  // namespace deflect::cli
