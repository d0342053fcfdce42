// Files through run_warp_job (the whole of `deflect warp` but its option
// parsing): every format keeps its channel count and depth, a zero-gravity
// warp returns the decoded input bit for bit, frames grow the gravity, and bad
// input leaves nothing behind. Files are made and read back with OpenImageIO
// directly.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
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

const Deflector2 kNoGravity{Vec2{{20, 15}}, Vec2{{0, 0}}, 12};
const Deflector2 kPull{Vec2{{20, 15}}, Vec2{{4, -3}}, 12};

class WarpIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_test_folder("deflect_warp_io");
    fs::create_directories(dir_ / "out");
    fs::create_directories(dir_ / "w");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A random image of `type` samples (as float in [0, 1]) written to `name`.
  fs::path make(const std::string& name, int w, int h, int channels, TypeDesc type, unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<float> data(static_cast<std::size_t>(w * h * channels));
    for (float& v : data) v = u(rng);
    const fs::path p = dir_ / name;
    auto out = OIIO::ImageOutput::create(p.string());
    OIIO::ImageSpec spec(w, h, channels, type);
    if (channels == 2 || channels == 4) spec.alpha_channel = channels - 1;
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("png:compressionLevel", 1);  // test files: fast over small
    EXPECT_TRUE(out && out->open(p.string(), spec)) << p;
    EXPECT_TRUE(out->write_image(TypeDesc::FLOAT, data.data()));
    out->close();
    return p;
  }

  struct Decoded {
    OIIO::ImageSpec spec;
    std::vector<unsigned char> bytes;  // in the file's own type
  };
  static Decoded decode(const fs::path& p) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(p.string(), &config);
    EXPECT_TRUE(in) << p << ": " << OIIO::geterror();
    Decoded d;
    if (!in) return d;
    d.spec = in->spec();
    d.bytes.resize(d.spec.image_bytes(true));
    EXPECT_TRUE(in->read_image(0, 0, 0, d.spec.nchannels, d.spec.format, d.bytes.data()));
    return d;
  }

  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  // Warping dir_/input to dir_/output is refused with a message holding `fragment`.
  void expect_refused(const std::string& input, const std::string& output, const std::string& fragment) const {
    try {
      (void)run_warp_job(job(dir_ / input, dir_ / output, {kPull}));
      ADD_FAILURE() << input;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }

  static WarpJob job(const fs::path& in, const fs::path& out, std::vector<Deflector2> ds) {
    WarpJob j;
    j.input = in;
    j.output = out;
    for (const Deflector2& d : ds) j.deflectors.push_back({d, "deflector", ""});
    return j;
  }

  fs::path dir_;
};


TEST_F(WarpIo, ZeroGravityGivesTheInputBackBitForBit) {
  struct Case {
    std::string name;
    int channels;
    TypeDesc type;
  };
  const std::vector<Case> cases = {{"g8.png", 1, TypeDesc::UINT8},    {"ga8.png", 2, TypeDesc::UINT8},
                                   {"rgb8.png", 3, TypeDesc::UINT8},  {"rgba8.png", 4, TypeDesc::UINT8},
                                   {"rgba16.png", 4, TypeDesc::UINT16}, {"g16.png", 1, TypeDesc::UINT16},
                                   {"f.exr", 4, TypeDesc::FLOAT},      {"h.exr", 3, TypeDesc::HALF},
                                   {"five.tif", 5, TypeDesc::UINT16},  {"f.tif", 2, TypeDesc::FLOAT}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path in = make(c.name, 37, 29, c.channels, c.type);
    const fs::path out = dir_ / "out" / c.name;
    (void)run_warp_job(job(in, out, {kNoGravity}));
    const Decoded a = decode(in), b = decode(out);
    EXPECT_EQ(b.spec.nchannels, c.channels);
    EXPECT_EQ(b.spec.format, c.type);
    EXPECT_EQ(b.spec.alpha_channel, a.spec.alpha_channel);
    EXPECT_EQ(a.bytes, b.bytes);
  }
}

TEST_F(WarpIo, WarpedFilesKeepChannelsAndDepth) {
  for (const auto& [name, channels, type] :
       std::vector<std::tuple<std::string, int, TypeDesc>>{{"a.png", 2, TypeDesc::UINT16},
                                                           {"b.exr", 4, TypeDesc::HALF},
                                                           {"c.tif", 3, TypeDesc::UINT8},
                                                           {"d.jpg", 3, TypeDesc::UINT8}}) {
    SCOPED_TRACE(name);
    const fs::path in = make(name, 40, 30, channels, type);
    const fs::path out = dir_ / "w" / name;
    const WarpReport r = run_warp_job(job(in, out, {kPull}));
    ASSERT_EQ(r.written, std::vector<fs::path>{out});
    const Decoded a = decode(in), b = decode(out);
    EXPECT_EQ(b.spec.nchannels, channels);
    EXPECT_EQ(b.spec.format, type);
    EXPECT_NE(a.bytes, b.bytes) << "the deflector moved something";
  }
  // Across formats: 16-bit PNG in, float EXR out keeps every channel.
  const Decoded x = decode(dir_ / "w" / "a.png");
  (void)run_warp_job(job(dir_ / "a.png", dir_ / "x.exr", {kPull}));
  EXPECT_EQ(decode(dir_ / "x.exr").spec.nchannels, 2);
  EXPECT_EQ(x.spec.nchannels, 2);
}

TEST_F(WarpIo, TransparentBorderAddsAlphaWhenMissing) {
  const fs::path in = make("rgb.png", 30, 20, 3, TypeDesc::UINT8);
  WarpJob j = job(in, dir_ / "t.png", {Deflector2{Vec2{{0, 10}}, Vec2{{-5, 0}}, 8}});
  j.options.border = Border::Transparent;
  const WarpReport r = run_warp_job(j);
  EXPECT_TRUE(r.alpha_added);
  const Decoded d = decode(dir_ / "t.png");
  ASSERT_EQ(d.spec.nchannels, 4);
  EXPECT_EQ(d.spec.alpha_channel, 3);
  const auto alpha = [&](int x, int y) { return d.bytes[static_cast<std::size_t>((y * 30 + x) * 4 + 3)]; };
  EXPECT_EQ(alpha(0, 10), 0) << "samples left of the image are transparent";
  EXPECT_EQ(alpha(29, 10), 255) << "the rest stays opaque";
  EXPECT_EQ(alpha(15, 0), 255);
}

TEST_F(WarpIo, FramesGrowGravityFromZeroToFull) {
  const fs::path in = make("in.png", 40, 30, 4, TypeDesc::UINT8);
  (void)run_warp_job(job(in, dir_ / "full.png", {kPull}));
  WarpJob j = job(in, dir_ / "anim.png", {kPull});
  j.frames = 3;
  const WarpReport r = run_warp_job(j);
  ASSERT_EQ(r.written.size(), 3u);
  EXPECT_EQ(r.written[0], dir_ / "anim_0000.png");
  EXPECT_EQ(r.written[2], dir_ / "anim_0002.png");
  EXPECT_EQ(decode(dir_ / "anim_0000.png").bytes, decode(in).bytes) << "frame 0 is the input";
  EXPECT_EQ(decode(dir_ / "anim_0002.png").bytes, decode(dir_ / "full.png").bytes) << "the last is the full warp";
  EXPECT_NE(decode(dir_ / "anim_0001.png").bytes, decode(in).bytes);
  EXPECT_EQ(frame_factor(1, 3), 0.5);
  EXPECT_EQ(frame_factor(0, 1), 1.0);
  EXPECT_EQ(frame_paths("x/y.z.exr", 2)[1], fs::path("x/y.z_0001.exr"));
}

TEST_F(WarpIo, BadInputLeavesNothingBehind) {
  auto expect_error = [&](const fs::path& in, const fs::path& out, const std::string& fragment, int frames = 0) {
    const auto before = files();
    WarpJob j = job(in, out, {kPull});
    j.frames = frames;
    try {
      (void)run_warp_job(j);
      ADD_FAILURE() << "no error for " << in;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
    EXPECT_EQ(files(), before) << "no output and no temporary file";
  };
  expect_error(dir_ / "missing.png", dir_ / "o.png", "no such file");
  std::ofstream(dir_ / "junk.png") << "this is not a png";
  expect_error(dir_ / "junk.png", dir_ / "o.png", "cannot read the image");

  // A PNG cut short: the header reads, decoding fails half-way, after the
  // first rows of every frame may already have been encoded.
  const fs::path good = make("good.png", 64, 64, 3, TypeDesc::UINT8);
  std::string bytes;
  {
    std::ifstream f(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  std::ofstream(dir_ / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_error(dir_ / "cut.png", dir_ / "o.png", "cut.png: error: cannot decode");
  expect_error(dir_ / "cut.png", dir_ / "o.png", "cut.png: error: cannot decode", 4);

  make("five.tif", 8, 8, 5, TypeDesc::UINT8);
  expect_error(dir_ / "five.tif", dir_ / "o.png", "PNG holds 1 to 4 channels, the image has 5");
  expect_error(good, dir_ / "o.bmp", "unsupported output format");
}

// A PNG whose header promises a huge image: refused before any allocation.
TEST_F(WarpIo, OversizedHeadersAreRefusedBeforeAllocating) {
  auto chunk = [](const std::string& type_and_data) {
    std::string c;
    const auto n = static_cast<std::uint32_t>(type_and_data.size() - 4);
    for (int s = 24; s >= 0; s -= 8) c += static_cast<char>((n >> s) & 0xff);
    c += type_and_data;
    const uLong crc =
        crc32(0, reinterpret_cast<const Bytef*>(type_and_data.data()), static_cast<uInt>(type_and_data.size()));
    for (int s = 24; s >= 0; s -= 8) c += static_cast<char>((crc >> s) & 0xff);
    return c;
  };
  // Signature, IHDR, then an IDAT whose data never comes: the header is all
  // a reader sees before it must decide.
  auto png_header = [&](std::uint32_t w, std::uint32_t h) {
    std::string ihdr = "IHDR";
    for (std::uint32_t v : {w, h})
      for (int s = 24; s >= 0; s -= 8) ihdr += static_cast<char>((v >> s) & 0xff);
    ihdr.append("\x08\x06\x00\x00\x00", 5);  // 8-bit RGBA
    std::string png = "\x89PNG\r\n\x1a\n";
    png += chunk(ihdr);
    png += chunk("IDATxx");
    return png;
  };
  std::ofstream(dir_ / "wide.png", std::ios::binary) << png_header(70000, 4);
  std::ofstream(dir_ / "big.png", std::ios::binary) << png_header(20000, 20000);
  expect_refused("wide.png", "o.png", "each side must lie in 1..65536");
  expect_refused("big.png", "o.png", "exceeds the limit of 268435456 pixels");
  EXPECT_FALSE(fs::exists(dir_ / "o.png"));
}

// OpenEXR allocates an attribute at the size its header claims: a 317-byte
// file claiming 1.7 GB took 15 s and 1.8 GB to refuse. The header's layout is
// walked first, and an attribute larger than the rest of the file refused.
TEST_F(WarpIo, ExrAttributesLargerThanTheFileAreRefusedBeforeOpenExrReadsThem) {
  const fs::path good = make("good.exr", 8, 6, 4, TypeDesc::HALF);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  // The first attribute: magic and version (8 bytes), its name, its type, then its size.
  const std::size_t name_end = bytes.find('\0', 8), type_end = bytes.find('\0', name_end + 1);
  ASSERT_LT(type_end + 4, bytes.size());
  std::string claims = bytes;
  claims.replace(type_end + 1, 4, std::string("\x00\x00\x00\x65", 4));  // 1.7e9 bytes
  std::ofstream(dir_ / "claims.exr", std::ios::binary) << claims;
  std::ofstream(dir_ / "cut.exr", std::ios::binary) << bytes.substr(0, type_end - 2);
  (void)run_warp_job(job(good, dir_ / "o.exr", {kPull}));  // the file as written reads
  expect_refused("claims.exr", "x.exr", "not a valid OpenEXR file: attribute '" + bytes.substr(8, name_end - 8));
  expect_refused("claims.exr", "x.exr", "claims 1694498816 bytes");
  expect_refused("cut.exr", "x.exr", "not a valid OpenEXR file: attribute");
  EXPECT_FALSE(fs::exists(dir_ / "x.exr"));
}

// What a PNG says of itself beside its pixels: its gamma, pixel density and
// text (written here through libpng) stay in a warped PNG; a TIFF keeps the
// description, with the run's provenance after it.
TEST_F(WarpIo, PngGammaDensityAndTextAreKept) {
  const fs::path in = dir_ / "tagged.png";
  {
    std::FILE* f = std::fopen(in.c_str(), "wb");
    ASSERT_TRUE(f);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_IHDR(png, info, 8, 6, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_gAMA(png, info, 1.0);
    png_set_pHYs(png, info, 11811, 5906, PNG_RESOLUTION_METER);
    std::vector<std::pair<std::string, std::string>> texts = {
        {"Copyright", "ACME 2026"}, {"Author", "Jane"}, {"Description", "my picture"}, {"Software", "painter"}};
    std::vector<png_text> chunks;
    for (auto& [key, value] : texts) {
      png_text t{};
      t.compression = PNG_TEXT_COMPRESSION_NONE;
      t.key = key.data();
      t.text = value.data();
      t.text_length = value.size();
      chunks.push_back(t);
    }
    png_set_text(png, info, chunks.data(), static_cast<int>(chunks.size()));
    png_write_info(png, info);
    std::vector<png_byte> row(8 * 3, 100);
    for (int y = 0; y < 6; ++y) png_write_row(png, row.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
  }
  WarpJob j = job(in, dir_ / "out.png", {kPull});
  j.write.metadata = {{"Software", "deflect"}, {"deflect:command", "deflect warp"}};
  (void)run_warp_job(j);
  std::FILE* f = std::fopen((dir_ / "out.png").c_str(), "rb");
  ASSERT_TRUE(f);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_read_info(png, info);
  double gamma = 0;
  EXPECT_TRUE(png_get_gAMA(png, info, &gamma));
  EXPECT_NEAR(gamma, 1.0, 1e-5);
  png_uint_32 x = 0, y = 0;
  int unit = -1;
  EXPECT_TRUE(png_get_pHYs(png, info, &x, &y, &unit));
  EXPECT_EQ(x, 11811u);
  EXPECT_EQ(y, 5906u);
  EXPECT_EQ(unit, PNG_RESOLUTION_METER);
  png_textp text = nullptr;
  int count = 0;
  png_get_text(png, info, &text, &count);
  std::vector<std::pair<std::string, std::string>> got;
  for (int k = 0; k < count; ++k) got.emplace_back(text[k].key, text[k].text);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  const std::vector<std::pair<std::string, std::string>> expected = {{"Copyright", "ACME 2026"},
                                                                     {"Author", "Jane"},
                                                                     {"Description", "my picture"},
                                                                     {"Software", "deflect"},
                                                                     {"deflect:command", "deflect warp"}};
  EXPECT_EQ(got, expected) << "the input's text, less its Software, then the run's";

  j.output = dir_ / "out.tif";
  (void)run_warp_job(j);
  const Decoded tiff = decode(dir_ / "out.tif");
  EXPECT_EQ(tiff.spec.get_string_attribute("ImageDescription"), "my picture\ndeflect:command: deflect warp\n");
  EXPECT_EQ(tiff.spec.get_string_attribute("Copyright"), "ACME 2026");
  EXPECT_EQ(tiff.spec.get_string_attribute("Artist"), "Jane");

  // The density, X and Y apart (pHYs: 11811 and 5906 pixels a metre): TIFF
  // kept only X for both, and EXR's pixel aspect came out inverted.
  for (const char* name : {"out.tif", "out.exr"}) {
    j.output = dir_ / name;
    (void)run_warp_job(j);
    const OIIO::ImageSpec spec = decode(j.output).spec;
    const double per_metre = spec.get_string_attribute("ResolutionUnit") == "cm" ? 100.0 : 1.0 / 0.0254;
    EXPECT_NEAR(spec.get_float_attribute("XResolution") * per_metre, 11811.0, 0.5) << name;
    EXPECT_NEAR(spec.get_float_attribute("YResolution") * per_metre, 5906.0, 0.5) << name;
    EXPECT_NEAR(spec.get_float_attribute("PixelAspectRatio"), 5906.0 / 11811.0, 1e-4) << name << ": width / height of a pixel";
  }
}

TEST_F(WarpIo, InputAndOutputMustFitTheMemoryBudget) {
  const fs::path in = make("in.png", 40, 30, 4, TypeDesc::UINT8);
  WarpJob j = job(in, dir_ / "o.png", {kPull});
  j.max_memory = 2 * 40 * 30 * 4 - 1;  // one byte short of two 8-bit RGBA buffers
  try {
    (void)run_warp_job(j);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("warping 40x30 pixels of 4 8-bit channels (input and output) needs 9600 "
                                         "bytes, more than the memory limit of 9599 bytes; if the machine has the memory, raise "
                                         "it with --max-memory 1M"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "o.png"));
  j.max_memory = 2 * 40 * 30 * 4;
  EXPECT_NO_THROW((void)run_warp_job(j));
}

}  // namespace
}  // namespace deflect::warp

namespace deflect::warp {
namespace {

// libpng with every check on (CRCs, the final IEND): the parallel encoder's
// chunks must make one valid zlib stream and decode to the warped pixels.
std::vector<unsigned char> strict_png_decode(const fs::path& p, int& channels, int& depth) {
  std::FILE* f = std::fopen(p.c_str(), "rb");
  EXPECT_TRUE(f);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<unsigned char> pixels;
  if (setjmp(png_jmpbuf(png))) {
    ADD_FAILURE() << "libpng rejected " << p;
    pixels.clear();
  } else {
    png_init_io(png, f);
    png_read_info(png, info);
    channels = png_get_channels(png, info);
    depth = png_get_bit_depth(png, info);
    if (depth == 16) png_set_swap(png);
    const std::size_t rb = png_get_rowbytes(png, info);
    const png_uint_32 h = png_get_image_height(png, info);
    pixels.resize(rb * h);
    for (png_uint_32 y = 0; y < h; ++y) png_read_row(png, pixels.data() + rb * y, nullptr);
    png_read_end(png, info);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return pixels;
}

TEST_F(WarpIo, ParallelPngEncoderWritesValidFiles) {
  // Sizes that take several chunks of about 1 MB each.
  for (const auto& [name, w, h, channels, type] : std::vector<std::tuple<std::string, int, int, int, TypeDesc>>{
           {"big16.png", 1000, 300, 4, TypeDesc::UINT16}, {"big8.png", 700, 900, 3, TypeDesc::UINT8},
           {"tiny.png", 1, 1, 2, TypeDesc::UINT8}}) {
    SCOPED_TRACE(name);
    const fs::path in = make(name, w, h, channels, type);
    for (const int level : {0, 1}) {
      WarpJob j = job(in, dir_ / "out" / name, {Deflector2{Vec2{{w / 2.0, h / 2.0}}, Vec2{{9, 5}}, 40}});
      j.write.png_level = level;
      (void)run_warp_job(j);
      int c = 0, d = 0;
      const std::vector<unsigned char> strict = strict_png_decode(dir_ / "out" / name, c, d);
      EXPECT_EQ(c, channels);
      EXPECT_EQ(d, type == TypeDesc::UINT16 ? 16 : 8);
      EXPECT_EQ(strict, decode(dir_ / "out" / name).bytes);
    }
  }
}

}  // namespace
}  // namespace deflect::warp
