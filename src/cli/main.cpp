// deflect: render scenes through ray deflectors, map points through the field,
// check scene files. Exit codes: 0 success, 1 bad input, 2 bad usage.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <iostream>

#include "cli/commands.h"

int main(int argc, char** argv) {
  using namespace deflect::cli;
  CLI::App app{"deflect: deform space by bending the rays that render it (Kurzion & Yagel ray deflectors)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("deflect ") + DEFLECT_VERSION);

  RenderArgs render;
  auto* r = app.add_subcommand("render", "Render a scene to an image (.png: 8-bit sRGB RGBA, alpha = coverage; .exr: linear float RGBA)");
  r->add_option("scene", render.scene, "Scene file (JSON, comments allowed)")->required();
  r->add_option("-o,--output", render.output, "Output image, .png or .exr")->required();
  r->add_option("--width", render.width, "Override film/width (pixels)")->check(CLI::PositiveNumber);
  r->add_option("--height", render.height, "Override film/height (pixels)")->check(CLI::PositiveNumber);
  r->add_option("--spp", render.spp, "Override film/spp (samples per pixel)")->check(CLI::PositiveNumber);
  r->add_option("--threads", render.threads, "Worker threads (default: all cores)")->check(CLI::PositiveNumber);
  r->add_flag("-q,--quiet", render.quiet, "No progress bar, no summary");
  r->add_flag("--allow-foldover", render.common.allow_foldover,
              "Render deflectors that break the bound |G| < 0.6495 R (space folds over), with a warning");
  r->add_option("--set", render.common.overrides, "Override a scene value: --set PATH=JSON, e.g. --set deflectors/0/gravity=[0,0.3,0]")
      ->type_name("PATH=JSON");

  TransformArgs transform;
  auto* t = app.add_subcommand("transform", "Read points 'x y z' from stdin and print T_all(p) (17 significant digits)");
  t->add_option("scene", transform.scene, "Scene file whose deflectors define T_all")->required();
  t->add_flag("--inverse", transform.inverse, "Print T_all^-1(p) instead");
  t->add_flag("--allow-foldover", transform.common.allow_foldover, "Accept deflectors past the one-to-one bound");
  t->add_option("--set", transform.common.overrides, "Override a scene value: --set PATH=JSON")->type_name("PATH=JSON");

  ValidateArgs validate;
  auto* v = app.add_subcommand("validate", "Check a scene file and print a summary; exit 0 if it is valid, 1 if not");
  v->add_option("scene", validate.scene, "Scene file")->required();
  v->add_flag("--allow-foldover", validate.common.allow_foldover, "Accept deflectors past the one-to-one bound");
  v->add_option("--set", validate.common.overrides, "Override a scene value: --set PATH=JSON")->type_name("PATH=JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "deflect: error: " << e.what() << "\nRun 'deflect --help' for usage.\n";
    return kExitUsage;
  }

  if (*r) return run_render(render, argc, argv);
  if (*t) return run_transform(transform);
  if (*v) return run_validate(validate);
  return kExitUsage;
}
