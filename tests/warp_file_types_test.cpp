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

// A TIFF as the bytes say: one strip, uncompressed, little-endian; grey for 1
// or 2 samples, RGB for more; `extra` gives ExtraSamples, `date` DateTime.
struct TiffFile {
  int width = 0, height = 0, samples = 1, bits = 8;
  int format = 1;  // SampleFormat: 1 unsigned integer, 3 floating point
  std::vector<unsigned char> pixels;
  std::vector<std::uint32_t> extra;
  std::string date;
};

void put(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) b[at + static_cast<std::size_t>(k)] = static_cast<unsigned char>(v >> (8 * k));
}

void write_tiff(const fs::path& path, const TiffFile& t) {
  struct Field {
    std::uint16_t tag, type;  // type 2 ASCII, 3 SHORT, 4 LONG
    std::vector<std::uint32_t> values;
    std::string text;
  };
  const auto n = static_cast<std::uint32_t>(t.samples);
  const bool rgb = t.samples >= 3;
  std::vector<Field> fields = {
      {256, 4, {static_cast<std::uint32_t>(t.width)}, ""},
      {257, 4, {static_cast<std::uint32_t>(t.height)}, ""},
      {258, 3, std::vector<std::uint32_t>(n, static_cast<std::uint32_t>(t.bits)), ""},
      {259, 3, {1}, ""},
      {262, 3, {rgb ? 2u : 1u}, ""},
      {273, 4, {8}, ""},
      {277, 3, {n}, ""},
      {278, 4, {static_cast<std::uint32_t>(t.height)}, ""},
      {279, 4, {static_cast<std::uint32_t>(t.pixels.size())}, ""},
      {284, 3, {1}, ""},
  };
  if (!t.date.empty()) fields.push_back({306, 2, {}, t.date});
  if (!t.extra.empty()) fields.push_back({338, 3, t.extra, ""});
  fields.push_back({339, 3, std::vector<std::uint32_t>(n, static_cast<std::uint32_t>(t.format)), ""});

  std::vector<unsigned char> b = {'I', 'I', 42, 0, 0, 0, 0, 0};
  b.insert(b.end(), t.pixels.begin(), t.pixels.end());
  if (b.size() % 2) b.push_back(0);
  // Values longer than four bytes go before the directory.
  std::vector<std::uint32_t> where(fields.size(), 0);
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const Field& d = fields[f];
    const std::size_t size = d.type == 2 ? d.text.size() + 1 : d.values.size() * (d.type == 3 ? 2 : 4);
    if (size <= 4) continue;
    where[f] = static_cast<std::uint32_t>(b.size());
    b.resize(b.size() + size + size % 2, 0);
    if (d.type == 2) std::memcpy(&b[where[f]], d.text.c_str(), d.text.size());
    const int step = d.type == 3 ? 2 : 4;
    for (std::size_t k = 0; k < d.values.size(); ++k) put(b, where[f] + k * step, d.values[k], step);
  }
  const auto ifd = static_cast<std::uint32_t>(b.size());
  put(b, 4, ifd, 4);
  b.resize(b.size() + 2 + 12 * fields.size() + 4, 0);
  put(b, ifd, static_cast<std::uint32_t>(fields.size()), 2);
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const Field& d = fields[f];
    const std::size_t e = ifd + 2 + 12 * f;
    const auto count = static_cast<std::uint32_t>(d.type == 2 ? d.text.size() + 1 : d.values.size());
    put(b, e, d.tag, 2);
    put(b, e + 2, d.type, 2);
    put(b, e + 4, count, 4);
    if (where[f]) {
      put(b, e + 8, where[f], 4);
    } else if (d.type == 2) {
      std::memcpy(&b[e + 8], d.text.c_str(), d.text.size());
    } else {
      const int step = d.type == 3 ? 2 : 4;
      for (std::size_t k = 0; k < d.values.size(); ++k) put(b, e + 8 + k * step, d.values[k], step);
    }
  }
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

template <typename T>
std::vector<unsigned char> bytes_of(const std::vector<T>& values) {
  std::vector<unsigned char> b(values.size() * sizeof(T));
  std::memcpy(b.data(), values.data(), b.size());
  return b;
}

// An output file's samples in its own type, and that type.
struct Samples {
  TypeDesc type;
  std::vector<unsigned char> bytes;
};
Samples read_samples(const fs::path& p) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(p.string(), &config);
  EXPECT_TRUE(in) << p << ": " << OIIO::geterror();
  Samples s;
  if (!in) return s;
  s.type = in->spec().format;
  s.bytes.resize(in->spec().image_bytes(true));
  EXPECT_TRUE(in->read_image(0, 0, 0, in->spec().nchannels, s.type, s.bytes.data()));
  return s;
}

// The first directory's tags of a little-endian TIFF, as written: numbers
// (BYTE, SHORT, LONG) or text (ASCII, less its NUL).
struct Tag {
  std::vector<std::uint32_t> values;
  std::string text;
};
std::map<int, Tag> tiff_tags(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto get = [&](std::size_t at, int bytes) {
    std::uint32_t v = 0;
    for (int k = bytes - 1; k >= 0; --k)
      v = v << 8 | static_cast<unsigned char>(b.at(at + static_cast<std::size_t>(k)));
    return v;
  };
  std::map<int, Tag> tags;
  if (b.size() < 8 || b.compare(0, 4, "II*\0", 4) != 0) {
    ADD_FAILURE() << path << " is not a little-endian TIFF";
    return tags;
  }
  const std::size_t ifd = get(4, 4);
  for (std::uint32_t e = 0, n = get(ifd, 2); e < n; ++e) {
    const std::size_t at = ifd + 2 + 12 * e;
    const std::uint32_t type = get(at + 2, 2), count = get(at + 4, 4);
    const int size = type == 3 ? 2 : type == 4 ? 4 : type == 1 || type == 2 ? 1 : 0;
    if (size == 0) continue;  // rationals and others: not needed here
    const std::size_t data = static_cast<std::size_t>(size) * count <= 4 ? at + 8 : get(at + 8, 4);
    Tag& t = tags[static_cast<int>(get(at, 2))];
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::uint32_t v = get(data + static_cast<std::size_t>(size) * k, size);
      if (type == 2) {
        if (v != 0) t.text += static_cast<char>(v);
      } else {
        t.values.push_back(v);
      }
    }
  }
  return tags;
}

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

// OpenImageIO 2.4 reads a 64-bit TIFF right only in whole strips: rows read
// one at a time, or a range cut inside a strip, came back untouched and the
// warp wrote zeros, with exit 0. 30x40 has strips of 34 rows (libtiff cuts a
// single uncompressed strip into ~8 KB ones), 5x33 one strip of 33 rows.
TEST_F(WarpFileTypes, DoubleTiffsOfAnyShapeComeBackWhole) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{30, 40}, {40, 30}, {6, 100}, {5, 33}, {3, 2}, {30, 35}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    std::vector<double> values(static_cast<std::size_t>(w * h));
    for (std::size_t k = 0; k < values.size(); ++k) values[k] = static_cast<double>(k % 7) + 1.5;
    const fs::path in = dir_ / "d.tif", out = dir_ / "o.tif";
    write_tiff(in, {w, h, 1, 64, 3, bytes_of(values), {}, ""});
    (void)run_warp_job(still(in, out));
    const Samples s = read_samples(out);
    EXPECT_EQ(s.type, TypeDesc::DOUBLE);
    EXPECT_EQ(s.bytes, bytes_of(values));
  }
  // One row cannot be read at all (OpenImageIO reads single rows alone): refused.
  write_tiff(dir_ / "row.tif", {4, 1, 1, 64, 3, bytes_of(std::vector<double>{1, 2, 3, 4}), {}, ""});
  EXPECT_NE(refusal(still(dir_ / "row.tif", dir_ / "o2.tif")).find("64-bit samples with only one row"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "o2.tif"));
}

// Tiled files crashed the warp (SIGFPE inside OpenImageIO 2.4, which divides
// by zero reading scanlines of a tiled image): they are read by rows of tiles.
TEST_F(WarpFileTypes, TiledFilesAreReadByTiles) {
  for (const auto& [name, type] : std::vector<std::pair<std::string, TypeDesc>>{
           {"t.tif", TypeDesc::FLOAT}, {"t16.tif", TypeDesc::UINT16}, {"t.exr", TypeDesc::HALF}}) {
    SCOPED_TRACE(name);
    const int w = 37, h = 29;  // partial tiles at the right and bottom
    std::vector<float> values(static_cast<std::size_t>(w * h * 2));
    for (std::size_t k = 0; k < values.size(); ++k) values[k] = static_cast<float>(k % 11) / 16.0f;
    const fs::path in = dir_ / name, out = dir_ / ("o_" + name);
    OIIO::ImageSpec spec(w, h, 2, type);
    spec.tile_width = spec.tile_height = 16;
    auto file = OIIO::ImageOutput::create(in.string());
    ASSERT_TRUE(file && file->open(in.string(), spec)) << OIIO::geterror();
    ASSERT_TRUE(file->write_image(TypeDesc::FLOAT, values.data()));
    file->close();
    (void)run_warp_job(still(in, out));
    EXPECT_EQ(read_samples(out).bytes, read_samples(in).bytes);
  }
  // A tiled 64-bit TIFF has no right reading in OpenImageIO 2.4: refused.
  OIIO::ImageSpec spec(8, 8, 1, TypeDesc::DOUBLE);
  spec.tile_width = spec.tile_height = 16;
  const fs::path in = dir_ / "d.tif";
  const std::vector<double> values(64, 0.5);
  auto file = OIIO::ImageOutput::create(in.string());
  ASSERT_TRUE(file && file->open(in.string(), spec));
  ASSERT_TRUE(file->write_image(TypeDesc::DOUBLE, values.data()));
  file->close();
  EXPECT_NE(refusal(still(in, dir_ / "o.tif")).find("a tiled TIFF of 64-bit samples"), std::string::npos);
}

// A half TIFF stays half (OpenImageIO writes half TIFF as float unless asked).
TEST_F(WarpFileTypes, HalfTiffStaysHalf) {
  // 0.1 (rounded to half), 0.5, 1, 2, 65504, a NaN, -0, the smallest subnormal.
  const std::vector<std::uint16_t> values = {0x2e66, 0x3800, 0x3c00, 0x4000, 0x7bff, 0x7e00, 0x8000, 0x0001};
  write_tiff(dir_ / "h.tif", {4, 2, 1, 16, 3, bytes_of(values), {}, ""});
  (void)run_warp_job(still(dir_ / "h.tif", dir_ / "o.tif"));
  const Samples s = read_samples(dir_ / "o.tif");
  EXPECT_EQ(s.type, TypeDesc::HALF);
  EXPECT_EQ(s.bytes, bytes_of(values));
}

// TIFF and EXR output carried the time of the run (TIFF DateTime, EXR
// capDate), so the same warp gave different bytes from one second to the
// next. An input's own date is kept; none is made up.
TEST_F(WarpFileTypes, OutputsCarryTheInputsDateAndNeverTheTimeOfTheRun) {
  const std::vector<std::uint8_t> grey = {10, 20, 30, 40, 50, 60, 70, 80};
  write_tiff(dir_ / "undated.tif", {4, 2, 1, 8, 1, grey, {}, ""});
  write_tiff(dir_ / "dated.tif", {4, 2, 1, 8, 1, grey, {}, "2001:02:03 04:05:06"});
  for (const char* ext : {".tif", ".exr"}) {
    SCOPED_TRACE(ext);
    const fs::path undated = dir_ / (std::string("u") + ext), dated = dir_ / (std::string("d") + ext);
    ::testing::internal::CaptureStderr();
    (void)run_warp_job(still(dir_ / "undated.tif", undated));
    (void)run_warp_job(still(dir_ / "dated.tif", dated));
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "OpenImageIO's notes are not for the user";
    auto date_of = [](const fs::path& p) {
      auto in = OIIO::ImageInput::open(p.string());
      EXPECT_TRUE(in) << p;
      const OIIO::ParamValue* d = in ? in->spec().find_attribute("DateTime") : nullptr;
      return d ? d->get_string() : std::string("(none)");
    };
    EXPECT_EQ(date_of(undated), "(none)");
    EXPECT_EQ(date_of(dated), "2001:02:03 04:05:06");
  }
  // In the bytes: no DateTime tag, or the input's.
  EXPECT_EQ(tiff_tags(dir_ / "u.tif").count(306), 0u);
  EXPECT_EQ(tiff_tags(dir_ / "d.tif")[306].text, "2001:02:03 04:05:06");
}

// TIFF to TIFF keeps the file's alpha association: associated alpha
// (ExtraSamples 1, premultiplied) came out labelled unassociated (2) with the
// same numbers, which then mean another colour.
TEST_F(WarpFileTypes, TiffAlphaKeepsItsAssociation) {
  const std::vector<std::uint8_t> rgba = {64, 64, 64, 128, 10, 20, 30, 40, 0, 0, 0, 0, 255, 255, 255, 255};
  for (const std::uint32_t extra : {1u, 2u}) {
    SCOPED_TRACE(extra);
    write_tiff(dir_ / "a.tif", {2, 2, 4, 8, 1, rgba, {extra}, ""});
    (void)run_warp_job(still(dir_ / "a.tif", dir_ / "o.tif"));
    EXPECT_EQ(tiff_tags(dir_ / "o.tif")[338].values, std::vector<std::uint32_t>{extra});
    EXPECT_EQ(read_samples(dir_ / "o.tif").bytes, rgba);
  }
}

}  // namespace
}  // namespace deflect::warp
