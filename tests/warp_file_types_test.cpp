// Inputs of the less common kinds through run_warp_job: what is not a regular
// file, and TIFF and EXR sample types and tags. The TIFF inputs are written
// byte by byte here (one strip, uncompressed, little-endian), so what the
// file holds is known without OpenImageIO; outputs are read back with
// OpenImageIO in their own type, or their tags straight from the bytes.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "scene/json/input_error.h"
#include "warp/warp_job.h"
#include "test_folder.h"

namespace deflect::warp {
namespace {

namespace fs = std::filesystem;
using OIIO::TypeDesc;

// A TIFF as the bytes say: one strip, uncompressed, little-endian; grey for 1
// or 2 samples, RGB for more; `extra` gives ExtraSamples, `date` DateTime.
struct TiffFile {
  int width = 0, height = 0, samples = 1, bits = 8;
  int format = 1;  // SampleFormat: 1 unsigned integer, 2 signed integer, 3 floating point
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

// A file's samples as stored, channel by channel in their own types (an EXR
// may mix them), and those types.
struct NativeSamples {
  std::vector<TypeDesc> types;
  std::vector<unsigned char> bytes;
};
NativeSamples read_native(const fs::path& p) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p << ": " << OIIO::geterror();
  NativeSamples s;
  if (!in) return s;
  for (int c = 0; c < in->spec().nchannels; ++c) s.types.push_back(in->spec().channelformat(c));
  s.bytes.resize(in->spec().image_bytes(true));
  EXPECT_TRUE(in->read_image(0, 0, 0, in->spec().nchannels, TypeDesc::UNKNOWN, s.bytes.data()));
  return s;
}

// An EXR of the given channels, each of its own type, from their samples as
// stored (native data: OpenImageIO copies it without converting).
void write_exr(const fs::path& path, int w, int h, const std::vector<std::string>& names,
               const std::vector<TypeDesc>& types, const std::vector<unsigned char>& native) {
  OIIO::ImageSpec spec(w, h, static_cast<int>(names.size()), types[0]);
  spec.channelnames = names;
  spec.channelformats = types;
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out && out->open(path.string(), spec)) << OIIO::geterror();
  ASSERT_TRUE(out->write_image(TypeDesc::UNKNOWN, native.data()));
  ASSERT_TRUE(out->close());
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
    dir_ = test::fresh_test_folder("deflect_warp_types");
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

namespace deflect::warp {
namespace {

// Samples of the 32-bit integer and double kinds, the awkward ones included:
// what float's 24 bits cannot hold, the ends of each range, and for double
// 0.1, 1/3, the smallest subnormal, -0, the infinities and a NaN with a payload.
std::vector<std::uint32_t> some_uint32(std::size_t n) {
  const std::vector<std::uint32_t> special = {16777217u, 3000000001u, 4294967295u, 4294967294u, 0u, 1u,
                                              2147483648u, 2147483647u, 123456789u};
  std::vector<std::uint32_t> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = k < special.size() ? special[k] : static_cast<std::uint32_t>(k * 2654435761u);
  return v;
}
std::vector<std::int32_t> some_int32(std::size_t n) {
  const std::vector<std::int32_t> special = {std::numeric_limits<std::int32_t>::min(),
                                             std::numeric_limits<std::int32_t>::max(), -1, 0, 1, 16777217, -16777217,
                                             -2000000001, 2000000001};
  std::vector<std::int32_t> v(n);
  for (std::size_t k = 0; k < n; ++k)
    v[k] = k < special.size() ? special[k] : static_cast<std::int32_t>(static_cast<std::uint32_t>(k * 2654435761u));
  return v;
}
std::vector<double> some_doubles(std::size_t n) {
  std::uint64_t nan_bits = 0x7ff8000000000123u;
  double nan;
  std::memcpy(&nan, &nan_bits, sizeof nan);
  const std::vector<double> special = {0.1, 1.0 / 3, 1e-300, 5e-324, -0.0, HUGE_VAL, -HUGE_VAL, nan, 1e300, 2.0};
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = k < special.size() ? special[k] : std::sqrt(static_cast<double>(k)) / 7;
  return v;
}

// Float holds only 24 bits: 32-bit integers and doubles came back rounded
// even where no pixel moves (16777217 as 16777216, 3000000001 as 2999999999,
// 0.1 as 0.100000001490116). They are held as double and written in their own
// type, bit for bit.
TEST_F(WarpFileTypes, ThirtyTwoBitIntegerAndDoubleTiffsComeBackBitForBit) {
  const int w = 6, h = 5;
  struct Case {
    std::string name;
    int samples, bits, format;
    TypeDesc type;
    std::vector<unsigned char> pixels;
  };
  const auto n = [&](int samples) { return static_cast<std::size_t>(w * h * samples); };
  const std::vector<Case> cases = {
      {"u32.tif", 1, 32, 1, TypeDesc::UINT, bytes_of(some_uint32(n(1)))},
      {"u32x3.tif", 3, 32, 1, TypeDesc::UINT, bytes_of(some_uint32(n(3)))},
      {"i32.tif", 1, 32, 2, TypeDesc::INT, bytes_of(some_int32(n(1)))},
      {"i32x4.tif", 4, 32, 2, TypeDesc::INT, bytes_of(some_int32(n(4)))},
      {"f64.tif", 1, 64, 3, TypeDesc::DOUBLE, bytes_of(some_doubles(n(1)))},
      {"f64x3.tif", 3, 64, 3, TypeDesc::DOUBLE, bytes_of(some_doubles(n(3)))},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    write_tiff(dir_ / c.name, {w, h, c.samples, c.bits, c.format, c.pixels, {}, ""});
    for (const Filter filter : {Filter::Bilinear, Filter::Bicubic, Filter::Supersample}) {
      WarpJob j = still(dir_ / c.name, dir_ / ("o_" + c.name));
      j.options.filter = filter;
      (void)run_warp_job(j);
      const Samples s = read_samples(dir_ / ("o_" + c.name));
      EXPECT_EQ(s.type, c.type);
      EXPECT_EQ(s.bytes, c.pixels) << filter_name(filter);
    }
  }
  // Into EXR, which has unsigned 32-bit integers (UINT) too.
  (void)run_warp_job(still(dir_ / "u32x3.tif", dir_ / "u32.exr"));
  const NativeSamples e = read_native(dir_ / "u32.exr");
  EXPECT_EQ(e.types, std::vector<TypeDesc>(3, TypeDesc::UINT));
  EXPECT_EQ(e.bytes, cases[1].pixels);
}

// An EXR's UINT channels (an object id beside half colour, or all of them)
// came back through float; now bit for bit, each channel in its own type.
TEST_F(WarpFileTypes, ExrUintChannelsComeBackBitForBit) {
  const int w = 7, h = 5;
  const std::vector<std::uint32_t> ids = some_uint32(static_cast<std::size_t>(w * h));
  // R, G, B half and "id" UINT, interleaved as the file's own types.
  std::vector<unsigned char> mixed;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      const std::uint16_t half_bits = static_cast<std::uint16_t>(0x3000 + k * 3 + static_cast<std::size_t>(c));
      mixed.push_back(static_cast<unsigned char>(half_bits & 0xff));
      mixed.push_back(static_cast<unsigned char>(half_bits >> 8));
    }
    for (int b = 0; b < 4; ++b) mixed.push_back(static_cast<unsigned char>(ids[k] >> (8 * b)));
  }
  const std::vector<TypeDesc> mixed_types = {TypeDesc::HALF, TypeDesc::HALF, TypeDesc::HALF, TypeDesc::UINT};
  write_exr(dir_ / "mixed.exr", w, h, {"R", "G", "B", "id"}, mixed_types, mixed);
  const std::vector<unsigned char> all_uint = bytes_of(some_uint32(static_cast<std::size_t>(w * h * 2)));
  write_exr(dir_ / "uint.exr", w, h, {"Y", "id"}, {TypeDesc::UINT, TypeDesc::UINT}, all_uint);
  for (const auto& [name, types, bytes] :
       std::vector<std::tuple<std::string, std::vector<TypeDesc>, std::vector<unsigned char>>>{
           {"mixed.exr", mixed_types, mixed}, {"uint.exr", {TypeDesc::UINT, TypeDesc::UINT}, all_uint}}) {
    SCOPED_TRACE(name);
    ASSERT_EQ(read_native(dir_ / name).bytes, bytes) << "the test's own file";
    (void)run_warp_job(still(dir_ / name, dir_ / ("o_" + name)));
    const NativeSamples s = read_native(dir_ / ("o_" + name));
    EXPECT_EQ(s.types, types);
    EXPECT_EQ(s.bytes, bytes);
  }
}

// Where a deflector does pull, the pixels outside its disc are still copied
// unchanged, for double images too (band and span copies move 8-byte samples).
TEST_F(WarpFileTypes, PixelsOutsideTheDiscsStayExactInDoubleImages) {
  const int w = 40, h = 30, channels = 2;
  const std::size_t n = static_cast<std::size_t>(w * h * channels);
  struct Case {
    std::string name;
    int bits, format;
    std::vector<unsigned char> pixels;
  };
  const std::vector<Case> cases = {{"u32.tif", 32, 1, bytes_of(some_uint32(n))},
                                   {"i32.tif", 32, 2, bytes_of(some_int32(n))},
                                   {"f64.tif", 64, 3, bytes_of(some_doubles(n))}};
  const double cx = 20, cy = 15, r = 6;
  for (const Case& c : cases)
    for (const Filter filter : {Filter::Bilinear, Filter::Bicubic, Filter::Supersample}) {
      SCOPED_TRACE(c.name + " " + filter_name(filter));
      write_tiff(dir_ / c.name, {w, h, channels, c.bits, c.format, c.pixels, {}, ""});
      WarpJob j = still(dir_ / c.name, dir_ / ("o_" + c.name));
      j.deflectors = {{Deflector2{Vec2{{cx, cy}}, Vec2{{3, -2}}, r}, "deflector", ""}};
      j.options.filter = filter;
      (void)run_warp_job(j);
      const Samples s = read_samples(dir_ / ("o_" + c.name));
      ASSERT_EQ(s.bytes.size(), c.pixels.size());
      const std::size_t px = c.pixels.size() / static_cast<std::size_t>(w * h);
      int outside = 0, moved = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const std::size_t at = (static_cast<std::size_t>(y) * w + x) * px;
          const bool same = std::memcmp(&s.bytes[at], &c.pixels[at], px) == 0;
          if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) > r + 1) {
            ++outside;
            EXPECT_TRUE(same) << "pixel " << x << ", " << y << " lies outside the disc";
          } else {
            moved += same ? 0 : 1;
          }
        }
      EXPECT_GT(outside, 1000);
      EXPECT_GT(moved, 20) << "the deflector should move the pixels inside its disc";
    }
}

// Warped 32-bit integers round to nearest and clamp to their type's range,
// as 8- and 16-bit ones do. A flat image stays flat under any warp and
// filter (through float, 3000000001 became 2999999999 or 3000000000); a
// step from the least to the greatest value, warped with the overshooting
// bicubic filter, gives what the same step in 16 bits gives (the trusted
// 8/16-bit path), scaled: 4294967295 = 65535 * 65537.
TEST_F(WarpFileTypes, WarpedThirtyTwoBitIntegersRoundAndClampToTheirType) {
  const int w = 32, h = 24;
  const std::size_t n = static_cast<std::size_t>(w * h);
  const std::vector<WarpDeflector> pull = {{Deflector2{Vec2{{16, 12}}, Vec2{{4, 3}}, 9}, "deflector", ""}};
  for (const Filter filter : {Filter::Bilinear, Filter::Bicubic, Filter::Supersample}) {
    SCOPED_TRACE(filter_name(filter));
    for (const auto& [name, format, value] : std::vector<std::tuple<std::string, int, std::uint32_t>>{
             {"flat_u.tif", 1, 3000000001u}, {"flat_i.tif", 2, static_cast<std::uint32_t>(-2000000001)}}) {
      write_tiff(dir_ / name, {w, h, 1, 32, format, bytes_of(std::vector<std::uint32_t>(n, value)), {}, ""});
      WarpJob j = still(dir_ / name, dir_ / ("o_" + name));
      j.deflectors = pull;
      j.options.filter = filter;
      (void)run_warp_job(j);
      EXPECT_EQ(read_samples(dir_ / ("o_" + name)).bytes, bytes_of(std::vector<std::uint32_t>(n, value))) << name;
    }
  }
  // The step runs across the disc, left dark, right bright.
  std::vector<std::uint16_t> step16(n);
  std::vector<std::uint32_t> step_u(n);
  std::vector<std::int32_t> step_i(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool bright = static_cast<int>(k % w) >= 15;
    step16[k] = bright ? 65535 : 0;
    step_u[k] = bright ? 4294967295u : 0u;
    step_i[k] = bright ? std::numeric_limits<std::int32_t>::max() : std::numeric_limits<std::int32_t>::min();
  }
  write_tiff(dir_ / "s16.tif", {w, h, 1, 16, 1, bytes_of(step16), {}, ""});
  write_tiff(dir_ / "su.tif", {w, h, 1, 32, 1, bytes_of(step_u), {}, ""});
  write_tiff(dir_ / "si.tif", {w, h, 1, 32, 2, bytes_of(step_i), {}, ""});
  for (const char* name : {"s16.tif", "su.tif", "si.tif"}) {
    WarpJob j = still(dir_ / name, dir_ / (std::string("o_") + name));
    j.deflectors = pull;
    j.options.filter = Filter::Bicubic;
    (void)run_warp_job(j);
  }
  const Samples r16 = read_samples(dir_ / "o_s16.tif"), ru = read_samples(dir_ / "o_su.tif"),
                ri = read_samples(dir_ / "o_si.tif");
  ASSERT_EQ(r16.bytes.size(), n * 2);
  ASSERT_EQ(ru.bytes.size(), n * 4);
  ASSERT_EQ(ri.bytes.size(), n * 4);
  for (std::size_t k = 0; k < n; ++k) {
    std::uint16_t v16;
    std::uint32_t vu;
    std::int32_t vi;
    std::memcpy(&v16, &r16.bytes[k * 2], 2);
    std::memcpy(&vu, &ru.bytes[k * 4], 4);
    std::memcpy(&vi, &ri.bytes[k * 4], 4);
    // The 16-bit result is rounded to 1/65535, the 32-bit ones to far less;
    // an overshoot that was not clamped would wrap round, far off.
    EXPECT_NEAR(vu / 65537.0, v16, 0.51) << "pixel " << k;
    EXPECT_NEAR((vi + 2147483648.0) / 65537.0, v16, 0.51) << "pixel " << k;
  }
}

// A double image takes 8 bytes a sample, input and output: a budget that
// held them as float (4 bytes) is too small now.
TEST_F(WarpFileTypes, DoubleImagesCountEightBytesASampleAgainstTheMemoryBudget) {
  const int w = 40, h = 30;
  write_tiff(dir_ / "u32.tif", {w, h, 1, 32, 1, bytes_of(some_uint32(static_cast<std::size_t>(w * h))), {}, ""});
  WarpJob j = still(dir_ / "u32.tif", dir_ / "o.tif");
  j.max_memory = 2 * 8 * w * h - 1;
  EXPECT_NE(refusal(j).find("warping 40x30 pixels of 1 double channels (input and output) needs 19200 bytes, more "
                            "than the memory limit of 19199 bytes"),
            std::string::npos)
      << refusal(j);
  EXPECT_FALSE(fs::exists(dir_ / "o.tif"));
  j.max_memory = 2 * 8 * w * h;
  EXPECT_EQ(refusal(j), "");
}

}  // namespace
}  // namespace deflect::warp
