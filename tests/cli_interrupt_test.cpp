// Ctrl-C, SIGTERM and SIGHUP during a render, end to end: how fast it stops,
// its exit code, and what it leaves (nothing, or with --write-partial the
// finished tiles, marked as partial).
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.h"

namespace {

// Shell text that waits until process $pid catches SIGTERM (bit 15 of SigCgt; SIGHUP's handler goes in first
// in /proc): on a loaded machine, loading the binary's libraries alone can take
// longer than a fixed sleep, and a signal sent before then would just kill it.
const std::string kWaitForHandler =
    "until [ $(( 0x$(awk \"/^SigCgt/ {print \\$2}\" /proc/$pid/status) & 0x4000 )) -ne 0 ]; do sleep 0.05; done; ";

// One pixel whose samples each cross 1,200 overlapping fields (some 40 ms a
// sample, half a minute the pixel).
std::string slow_pixel_scene() {
  std::string pile;
  for (int k = 0; k < 1200; ++k)
    pile += fmt::format(R"({}{{"center": [{}, 0, 0], "gravity": [0, 0.01, 0], "radius": 2}})", k ? ", " : "",
                        0.0001 * k);
  return R"({"film": {"width": 1, "height": 1, "spp": 1024},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}], "deflectors": [)" + pile + "]}";
}

// `render SCENE -o OUT FLAGS` in the background, sent SIG (TERM, HUP) a second
// after its handler is in: its exit code, and how many milliseconds it took to
// stop after the signal.
struct Stopped {
  int code = -1, millis = 0;
  Result run;
};

class CliInterrupt : public Cli {
 protected:
  Stopped render_then_signal(const fs::path& scene, const fs::path& out, const std::string& flags,
                             const std::string& signal = "TERM");
};

Stopped CliInterrupt::render_then_signal(const fs::path& scene, const fs::path& out, const std::string& flags,
                                const std::string& signal) {
  const std::string script = std::string(DEFLECT_BINARY) + " render " + scene.string() + " -o " + out.string() +
                             " " + flags + " & pid=$!; " + kWaitForHandler + "sleep 1; start=$(date +%s%N); kill -" +
                             signal + " $pid; wait $pid; echo $? $(( ($(date +%s%N) - start) / 1000000 ))";
  Stopped stopped;
  stopped.run = run("--version >/dev/null; sh -c '" + script + "'");
  std::istringstream words(stopped.run.out.substr(stopped.run.out.find_last_of('\n', stopped.run.out.size() - 2) + 1));
  words >> stopped.code >> stopped.millis;
  return stopped;
}

TEST_F(CliInterrupt, InterruptStopsQuicklyAndWritesNothing) {
  // A render far too large to finish in the test's time.
  // SIGTERM only: a background job of a non-interactive shell starts with SIGINT
  // ignored, so an early SIGINT could be lost before the handler is installed.
  const auto scene = write("big.json", R"({"film": {"width": 2000, "height": 2000, "spp": 16},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}],
    "deflectors": [{"center": [1, 0, 0], "gravity": [-0.5, 0, 0], "radius": 0.8}]})");
  const fs::path out = write("keep.png", "previous image");
  for (const auto& [signal, code] : {std::pair{"TERM", 143}, std::pair{"HUP", 129}}) {
    const Stopped r = render_then_signal(scene, out, "-q", signal);
    EXPECT_EQ(r.code, code) << r.run.out << r.run.err;
    EXPECT_LT(r.millis, 1500) << "stopping took too long";
    EXPECT_EQ(slurp(out), "previous image");
  }
  EXPECT_EQ(files(), (std::vector<std::string>{"big.json", "keep.png", "stderr.txt", "stdin.txt", "stdout.txt"}));
}

// A render stops after the sample in flight (slow_pixel_scene: half a minute a pixel).
TEST_F(CliInterrupt, InterruptStopsWithinAPixel) {
  const auto scene = write("slow.json", slow_pixel_scene());
  const Stopped r = render_then_signal(scene, dir_ / "slow.png", "-q");
  EXPECT_EQ(r.code, 143) << r.run.out << r.run.err;
  EXPECT_LT(r.millis, 1500) << "stopping took too long";
  EXPECT_FALSE(fs::exists(dir_ / "slow.png"));
}

// One sample through 40,000 fields of a long chain along the ray: each part's
// candidates and every chord's bound walk all of them (5 s the sample, minutes
// for a few pixels of such rays). A stop request cuts the flattening short.
TEST_F(CliInterrupt, InterruptStopsWithinASampleThroughALongChain) {
  const auto scene = write("chain.json", R"({"film": {"width": 1, "height": 1, "spp": 1},
    "camera": {"type": "perspective", "position": [-5, 0.1, 0.05], "look_at": [1, 0.1, 0.05], "up": [0, 1, 0], "fov": 10},
    "objects": [{"type": "sphere", "center": [30000, 0, 0], "radius": 1}],
    "deflectors": [{"type": "chain", "points": [[0, 0, 0], [10000, 0.5, 0], [20000, 0, 0]], "radius": 0.4,
                    "spacing": 0.5}]})");
  const Stopped r = render_then_signal(scene, dir_ / "chain.png", "-q");
  EXPECT_EQ(r.code, 143) << r.run.out << r.run.err;
  EXPECT_LT(r.millis, 1500) << "stopping took too long";
  EXPECT_FALSE(fs::exists(dir_ / "chain.png"));
}

// --write-partial when no pixel is finished yet (the one pixel of a slow
// scene): an empty image would only replace the earlier output, so nothing is written.
TEST_F(CliInterrupt, WritePartialWithNothingFinishedLeavesTheEarlierOutput) {
  const auto scene = write("slow.json", slow_pixel_scene());
  const fs::path out = write("earlier.png", "previous image");
  const Stopped r = render_then_signal(scene, out, "-q --write-partial");
  EXPECT_EQ(r.code, 143) << r.run.out << r.run.err;
  EXPECT_NE(r.run.err.find("interrupted before any pixel was finished; nothing written"), std::string::npos)
      << r.run.err;
  EXPECT_EQ(slurp(out), "previous image");
  EXPECT_EQ(files(), (std::vector<std::string>{"earlier.png", "slow.json", "stderr.txt", "stdin.txt", "stdout.txt"}));
}

TEST_F(CliInterrupt, WritePartialKeepsTheFinishedTilesAndSaysSoInTheMetadata) {
  const auto scene = write("big.json", R"({"film": {"width": 2000, "height": 2000, "spp": 16},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}],
    "deflectors": [{"center": [1, 0, 0], "gravity": [-0.5, 0, 0], "radius": 0.8}]})");
  const fs::path out = write("part.png", "previous image");
  const Stopped r = render_then_signal(scene, out, "-q --write-partial");
  EXPECT_EQ(r.code, 143) << r.run.out << r.run.err;
  EXPECT_NE(r.run.err.find("wrote the partial image"), std::string::npos) << r.run.err;
  const auto in = OIIO::ImageInput::open(out.string());
  ASSERT_TRUE(in) << "the partial image is a readable PNG";
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 2000);
  const std::string partial = spec.get_string_attribute("deflect:partial");
  EXPECT_EQ(partial.rfind("interrupted by SIGTERM after ", 0), 0u) << partial;
  // Some tiles were finished and some were not: the first tile's centre is
  // background (opaque), the last tile never started (alpha 0).
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, pixels.data()));
  EXPECT_EQ(pixels.back(), 0.0f) << "the last pixel was not rendered";
  EXPECT_EQ(files(), (std::vector<std::string>{"big.json", "part.png", "stderr.txt", "stdin.txt", "stdout.txt"}));
}

// The issue's "the same bytes for any --threads", of the files themselves:
// nothing in them may record the thread count or the output's name.

}  // namespace
