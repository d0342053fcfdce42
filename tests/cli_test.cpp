// The deflect executable end to end: exit codes, messages, and that bad input
// never leaves a file behind.
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "cli_fixture.h"

namespace {

TEST_F(Cli, RendersPngAndExr) {
  const auto scene = write("s.json", kGood);
  EXPECT_EQ(run(scene.string() + " -o " + (dir_ / "a.png").string()).code, 2) << "render needs its subcommand";
  const Result r = run("render " + scene.string() + " -o " + (dir_ / "a.png").string() + " --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "a.png"));
  EXPECT_EQ(run("render " + scene.string() + " -o " + (dir_ / "a.exr").string() + " -q").code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "a.exr"));
  EXPECT_EQ(r.err, "") << "--quiet prints nothing";
}

// A scene on the standard input, as "-" or /dev/stdin (from a pipe or a
// file): its relative files are the current folder's (they were looked for
// in /dev), and its messages name it <stdin>.
TEST_F(Cli, ScenesFromTheStandardInputFindTheirFilesInTheCurrentFolder) {
  fs::create_directories(dir_ / "work");
  std::ofstream(dir_ / "work" / "tri.obj") << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
  const std::string scene = R"({"film": {"width": 8, "height": 8},
    "objects": [{"type": "mesh", "file": "tri.obj"}]})";
  write("scene.txt", scene);
  const std::string cd = "cd " + (dir_ / "work").string() + " && ";
  const std::vector<std::string> feeds = {"cat ../scene.txt | " + std::string(DEFLECT_BINARY) + " render - ",
                                          "cat ../scene.txt | " + std::string(DEFLECT_BINARY) + " render /dev/stdin ",
                                          std::string(DEFLECT_BINARY) + " render /dev/stdin <../scene.txt "};
  for (const std::string& feed : feeds) {
    SCOPED_TRACE(feed);
    fs::remove(dir_ / "work" / "o.png");
    EXPECT_EQ(std::system((cd + feed + "-o o.png -q 2>../err.txt").c_str()), 0) << slurp(dir_ / "err.txt");
    EXPECT_TRUE(fs::exists(dir_ / "work" / "o.png"));
  }
  const Result bad = run("render - -o " + (dir_ / "x.png").string(), R"({"film": {"width": -1}})");
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.err.rfind("<stdin>:1:20: error: /film/width: -1 is outside 1..65536", 0), 0u) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  // transform reads its points there.
  for (const char* stdin_name : {"-", "/dev/stdin"}) {
    const Result transform = run(std::string("transform ") + stdin_name, "0 0 0\n");
    EXPECT_EQ(transform.code, 2) << stdin_name;
    EXPECT_NE(transform.err.find("transform reads its points on the standard input"), std::string::npos)
        << transform.err;
  }
}

TEST_F(Cli, SyntaxErrorNamesLineAndColumn) {
  const auto scene = write("bad.json", "{\n  \"film\": {\"width\": 24,,}\n}\n");
  const Result r = run("render " + scene.string() + " -o " + (dir_ / "o.png").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.json:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error:"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "o.png"));
}

TEST_F(Cli, MessagesQuotingBrokenBytesAreValidUtf8) {
  // A NRRD type with a stray 0xff byte, and a scene name that is valid UTF-8 (kept as it is).
  write("ff.nrrd", std::string("NRRD0004\ntype: sh\xffort\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                               "endian: little\n\n") + std::string(16, '\1'));
  const auto scene = write("sc\xc3\xa8ne.json", R"({"objects": [{"type": "volume", "file": "ff.nrrd"}]})");
  const Result r = run("validate " + scene.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unsupported type \"sh?ort\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sc\xc3\xa8ne.json:1:"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\xff'), std::string::npos);
}

TEST_F(Cli, UnknownKeySuggestsTheRightOne) {
  const auto scene = write("typo.json", R"({"objects": [
    {"type": "sphere", "center": [0, 0, 0], "raduis": 1}]})");
  const Result r = run("validate " + scene.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("typo.json:2:45"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/objects/0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean \"radius\""), std::string::npos) << r.err;
}

TEST_F(Cli, WrongTypesAndMissingKeysAreNamed) {
  const auto scene = write("t.json", R"({"camera": {"fov": "wide"}})");
  Result r = run("validate " + scene.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/camera/fov"), std::string::npos) << r.err;
  const auto missing = write("m.json", R"({"objects": [{"type": "box", "min": [0, 0, 0]}]})");
  r = run("validate " + missing.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("\"max\""), std::string::npos) << r.err;
}

TEST_F(Cli, FoldoverIsRefusedUnlessAllowed) {
  const auto scene = write("fold.json", R"({"film": {"width": 8, "height": 8},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}],
    "deflectors": [{"center": [1, 0, 0], "gravity": [0.3, 0, 0], "radius": 1},
                   {"center": [1, 0, 0], "gravity": [0, 0.7, 0], "radius": 1}]})");
  const fs::path out = dir_ / "fold.png";
  Result r = run("render " + scene.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/deflectors/1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0.7000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0.6495"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--allow-foldover"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = run("render " + scene.string() + " -o " + out.string() + " --allow-foldover -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
  // Just past the bound, both numbers get the digits that tell them apart.
  const auto close = write("close.json", R"({"deflectors": [{"center": [1, 0, 0], "gravity": [0.64952, 0, 0], "radius": 1}]})");
  r = run("validate " + close.string());
  EXPECT_NE(r.err.find("|G|/R = 0.649520 breaks the bound |G| < (3 sqrt 3 / 8) R = 0.649519 R"), std::string::npos)
      << r.err;
}

TEST_F(Cli, BadUsageExitsTwoAndWritesNothing) {
  const auto scene = write("s.json", kGood);
  EXPECT_EQ(run("render " + scene.string() + " -o " + (dir_ / "o.bmp").string()).code, 2);
  EXPECT_EQ(run("render " + scene.string()).code, 2);
  EXPECT_EQ(run("render " + scene.string() + " -o x.png --bogus").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  const Result misspelt = run("rendr " + scene.string());
  EXPECT_EQ(misspelt.code, 2);
  EXPECT_NE(misspelt.err.find("unknown command 'rendr'; did you mean 'render'?"), std::string::npos) << misspelt.err;
  // A usage error (exit 2) whose message holds `message`.
  const auto expect_usage_error = [&](const std::string& options, const std::string& message) {
    const Result r = run("render " + scene.string() + " -o x.png " + options);
    EXPECT_EQ(r.code, 2) << options;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    return r;
  };
  const Result set = expect_usage_error("--set camera", "--set: expected PATH=JSON (no '=')");
  EXPECT_NE(set.err.find("Run 'deflect render --help' for usage."), std::string::npos) << set.err;
  expect_usage_error("--set =5", "--set: expected PATH=JSON (no path before '=')");
  expect_usage_error("--width -3", "--width: must be from 1 to 65536, got -3");
  // Integers are decimal and whole: CLI11 alone read "010" as octal 8 (an 8-pixel image).
  expect_usage_error("--width 0x10", "--width: '0x10' is not a number");
  expect_usage_error("--spp 1.5", "--spp: must be a whole number, got 1.5");
  // Past the scene file's limits: a usage error about the option, not about the scene.
  for (const std::string option : {"--width", "--height", "--spp"})
    expect_usage_error(option + " 70000", option + ": must be from 1 to 65536, got 70000");
  expect_usage_error("--threads many", "--threads: 'many' is not a number");
  // TBB's arena crashed (SIGSEGV) when asked for some 70,000 threads.
  expect_usage_error("--threads 100000", "--threads: must be from 1 to 1024, got 100000");
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(files(), (std::vector<std::string>{"s.json", "stderr.txt", "stdin.txt", "stdout.txt"}));
}

// Writing over the file a command reads is refused, by any name for it.
TEST_F(Cli, OutputThatIsTheInputIsRefused) {
  const auto scene = write("scene.png", kGood);  // a scene file under an image's name
  const Result r = run("render " + scene.string() + " -o " + (dir_ / "." / "scene.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("error: the output is the scene file itself"), std::string::npos) << r.err;
  std::ifstream in(scene);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), kGood);
}

// A scene is read up to a cap: /dev/zero as the scene used to fill the memory.
TEST_F(Cli, EndlessSceneFilesAreRefusedAtTheCap) {
  const Result r = run("validate /dev/zero");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/dev/zero: error: scene file is larger than 256 MiB"), std::string::npos) << r.err;
}

TEST_F(Cli, FailedRenderLeavesEarlierOutputUntouched) {
  const fs::path out = write("keep.png", "previous image");
  const auto bad = write("bad.json", R"({"film": {"width": 0}})");
  const Result r = run("render " + bad.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/film/width"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out), "previous image");
  EXPECT_EQ(run("render " + (dir_ / "missing.json").string() + " -o " + out.string()).code, 1);
  EXPECT_EQ(slurp(out), "previous image");
  EXPECT_EQ(files(), (std::vector<std::string>{"bad.json", "keep.png", "stderr.txt", "stdin.txt", "stdout.txt"}));
  // A successful run replaces it and keeps its permissions (a private image stays private).
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_write);
  const auto good = write("good.json", kGood);
  ASSERT_EQ(run("render " + good.string() + " -q -o " + out.string()).code, 0);
  EXPECT_NE(slurp(out), "previous image");
  EXPECT_EQ(fs::status(out).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
}

// An output that cannot be written is named once, in the located form, and
// what was in the way (here a folder) is left as it was.
TEST_F(Cli, UnwritableOutputIsNamedOnce) {
  const auto scene = write("good.json", kGood);
  fs::create_directory(dir_ / "taken.png");
  const Result r = run("render " + scene.string() + " -o " + (dir_ / "taken.png").string() + " -q");
  EXPECT_EQ(r.code, 1);
  // Said before rendering, not when the finished image cannot take the folder's place.
  EXPECT_EQ(r.err.rfind((dir_ / "taken.png").string() + ": error: the output is a folder; name a file in it", 0), 0u)
      << r.err;
  EXPECT_EQ(r.err.find("error:", r.err.find("error:") + 1), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_directory(dir_ / "taken.png"));
  EXPECT_TRUE(fs::is_empty(dir_ / "taken.png"));
  EXPECT_EQ(files(), (std::vector<std::string>{"good.json", "stderr.txt", "stdin.txt", "stdout.txt", "taken.png"}));
  fs::create_directory(dir_ / "taken.nrrd");
  const Result voxels = run("voxelize " + scene.string() + " --object 0 -o " + (dir_ / "taken.nrrd").string());
  EXPECT_EQ(voxels.code, 1);
  EXPECT_NE(voxels.err.find("the output is a folder"), std::string::npos) << voxels.err;
  fs::remove(dir_ / "taken.nrrd");
  // A pipe (or a device) is not replaced by the finished file, by any command.
  ASSERT_EQ(::mkfifo((dir_ / "pipe.png").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir_ / "pipe.nrrd").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir_ / "pipe.obj").c_str(), 0600), 0);
  for (const std::string& command :
       {"render " + scene.string() + " -q -o " + (dir_ / "pipe.png").string(),
        "voxelize " + scene.string() + " --object 0 -o " + (dir_ / "pipe.nrrd").string(),
        "bake " + scene.string() + " -o " + (dir_ / "pipe.obj").string()}) {
    SCOPED_TRACE(command);
    const Result piped = run(command);
    EXPECT_EQ(piped.code, 1);
    EXPECT_NE(piped.err.find(": error: the output is not a file (a pipe, device or socket)"), std::string::npos)
        << piped.err;
  }
  for (const char* pipe : {"pipe.png", "pipe.nrrd", "pipe.obj"}) {
    EXPECT_TRUE(fs::is_fifo(dir_ / pipe)) << pipe;
    fs::remove(dir_ / pipe);
  }
  // A file where a folder of the path should be is named as such.
  const Result under = run("render " + scene.string() + " -o " + (dir_ / "good.json" / "x.png").string() + " -q");
  EXPECT_EQ(under.code, 1);
  EXPECT_NE(under.err.find("the output folder '" + (dir_ / "good.json").string() + "' is not a folder"),
            std::string::npos)
      << under.err;
}

// A name as long as a file name may be (255 bytes) is written: the temporary
// file beside it keeps within the limit too.
TEST_F(Cli, OutputsMayHaveTheLongestNames) {
  const auto scene = write("good.json", kGood);
  const std::string name = std::string(251, 'a') + ".png";
  const Result r = run("render " + scene.string() + " -o " + (dir_ / name).string() + " -q");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(files(), (std::vector<std::string>{name, "good.json", "stderr.txt", "stdin.txt", "stdout.txt"}));
}

TEST_F(Cli, MaxMemoryRefusesWhatDoesNotFitAndBadSizesAreUsageErrors) {
  const auto scene = write("s.json", kGood);
  const fs::path out = dir_ / "o.png";
  // 1000x1000 pixels at 20 bytes = 19.1 MiB of film against 1 MiB.
  Result r = run("render " + scene.string() + " -o " + out.string() + " --width 1000 --height 1000 --max-memory 1M");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a 1000x1000 film needs 19.1 MiB, more than the memory limit of 1.0 MiB; if the machine has "
                       "the memory, raise it with --max-memory 20M"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = run("render " + scene.string() + " -o " + out.string() + " --width 1000 --height 1000 --max-memory 20M");
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("render " + scene.string() + " -o " + out.string() + " --max-memory lots");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'lots' is not a size like 512M"), std::string::npos) << r.err;
  EXPECT_EQ(run("validate " + scene.string() + " --max-memory 0").code, 2);
  EXPECT_EQ(run("warp in.png -o x.png --deflector 1,1,0,0,1 --max-memory -5").code, 2);
}

TEST_F(Cli, SetOverridesValues) {
  const auto scene = write("s.json", kGood);
  Result r = run("validate " + scene.string() + " --set deflectors/0/gravity=[0,0.7,0]");
  EXPECT_EQ(r.code, 1) << "the override breaks the bound";
  EXPECT_NE(r.err.find("0.8750"), std::string::npos) << r.err;
  r = run("validate " + scene.string() + " --set deflectors/5/gravity=[0,0,0]");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("deflectors/5"), std::string::npos) << r.err;
  r = run("validate " + scene.string() + " --set film/width=33");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("33x16"), std::string::npos) << r.out;
  // Decimal, whatever the leading zeros or exponent (CLI11 alone took "010" for octal 8).
  for (const char* width : {"010", "1e1", "+10"}) {
    r = run("render " + scene.string() + " -q -o " + (dir_ / "w.png").string() + " --width " + width);
    ASSERT_EQ(r.code, 0) << width << r.err;
    const auto in = OIIO::ImageInput::open((dir_ / "w.png").string());
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().width, 10) << width;
  }
}

TEST_F(Cli, TransformPrintsTheCompositeAndItsInverse) {
  const auto scene = write("s.json", R"({"deflectors": [
    {"center": [0, 0, 0], "gravity": [0.2, 0.1, 0], "radius": 1},
    {"center": [0.5, 0, 0], "gravity": [0, -0.3, 0.1], "radius": 0.8}]})");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::string input;
  std::vector<std::array<double, 3>> points;
  for (int k = 0; k < 50; ++k) {
    points.push_back({u(rng), u(rng), u(rng)});
    char line[128];
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", points.back()[0], points.back()[1], points.back()[2]);
    input += line;
  }
  const Result forward = run("transform " + scene.string(), input);
  ASSERT_EQ(forward.code, 0) << forward.err;
  // Reference: the two deflectors composed by hand.
  std::istringstream got(forward.out);
  for (const auto& p : points) {
    std::array<double, 3> q = p;
    const double c[2][3] = {{0, 0, 0}, {0.5, 0, 0}}, g[2][3] = {{0.2, 0.1, 0}, {0, -0.3, 0.1}}, R[2] = {1, 0.8};
    for (int d = 0; d < 2; ++d) {
      const double r2 = (q[0] - c[d][0]) * (q[0] - c[d][0]) + (q[1] - c[d][1]) * (q[1] - c[d][1]) +
                        (q[2] - c[d][2]) * (q[2] - c[d][2]);
      const double s = r2 < R[d] * R[d] ? std::pow(1 - r2 / (R[d] * R[d]), 2) : 0.0;
      for (int i = 0; i < 3; ++i) q[i] += g[d][i] * s;
    }
    double x, y, z;
    ASSERT_TRUE(got >> x >> y >> z);
    EXPECT_NEAR(x, q[0], 1e-14);
    EXPECT_NEAR(y, q[1], 1e-14);
    EXPECT_NEAR(z, q[2], 1e-14);
  }
  const Result back = run("transform --inverse " + scene.string(), forward.out);
  ASSERT_EQ(back.code, 0) << back.err;
  std::istringstream again(back.out);
  for (const auto& p : points) {
    double x, y, z;
    ASSERT_TRUE(again >> x >> y >> z);
    EXPECT_NEAR(x, p[0], 1e-11);
    EXPECT_NEAR(y, p[1], 1e-11);
    EXPECT_NEAR(z, p[2], 1e-11);
  }
  const Result bad = run("transform " + scene.string(), "1 2 3\n1 two 3\n");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("<stdin>:2:1: error"), std::string::npos) << bad.err;
  // A bad line is quoted up to 80 bytes, not whole (a 5 MB line filled the terminal).
  const Result long_line = run("transform " + scene.string(), std::string(50000, 'x') + "\n");
  EXPECT_EQ(long_line.code, 1);
  EXPECT_LT(long_line.err.size(), 300u) << long_line.err.substr(0, 300);
  EXPECT_NE(long_line.err.find("got '" + std::string(80, 'x') + "...'"), std::string::npos);
  // Input without newlines (/dev/zero) is refused past 64 KiB, not gathered
  // into one line until memory runs out; the points before it are answered.
  const Result endless = run("transform " + scene.string(), "1 2 3\n" + std::string(1 << 20, '\0'));
  EXPECT_EQ(endless.code, 1);
  EXPECT_EQ(std::count(endless.out.begin(), endless.out.end(), '\n'), 1) << endless.out;
  EXPECT_NE(endless.err.find("<stdin>:2:1: error: the line is longer than 65536 bytes"), std::string::npos)
      << endless.err.substr(0, 300);
  // Blank lines and '#' comments are skipped; a last line without a newline counts.
  const Result sparse = run("transform " + scene.string(), "\n  # a comment\n1 2 3\n\t\r\n4 5 6");
  EXPECT_EQ(sparse.code, 0) << sparse.err;
  EXPECT_EQ(std::count(sparse.out.begin(), sparse.out.end(), '\n'), 2) << sparse.out;
  // A budget too small for the film does not matter to a command that renders nothing.
  const std::string big_film = " --set 'film={\"width\": 4000, \"height\": 4000}' --max-memory 1M";
  const Result small = run("transform " + scene.string() + big_film, "1 2 3\n");
  EXPECT_EQ(small.code, 0) << small.err;
  EXPECT_EQ(run("render " + scene.string() + big_film + " -o x.png").code, 1);
  // Results that could not be written are no success (a full disk behind stdout).
  const Result full = run("--version >/dev/null; sh -c 'echo 1 2 3 | " + std::string(DEFLECT_BINARY) + " transform " +
                          scene.string() + " >/dev/full; echo $?'");
  EXPECT_EQ(full.out, "1\n") << full.err;
  EXPECT_NE(full.err.find("deflect: error: cannot write to standard output"), std::string::npos) << full.err;
}

TEST_F(Cli, FilesAreTheSameBytesForAnyThreadCountAndName) {
  const auto scene = write("s.json", kGood);
  for (const char* ext : {".png", ".exr"}) {
    SCOPED_TRACE(ext);
    const std::string a = (dir_ / (std::string("a") + ext)).string(), b = (dir_ / (std::string("b") + ext)).string();
    ASSERT_EQ(run("render " + scene.string() + " -o " + a + " --threads 1 -q --width 40 --height 30").code, 0);
    ASSERT_EQ(run("render " + scene.string() + " --width 40 --threads=3 --height 30 --quiet -o" + b).code, 0);
    const std::string c = (dir_ / (std::string("c") + ext)).string();
    ASSERT_EQ(run("render " + scene.string() + " --width 40 --height 30 -qo " + c).code, 0);  // flags run together
    const std::string bytes_a = slurp(a), bytes_b = slurp(b);
    EXPECT_GT(bytes_a.size(), 100u);
    EXPECT_TRUE(bytes_a == bytes_b) << "the files differ";
    EXPECT_TRUE(bytes_a == slurp(c)) << "-qo changed the file";
  }
}

TEST_F(Cli, OutputsSayHowTheyWereMade) {
  const auto scene = write("s.json", kGood);
  for (const char* name : {"m.png", "m.exr"}) {
    SCOPED_TRACE(name);
    const fs::path out = dir_ / name;
    const std::string args = "render " + scene.string() + " -o " + out.string() + " -q --set film/spp=2";
    ASSERT_EQ(run(args).code, 0);
    const auto in = OIIO::ImageInput::open(out.string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    // The command as a shell would repeat it, less the output's name and -q.
    EXPECT_EQ(spec.get_string_attribute("deflect:command"), "deflect render " + scene.string() + " --set film/spp=2");
    EXPECT_EQ(spec.get_string_attribute("deflect:version"), DEFLECT_VERSION);
    const std::string json = spec.get_string_attribute("deflect:scene");
    EXPECT_NE(json.find("\"spp\":2"), std::string::npos) << "the scene after overrides: " << json;
    EXPECT_NE(json.find("\"gravity\":[-0.3,0,0]"), std::string::npos) << json;
    EXPECT_EQ(spec.get_string_attribute("deflect:partial"), "");
  }
}

TEST_F(Cli, ValidatePrintsASummary) {
  const auto scene = write("s.json", kGood);
  const Result r = run("validate " + scene.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("deflectors  1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("objects     1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("volumes"), std::string::npos) << "no volumes, no line";
  write("v.raw", std::string(27, '\1'));
  const auto with_volume = write("v.json", R"({"objects": [{"type": "volume", "file": "v.raw",
      "raw": {"dimensions": [3, 3, 3], "type": "uint8"}}]})");
  const Result v = run("validate " + with_volume.string());
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.out.find("objects     1\n  volumes     1\n"), std::string::npos) << v.out;
  // A mesh: its size, and whose colour it shows.
  write("m.mtl", "newmtl paint\nKd 0.2 0.4 0.6\n");
  write("m.obj", "mtllib m.mtl\nusemtl paint\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const auto with_mesh = write("m.json", R"({"objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1},
      {"type": "mesh", "file": "m.obj"}, {"type": "mesh", "file": "m.obj", "material": {"color": [1, 0, 0]}}]})");
  const Result m = run("validate " + with_mesh.string());
  EXPECT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.out.find("objects     3\n"
                       "  mesh        /objects/1: 2 triangles, 4 vertices, the file's colours\n"
                       "  mesh        /objects/2: 2 triangles, 4 vertices, the material's colour\n"),
            std::string::npos)
      << m.out;
  // Indices are the file's: a volume first counts as /objects/0.
  const auto volume_first = write("vm.json", R"({"objects": [{"type": "volume", "file": "v.raw",
      "raw": {"dimensions": [3, 3, 3], "type": "uint8"}}, {"type": "mesh", "file": "m.obj"}]})");
  const Result vm = run("validate " + volume_first.string());
  EXPECT_EQ(vm.code, 0) << vm.err;
  EXPECT_NE(vm.out.find("objects     2\n  mesh        /objects/1: 2 triangles"), std::string::npos) << vm.out;
}

}  // namespace
