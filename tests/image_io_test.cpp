// Image output: PNG/EXR encoding, metadata, and the atomic-replace promise
// (failures leave no temporary file and never damage an existing target).
// Raw PNG bytes and text chunks are read back with libpng directly, and the
// sRGB formula is written out here, so the tests do not trust the code
// under test to check itself.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "image/exr_io.h"
#include "image/image.h"
#include "image/image_writer.h"
#include "image/png_io.h"
#include "image/temporary_file.h"
#include "scene/json/input_error.h"

namespace deflect {
namespace {

namespace fs = std::filesystem;

// IEC 61966-2-1, independent of src/image/srgb.h.
int expected_srgb8(double linear) {
  if (!(linear > 0)) return 0;
  if (linear >= 1) return 255;
  const double e = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
  return static_cast<int>(std::floor(e * 255 + 0.5));
}

class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("deflect_image_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::set<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }
  static std::string contents(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fs::path dir_;
};

Image gradient(int w, int h) {
  Image image = Image::blank(w, h);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = static_cast<float>(i) * 0.01f;
  return image;
}

// 8-bit RGBA samples exactly as stored, via libpng's simplified API.
std::vector<unsigned char> raw_rgba8(const fs::path& p, int* w, int* h) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_file(&img, p.c_str()), 0) << img.message;
  img.format = PNG_FORMAT_RGBA;
  std::vector<unsigned char> data(PNG_IMAGE_SIZE(img));
  EXPECT_NE(png_image_finish_read(&img, nullptr, data.data(), 0, nullptr), 0) << img.message;
  *w = static_cast<int>(img.width);
  *h = static_cast<int>(img.height);
  return data;
}

// Text chunks and the sRGB intent through the full libpng API. No object
// with a destructor lives in this frame across the setjmp.
bool read_png_text(const char* path, std::map<std::string, std::string>* out, int* srgb_intent) {
  FILE* f = std::fopen(path, "rb");
  if (!f) return false;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  png_textp text = nullptr;
  int count = 0;
  png_get_text(png, info, &text, &count);
  for (int i = 0; i < count; ++i) (*out)[text[i].key] = text[i].text;
  *srgb_intent = -1;
  png_get_sRGB(png, info, srgb_intent);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return true;
}

TEST_F(ImageIo, PngStoresSrgbEncodedColourAndLinearAlpha) {
  const std::vector<float> values{0.0f,  0.001f, 0.0031308f, 0.01f, 0.05f, 0.18f, 0.2f,    0.5f,
                                  0.73f, 0.9f,   1.0f,       -0.5f, 2.0f,  NAN,   0.0005f, 0.25f};
  Image image = Image::blank(4, 4);
  for (int i = 0; i < 16; ++i) {
    float* p = image.pixel(i % 4, i / 4);
    p[0] = values[i];
    p[1] = values[(i + 5) % 16];
    p[2] = values[(i + 11) % 16];
    p[3] = values[(i + 7) % 16];
  }
  const fs::path out = dir_ / "colours.png";
  write_image_atomically(image, out);

  int w = 0, h = 0;
  const std::vector<unsigned char> raw = raw_rgba8(out, &w, &h);
  ASSERT_EQ(w, 4);
  ASSERT_EQ(h, 4);
  for (int i = 0; i < 16; ++i) {
    const float* p = image.pixel(i % 4, i / 4);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(raw[i * 4 + c], expected_srgb8(p[c])) << i << "," << c;
    const double a = std::isnan(p[3]) ? 0.0 : std::clamp(static_cast<double>(p[3]), 0.0, 1.0);
    EXPECT_EQ(raw[i * 4 + 3], static_cast<int>(std::floor(a * 255 + 0.5))) << i;
  }
  // Spot values, by hand: linear 0.5 -> sRGB 0.7354 -> 188; 0.18 -> 0.4614 -> 118.
  EXPECT_EQ(expected_srgb8(0.5), 188);
  EXPECT_EQ(expected_srgb8(0.18), 118);
  EXPECT_EQ(raw[7 * 4 + 0], 188);
  EXPECT_EQ(raw[5 * 4 + 0], 118);

  // read_png inverts the curve to within one 8-bit step.
  const Image back = read_png(out);
  ASSERT_EQ(back.width, 4);
  ASSERT_EQ(back.height, 4);
  for (std::size_t i = 0; i < back.rgba.size(); ++i) {
    const int stored = raw[i];
    const double e = stored / 255.0;
    const double linear =
        i % 4 == 3 ? e : (e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    EXPECT_NEAR(back.rgba[i], linear, 1e-6) << i;
  }
}

TEST_F(ImageIo, PngMetadataAndSrgbChunk) {
  const fs::path out = dir_ / "meta.png";
  write_image_atomically(
      gradient(3, 2), out,
      {{"Software", "deflect 0.1"}, {"Scene", "scenes/demo.json"}, {"Note", "caf\xC3\xA9"}});
  std::map<std::string, std::string> text;
  int intent = -1;
  ASSERT_TRUE(read_png_text(out.c_str(), &text, &intent));
  EXPECT_EQ(text["Software"], "deflect 0.1");
  EXPECT_EQ(text["Scene"], "scenes/demo.json");
  EXPECT_EQ(text["Note"], "caf\xC3\xA9");
  EXPECT_EQ(intent, PNG_sRGB_INTENT_PERCEPTUAL);
}

TEST_F(ImageIo, ReadPngConvertsGrayAnd16Bit) {
  // 8-bit sRGB gray, no alpha.
  const unsigned char gray[4] = {0, 64, 188, 255};
  png_image g{};
  g.version = PNG_IMAGE_VERSION;
  g.width = 2;
  g.height = 2;
  g.format = PNG_FORMAT_GRAY;
  ASSERT_NE(png_image_write_to_file(&g, (dir_ / "g.png").c_str(), 0, gray, 0, nullptr), 0);
  const Image gi = read_png(dir_ / "g.png");
  EXPECT_NEAR(gi.pixel(1, 1)[0], 1.0f, 1e-6);
  EXPECT_NEAR(gi.pixel(0, 1)[1], std::pow((188 / 255.0 + 0.055) / 1.055, 2.4), 1e-6);
  EXPECT_EQ(gi.pixel(0, 1)[0], gi.pixel(0, 1)[2]);
  EXPECT_EQ(gi.pixel(1, 0)[3], 1.0f);

  // 16-bit linear RGB (libpng tags it gAMA 1.0): read back unchanged.
  const png_uint_16 rgb[6] = {0, 1000, 65535, 32768, 12345, 7};
  png_image l{};
  l.version = PNG_IMAGE_VERSION;
  l.width = 2;
  l.height = 1;
  l.format = PNG_FORMAT_LINEAR_RGB;
  ASSERT_NE(png_image_write_to_file(&l, (dir_ / "l.png").c_str(), 0, rgb, 0, nullptr), 0);
  const Image li = read_png(dir_ / "l.png");
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(li.rgba[(i / 3) * 4 + i % 3], rgb[i] / 65535.0, 1e-6);
  EXPECT_EQ(li.rgba[3], 1.0f);
}

TEST_F(ImageIo, ExrRoundTripIsExactWithMetadata) {
  Image image = Image::blank(5, 3);
  const float specials[] = {0.0f, 1e-8f, 123.456f, -2.0f, 65504.5f, 3.14159265f, 1e20f};
  for (std::size_t i = 0; i < image.rgba.size(); ++i)
    image.rgba[i] = specials[i % 7] + static_cast<float>(i);
  const fs::path out = dir_ / "exact.EXR";  // extension match is case-insensitive
  write_image_atomically(image, out, {{"deflect:scene", "demo.json"}, {"samples", "64"}});
  const Image back = read_exr(out);
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  EXPECT_EQ(back.rgba, image.rgba);

  Imf::InputFile file(out.c_str());
  const auto* scene = file.header().findTypedAttribute<Imf::StringAttribute>("deflect:scene");
  ASSERT_NE(scene, nullptr);
  EXPECT_EQ(scene->value(), "demo.json");
  EXPECT_EQ(file.header().channels().findChannel("A")->type, Imf::FLOAT);
}

TEST_F(ImageIo, UnsupportedExtensionWritesNothing) {
  const fs::path out = dir_ / "render.xyz";
  try {
    write_image_atomically(gradient(2, 2), out);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              out.string() + ": error: unsupported output format '.xyz' (use .png or .exr)");
  }
  EXPECT_THROW(write_image_atomically(gradient(2, 2), dir_ / "noext"), InputError);
  EXPECT_TRUE(entries().empty());
}

TEST_F(ImageIo, MissingFolderFailsAndCreatesNothing) {
  const fs::path out = dir_ / "missing" / "out.png";
  try {
    write_image_atomically(gradient(2, 2), out);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(out.string() + ": error: ", 0), 0u) << e.what();
  }
  EXPECT_TRUE(entries().empty());
}

TEST_F(ImageIo, FailedWritesLeaveExistingTargetAndNoTemporaries) {
  const fs::path out = dir_ / "keep.png";
  std::ofstream(out) << "previous render";

  Image bad = gradient(2, 2);
  bad.rgba.pop_back();  // wrong size: refused
  EXPECT_THROW(write_image_atomically(bad, out), std::runtime_error);
  // Invalid PNG keyword: refused by the PNG writer itself.
  EXPECT_THROW(write_image_atomically(gradient(2, 2), out, {{"", "x"}}), std::runtime_error);
  // Clashes with a standard EXR attribute.
  const fs::path exr = dir_ / "keep.exr";
  std::ofstream(exr) << "previous exr";
  EXPECT_THROW(write_image_atomically(gradient(2, 2), exr, {{"compression", "none"}}),
               std::runtime_error);
  // The target is a folder: the data gets written, the rename fails.
  const fs::path folder = dir_ / "taken.png";
  fs::create_directories(folder / "inside");
  EXPECT_THROW(write_image_atomically(gradient(2, 2), folder), std::runtime_error);

  EXPECT_EQ(contents(out), "previous render");
  EXPECT_EQ(contents(exr), "previous exr");
  EXPECT_TRUE(fs::is_directory(folder / "inside"));
  EXPECT_EQ(entries(), (std::set<std::string>{"keep.png", "keep.exr", "taken.png"}));
}

TEST_F(ImageIo, SuccessfulWriteReplacesTarget) {
  const fs::path out = dir_ / "out.png";
  std::ofstream(out) << "old";
  write_image_atomically(gradient(2, 2), out);
  EXPECT_EQ(read_png(out).width, 2);
  EXPECT_EQ(entries(), std::set<std::string>{"out.png"});
}

TEST_F(ImageIo, TemporaryFileGuard) {
  const fs::path target = dir_ / "data.bin";
  const fs::path a = temporary_sibling(target);
  const fs::path b = temporary_sibling(target);
  EXPECT_NE(a, b);
  EXPECT_EQ(a.parent_path(), dir_);
  EXPECT_EQ(a.filename().string().rfind(".data.bin.tmp-" + std::to_string(::getpid()) + "-", 0),
            0u);

  fs::path left;
  {
    TemporaryFile temp(target);
    left = temp.path();
    std::ofstream(temp.path()) << "abandoned";
    EXPECT_TRUE(fs::exists(left));
  }
  EXPECT_FALSE(fs::exists(left));
  EXPECT_FALSE(fs::exists(target));
  {
    TemporaryFile temp(target);
    std::ofstream(temp.path()) << "kept";
    temp.commit();
    EXPECT_TRUE(temp.committed());
  }
  EXPECT_EQ(contents(target), "kept");
  EXPECT_EQ(entries(), std::set<std::string>{"data.bin"});
  {
    TemporaryFile temp(dir_ / "never.bin");  // nothing written: commit fails cleanly
    EXPECT_THROW(temp.commit(), std::runtime_error);
  }
  EXPECT_EQ(entries(), std::set<std::string>{"data.bin"});
}

}  // namespace
}  // namespace deflect
