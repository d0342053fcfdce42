// OpenImageIO lives in a module (libdeflect_oiio.so) that the binary loads
// only when a file needs it: starting, and warping plain PNG to PNG, must not
// load it (it costs ~0.6 s of CPU per start), while JPEG, TIFF and EXR still
// work through it. The dynamic loader's own log (LD_DEBUG=files) says which
// libraries a run loaded.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_folder.h"

namespace {

namespace fs = std::filesystem;

class WarpModule : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = deflect::test::fresh_test_folder("deflect_warp_module");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A 32x24 picture of `channels` of `type`, in any format OpenImageIO writes.
  fs::path make(const std::string& name, OIIO::TypeDesc type, int channels = 4) {
    const fs::path p = dir_ / name;
    auto out = OIIO::ImageOutput::create(p.string());
    EXPECT_TRUE(out) << OIIO::geterror();
    const OIIO::ImageSpec spec(32, 24, channels, type);
    std::vector<float> pixels(static_cast<std::size_t>(32 * 24 * channels));
    for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<float>((i * 37) % 256) / 255.0f;
    EXPECT_TRUE(out->open(p.string(), spec));
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
    out->close();
    return p;
  }

  struct Result {
    int code;
    std::string log;  // stderr: the loader's log, then deflect's messages
  };
  Result run(const std::string& args) {
    const std::string cmd =
        "cd " + dir_.string() + " && LD_DEBUG=files " + DEFLECT_BINARY + " " + args + " >/dev/null 2>log.txt";
    const int status = std::system(cmd.c_str());
    std::ifstream in(dir_ / "log.txt");
    std::stringstream s;
    s << in.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
  }
  static bool loaded_oiio(const std::string& log) { return log.find("OpenImageIO") != std::string::npos; }

  fs::path dir_;
};

TEST_F(WarpModule, StartingDoesNotLoadOpenImageIO) {
  const Result r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.log.find("file="), std::string::npos) << "LD_DEBUG gave no log: " << r.log;
  EXPECT_FALSE(loaded_oiio(r.log));
}

TEST_F(WarpModule, PngToPngDoesNotLoadOpenImageIO) {
  for (const auto type : {OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT16}) {
    make("in.png", type);
    const Result r = run("warp in.png -o out.png --deflector 16,12,3,0,10");
    EXPECT_EQ(r.code, 0) << r.log.substr(r.log.size() > 2000 ? r.log.size() - 2000 : 0);
    EXPECT_FALSE(loaded_oiio(r.log)) << type;
    EXPECT_TRUE(fs::exists(dir_ / "out.png"));
    // Adding an alpha channel to grey takes the same path.
    make("grey.png", type, 1);
    const Result g = run("warp grey.png -o grey_out.png --border transparent --deflector 16,12,3,0,10");
    EXPECT_EQ(g.code, 0);
    EXPECT_FALSE(loaded_oiio(g.log));
  }
}

TEST_F(WarpModule, OtherFormatsGoThroughTheModule) {
  make("in.png", OIIO::TypeDesc::UINT8);
  make("in3.png", OIIO::TypeDesc::UINT8, 3);
  make("in.tif", OIIO::TypeDesc::UINT16);
  make("in.jpg", OIIO::TypeDesc::UINT8, 3);
  make("in.exr", OIIO::TypeDesc::HALF);
  for (const std::string args :
       {"in.png -o out.tif", "in3.png -o out.jpg", "in.tif -o out.exr", "in.jpg -o out.png",
        "in.exr -o out.png", "in.exr -o out2.exr"}) {
    const Result r = run("warp " + args + " --deflector 16,12,3,0,10");
    EXPECT_EQ(r.code, 0) << args << ": " << r.log.substr(r.log.size() > 2000 ? r.log.size() - 2000 : 0);
    EXPECT_NE(r.log.find("libdeflect_oiio.so"), std::string::npos) << args;
    EXPECT_TRUE(loaded_oiio(r.log)) << args;
  }
  for (const char* name : {"out.tif", "out.jpg", "out.exr", "out.png", "out2.exr"}) {
    auto in = OIIO::ImageInput::open((dir_ / name).string());
    ASSERT_TRUE(in) << name << ": " << OIIO::geterror();
    EXPECT_EQ(in->spec().width, 32) << name;
    EXPECT_EQ(in->spec().height, 24) << name;
  }
}

}  // namespace
