// Chains (the paper's Section 3): the deflectors a polyline expands into,
// against the construction docs/scene-format.md states (centres at equal arc
// lengths from the tip, each gravity to the next centre, the last one going
// on into the object), in 3-D scenes and in 2-D warp files alike.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "scene/chain.h"
#include "scene/json/input_error.h"
#include "scene/scene_loader.h"
#include "warp/warp_deflectors.h"

namespace deflect {
namespace {

// The point at arc length s along the polyline, walked from its last point
// (the tip) back to its first; written here independently of build_chain.
template <std::size_t N>
Vec<N> point_from_tip(const std::vector<Vec<N>>& points, double s) {
  for (std::size_t k = points.size() - 1; k > 0; --k) {
    const Vec<N> a = points[k], b = points[k - 1];
    const double len = length(b - a);
    if (s <= len || k == 1) return a + (b - a) * (std::min(s, len) / len);
    s -= len;
  }
  return points.front();
}

template <std::size_t N>
void expect_chain(const std::vector<DeflectorN<N>>& chain, const std::vector<Vec<N>>& points, double radius,
                  double spacing) {
  double total = 0;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) total += length(points[k + 1] - points[k]);
  const auto steps = static_cast<std::size_t>(std::ceil(total / (spacing * radius) - 1e-12));
  const double step = total / static_cast<double>(steps);
  ASSERT_EQ(chain.size(), steps + 1);
  for (std::size_t k = 0; k <= steps; ++k) {
    const Vec<N> want = point_from_tip(points, step * static_cast<double>(k));
    for (std::size_t i = 0; i < N; ++i) EXPECT_NEAR(chain[k].center[i], want[i], 1e-12) << "centre " << k;
    EXPECT_EQ(chain[k].radius, radius);
    EXPECT_LE(length(chain[k].gravity), spacing * radius * (1 + 1e-12));
    EXPECT_FALSE(chain[k].folds_over());
  }
  for (std::size_t k = 0; k + 1 <= steps; ++k)
    for (std::size_t i = 0; i < N; ++i)
      EXPECT_NEAR(chain[k].gravity[i], chain[k + 1].center[i] - chain[k].center[i], 1e-12) << "gravity " << k;
  // The last sits at the attachment point and goes on along the final segment, by one step.
  const Vec<N> last_direction = normalize(points[0] - points[1]);
  for (std::size_t i = 0; i < N; ++i) {
    EXPECT_NEAR(chain.back().center[i], points[0][i], 1e-12);
    EXPECT_NEAR(chain.back().gravity[i], last_direction[i] * step, 1e-12);
  }
}

TEST(Chain, StraightTwoDimensionalChainByHand) {
  // 40 pixels at most 0.5 * 20 apart: 4 steps of 10, tip first.
  const auto chain = build_chain(ChainSpecN<2>{{{{10, 10}}, {{10, 50}}}, 20, 0.5});
  ASSERT_EQ(chain.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(chain[k].center, (Vec2{{10, 50 - 10.0 * static_cast<double>(k)}}));
    EXPECT_EQ(chain[k].gravity, (Vec2{{0, -10}}));
  }
}

TEST(Chain, BentAndUnevenPolylinesFollowTheConstruction) {
  const std::vector<Vec3> bent{{{0, 0, 0}}, {{3, 0, 0}}, {{3, 4, 0}}};
  expect_chain(build_chain(ChainSpec{bent, 1.0, 0.5}), bent, 1.0, 0.5);
  // A length that is no whole number of spacings: the steps shrink to fit.
  const std::vector<Vec2> uneven{{{0, 0}}, {{1, 0}}, {{1.5, 0.7}}, {{2.5, 0.2}}};
  expect_chain(build_chain(ChainSpecN<2>{uneven, 1.0, 0.3}), uneven, 1.0, 0.3);
  // Repeated points are no segment at all.
  const std::vector<Vec2> repeated{{{0, 0}}, {{0, 0}}, {{0, 2}}};
  expect_chain(build_chain(ChainSpecN<2>{repeated, 2.0, 0.6}), std::vector<Vec2>{{{0, 0}}, {{0, 2}}}, 2.0, 0.6);
}

TEST(Chain, DegenerateChainsAreRefused) {
  EXPECT_THROW(build_chain(ChainSpecN<2>{{{{1, 1}}}, 1, 0.5}), std::invalid_argument);
  EXPECT_THROW(build_chain(ChainSpecN<2>{{{{1, 1}}, {{1, 1}}}, 1, 0.5}), std::invalid_argument);
  EXPECT_THROW(build_chain(ChainSpecN<2>{{{{0, 0}}, {{1, 1}}}, 1, 0.7}), std::invalid_argument);
  EXPECT_THROW(build_chain(ChainSpecN<2>{{{{0, 0}}, {{100, 0}}}, 1, 0.5, 10}), std::invalid_argument);
}

class ChainFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("deflect_chain_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string warp_error(const std::string& text) {
    try {
      warp::load_warp_scene(write("bad.json", text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(ChainFiles, SceneChainsExpandInPlace) {
  const LoadedScene s = load_scene_text(R"({"deflectors": [
      {"center": [5, 0, 0], "gravity": [0.1, 0, 0], "radius": 1},
      {"type": "chain", "points": [[0, 0, 0], [0, 2, 0], [1, 3, 0]], "radius": 0.8, "spacing": 0.4},
      {"center": [-5, 0, 0], "gravity": [0, 0.1, 0], "radius": 1}]})",
                                        "scene.json", dir_);
  const std::vector<Vec3> points{{{0, 0, 0}}, {{0, 2, 0}}, {{1, 3, 0}}};
  const auto& all = s.scene.field.deflectors();
  const std::vector<Deflector> chain(all.begin() + 1, all.end() - 1);
  expect_chain(chain, points, 0.8, 0.4);
  EXPECT_EQ(all.front().center, (Vec3{{5, 0, 0}}));
  EXPECT_EQ(all.back().center, (Vec3{{-5, 0, 0}}));
}

TEST_F(ChainFiles, WarpFilesTakeTwoDimensionalChains) {
  const auto loaded = warp::load_warp_scene(write("warp.json", R"({"deflectors": [
      {"type": "chain", "points": [[100, 200], [160, 120], [240, 110]], "radius": 40},
      {"type": "deflector", "center": [20, 20], "gravity": [5, 0], "radius": 30}]})"));
  const std::vector<Vec2> points{{{100, 200}}, {{160, 120}}, {{240, 110}}};
  ASSERT_GT(loaded.size(), 2u);
  std::vector<Deflector2> chain;
  for (std::size_t k = 0; k + 1 < loaded.size(); ++k) chain.push_back(loaded[k].deflector);
  expect_chain(chain, points, 40.0, 0.5);  // the default spacing
  EXPECT_EQ(loaded.back().deflector.center, (Vec2{{20, 20}}));
  EXPECT_EQ(loaded.front().name, "/deflectors/0 (deflector 0 of the chain)");
  EXPECT_EQ(loaded.front().location, (dir_ / "warp.json").string() + ":2:35");  // its "points" value
  // The shipped example loads, as a chain.
  EXPECT_GT(warp::load_warp_scene(DEFLECT_SOURCE_DIR "/examples/warp/arm.json").size(), 5u);
}

TEST_F(ChainFiles, BadWarpChainsSayWhereAndWhat) {
  // The error of a one-line file, and where it should point: at `token` (the bad value).
  const auto expect_error = [&](const std::string& text, const std::string& token, const std::string& what) {
    const std::size_t column = text.find(token) + 1;
    ASSERT_GT(column, 0u) << token;
    EXPECT_EQ(warp_error(text), (dir_ / "bad.json").string() + ":1:" + std::to_string(column) + ": error: " + what);
  };
  expect_error(R"({"deflectors": [{"type": "chain", "points": [[1, 2]], "radius": 4}]})", "[[1, 2]]",
               "/deflectors/0/points: a chain needs at least two points");
  expect_error(R"({"deflectors": [{"type": "chain", "points": [[1, 2], [3, 4]], "radius": 0}]})", "0}",
               "/deflectors/0/radius: must be positive");
  expect_error(R"({"deflectors": [{"type": "chain", "points": [[1, 2], [3, 4]], "radius": 2, "spacing": 0.7}]})",
               "0.7", "/deflectors/0/spacing: must lie in (0, 0.6495) of the radius");
  expect_error(R"({"deflectors": [{"type": "chain", "points": [[1, 2, 3], [3, 4, 5]], "radius": 2}]})", "[1, 2, 3]",
               "/deflectors/0/points/0: expected an array of 2 numbers, got an array of 3");
  expect_error(R"({"deflectors": [{"type": "chain", "points": [[1000000005, 2], [1000000010, 2]], "radius": 2}]})",
               "[[1000000005",
               "/deflectors/0: a deflector of the chain is out of bounds: its center coordinate 1000000010 lies "
               "outside -1e+09..1e+09");
  expect_error(R"({"deflectors": [{"type": "spring", "center": [1, 2], "gravity": [0, 0], "radius": 2}]})",
               R"("spring")", "/deflectors/0/type: unknown deflector type \"spring\" (use \"deflector\" or \"chain\")");
}

}  // namespace
}  // namespace deflect
