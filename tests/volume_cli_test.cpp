// deflect voxelize end to end: the written NRRD reads back as the voxelized
// shape, and bad requests fail with a message and no file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "volume/volume_readers.h"
#include "volume_test_files.h"

namespace deflect {
namespace {

using namespace deflect::test;

int run(const std::string& args) {
  const std::string cmd = std::string(DEFLECT_BINARY) + " voxelize " + args + " >/dev/null 2>" + (scratch_dir() / "err.txt").string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string error_text() {
  std::ifstream in(scratch_dir() / "err.txt");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(VoxelizeCommand, WritesANrrdThatReadsBackAsTheShape) {
  const auto scene = write_file("sphere.json", text(R"({"objects": [
      {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1]},
      {"type": "sphere", "center": [3, 0, 0], "radius": 0.5}]})"));
  const auto out = scratch_dir() / "sphere.nrrd";
  ASSERT_EQ(run(scene.string() + " --object 1 --resolution 24 -o " + out.string()), 0) << error_text();
  const VolumeGrid g = read_volume_file(out, {});
  EXPECT_EQ(g.size()[0], 24);
  EXPECT_FLOAT_EQ(g.sample(g.world_to_index().apply({{3, 0, 0}})), 1.0f);
  EXPECT_NEAR(g.sample(g.world_to_index().apply({{3.5, 0, 0}})), 0.5, 0.03);  // the surface
  EXPECT_FLOAT_EQ(g.sample(Vec3{}), 0.0f);

  EXPECT_EQ(run(scene.string() + " --object 2 -o " + (scratch_dir() / "x.nrrd").string()), 1);
  EXPECT_NE(error_text().find("--object 2 is out of range: the scene has 2 objects"), std::string::npos)
      << error_text();
  EXPECT_EQ(run(scene.string() + " -o " + (scratch_dir() / "x.raw").string()), 2);
  EXPECT_FALSE(std::filesystem::exists(scratch_dir() / "x.nrrd"));
}

// A detached NRRD header's data file is an input too: voxelize must not
// write over it (it did, when the scene named only the .nhdr).
TEST(VoxelizeCommand, NeverWritesOverADetachedHeadersDataFile) {
  write_file("data.nrrd", test::Bytes(27, 1));
  const std::string header =
      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 3 3\nencoding: raw\ndata file: data.nrrd\n";
  write_file("head.nhdr", test::Bytes(header.begin(), header.end()));
  const auto scene = write_file("detached.json", text(R"({"objects": [{"type": "volume", "file": "head.nhdr"},
      {"type": "sphere", "center": [0, 0, 0], "radius": 1}]})"));
  EXPECT_EQ(run(scene.string() + " --object 1 -o " + (scratch_dir() / "data.nrrd").string()), 2);
  EXPECT_NE(error_text().find("a file the scene reads"), std::string::npos) << error_text();
  EXPECT_EQ(test::read_file(scratch_dir() / "data.nrrd"), test::Bytes(27, 1));
}

// --object K is /objects/K of the file: a volume before the shape counts.
TEST(VoxelizeCommand, ObjectIndicesAreTheFilesWithVolumesCounted) {
  write_file("ones.raw", test::Bytes(27, 1));
  const auto scene = write_file("mixed.json", text(R"({"objects": [
      {"type": "volume", "file": "ones.raw", "raw": {"dimensions": [3, 3, 3], "type": "uint8"}},
      {"type": "sphere", "center": [5, 0, 0], "radius": 1}]})"));
  const auto out = scratch_dir() / "mixed.nrrd";
  ASSERT_EQ(run(scene.string() + " --object 1 --resolution 16 -o " + out.string()), 0) << error_text();
  const VolumeGrid g = read_volume_file(out, {});
  EXPECT_FLOAT_EQ(g.sample(g.world_to_index().apply({{5, 0, 0}})), 1.0f) << "the sphere";
  EXPECT_EQ(run(scene.string() + " --object 0 -o " + out.string()), 1);
  EXPECT_NE(error_text().find("object 0 is a volume already"), std::string::npos) << error_text();
}

}  // namespace
}  // namespace deflect
