#pragma once
// The fixture of the mesh-loading tests (mesh_loader_test.cpp,
// mesh_file_checks_test.cpp): a scratch folder per test, files written into
// it, scenes of one object loaded from it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>

#include "mesh/mesh_shape.h"
#include "render/renderer.h"
#include "scene/json/input_error.h"
#include "scene/scene_loader.h"

namespace deflect::testing_mesh {

namespace fs = std::filesystem;
inline const fs::path kModels = "/usr/share/assimp/models";  // the assimp-testmodels package

class MeshLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("deflect_mesh_loader_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    fs::create_directories((dir_ / name).parent_path());
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  // A scene holding one object, the JSON given, loaded from dir_.
  LoadedScene load(const std::string& object) {
    return load_scene_text(R"({"objects": [)" + object + "]}", "scene.json", dir_);
  }
  static const MeshShape& mesh_of(const LoadedScene& s, std::size_t k = 0) {
    return dynamic_cast<const MeshShape&>(*s.scene.objects.at(k).shape);
  }
  // The error message of loading `object`, or "" when it loads.
  std::string error_of(const std::string& object) {
    try {
      load(object);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

// Looking straight down -z (orthographic, 64 x 64 pixels) at the square of
// side `side` whose lower-left corner is (x0, y0), lit from the camera by a
// directional light of intensity 1: a pixel's colour is the albedo times
// (ambient + diffuse). `objects` is the scene's object list, loaded from
// `dir`. Returns the pixel that sees (x, y).
inline std::function<Vec3(double, double)> top_view(const std::string& objects, const fs::path& dir, double x0,
                                                    double y0, double side) {
  const double cx = x0 + side / 2, cy = y0 + side / 2;
  const LoadedScene s = load_scene_text(
      fmt::format(R"({{"camera": {{"type": "orthographic", "position": [{0}, {1}, 5], "look_at": [{0}, {1}, 0],
                     "height": {2}}}, "film": {{"width": 64, "height": 64, "spp": 1}},
                     "lights": [{{"type": "directional", "direction": [0, 0, -1], "intensity": [1, 1, 1]}}],
                     "objects": [{3}]}})",
                  cx, cy, side, objects),
      "scene.json", dir);
  const auto image = std::make_shared<Image>(render(s.scene, {}));
  return [image, x0, y0, side](double x, double y) {
    const int i = static_cast<int>((x - x0) / side * 64), j = static_cast<int>((y0 + side - y) / side * 64);
    const float* p = &image->rgba[4 * (static_cast<std::size_t>(j) * 64 + static_cast<std::size_t>(i))];
    return Vec3{{p[0], p[1], p[2]}};
  };
}

// Two triangles making the unit square in z = 0, and one more above it.
inline const char* kSquareObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 2\nv 1 0 2\nv 0 1 2\n"
    "f 1 2 3\nf 1 3 4\nf 5 6 7\n";

}  // namespace deflect::testing_mesh
