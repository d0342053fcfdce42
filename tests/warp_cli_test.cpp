// `deflect warp` on the command line: --deflector texts and scene files are
// checked with clear messages, exit codes are 2 for usage and 1 for bad input,
// and a failing run leaves no file behind. The parsing rules are tested in
// process; the binary is run only for what needs it (each start costs ~0.5 s).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene/json/input_error.h"
#include "warp/warp_deflectors.h"
#include "test_folder.h"

namespace deflect::warp {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& text) {
  try {
    (void)parse_deflector_arg(text, 3);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(WarpDeflectorArg, ParsesFiveNumbers) {
  EXPECT_EQ(parse_deflector_arg("+1,+2.5,-3,+4e1,+5", 1).deflector.gravity, (Vec2{{-3, 40}}));
  EXPECT_NE(error_of("++1,2,3,4,5").find("CX '++1' is not a number"), std::string::npos);
  EXPECT_NE(error_of("+-1,2,3,4,5").find("CX '+-1' is not a number"), std::string::npos);
  const WarpDeflector d = parse_deflector_arg("10.5, -20,3e1,-4,7", 1);
  EXPECT_EQ(d.deflector.center, (Vec2{{10.5, -20}}));
  EXPECT_EQ(d.deflector.gravity, (Vec2{{30, -4}}));
  EXPECT_EQ(d.deflector.radius, 7);
  EXPECT_EQ(d.name, "--deflector #1 '10.5, -20,3e1,-4,7'");
}

TEST(WarpDeflectorArg, RefusesMalformedTextWithAClearMessage) {
  EXPECT_EQ(error_of("1,2,3"), "--deflector #3 '1,2,3': expected 5 numbers CX,CY,GX,GY,R (pixels), got 3 fields");
  EXPECT_NE(error_of("1,2,3,4,5,6").find("got 6 fields"), std::string::npos);
  EXPECT_NE(error_of("").find("got 1 field"), std::string::npos);
  EXPECT_EQ(error_of("1,2,x,4,5"), "--deflector #3 '1,2,x,4,5': GX 'x' is not a number");
  EXPECT_EQ(error_of("1,,3,4,5"), "--deflector #3 '1,,3,4,5': CY '' is not a number");
  EXPECT_EQ(error_of("1,2,3,4,5px"), "--deflector #3 '1,2,3,4,5px': R '5px' is not a number");
  EXPECT_EQ(error_of("nan,2,3,4,5"), "--deflector #3 'nan,2,3,4,5': CX must be finite, got nan");
  EXPECT_EQ(error_of("1,2,inf,4,5"), "--deflector #3 '1,2,inf,4,5': GX must be finite, got inf");
  EXPECT_EQ(error_of("1,2,3,4,1e999"), "--deflector #3 '1,2,3,4,1e999': R '1e999' is not a number");
  EXPECT_EQ(error_of("1,2,3,4,0"), "--deflector #3 '1,2,3,4,0': the radius R must be positive, got 0");
  EXPECT_EQ(error_of("1,2,3,4,-2"), "--deflector #3 '1,2,3,4,-2': the radius R must be positive, got -2");
}

TEST(WarpDeflectorArg, FoldoverIsRefusedUnlessAllowed) {
  const std::vector<WarpDeflector> ds = {parse_deflector_arg("0,0,1,0,10", 1), parse_deflector_arg("5,5,0,7,10", 2)};
  try {
    (void)check_foldover(ds, false);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "deflect: error: --deflector #2 '5,5,0,7,10': |G|/R = 0.7000 breaks the bound |G| < (3 sqrt 3 / 8) "
                 "R = 0.6495 R, so space folds over itself; lower the gravity, enlarge the radius, or pass "
                 "--allow-foldover");
  }
  const auto warnings = check_foldover(ds, true);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("warning: --deflector #2"), std::string::npos);
}

class WarpCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_test_folder("deflect_warp_cli");
    // A 24x16 RGB picture as binary PPM, which OpenImageIO reads.
    std::ofstream ppm(dir_ / "in.ppm", std::ios::binary);
    ppm << "P6\n24 16\n255\n";
    for (int i = 0; i < 24 * 16 * 3; ++i) ppm.put(static_cast<char>((i * 37) & 0xff));
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  struct Result {
    int code;
    std::string err;
  };
  Result run(const std::string& args) {
    const std::string cmd = "cd " + dir_.string() + " && " + DEFLECT_BINARY + " warp " + args + " 2>stderr.txt";
    const int status = std::system(cmd.c_str());
    std::ifstream in(dir_ / "stderr.txt");
    std::stringstream s;
    s << in.rdbuf();
    fs::remove(dir_ / "stderr.txt");
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
  }
  static std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

TEST_F(WarpCli, UsageErrorsExitTwoAndWriteNothing) {
  const auto before = files();
  Result r = run("in.ppm -o out.png --deflector 1,2,x,4,5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("deflect: error: --deflector #1 '1,2,x,4,5': GX 'x' is not a number"), std::string::npos)
      << r.err;
  r = run("in.ppm -o out.bmp --deflector 12,8,2,0,6");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unsupported output format '.bmp'"), std::string::npos) << r.err;
  EXPECT_EQ(files(), before);
}

TEST_F(WarpCli, BadInputExitsOneWithItsLocation) {
  write("scene.json", "{\n  \"deflectors\": [\n    {\"center\": [12, 8], \"gravity\": [2, 0], \"radus\": 6}\n  ]\n}\n");
  write("fold.json", "{\"deflectors\": [{\"center\": [12, 8], \"gravity\": [5, 0], \"radius\": 6}]}");
  write("bad.ppm", "P6\n24 16\n255\n short");
  const auto before = files();
  Result r = run("in.ppm -o out.png --scene scene.json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("scene.json:3:44: error: /deflectors/0/radus: unknown key \"radus\"; did you mean \"radius\"?"),
            std::string::npos)
      << r.err;
  r = run("in.ppm -o out.png --scene fold.json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("fold.json:1:48: error: /deflectors/0: |G|/R = 0.8333 breaks the bound"), std::string::npos)
      << r.err;
  r = run("bad.ppm -o out.png --deflector 12,8,2,0,6");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.ppm: error:"), std::string::npos) << r.err;
  // A chain of about 280,000 deflectors, all within reach of one another:
  // past the cap on overlapping pairs, refused naming the scene file.
  write("pile.json", R"({"deflectors": [{"type": "chain", "points": [[12, 8], [84, 8]], "radius": 26, "spacing": 1e-5}]})");
  const auto with_pile = files();
  r = run("in.ppm -o out.png --scene pile.json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("pile.json: error: /deflectors: the deflectors' fields overlap in more than"), std::string::npos)
      << r.err;
  EXPECT_EQ(files(), with_pile) << "no output, no temporary file";
  std::filesystem::remove(dir_ / "pile.json");
  EXPECT_EQ(files(), before) << "no output, no temporary file";
}

TEST_F(WarpCli, WritesAnAnimation) {
  const Result r = run("in.ppm -o anim.png --frames 3 --deflector 12,8,2,0,6 --filter aa -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(files(), (std::vector<std::string>{"anim_0000.png", "anim_0001.png", "anim_0002.png", "in.ppm"}));
  const auto in = OIIO::ImageInput::open((dir_ / "anim_0001.png").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().get_string_attribute("deflect:frame"), "1 of 3, gravity x 0.5");
}

// All frames or none: a frame that cannot be written leaves every earlier
// file as it was (a failed third frame used to delete the first two).
TEST_F(WarpCli, AFailedAnimationLeavesEarlierFilesAsTheyWere) {
  std::ofstream(dir_ / "anim_0000.png") << "old 0";
  std::ofstream(dir_ / "anim_0001.png") << "old 1";
  fs::create_directory(dir_ / "anim_0002.png");
  const auto before = files();
  const Result r = run("in.ppm -o anim.png --frames 3 --deflector 12,8,2,0,6 -q");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("anim_0002.png: error: cannot replace it: it is not a file but a folder"), std::string::npos)
      << r.err;
  EXPECT_EQ(files(), before) << "no temporary file left";
  for (const char* name : {"anim_0000.png", "anim_0001.png"}) {
    std::ifstream in(dir_ / name);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), std::string("old ") + name[8]);
  }
  fs::remove(dir_ / "anim_0002.png");
  EXPECT_EQ(run("in.ppm -o anim.png --frames 3 --deflector 12,8,2,0,6 -q").code, 0);
  EXPECT_EQ(files(), (std::vector<std::string>{"anim_0000.png", "anim_0001.png", "anim_0002.png", "in.ppm"}));
  EXPECT_GT(fs::file_size(dir_ / "anim_0000.png"), 5u) << "replaced by the new frame";
}

// A frame's name can be the input's: it is refused like a single output would be.
TEST_F(WarpCli, AFrameThatWouldReplaceTheInputIsRefused) {
  ASSERT_EQ(run("in.ppm -o anim_0001.png --deflector 12,8,2,0,6 -q").code, 0);
  const std::string before = read_file(dir_ / "anim_0001.png");
  const Result r = run("anim_0001.png -o anim.png --frames 3 --deflector 12,8,2,0,6 -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("anim_0001.png: the output is the input image itself"), std::string::npos) << r.err;
  EXPECT_EQ(files(), (std::vector<std::string>{"anim_0001.png", "in.ppm"}));
  EXPECT_TRUE(read_file(dir_ / "anim_0001.png") == before);
}

// libjpeg calls a file that ends early a warning and fills the missing rows
// with grey; the warp must refuse it like any other cut file.
TEST_F(WarpCli, ACutJpegIsRefused) {
  {  // large enough that half the file holds the header and some rows
    std::ofstream ppm(dir_ / "in.ppm", std::ios::binary);
    ppm << "P6\n160 160\n255\n";
    for (int i = 0; i < 160 * 160 * 3; ++i) ppm.put(static_cast<char>((i * 37) & 0xff));
  }
  ASSERT_EQ(run("in.ppm -o whole.jpg --deflector 12,8,2,0,6 -q").code, 0);
  const std::string whole = read_file(dir_ / "whole.jpg");
  std::ofstream(dir_ / "cut.jpg", std::ios::binary) << whole.substr(0, whole.size() / 2);
  const Result r = run("cut.jpg -o out.png --deflector 12,8,2,0,6 -q");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cut.jpg: error: cannot decode the image"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Premature end of JPEG file"), std::string::npos) << r.err;
  EXPECT_EQ(files(), (std::vector<std::string>{"cut.jpg", "in.ppm", "whole.jpg"}));
}

// A PNG chunk: length, type, data, CRC.
std::string png_chunk(const std::string& type, const std::string& data) {
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                       static_cast<char>(v)};
  };
  const std::string body = type + data;
  return be32(static_cast<std::uint32_t>(data.size())) + body +
         be32(static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

// An 8x4 PNG of colour type `type` (2: RGB, 3: palette), its rows filtered
// with "none", compressed by zlib.
std::string png_file(int type) {
  const int channels = type == 2 ? 3 : 1;
  std::string rows;
  for (int y = 0; y < 4; ++y) {
    rows += '\0';
    for (int x = 0; x < 8 * channels; ++x) rows += static_cast<char>((x * 7 + y * 3) % 8);
  }
  std::string packed(compressBound(static_cast<uLong>(rows.size())), '\0');
  uLongf size = static_cast<uLongf>(packed.size());
  compress(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(rows.data()),
           static_cast<uLong>(rows.size()));
  packed.resize(size);
  const std::string ihdr{0, 0, 0, 8, 0, 0, 0, 4, 8, static_cast<char>(type), 0, 0, 0};
  std::string palette;
  for (int k = 0; k < 8 * 3; ++k) palette += static_cast<char>(k * 10);
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + (type == 3 ? png_chunk("PLTE", palette) : "") +
         png_chunk("IDAT", packed) + png_chunk("IEND", "");
}

// Broken PNGs are refused in our own words. OpenImageIO's PNG reader, which
// decodes palette files, printed raw "libpng error: ..." lines before them.
TEST_F(WarpCli, BrokenPngsAreRefusedInOneMessage) {
  const std::string rgb = png_file(2), palette = png_file(3);
  std::ofstream(dir_ / "palette.png", std::ios::binary) << palette;
  ASSERT_EQ(run("palette.png -o whole.png --deflector 4,2,1,0,3 -q").code, 0) << "the good file warps";
  std::string bad_data = palette;
  bad_data[palette.size() - 12 - 10] ^= 0x55;  // a byte inside the compressed rows (CRC fixed below)
  const std::size_t idat = palette.find("IDAT");
  const std::uint32_t idat_length = (static_cast<std::uint8_t>(palette[idat - 2]) << 8) | static_cast<std::uint8_t>(palette[idat - 1]);
  bad_data = palette.substr(0, idat - 4) + png_chunk("IDAT", bad_data.substr(idat + 4, idat_length)) + png_chunk("IEND", "");
  std::string bad_header_crc = rgb;
  bad_header_crc[8 + 8 + 13] ^= 0x01;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"palette_data.png", bad_data},
      {"palette_cut.png", palette.substr(0, palette.size() - 20)},
      {"header_crc.png", bad_header_crc},
      {"header_cut.png", rgb.substr(0, 8 + 8 + 6)},
  };
  for (const auto& [name, bytes] : cases) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    const Result r = run(name + " -o out.png --deflector 4,2,1,0,3 -q");
    EXPECT_EQ(r.code, 1) << name;
    EXPECT_EQ(r.err.rfind(name + ": error: ", 0), 0u) << name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": one line: " << r.err;
    EXPECT_EQ(r.err.find("libpng error"), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out.png")) << name;
  }
}

// SIGTERM while frames are being written: exit 143, and none of the frames'
// temporary files stays behind (the warp, deep in its encoders, never polls).
TEST_F(WarpCli, AnInterruptedAnimationLeavesNoTemporaryFile) {
  {
    std::ofstream ppm(dir_ / "big.ppm", std::ios::binary);
    ppm << "P6\n1500 1500\n255\n";
    for (long i = 0; i < 1500L * 1500 * 3; ++i) ppm.put(static_cast<char>((i * 7919) % 251));
  }
  const std::string warp = std::string(DEFLECT_BINARY) +
                           " warp big.ppm -o anim.png --frames 400 --filter aa --deflector 700,700,200,0,600 -q";
  // SIGHUP too: a closed terminal or a dropped ssh session.
  for (const auto& [signal, code] : {std::pair{"TERM", "143\n"}, std::pair{"HUP", "129\n"}}) {
    SCOPED_TRACE(signal);
    // Wait for a frame's temporary file (at most 60 s), then stop the run.
    const std::string script = "cd " + dir_.string() + " && (" + warp +
                               " 2>err.txt & pid=$!; n=0; until ls -A | grep -q '^[.]anim_'; do sleep 0.02; "
                               "n=$((n+1)); [ $n -gt 3000 ] && break; done; ls -A | grep -q '^[.]anim_' && touch seen.txt; "
                               "kill -" + std::string(signal) + " $pid; wait $pid; echo $? > code.txt)";
    ASSERT_EQ(std::system(script.c_str()), 0);
    EXPECT_TRUE(fs::exists(dir_ / "seen.txt")) << "the run was stopped while a frame's temporary file existed";
    fs::remove(dir_ / "seen.txt");
    EXPECT_EQ(read_file(dir_ / "code.txt"), code);
    EXPECT_EQ(read_file(dir_ / "err.txt"), "deflect: interrupted; no output written\n");
    fs::remove(dir_ / "code.txt");
    fs::remove(dir_ / "err.txt");
    EXPECT_EQ(files(), (std::vector<std::string>{"big.ppm", "in.ppm"}));
  }
}

TEST_F(WarpCli, OutputsSayHowTheyWereMade) {
  write("s.json", R"({"deflectors": [{"center": [3, 4], "gravity": [1, 0], "radius": 5}]})");
  const std::string scene = R"({"deflectors":[{"center":[3.0,4.0],"gravity":[1.0,0.0],"radius":5.0},)"
                            R"({"center":[12.0,8.0],"gravity":[2.0,0.0],"radius":6.0}]})";
  for (const char* name : {"m.png", "m.exr", "m.tif", "m.jpg"}) {
    SCOPED_TRACE(name);
    const std::string args = std::string("in.ppm -o ") + name + " --scene s.json --deflector 12,8,2,0,6 -q";
    ASSERT_EQ(run(args).code, 0);
    const auto in = OIIO::ImageInput::open((dir_ / name).string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    const std::string command = "deflect warp in.ppm --scene s.json --deflector 12,8,2,0,6";  // no -o, no -q
    if (fs::path(name).extension() == ".png" || fs::path(name).extension() == ".exr") {
      EXPECT_EQ(spec.get_string_attribute("deflect:command"), command);
      EXPECT_EQ(spec.get_string_attribute("deflect:version"), DEFLECT_VERSION);
      EXPECT_EQ(spec.get_string_attribute("deflect:scene"), scene);
      EXPECT_EQ(spec.get_string_attribute("deflect:frame"), "") << "a single image is no frame";
    } else {  // formats without free-form keys: the image description
      EXPECT_EQ(spec.get_string_attribute("ImageDescription"),
                std::string("deflect:version: ") + DEFLECT_VERSION + "\ndeflect:command: " + command +
                    "\ndeflect:scene: " + scene + "\n");
    }
    EXPECT_EQ(spec.get_string_attribute("Software"), std::string("deflect ") + DEFLECT_VERSION);
  }
}

}  // namespace
}  // namespace deflect::warp
