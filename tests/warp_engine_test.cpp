// The 2-D warp against an implementation written here from the definitions
// alone (docs/deflectors.md, docs/warp.md): T_i(p) = p + G (1 - r^2/R^2)^2 in
// the disc, applied in index order; output pixel (i, j) has its centre at
// (i + 0.5, j + 0.5) and shows the input at T_all(centre), bilinearly, with the
// border rule for taps outside. Random images, random deflectors under the
// foldover bound; results must agree to within one level.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "warp/band_plan.h"
#include "warp/warp_deflectors.h"
#include "warp/warp_engine.h"

namespace deflect::warp {
namespace {

struct Disc {
  double cx, cy, gx, gy, r;
};

// T_all as the paper defines it: every deflector in turn, identity outside its disc.
void reference_transform(const std::vector<Disc>& discs, double& x, double& y) {
  for (const Disc& d : discs) {
    const double dx = x - d.cx, dy = y - d.cy;
    const double w = 1.0 - (dx * dx + dy * dy) / (d.r * d.r);
    if (w <= 0) continue;
    x += d.gx * w * w;
    y += d.gy * w * w;
  }
}

// Channel c of the input pixel a tap at integer (i, j) reads; `inside` false
// for transparent taps.
template <typename T>
double tap(const PixelBuffer& img, int i, int j, int c, Border border, bool& inside) {
  const int w = img.width(), h = img.height();
  inside = true;
  if (i < 0 || j < 0 || i >= w || j >= h) {
    if (border == Border::Transparent) {
      inside = false;
      return 0.0;
    }
    if (border == Border::Clamp) {
      i = std::min(std::max(i, 0), w - 1);
      j = std::min(std::max(j, 0), h - 1);
    } else {
      i = ((i % w) + w) % w;
      j = ((j % h) + h) % h;
    }
  }
  return static_cast<double>(img.pixel<T>(i, j)[c]);
}

// Bilinear at the point (x, y) in pixel units: the four pixels whose centres
// surround it, weighted by distance.
template <typename T>
double reference_bilinear(const PixelBuffer& img, double x, double y, int c, Border border) {
  const double u = x - 0.5, v = y - 0.5;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  const double fx = u - i, fy = v - j;
  bool in;
  double s = 0;
  s += (1 - fx) * (1 - fy) * tap<T>(img, i, j, c, border, in);
  s += fx * (1 - fy) * tap<T>(img, i + 1, j, c, border, in);
  s += (1 - fx) * fy * tap<T>(img, i, j + 1, c, border, in);
  s += fx * fy * tap<T>(img, i + 1, j + 1, c, border, in);
  return s;
}

template <typename T>
PixelBuffer random_image(int w, int h, int channels, SampleType type, std::mt19937& rng) {
  PixelBuffer img({w, h, channels, type});
  std::uniform_real_distribution<double> u(0, 1);
  const double top = type == SampleType::U8 ? 255 : type == SampleType::U16 ? 65535 : 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const double v = u(rng) * top;
        img.pixel<T>(x, y)[c] = std::is_floating_point_v<T> ? static_cast<T>(v) : static_cast<T>(std::lround(v));
      }
  return img;
}

std::vector<Disc> random_discs(int count, int w, int h, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Disc> discs;
  for (int k = 0; k < count; ++k) {
    const double r = 4 + 26 * u(rng);
    const double strength = 0.64 * u(rng), angle = 6.283185307179586 * u(rng);
    // Centres may lie off the image, so discs cross its edges.
    discs.push_back({-10 + (w + 20) * u(rng), -10 + (h + 20) * u(rng), strength * r * std::cos(angle),
                     strength * r * std::sin(angle), r});
  }
  return discs;
}

DeflectorField2 field_of(const std::vector<Disc>& discs) {
  std::vector<Deflector2> ds;
  for (const Disc& d : discs) ds.push_back({Vec2{{d.cx, d.cy}}, Vec2{{d.gx, d.gy}}, d.r});
  return DeflectorField2(std::move(ds));
}

// Largest |warp - reference| over all samples, in units of the type's levels.
template <typename T>
double max_error(const PixelBuffer& in, const PixelBuffer& out, const std::vector<Disc>& discs, Border border) {
  double worst = 0;
  for (int j = 0; j < in.height(); ++j)
    for (int i = 0; i < in.width(); ++i) {
      double x = i + 0.5, y = j + 0.5;
      reference_transform(discs, x, y);
      for (int c = 0; c < in.channels(); ++c) {
        const double want = reference_bilinear<T>(in, x, y, c, border);
        worst = std::max(worst, std::abs(static_cast<double>(out.pixel<T>(i, j)[c]) - want));
      }
    }
  return worst;
}

TEST(WarpEngine, MatchesIndependentBilinearOnRandomImages) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 12; ++trial) {
    const int w = 40 + trial * 7, h = 33 + trial * 3, channels = 1 + trial % 5;
    const auto discs = random_discs(1 + trial % 6, w, h, rng);
    const Border border = static_cast<Border>(trial % 3);
    WarpOptions options;
    options.border = border;
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ", " << channels << " channels, border "
                                      << border_name(border));
    {
      const PixelBuffer in = random_image<std::uint8_t>(w, h, channels, SampleType::U8, rng);
      PixelBuffer out(in.layout());
      ASSERT_TRUE(warp_image(in, out, field_of(discs), options));
      // Rounding to the nearest level: off by at most one level from the exact value.
      EXPECT_LE(max_error<std::uint8_t>(in, out, discs, border), 1.0);
    }
    {
      const PixelBuffer in = random_image<std::uint16_t>(w, h, channels, SampleType::U16, rng);
      PixelBuffer out(in.layout());
      ASSERT_TRUE(warp_image(in, out, field_of(discs), options));
      EXPECT_LE(max_error<std::uint16_t>(in, out, discs, border), 1.0);
    }
    {
      const PixelBuffer in = random_image<float>(w, h, channels, SampleType::F32, rng);
      PixelBuffer out(in.layout());
      ASSERT_TRUE(warp_image(in, out, field_of(discs), options));
      EXPECT_LE(max_error<float>(in, out, discs, border), 1e-5);
    }
  }
}

TEST(WarpEngine, ZeroGravityIsBitForBitTheInput) {
  std::mt19937 rng(11);
  auto discs = random_discs(8, 64, 48, rng);
  for (Disc& d : discs) d.gx = d.gy = 0;
  for (const Filter f : {Filter::Bilinear, Filter::Bicubic, Filter::Supersample}) {
    WarpOptions options;
    options.filter = f;
    const PixelBuffer a = random_image<std::uint8_t>(64, 48, 4, SampleType::U8, rng);
    const PixelBuffer b = random_image<std::uint16_t>(64, 48, 3, SampleType::U16, rng);
    PixelBuffer c = random_image<float>(64, 48, 2, SampleType::F32, rng);
    // Values no arithmetic may touch: they must come through as they are.
    c.pixel<float>(10, 10)[0] = std::numeric_limits<float>::infinity();
    c.pixel<float>(20, 20)[1] = std::numeric_limits<float>::quiet_NaN();
    for (const PixelBuffer* in : {&a, &b, static_cast<const PixelBuffer*>(&c)}) {
      PixelBuffer out(in->layout());
      ASSERT_TRUE(warp_image(*in, out, field_of(discs), options));
      EXPECT_EQ(std::memcmp(in->data(), out.data(), in->layout().total_bytes()), 0) << filter_name(f);
    }
  }
}

// The band and span shortcuts must give exactly the field's T_all (band_plan.cpp).
TEST(WarpEngine, BandFieldsAndSingleSpansReproduceTheWholeField) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 90, h = 70;
    const DeflectorField2 field = field_of(random_discs(1 + trial % 9, w, h, rng));
    for (const double reach : {0.0, 0.5}) {
      WarpOptions options;
      options.filter = reach > 0 ? Filter::Supersample : Filter::Bilinear;
      std::vector<Span> spans;
      for (const Band& band : plan_bands(field, w, h, options, 8)) {
        for (int y = band.y0; y < band.y1; ++y) {
          std::vector<int> covered(w, -2);  // -2: in no span
          if (band.field) {
            row_spans(*band.field, y, w, reach, spans);
            for (const Span& s : spans)
              for (int x = s.x0; x < s.x1; ++x) covered[static_cast<std::size_t>(x)] = s.only;
          }
          for (int x = 0; x < w; ++x)
            for (const double oy : {0.0, -reach, reach}) {
              const Vec2 p{{x + 0.5 + oy, y + 0.5 + oy}};
              const Vec2 want = field.transform(p);
              const int only = covered[static_cast<std::size_t>(x)];
              if (only == -2) {
                EXPECT_EQ(want, p) << "a pixel outside every span moved: " << x << "," << y;
              } else {
                const Vec2 got = only >= 0 ? band.field->deflectors()[static_cast<std::size_t>(only)].transform(p)
                                           : band.field->transform(p);
                EXPECT_EQ(got, want) << x << "," << y << " only=" << only;
              }
            }
        }
      }
    }
  }
}

TEST(WarpEngine, BordersBehaveAsDocumented) {
  // A deflector on the left edge pulling from outside: G points left, so the
  // pixels near the edge show what lies left of the image.
  PixelBuffer in({16, 8, 2, SampleType::U8});
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      in.pixel<std::uint8_t>(x, y)[0] = static_cast<std::uint8_t>(10 * x + 5);
      in.pixel<std::uint8_t>(x, y)[1] = 255;  // alpha
    }
  const std::vector<Disc> discs = {{0.5, 4.0, -3.0, 0.0, 6.0}};
  const DeflectorField2 field = field_of(discs);
  auto warp = [&](Border b) {
    PixelBuffer out(in.layout());
    WarpOptions o;
    o.border = b;
    EXPECT_TRUE(warp_image(in, out, field, o));
    return out;
  };
  // Pixel (0, 4) has its centre at (0.5, 4.5), near the disc centre: it
  // samples at about x = -2.4, over two pixels left of the image.
  const PixelBuffer clamp = warp(Border::Clamp), transparent = warp(Border::Transparent), wrap = warp(Border::Wrap);
  EXPECT_EQ(clamp.pixel<std::uint8_t>(0, 4)[0], 5) << "clamp repeats the edge pixel";
  EXPECT_EQ(clamp.pixel<std::uint8_t>(0, 4)[1], 255);
  EXPECT_EQ(transparent.pixel<std::uint8_t>(0, 4)[1], 0) << "transparent: alpha 0 outside";
  EXPECT_EQ(transparent.pixel<std::uint8_t>(0, 4)[0], 0);
  EXPECT_GT(wrap.pixel<std::uint8_t>(0, 4)[0], 100) << "wrap reads the right-hand side";
  EXPECT_EQ(wrap.pixel<std::uint8_t>(0, 4)[1], 255);
  for (const Border b : {Border::Clamp, Border::Transparent, Border::Wrap})
    EXPECT_LE(max_error<std::uint8_t>(in, warp(b), discs, b), 1.0) << border_name(b);
}

TEST(WarpEngine, WithAlphaAppendsAnOpaqueChannel) {
  std::mt19937 rng(2);
  const PixelBuffer rgb = random_image<std::uint16_t>(9, 7, 3, SampleType::U16, rng);
  const PixelBuffer rgba = with_alpha(rgb);
  ASSERT_EQ(rgba.channels(), 4);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 9; ++x) {
      for (int c = 0; c < 3; ++c) EXPECT_EQ(rgba.pixel<std::uint16_t>(x, y)[c], rgb.pixel<std::uint16_t>(x, y)[c]);
      EXPECT_EQ(rgba.pixel<std::uint16_t>(x, y)[3], 65535);
    }
}

TEST(WarpEngine, BicubicIsCloseToBilinearOnSmoothImagesAndExactAtPixelCentres) {
  // A smooth ramp: both filters reproduce it (Catmull-Rom is exact on linear data).
  PixelBuffer in({48, 40, 1, SampleType::F32});
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x) in.pixel<float>(x, y)[0] = 0.01f * static_cast<float>(x) + 0.02f * static_cast<float>(y);
  const std::vector<Disc> discs = {{24, 20, 4, -3, 12}};
  PixelBuffer out(in.layout());
  WarpOptions o;
  o.filter = Filter::Bicubic;
  ASSERT_TRUE(warp_image(in, out, field_of(discs), o));
  EXPECT_LE(max_error<float>(in, out, discs, Border::Clamp), 1e-5);
}

}  // namespace
}  // namespace deflect::warp
