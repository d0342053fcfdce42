// The "volume" scene object: files, transfer functions (points, presets,
// ParaView colour maps), voxelize sources, and the errors a scene author sees.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "scene/json/input_error.h"
#include "scene/scene_loader.h"
#include "volume_test_files.h"

namespace deflect {
namespace {

using namespace deflect::test;

// A small int16 NIfTI file with values 0..100 along i.
std::string small_nifti() {
  static const std::string path = [] {
    NiftiFields f;
    f.dim[1] = f.dim[2] = f.dim[3] = 6;
    std::vector<std::int16_t> v;
    for (int k = 0; k < 216; ++k) v.push_back(static_cast<std::int16_t>(20 * (k % 6)));
    return write_file("loader.nii", concat(nifti1_header(f), pack(v))).string();
  }();
  return path;
}

LoadedScene load(const std::string& volume_json) {
  const std::string text = R"({"objects": [)" + volume_json + "]}";
  return load_scene_text(text, "test.json", scratch_dir(), {});
}

std::string volume(const std::string& extra) {
  return R"({"type": "volume", "file": ")" + small_nifti() + "\"" + (extra.empty() ? "" : ", " + extra) + "}";
}

// Expects an InputError located in the scene whose message contains `what`.
void expect_error(const std::string& volume_json, const std::string& what) {
  try {
    (void)load(volume_json);
    ADD_FAILURE() << "loaded without error, expected: " << what;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("test.json:", 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(VolumeLoader, ReadsAFileWithPointsModeAndStep) {
  const LoadedScene s = load(volume(R"("mode": "mip", "step": 0.25,
      "transfer_function": {"color": [[0, 0, 0, 0], [100, 1, 0.5, 0.25]], "opacity": [[0, 0], [100, 0.8]]})"));
  ASSERT_EQ(s.scene.volumes.size(), 1u);
  EXPECT_TRUE(s.scene.objects.empty());
  const SceneVolume& v = s.scene.volumes[0];
  EXPECT_EQ(v.settings().mode, VolumeMode::Mip);
  EXPECT_DOUBLE_EQ(v.settings().step, 0.25);
  EXPECT_FALSE(v.settings().shading.enabled);
  EXPECT_NEAR(v.settings().transfer.opacity(50), 0.4, 1e-12);
  EXPECT_NEAR(v.settings().transfer.color(50)[1], 0.25, 1e-12);
  EXPECT_FLOAT_EQ(v.grid().max_value(), 100.0f);
}

TEST(VolumeLoader, PresetsOverTheDataRangeOrAGivenRange) {
  const LoadedScene grey = load(volume(""));
  EXPECT_NEAR(grey.scene.volumes[0].settings().transfer.opacity(50), 0.5, 1e-12);  // grey over 0..100
  const LoadedScene bone = load(volume(R"("transfer_function": {"preset": "bone", "range": [40, 60]})"));
  EXPECT_NEAR(bone.scene.volumes[0].settings().transfer.opacity(30), 0.0, 1e-12);
  EXPECT_NEAR(bone.scene.volumes[0].settings().transfer.opacity(70), 0.95, 1e-12);
  const LoadedScene skin = load(volume(R"("transfer_function": "skin", "mode": "iso", "iso_value": 30)"));
  EXPECT_NEAR(skin.scene.volumes[0].settings().transfer.opacity(100), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(skin.scene.volumes[0].settings().iso_value, 30);
}

// Data of one value have no range for a preset to spread over: every sample
// falls on the preset's first point (opacity 0) and nothing shows. Loading
// says so, and what to give instead; a range or points of its own do show.
TEST(VolumeLoader, APresetOverDataOfOneValueWarns) {
  NiftiFields f;
  f.dim[1] = f.dim[2] = f.dim[3] = 3;
  const std::string flat = write_file("flat.nii", concat(nifti1_header(f), pack(std::vector<std::int16_t>(27, 7)))).string();
  const auto warnings_of = [&](const std::string& extra) {
    return load(R"({"type": "volume", "file": ")" + flat + "\"" + (extra.empty() ? "" : ", " + extra) + "}").warnings;
  };
  for (const char* preset : {"", R"("transfer_function": "bone")", R"("transfer_function": {"preset": "skin"})"}) {
    SCOPED_TRACE(preset);
    const auto warnings = warnings_of(preset);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("test.json:1:"), std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("warning: /objects/0: its data hold one value (7) everywhere"), std::string::npos)
        << warnings[0];
    EXPECT_NE(warnings[0].find("\"range\": [low, high]"), std::string::npos) << warnings[0];
  }
  EXPECT_TRUE(warnings_of(R"("transfer_function": {"preset": "bone", "range": [0, 10]})").empty());
  EXPECT_TRUE(warnings_of(R"("mode": "iso")").empty()) << "iso takes only colours from it";
  EXPECT_TRUE(warnings_of(R"("transfer_function": {"color": [[0, 1, 1, 1]], "opacity": [[0, 0], [10, 1]]})").empty());
  const LoadedScene ranged = load(R"({"type": "volume", "file": ")" + flat +
                                  R"(", "transfer_function": {"preset": "bone", "range": [0, 10]}})");
  EXPECT_NEAR(ranged.scene.volumes[0].settings().transfer.opacity(7), 0.95 * 0.7, 1e-12);
  EXPECT_TRUE(warnings_of("").size() == 1 && load(volume("")).warnings.empty()) << "data with a range do not warn";
}

TEST(VolumeLoader, ImportsParaViewColourMaps) {
  write_file("maps.json", text(R"([
    {"Name": "Other", "RGBPoints": [0, 1, 1, 1, 1, 1, 1, 1]},
    {"Name": "Test", "ColorSpace": "RGB", "RGBPoints": [-1, 0, 0, 0, 1, 1, 0.5, 0.04045],
     "Points": [-1, 0, 0.5, 0, 1, 0.6, 0.5, 0]}])"));
  const LoadedScene s = load(volume(R"("transfer_function": {"paraview": "maps.json", "name": "Test", "range": [0, 100]})"));
  const TransferFunction& tf = s.scene.volumes[0].settings().transfer;
  // sRGB 0.5 is linear 0.2140; 0.04045 is the segment joint, linear 0.04045 / 12.92.
  EXPECT_NEAR(tf.color(100)[1], 0.21404114, 1e-6);
  EXPECT_NEAR(tf.color(100)[2], 0.04045 / 12.92, 1e-9);
  // -1..1 rescaled onto 0..100; halfway, ParaView's RGB blend of the display values: sRGB 0.5.
  EXPECT_NEAR(tf.color(50)[0], 0.21404114, 1e-6);
  EXPECT_NEAR(tf.opacity(100), 0.6, 1e-12);
  const LoadedScene first = load(volume(R"("transfer_function": {"paraview": "maps.json", "opacity": [[0, 0.1]]})"));
  EXPECT_NEAR(first.scene.volumes[0].settings().transfer.color(0.5)[0], 1.0, 1e-12);
  expect_error(volume(R"("transfer_function": {"paraview": "maps.json", "name": "Nope"})"),
               "no colour map named \"Nope\" (the file has \"Other\", \"Test\")");
  expect_error(volume(R"("transfer_function": {"paraview": "maps.json", "name": "Other"})"), "has no opacities");
  // Between the points, each ColorSpace as ParaView blends it. Diverging (Moreland's
  // Msh): "Cool to Warm" is white of L* 88 halfway, display 0.865 (linear 0.7206);
  // Lab: black to white is L* 50 halfway (linear 0.1842); HSV: red to blue the
  // short way round is magenta.
  write_file("spaces.json", text(R"([
    {"Name": "Cool to Warm", "ColorSpace": "Diverging", "RGBPoints": [0, 0.23, 0.299, 0.754, 1, 0.706, 0.016, 0.15]},
    {"Name": "L", "ColorSpace": "Lab", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]},
    {"Name": "H", "ColorSpace": "HSV", "RGBPoints": [0, 1, 0, 0, 1, 0, 0, 1]},
    {"Name": "S", "ColorSpace": "Step", "RGBPoints": [0, 1, 0, 0, 1, 0, 0, 1]},
    {"Name": "X", "ColorSpace": "Munsell", "RGBPoints": [0, 1, 0, 0, 1, 0, 0, 1]}])"));
  const auto halfway = [&](const char* name, double at) {
    return load(volume(fmt::format(R"("transfer_function": {{"paraview": "spaces.json", "name": "{}",
                                        "opacity": [[0, 1]]}})", name)))
        .scene.volumes[0].settings().transfer.color(at);
  };
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(halfway("Cool to Warm", 0.5)[c], 0.7206, 2e-3) << c;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(halfway("L", 0.5)[c], 0.1842, 2e-3) << c;
  EXPECT_NEAR(halfway("H", 0.5)[0], 1.0, 1e-9);
  EXPECT_NEAR(halfway("H", 0.5)[1], 0.0, 1e-9);
  EXPECT_NEAR(halfway("H", 0.5)[2], 1.0, 1e-9);
  EXPECT_NEAR(halfway("S", 0.9)[0], 1.0, 1e-9);  // red up to the next point
  EXPECT_NEAR(halfway("S", 0.9)[2], 0.0, 1e-9);
  // The ends stay the points' own colours, linearised.
  EXPECT_NEAR(halfway("Cool to Warm", 0)[2], srgb_to_linear(0.754), 1e-9);
  expect_error(volume(R"("transfer_function": {"paraview": "spaces.json", "name": "X", "opacity": [[0, 1]]})"),
               "\"ColorSpace\": \"Munsell\" is not one deflect knows");
  write_file("unsorted.json", text(R"([{"Name": "U", "RGBPoints": [1, 0, 0, 0, 0, 1, 1, 1], "Points": [0, 0, 0.5, 0]}])"));
  expect_error(volume(R"("transfer_function": {"paraview": "unsorted.json"})"),
               "\"RGBPoints\": value 0 (point 1) comes after 1; list the points in order of value");
}

TEST(VolumeLoader, VoxelizesShapes) {
  const LoadedScene s = load(R"({"type": "volume", "mode": "iso", "iso_value": 0.5,
      "source": {"voxelize": {"shape": {"type": "sphere", "center": [1, 0, 0], "radius": 0.5}, "resolution": 33}}})");
  const VolumeGrid& g = s.scene.volumes[0].grid();
  EXPECT_EQ(g.size()[0], 33);
  const Vec3 centre = g.world_to_index().apply({{1, 0, 0}});
  EXPECT_FLOAT_EQ(g.sample(centre), 1.0f);
  // The iso-value 0.5 lies on the sphere.
  EXPECT_NEAR(g.sample(g.world_to_index().apply({{1.5, 0, 0}})), 0.5, 0.02);
  EXPECT_FLOAT_EQ(g.sample(Vec3{}), 0.0f);
  expect_error(R"({"type": "volume", "source": {"voxelize": {"shape": {"type": "plane"}}}})", "unbounded");
  expect_error(R"({"type": "volume", "source": {"voxelize": {"shape": {"type": "sphere", "center": [0, 0, 0], "radius": 1},
      "resolution": 1}}})", "resolution: must lie in 2..2048");
}

// Coarse grids keep the shape: at resolution 8 the default margin (3.5 voxels
// a side) used to take every voxel, and the sphere fell between the samples.
TEST(VolumeLoader, CoarseVoxelGridsStillHoldTheShape) {
  for (int resolution = 6; resolution <= 16; ++resolution) {
    SCOPED_TRACE(resolution);
    const LoadedScene s = load(fmt::format(R"({{"type": "volume", "mode": "iso", "iso_value": 0.5,
        "source": {{"voxelize": {{"shape": {{"type": "sphere", "center": [0, 0, 0], "radius": 1}},
        "resolution": {}}}}}}})", resolution));
    const VolumeGrid& g = s.scene.volumes[0].grid();
    ASSERT_EQ(g.size()[0], resolution);
    const double voxel = g.index_to_world().linear(0, 0);
    int inside = 0;
    float face_max = 0, most = 0;
    for (int k = 0; k < resolution; ++k)
      for (int j = 0; j < resolution; ++j)
        for (int i = 0; i < resolution; ++i) {
          const float v = g.at(i, j, k);
          inside += v >= 0.5f;
          most = std::max(most, v);
          if (i == 0 || j == 0 || k == 0 || i == resolution - 1 || j == resolution - 1 || k == resolution - 1)
            face_max = std::max(face_max, v);
        }
    EXPECT_EQ(face_max, 0.0f) << "the surface closes inside the grid";
    EXPECT_GT(most, 0.7f) << "a sample well inside";
    const double estimate = inside * voxel * voxel * voxel, exact = 4.0 / 3.0 * M_PI;
    EXPECT_GT(estimate, exact / 2);
    EXPECT_LT(estimate, exact * 2);
  }
}

TEST(VolumeLoader, ErrorsNameTheSceneKeyAndTheFile) {
  expect_error(volume(R"("mode": "volumetric")"), "/objects/0/mode: unknown mode \"volumetric\"");
  expect_error(volume(R"("stpe": 1)"), "unknown key \"stpe\"; did you mean \"step\"?");
  expect_error(volume(R"("step": 0)"), "/objects/0/step: the sample spacing");
  expect_error(volume(R"("iso_value": 3)"), "only iso volumes take an iso_value");
  expect_error(volume(R"("transfer_function": "skni")"), "unknown preset \"skni\" (use \"grey\", \"skin\", \"bone\")");
  expect_error(volume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "opacity": [[0, 1.5]]})"),
               "opacity 1.5 lies outside [0, 1]");
  expect_error(volume(R"("transfer_function": {"color": [[0, 1, 1]], "opacity": [[0, 1]]})"),
               "expected [value, r, g, b]");
  // Points out of order are refused (they were sorted without a word); equal values make a step.
  expect_error(volume(R"("transfer_function": {"color": [[0, 1, 1, 1]], "opacity": [[0.8, 0.5], [0.2, 0.1]]})"),
               "/transfer_function/opacity/1: value 0.2 comes after 0.8; list the points in order of value");
  expect_error(volume(R"("transfer_function": {"color": [[1, 0, 0, 0], [0, 1, 1, 1]], "opacity": [[0, 1]]})"),
               "/transfer_function/color/1: value 0 comes after 1");
  EXPECT_NO_THROW(load(volume(R"("transfer_function": {"color": [[0, 0, 0, 0], [0.5, 0, 0, 0], [0.5, 1, 1, 1]],
                                                        "opacity": [[0, 0], [0.5, 0], [0.5, 1]]})")));
  expect_error(volume(R"("transfer_function": {"preset": "bone", "color": [[0, 1, 1, 1]]})"), "exactly one of");
  expect_error(volume(R"("mode": "mip", "shading": true)"), "mip volumes are not shaded");
  expect_error(R"({"type": "volume"})", "exactly one of \"file\" and \"source\"");
  expect_error(R"({"type": "volume", "file": "absent.nii.gz"})", "/objects/0/file: ");
  expect_error(R"({"type": "volume", "file": "absent.nii.gz"})", "absent.nii.gz: no such file");
  std::filesystem::create_directories(scratch_dir() / "folder.nii.gz");
  expect_error(R"({"type": "volume", "file": "folder.nii.gz"})", "folder.nii.gz: is a folder, not a volume file");
  expect_error(R"({"type": "volume", "file": "folder.nii.gz", "raw": {"dimensions": [3, 3, 3], "type": "uint8"}})",
               "folder.nii.gz: is a folder, not a volume file");
  expect_error(R"({"type": "volume", "file": ""})", "/objects/0/file: must name a volume file");
  const Bytes good = read_file(small_nifti());
  write_file("cut_loader.nii", Bytes(good.begin(), good.end() - 10));
  expect_error(R"({"type": "volume", "file": "cut_loader.nii"})", "cut_loader.nii: truncated");
  write_file("v.raw", Bytes(27, 1));
  expect_error(R"({"type": "volume", "file": "v.raw", "raw": {"dimensions": [3, 3, 3], "type": "uint12"}})",
               "unknown voxel type \"uint12\" (use uint8, int8, uint16, int16, uint32, int32, uint64, int64, float32");
  const LoadedScene raw = load(R"({"type": "volume", "file": "v.raw", "raw": {"dimensions": [3, 3, 3], "type": "uint8"}})");
  EXPECT_FLOAT_EQ(raw.scene.volumes[0].grid().at(2, 2, 2), 1.0f);
  // header_bytes past 2^31 is a size like any other (here: more than the file holds); fractions are not.
  expect_error(R"({"type": "volume", "file": "v.raw", "raw": {"dimensions": [3, 3, 3], "type": "uint8",
                  "header_bytes": 3000000000}})", "v.raw: truncated");
  expect_error(R"({"type": "volume", "file": "v.raw", "raw": {"dimensions": [3, 3, 3], "type": "uint8",
                  "header_bytes": 1.5}})", "header_bytes: must be a whole number of bytes >= 0");
  expect_error(R"({"type": "volume", "file": "v.raw", "max_memory_mb": 0.00001,
                  "raw": {"dimensions": [3, 3, 3], "type": "uint8"}})", "max_memory_mb");
  expect_error(volume(R"("max_memory_mb": 0.001)"), "(20 bytes a voxel) needs ");  // shaded dvr: values + gradients
  expect_error(R"({"type": "volume", "max_memory_mb": 100, "source": {"voxelize": {"resolution": 2048,
                  "shape": {"type": "sphere", "center": [0, 0, 0], "radius": 1}}}})", "voxelize: a 2048x2048x2048 volume");
  expect_error(R"({"type": "csg", "operation": "union", "children": [{"type": "volume"}, {"type": "sphere",
                  "center": [0, 0, 0], "radius": 1}]})", "a volume is not a surface");
}

}  // namespace
}  // namespace deflect
