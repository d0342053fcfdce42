// --max-memory: sizes parse as documented, and every input that costs memory
// (film, volume, mesh, warp image) is refused against the budget before it is
// allocated, with a message naming the limit and how to raise it.
#include "scene/memory_limit.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <cstring>
#include <fstream>
#include <string>

#include "scene/json/input_error.h"
#include "scene/scene_loader.h"

namespace deflect {
namespace {

namespace fs = std::filesystem;

TEST(MemoryLimit, SizesParseInPowersOf1024) {
  EXPECT_EQ(parse_memory_size("8G"), std::uint64_t{8} << 30);
  EXPECT_EQ(parse_memory_size("8g"), std::uint64_t{8} << 30);
  EXPECT_EQ(parse_memory_size("8GiB"), std::uint64_t{8} << 30);
  EXPECT_EQ(parse_memory_size("8GB"), std::uint64_t{8} << 30);
  EXPECT_EQ(parse_memory_size("512M"), std::uint64_t{512} << 20);
  EXPECT_EQ(parse_memory_size("1.5G"), std::uint64_t{3} << 29);
  EXPECT_EQ(parse_memory_size("64k"), std::uint64_t{64} << 10);
  EXPECT_EQ(parse_memory_size("2T"), std::uint64_t{2} << 40);
  EXPECT_EQ(parse_memory_size("1000"), 1000u);
  EXPECT_EQ(parse_memory_size("0.5K"), 512u);
  // A fraction of a byte is a unit left out ("1.5" read as 1 byte before).
  for (const char* bad : {"", "0", "-1G", "G", "8X", "8 G", "eight", "1e30", "nan", "1.5", "100.25"})
    EXPECT_FALSE(parse_memory_size(bad).has_value()) << bad;
}

TEST(MemoryLimit, DefaultIsAtLeastOneGiB) { EXPECT_GE(default_memory_limit(), std::uint64_t{1} << 30); }

TEST(MemoryLimit, ExcessNamesNeedLimitAndTheFlagWithASizeThatWouldDo) {
  EXPECT_EQ(memory_excess(1000, 1000, "x"), "");
  // 7.45 GiB needed against 1 GiB: the suggestion rounds up to whole GiB.
  EXPECT_EQ(memory_excess(8e9, std::uint64_t{1} << 30, "a film"),
            "a film needs 7.5 GiB, more than the memory limit of 1.0 GiB; if the machine has the memory, raise "
            "it with --max-memory 8G");
  EXPECT_NE(memory_excess(3.5 * (1 << 20), 1 << 20, "y").find("--max-memory 4M"), std::string::npos);
  EXPECT_EQ(memory_excess(1e30, 1 << 20, "z"),
            "z needs 1e+30 bytes, more than the memory limit of 1.0 MiB and more than any machine has");
  const auto suggested = parse_memory_size("8G");
  ASSERT_TRUE(suggested);
  EXPECT_EQ(memory_excess(8e9, *suggested, "a film"), "");  // the suggestion is enough
}

class MemoryBudget : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("deflect_memory_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string error_of(const std::string& scene, std::uint64_t budget) {
    LoadOptions options;
    options.max_memory = budget;
    try {
      (void)load_scene_text(scene, "s.json", dir_, options);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(MemoryBudget, FilmAgainstTheBudget) {
  const std::string scene = R"({"film": {"width": 16000, "height": 16000}})";
  // 16000^2 pixels at 20 bytes (float RGBA + 8-bit copy) = 5.12e9 bytes = 4.77 GiB.
  EXPECT_EQ(error_of(scene, std::uint64_t{1} << 30),
            "s.json:1:20: error: /film: a 16000x16000 film needs 4.8 GiB, more than the memory limit of 1.0 GiB; "
            "if the machine has the memory, raise it with --max-memory 5G");
  // Past 2^28 pixels whatever the budget (the bad_alloc of a 65536^2 film had no location).
  EXPECT_EQ(error_of(R"({"film": {"width": 65536, "height": 4097}})", std::uint64_t{1} << 40),
            "s.json:1:20: error: /film: 65536x4097 is 268500992 pixels, more than 268435456 (2^28)");
  EXPECT_EQ(error_of(R"({"film": {"width": 100, "height": 100}})", std::uint64_t{1} << 30), "");
}

TEST_F(MemoryBudget, VolumeAgainstTheBudgetUnlessItSetsItsOwn) {
  std::ofstream(dir_ / "v.raw", std::ios::binary) << std::string(64 * 64 * 64, '\1');
  const std::string volume = R"({"objects": [{"type": "volume", "file": "v.raw", "shading": false,
      "raw": {"dimensions": [64, 64, 64], "type": "uint8"}%s}]})";
  auto with = [&](const std::string& extra) {
    std::string s = volume;
    return s.replace(s.find("%s"), 2, extra);
  };
  // 64^3 floats = 1 MiB.
  const std::string e = error_of(with(""), 512 << 10);
  EXPECT_NE(e.find("v.raw: a 64x64x64 volume (4 bytes a voxel) needs 1.0 MiB, more than the memory limit of "
                   "524288 bytes; if the machine has the memory, raise it with --max-memory 1M"),
            std::string::npos)
      << e;
  EXPECT_EQ(error_of(with(""), 2 << 20), "");
  EXPECT_EQ(error_of(with(R"(, "max_memory_mb": 2)"), 512 << 10), "");  // the volume's own limit wins
}

TEST_F(MemoryBudget, ShadedVolumeCountsItsBrickPadding) {
  // Shaded dvr keeps 16 bytes a voxel in bricks of 4^3: a 2 x 2 x 1000 grid
  // stores 4 x 4 x 1000 of them. 4000 floats + 16000 x 16 bytes = 272,000 bytes,
  // where 20 bytes for each of the 4000 voxels would say 80,000.
  std::ofstream(dir_ / "thin.raw", std::ios::binary) << std::string(2 * 2 * 1000, '\1');
  const auto scene = [](const char* shading) {
    return std::string(R"({"objects": [{"type": "volume", "file": "thin.raw", "shading": )") + shading +
           R"(, "raw": {"dimensions": [2, 2, 1000], "type": "uint8"}}]})";
  };
  const std::string e = error_of(scene("true"), 271999);
  EXPECT_NE(e.find("thin.raw: a 2x2x1000 volume (20 bytes a voxel) needs 272000 bytes,"), std::string::npos) << e;
  EXPECT_EQ(error_of(scene("true"), 272000), "");
  EXPECT_EQ(error_of(scene("false"), 16000), "");  // unshaded: the floats alone
}

TEST_F(MemoryBudget, MeshAgainstTheBudgetBeforeSubdividing) {
  std::ofstream(dir_ / "t.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  const std::string mesh = R"({"objects": [{"type": "mesh", "file": "t.obj", "subdivide": 10}]})";
  // 4 * 4^10 = 4.2 million triangles: far more than 64 MiB.
  const std::string e = error_of(mesh, 64 << 20);
  EXPECT_NE(e.find("(4 faces, subdivided 10 times) needs"), std::string::npos) << e;
  EXPECT_NE(e.find("--max-memory"), std::string::npos) << e;
  EXPECT_NE(e.find("/objects/0/subdivide"), std::string::npos) << e;
  EXPECT_EQ(error_of(R"({"objects": [{"type": "mesh", "file": "t.obj", "subdivide": 2}]})", 64 << 20), "");
}

// A mesh file over the budget is refused before assimp reads it (a 61 MB OBJ
// of 2 million triangles took 1.2 GB and 14 s to refuse after import): by the
// counts the file declares or holds, and by its own size, which the reader
// holds whole. The same files load within a budget that holds them.
TEST_F(MemoryBudget, MeshFilesAgainstTheBudgetBeforeTheyAreRead) {
  // A binary STL of 20,000 triangles (50 bytes each after an 84-byte header; its header says "solid").
  std::string stl(84 + 50 * 20000, '\0');
  stl.replace(0, 5, "solid");
  const std::uint32_t count = 20000;
  std::memcpy(stl.data() + 80, &count, 4);
  for (std::uint32_t t = 0; t < count; ++t) {
    const float corners[9] = {static_cast<float>(t), 0, 0, static_cast<float>(t) + 1, 0, 0, static_cast<float>(t), 1, 0};
    std::memcpy(stl.data() + 84 + 50 * t + 12, corners, sizeof corners);
  }
  std::ofstream(dir_ / "big.stl", std::ios::binary) << stl;
  // An OBJ of 20,000 faces over 3 vertices.
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int f = 0; f < 20000; ++f) obj += "f 1 2 3\n";
  std::ofstream(dir_ / "big.obj") << obj;
  for (const char* name : {"big.stl", "big.obj"}) {
    SCOPED_TRACE(name);
    const std::string mesh = std::string(R"({"objects": [{"type": "mesh", "file": ")") + name + R"("}]})";
    // 20,000 faces: 1.52 MB of triangles at least, more than a 1 MB budget.
    const std::string e = error_of(mesh, 1 << 20);
    EXPECT_NE(e.find(std::string("/objects/0/file: mesh file '") + (dir_ / name).string() + "' (20000 faces) needs"),
              std::string::npos)
        << e;
    EXPECT_EQ(error_of(mesh, 64 << 20), "");
  }
  // What the faces do not say, the file's size does.
  std::ofstream(dir_ / "padded.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n" << std::string(2 << 20, '#') << "\n";
  const std::string e = error_of(R"({"objects": [{"type": "mesh", "file": "padded.obj"}]})", 1 << 20);
  EXPECT_NE(e.find("(1 faces) needs 2.0 MiB"), std::string::npos) << e;
}

}  // namespace
}  // namespace deflect
