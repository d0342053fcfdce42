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

// A closed mesh voxelizes (its inside is ray-crossing parity); an open one is
// refused, on the command line and as a scene's voxelize source alike.
TEST(VoxelizeCommand, ClosedMeshesVoxelizeAndOpenOnesAreRefused) {
  std::string cube = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
  const std::string faces[] = {"1 3 2", "1 4 3", "5 6 7", "5 7 8", "1 2 6", "1 6 5",
                               "2 3 7", "2 7 6", "3 4 8", "3 8 7", "4 1 5", "4 5 8"};
  std::string open = cube;
  for (const std::string& f : faces) cube += "f " + f + "\n";
  for (int k = 0; k < 11; ++k) open += "f " + faces[k] + "\n";
  write_file("cube.obj", test::Bytes(cube.begin(), cube.end()));
  write_file("open.obj", test::Bytes(open.begin(), open.end()));
  const auto scene = write_file("meshes.json", text(R"({"objects": [{"type": "mesh", "file": "cube.obj"},
      {"type": "mesh", "file": "open.obj"}]})"));
  const auto out = scratch_dir() / "cube.nrrd";
  ASSERT_EQ(run(scene.string() + " --object 0 --resolution 16 -o " + out.string()), 0) << error_text();
  const VolumeGrid g = read_volume_file(out, {});
  EXPECT_FLOAT_EQ(g.sample(g.world_to_index().apply({{0.2, -0.3, 0.1}})), 1.0f) << "inside";
  EXPECT_NEAR(g.sample(g.world_to_index().apply({{1, 0, 0}})), 0.5, 0.05) << "on a face";
  EXPECT_EQ(run(scene.string() + " --object 1 -o " + (scratch_dir() / "open.nrrd").string()), 1);
  EXPECT_NE(error_text().find("object 1 is an open mesh"), std::string::npos) << error_text();
  EXPECT_FALSE(std::filesystem::exists(scratch_dir() / "open.nrrd"));
  const auto source = write_file("source.json", text(R"({"objects": [{"type": "volume", "mode": "iso",
      "source": {"voxelize": {"shape": {"type": "mesh", "file": "open.obj"}}}}]})"));
  const std::string cmd = std::string(DEFLECT_BINARY) + " validate " + source.string() + " >/dev/null 2>" +
                          (scratch_dir() / "err.txt").string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_NE(error_text().find("/objects/0/source/voxelize/shape: an open mesh"), std::string::npos) << error_text();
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

namespace deflect {
namespace {

using namespace deflect::test;

// A volume within --max-memory but beyond what the machine can give (here an
// address-space limit stands in for a small machine) is refused naming the
// file; it was "deflect: error: std::bad_alloc". A 4 GiB float volume, sparse on disk.
TEST(VolumeMemory, MoreThanTheMachineGivesIsRefusedNamingTheFile) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit allows";
#else
  NiftiFields f;
  f.dim[1] = f.dim[2] = f.dim[3] = 1024;
  f.datatype = 16, f.bitpix = 32;  // float32
  const auto file = write_file("huge.nii", nifti1_header(f));
  std::filesystem::resize_file(file, 352 + (std::uintmax_t{4} << 30));
  const auto scene = write_file("huge.json", text(R"({"objects": [{"type": "volume", "file": "huge.nii", "mode": "mip"}]})"));
  const std::string err = (scratch_dir() / "huge_err.txt").string();
  const int status = std::system(("ulimit -v 2000000; " + std::string(DEFLECT_BINARY) + " validate " + scene.string() +
                                  " --max-memory 64G >/dev/null 2>" + err)
                                     .c_str());
  std::filesystem::remove(file);
  std::ifstream in(err);
  const std::string message(std::istreambuf_iterator<char>(in), {});
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1) << message;
  EXPECT_NE(message.find("/objects/0/file: volume file '" + (scratch_dir() / "huge.nii").string() +
                         "': not enough memory for it"),
            std::string::npos)
      << message;
#endif
}

}  // namespace
}  // namespace deflect
