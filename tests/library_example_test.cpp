// examples/library/sculpt.cpp, the library's worked example (docs/library.md),
// against the command line: each frame it renders from code must be the frame
// `deflect render --set deflectors/0/gravity=...` renders from the same scene.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_folder.h"

namespace fs = std::filesystem;

namespace {

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<float> pixels_of(const fs::path& file, int* width, int* height) {
  const auto in = OIIO::ImageInput::open(file.string());
  if (!in) return {};
  *width = in->spec().width;
  *height = in->spec().height;
  std::vector<float> pixels(static_cast<std::size_t>(*width) * *height * 4);
  if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data())) return {};
  return pixels;
}

class LibraryExample : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = deflect::test::fresh_test_folder("deflect_library");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(LibraryExample, SculptsTheFramesTheCommandLineRenders) {
  const std::string scene = std::string(DEFLECT_SOURCE_DIR) + "/examples/box_bump.json";
  const std::string log = (dir_ / "log.txt").string();
  ASSERT_EQ(run(std::string(DEFLECT_SCULPT_BINARY) + " " + scene + " " + (dir_ / "sculpt").string() + " >" + log +
                " 2>&1"),
            0);
  // box_bump.json's one deflector has G = (-0.5, 0, 0); frame k uses (k + 1) / 4 of it.
  const char* gravity[] = {"[-0.125,0,0]", "[-0.25,0,0]", "[-0.375,0,0]", "[-0.5,0,0]"};
  std::vector<float> previous;
  for (int frame = 0; frame < 4; ++frame) {
    SCOPED_TRACE(frame);
    const fs::path ours = dir_ / ("sculpt_" + std::to_string(frame) + ".png");
    const fs::path cli = dir_ / ("cli_" + std::to_string(frame) + ".png");
    ASSERT_EQ(run(std::string(DEFLECT_BINARY) + " render " + scene + " -q --width 160 --height 120 --set " +
                  "deflectors/0/gravity=" + gravity[frame] + " -o " + cli.string()),
              0);
    int w = 0, h = 0, cw = 0, ch = 0;
    const std::vector<float> a = pixels_of(ours, &w, &h), b = pixels_of(cli, &cw, &ch);
    ASSERT_FALSE(a.empty()) << ours;
    ASSERT_FALSE(b.empty()) << cli;
    EXPECT_EQ(w, 160);
    EXPECT_EQ(h, 120);
    EXPECT_EQ(a, b) << "the library's frame differs from the command line's";
    // And the frames do change: a stronger bump moves the box's face.
    if (!previous.empty()) {
      EXPECT_NE(a, previous);
    }
    previous = a;
  }
}

TEST_F(LibraryExample, BadInputGetsTheLibrarysMessage) {
  const fs::path scene = dir_ / "bad.json";
  {
    std::FILE* f = std::fopen(scene.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("{\n  \"objects\": [{\"type\": \"sphere\", \"radius\": -1}]\n}\n", f);
    std::fclose(f);
  }
  const fs::path err = dir_ / "err.txt";
  EXPECT_EQ(run(std::string(DEFLECT_SCULPT_BINARY) + " " + scene.string() + " " + (dir_ / "x").string() + " >/dev/null 2>" +
                err.string()),
            1);
  std::FILE* f = std::fopen(err.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[512] = {};
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  std::fclose(f);
  EXPECT_EQ(std::string(line).rfind(scene.string() + ":2:", 0), 0u) << line;
  EXPECT_NE(std::string(line).find("error:"), std::string::npos) << line;
  EXPECT_FALSE(fs::exists(dir_ / "x_0.png"));
}

}  // namespace
