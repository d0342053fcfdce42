// Antialiasing: where the warp shrinks the picture, plain bilinear skips
// input pixels and a fine pattern aliases into false patterns. The
// supersampling filter must land much closer to the truth, measured here as a
// 16x16 box average over each output pixel of bilinear samples at T_all,
// computed independently of the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "warp/warp_engine.h"

namespace deflect::warp {
namespace {

constexpr int kSide = 128;

struct Disc {
  double cx, cy, gx, gy, r;
};

// Three coincident discs, each just under the foldover bound (|G| = 0.6 R):
// their composition squeezes the left half of the disc by up to several times.
const std::vector<Disc> kDiscs = {{64, 64, 30, 0, 50}, {64, 64, 30, 0, 50}, {64, 64, 30, 0, 50}};

void reference_transform(double& x, double& y) {
  for (const Disc& d : kDiscs) {
    const double dx = x - d.cx, dy = y - d.cy;
    const double w = 1.0 - (dx * dx + dy * dy) / (d.r * d.r);
    if (w <= 0) continue;
    x += d.gx * w * w;
    y += d.gy * w * w;
  }
}

// A checkerboard of single pixels: 0 and 255.
std::uint8_t checker(int i, int j) { return ((i + j) & 1) ? 255 : 0; }

double reference_bilinear(double x, double y) {
  const double u = x - 0.5, v = y - 0.5;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  const double fx = u - i, fy = v - j;
  auto at = [](int a, int b) {
    return static_cast<double>(checker(std::clamp(a, 0, kSide - 1), std::clamp(b, 0, kSide - 1)));
  };
  return (1 - fx) * (1 - fy) * at(i, j) + fx * (1 - fy) * at(i + 1, j) + (1 - fx) * fy * at(i, j + 1) +
         fx * fy * at(i + 1, j + 1);
}

double truth(int i, int j) {
  constexpr int n = 16;
  double sum = 0;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      double x = i + (a + 0.5) / n, y = j + (b + 0.5) / n;
      reference_transform(x, y);
      sum += reference_bilinear(x, y);
    }
  return sum / (n * n);
}

// How much the warp squeezes the picture at the pixel: the input distance
// between the images of its left and right edges.
double squeeze(int i, int j) {
  double x0 = i, y0 = j + 0.5, x1 = i + 1.0, y1 = j + 0.5;
  reference_transform(x0, y0);
  reference_transform(x1, y1);
  return std::hypot(x1 - x0, y1 - y0);
}

TEST(WarpAntialias, SupersamplingRemovesMostAliasingOnAShrinkingWarp) {
  PixelBuffer in({kSide, kSide, 1, SampleType::U8});
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) in.pixel<std::uint8_t>(i, j)[0] = checker(i, j);
  std::vector<Deflector2> ds;
  for (const Disc& d : kDiscs) ds.push_back({Vec2{{d.cx, d.cy}}, Vec2{{d.gx, d.gy}}, d.r});
  const DeflectorField2 field(std::move(ds));

  auto warp = [&](Filter f) {
    PixelBuffer out(in.layout());
    WarpOptions o;
    o.filter = f;
    EXPECT_TRUE(warp_image(in, out, field, o));
    return out;
  };
  const PixelBuffer bilinear = warp(Filter::Bilinear), aa = warp(Filter::Supersample);

  double err_bilinear = 0, err_aa = 0, most = 0;
  int count = 0;
  for (int j = 14; j < kSide - 14; ++j)
    for (int i = 14; i < kSide - 14; ++i) {
      const double s = squeeze(i, j);
      most = std::max(most, s);
      if (s < 2.0) continue;  // only where the warp shrinks at least twofold
      const double t = truth(i, j);
      err_bilinear += std::pow(bilinear.pixel<std::uint8_t>(i, j)[0] - t, 2);
      err_aa += std::pow(aa.pixel<std::uint8_t>(i, j)[0] - t, 2);
      ++count;
    }
  ASSERT_GT(count, 200) << "the test warp must shrink a sizeable region";
  EXPECT_GT(most, 4.0);
  err_bilinear = std::sqrt(err_bilinear / count);
  err_aa = std::sqrt(err_aa / count);
  // Bilinear at 2x and more squeeze picks near-random checker values (RMS
  // error around 80 levels); the box-filtered result is within a few levels.
  EXPECT_GT(err_bilinear, 40.0);
  EXPECT_LT(err_aa, 0.2 * err_bilinear) << "bilinear RMS " << err_bilinear << ", supersample RMS " << err_aa;
  RecordProperty("rms_bilinear", std::to_string(err_bilinear));
  RecordProperty("rms_supersample", std::to_string(err_aa));
}

TEST(WarpAntialias, SupersamplingIsPlainBilinearWhereTheWarpDoesNotShrink) {
  PixelBuffer in({40, 40, 3, SampleType::U8});
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i)
      for (int c = 0; c < 3; ++c) in.pixel<std::uint8_t>(i, j)[c] = checker(i + c, j);
  const DeflectorField2 field({Deflector2{Vec2{{20, 20}}, Vec2{{5.0, -3.0}}, 12}});
  PixelBuffer a(in.layout()), b(in.layout());
  WarpOptions o;
  ASSERT_TRUE(warp_image(in, a, field, o));
  o.filter = Filter::Supersample;
  ASSERT_TRUE(warp_image(in, b, field, o));
  int magnified = 0, squeezed = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const Mat<2> m = field.jacobian(Vec2{{i + 0.5, j + 0.5}});
      const bool shrinks = std::hypot(m(0, 0), m(1, 0)) > 1 + 1e-9 || std::hypot(m(0, 1), m(1, 1)) > 1 + 1e-9;
      (shrinks ? squeezed : magnified)++;
      if (!shrinks) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(a.pixel<std::uint8_t>(i, j)[c], b.pixel<std::uint8_t>(i, j)[c]);
      }
    }
  EXPECT_GT(squeezed, 50);
  EXPECT_GT(magnified, 50);
  EXPECT_NE(std::memcmp(a.data(), b.data(), in.layout().total_bytes()), 0) << "it does filter where it shrinks";
}

}  // namespace
}  // namespace deflect::warp
