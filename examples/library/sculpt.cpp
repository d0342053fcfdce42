// Using deflect as a library (docs/library.md): a deflector field on its own,
// then a scene file loaded, sculpted from code and rendered frame by frame.
//
//   build/examples/library/deflect_sculpt examples/box_bump.json out/sculpt
//
// writes out/sculpt_0.png ... out/sculpt_3.png: the box of box_bump.json with
// its bump raised a little further in each frame. Exits 1 with the library's
// own "file:line:col: error: ..." message on bad input.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "core/deflector_field.h"
#include "core/located_error.h"
#include "image/image_writer.h"
#include "render/renderer.h"
#include "scene/scene_loader.h"

namespace {

// One deflector <C, G, R> by itself: T, its inverse and its Jacobian.
bool show_a_field() {
  const deflect::Deflector bump{{{1.3, 0.1, 0.1}}, {{-0.5, 0.0, 0.0}}, 0.8};
  const deflect::DeflectorField field({bump});
  const deflect::Vec3 p{{1.0, 0.2, 0.0}};
  const deflect::Vec3 q = field.transform(p);            // where space moves p
  const deflect::Vec3 back = field.inverse(q);           // T_all^-1, to about 1e-12
  const deflect::Mat<3> jacobian = field.jacobian(p);    // carries normals: J^T
  std::printf("T(%g, %g, %g) = (%.6f, %.6f, %.6f); dTx/dx = %.6f; round trip off by %.1e\n",
              p[0], p[1], p[2], q[0], q[1], q[2], jacobian(0, 0), deflect::length(back - p));
  return deflect::length(back - p) <= 1e-12;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENE.json OUT_PREFIX\n", argv[0]);
    return 2;
  }
  if (!show_a_field()) return 1;
  try {
    deflect::LoadOptions options;
    options.film_width = 160;  // what --width and --height do on the command line
    options.film_height = 120;
    deflect::LoadedScene loaded = deflect::load_scene(argv[1], options);
    deflect::Scene& scene = loaded.scene;
    if (scene.field.empty()) {
      std::fprintf(stderr, "%s: error: the scene has no deflector to sculpt with\n", argv[1]);
      return 1;
    }
    // The scene is plain data: change the deflectors and render again. Only
    // the field is rebuilt; meshes and volumes stay loaded.
    const deflect::Deflector first = scene.field.deflectors().front();
    for (int frame = 0; frame < 4; ++frame) {
      deflect::Deflector d = first;
      d.gravity = first.gravity * (0.25 + 0.25 * frame);
      if (d.folds_over()) break;  // |G|/R past 3 sqrt(3)/8: T would no longer be one-to-one
      scene.field = deflect::DeflectorField({d});
      const deflect::Image image = deflect::render(scene, deflect::RenderOptions{});
      const std::filesystem::path out = std::string(argv[2]) + "_" + std::to_string(frame) + ".png";
      deflect::write_image_atomically(image, out);  // a temporary file, renamed when complete
      std::printf("%s: |G|/R = %.3f\n", out.string().c_str(), d.strength());
    }
  } catch (const deflect::LocatedError& e) {  // bad input: the message says where and what
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
