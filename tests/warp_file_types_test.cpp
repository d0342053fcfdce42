// Inputs of the less common kinds through run_warp_job: what is not a regular
// file, and TIFF and EXR sample types and tags. The TIFF inputs are written
// byte by byte here (one strip, uncompressed, little-endian), so what the
// file holds is known without OpenImageIO; outputs are read back with
// OpenImageIO in their own type, or their tags straight from the bytes.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "scene/json/input_error.h"
#include "warp/warp_job.h"

namespace deflect::warp {
namespace {

namespace fs = std::filesystem;
using OIIO::TypeDesc;

class WarpFileTypes : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = "deflect_warp_types_";
    name += std::to_string(::getpid());
    name += '_';
    name += ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A job whose one deflector has no gravity: every pixel stays.
  static WarpJob still(const fs::path& in, const fs::path& out) {
    WarpJob j;
    j.input = in;
    j.output = out;
    j.deflectors.push_back({Deflector2{Vec2{{2, 0.5}}, Vec2{{0, 0}}, 10}, "deflector", ""});
    return j;
  }

  // The message run_warp_job refuses `j` with ("" when it does not).
  static std::string refusal(const WarpJob& j) {
    try {
      (void)run_warp_job(j);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

// Warp reads its input twice (the signature, then the decoder) and to the
// end: a FIFO blocked the second open, /dev/zero never ended, a pipe lost the
// bytes the first read took. Such inputs are refused by name, at once.
TEST_F(WarpFileTypes, InputsThatAreNotRegularFilesAreRefused) {
  const std::string null_device = refusal(still("/dev/null", dir_ / "o.tif"));
  EXPECT_EQ(null_device, "/dev/null: error: is not a regular file (a pipe, FIFO or device cannot be warped: save it "
                         "to a file first)");
  if (null_device.find("not a regular file") == std::string::npos) return;  // a FIFO would block the test
  const fs::path fifo = dir_ / "fifo.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(refusal(still(fifo, dir_ / "o.png")).find("fifo.png: error: is not a regular file"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "o.png"));
  EXPECT_FALSE(fs::exists(dir_ / "o.tif"));
}

}  // namespace
}  // namespace deflect::warp
