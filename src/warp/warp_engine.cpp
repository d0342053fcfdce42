#include "warp/warp_engine.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "warp/band_plan.h"
#include "warp/sampler.h"
#include "warp/warp_limits.h"

namespace deflect::warp {
namespace {

// Samples per output axis for the supersampling filter: enough that their
// images lie at most one input pixel apart (|J e| is the stretch along e).
int samples_along(double stretch) {
  const double n = std::ceil(stretch - 1e-9);
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(kMaxSupersample)));
}

template <typename T, int kChannels>
class BandWarper {
 public:
  BandWarper(const PixelBuffer& in, PixelBuffer& out, const WarpOptions& options)
      : in_(in), out_(out), options_(options), sampler_(in, options.border) {}

  void run(const Band& band) {
    if (!band.field) {
      const std::size_t bytes = static_cast<std::size_t>(band.y1 - band.y0) * in_.row_bytes();
      std::memcpy(out_.row(band.y0), in_.row(band.y0), bytes);
      return;
    }
    std::vector<Span> spans;
    for (int y = band.y0; y < band.y1; ++y) {
      row_spans(*band.field, y, in_.width(), options_.filter == Filter::Supersample ? 0.5 : 0.0, spans);
      int x = 0;
      for (const Span& s : spans) {
        copy(x, s.x0, y);
        warp_span(*band.field, s, y);
        x = s.x1;
      }
      copy(x, in_.width(), y);
    }
  }

 private:
  void copy(int x0, int x1, int y) {
    if (x1 > x0)
      std::memcpy(out_.pixel<T>(x0, y), in_.pixel<T>(x0, y),
                  static_cast<std::size_t>(x1 - x0) * in_.layout().pixel_bytes());
  }

  using Acc = Accumulator<T>;

  void store(const Acc* acc, T* dst) const {
    for (int c = 0; c < sampler_.channels(); ++c) dst[c] = store_sample<T>(acc[c]);
  }

  // T_all on a span: the band's field, or (same numbers, see row_spans) the
  // span's only deflector directly, which skips the field's BVH lookup.
  struct SpanTransform {
    const DeflectorField2& field;
    const Deflector2* only;
    Vec2 operator()(const Vec2& p) const { return only ? only->transform(p) : field.transform(p); }
    Vec2 operator()(const Vec2& p, Mat<2>& j) const {
      if (!only) return field.transform(p, j);
      j = only->jacobian(p);
      return only->transform(p);
    }
  };

  // Two passes over blocks of pixels: first every T_all (and Jacobian), then
  // every sample. Apart, each loop keeps more of its work in flight (the
  // transform's division, the sample's loads) than one loop doing both: a
  // third less time for bilinear.
  void warp_span(const DeflectorField2& field, const Span& s, int y) {
    const SpanTransform transform{field, s.only >= 0 ? &field.deflectors()[static_cast<std::size_t>(s.only)] : nullptr};
    constexpr int kBlock = 64;
    Vec2 q[kBlock];
    Mat<2> jacobian[kBlock];
    const bool supersampling = options_.filter == Filter::Supersample;
    const int c = sampler_.channels();
    Acc acc[kMaxChannels];
    for (int x0 = s.x0; x0 < s.x1; x0 += kBlock) {
      const int n = std::min(kBlock, s.x1 - x0);
      for (int k = 0; k < n; ++k) {
        const Vec2 p{{x0 + k + 0.5, y + 0.5}};
        q[k] = supersampling ? transform(p, jacobian[k]) : transform(p);
      }
      T* dst = out_.pixel<T>(x0, y);
      const T* src = in_.pixel<T>(x0, y);
      for (int k = 0; k < n; ++k, dst += c, src += c) {
        const Vec2 p{{x0 + k + 0.5, y + 0.5}};
        if (q[k] == p) {  // not moved: the pixel itself, exactly (also for inf and NaN)
          std::copy(src, src + c, dst);
          continue;
        }
        if (options_.filter == Filter::Bilinear) {
          sampler_.bilinear(q[k][0] - 0.5, q[k][1] - 0.5, dst);
          continue;
        }
        std::fill(acc, acc + c, Acc(0));
        if (supersampling)
          supersample(transform, p, q[k], jacobian[k], acc);
        else
          sampler_.add_bicubic(q[k][0] - 0.5, q[k][1] - 0.5, acc);
        store(acc, dst);
      }
    }
  }

  // A box filter over the output pixel, as an nx x ny grid of bilinear
  // samples each mapped through T_all exactly; where the warp does not shrink
  // (nx = ny = 1) this is plain bilinear at T_all(p).
  void supersample(const SpanTransform& transform, const Vec2& p, const Vec2& q, const Mat<2>& j,
                   Acc* acc) const {
    const int nx = samples_along(std::hypot(j(0, 0), j(1, 0)));
    const int ny = samples_along(std::hypot(j(0, 1), j(1, 1)));
    if (nx == 1 && ny == 1) {
      sampler_.add_bilinear(q[0] - 0.5, q[1] - 0.5, Acc(1), acc);
      return;
    }
    const Acc weight = Acc(1) / static_cast<Acc>(nx * ny);
    for (int b = 0; b < ny; ++b)
      for (int a = 0; a < nx; ++a) {
        const Vec2 sp{{p[0] + (a + 0.5) / nx - 0.5, p[1] + (b + 0.5) / ny - 0.5}};
        const Vec2 sq = transform(sp);
        sampler_.add_bilinear(sq[0] - 0.5, sq[1] - 0.5, weight, acc);
      }
  }

  const PixelBuffer& in_;
  PixelBuffer& out_;
  WarpOptions options_;
  Sampler<T, kChannels> sampler_;
};

// Runs body(band) for every band; in order, with waits and progress, when streaming.
template <typename Body>
bool run_bands(const std::vector<Band>& bands, RowProgress* input_ready, RowProgress* output_done,
               Body&& body) {
  if (!input_ready && !output_done) {
    tbb::parallel_for(std::size_t{0}, bands.size(), [&](std::size_t b) { body(bands[b]); });
    return true;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::vector<char> done(bands.size(), 0);
  std::size_t prefix = 0;  // bands [0, prefix) are finished
  const int workers = tbb::this_task_arena::max_concurrency();
  try {
    // Each worker pulls the next band; a band whose input is not decoded yet
    // blocks its worker on the reader's progress, never on another band.
    tbb::parallel_for(0, workers, [&](int) {
      for (;;) {
        const std::size_t b = next++;
        if (b >= bands.size() || failed) return;
        if (input_ready && !input_ready->wait_for(bands[b].rows_needed)) {
          failed = true;
          return;
        }
        body(bands[b]);
        std::lock_guard lock(mutex);
        done[b] = 1;
        while (prefix < bands.size() && done[prefix]) ++prefix;
        if (output_done && prefix > 0) output_done->publish(bands[prefix - 1].y1);
      }
    });
  } catch (...) {
    if (output_done) output_done->fail();
    throw;
  }
  if (failed && output_done) output_done->fail();
  return !failed;
}

template <typename T, int kChannels>
bool warp_typed(const PixelBuffer& in, PixelBuffer& out, const DeflectorField2& field, const WarpOptions& options,
                RowProgress* input_ready, RowProgress* output_done) {
  const std::vector<Band> bands = plan_bands(field, in.width(), in.height(), options);
  return run_bands(bands, input_ready, output_done, [&](const Band& band) {
    BandWarper<T, kChannels>(in, out, options).run(band);
  });
}

template <typename T>
bool warp_channels(const PixelBuffer& in, PixelBuffer& out, const DeflectorField2& field,
                   const WarpOptions& options, RowProgress* input_ready, RowProgress* output_done) {
  switch (in.channels()) {
    case 1: return warp_typed<T, 1>(in, out, field, options, input_ready, output_done);
    case 2: return warp_typed<T, 2>(in, out, field, options, input_ready, output_done);
    case 3: return warp_typed<T, 3>(in, out, field, options, input_ready, output_done);
    case 4: return warp_typed<T, 4>(in, out, field, options, input_ready, output_done);
    default: return warp_typed<T, 0>(in, out, field, options, input_ready, output_done);
  }
}

}  // namespace

bool warp_image(const PixelBuffer& in, PixelBuffer& out, const DeflectorField2& field, const WarpOptions& options,
                RowProgress* input_ready, RowProgress* output_done) {
  if (!(in.layout() == out.layout())) throw std::invalid_argument("warp_image: output layout differs from input");
  if (in.channels() < 1 || in.channels() > kMaxChannels)
    throw std::invalid_argument("warp_image: unsupported channel count");
  if (in.width() == 0 || in.height() == 0) {
    if (output_done) output_done->publish(in.height());
    return true;
  }
  switch (in.layout().type) {
    case SampleType::U8: return warp_channels<std::uint8_t>(in, out, field, options, input_ready, output_done);
    case SampleType::U16: return warp_channels<std::uint16_t>(in, out, field, options, input_ready, output_done);
    case SampleType::F32: return warp_channels<float>(in, out, field, options, input_ready, output_done);
    case SampleType::F64: return warp_channels<double>(in, out, field, options, input_ready, output_done);
  }
  return false;
}

namespace {
template <typename T>
void append_alpha(const PixelBuffer& in, PixelBuffer& out) {
  const int c = in.channels();
  tbb::parallel_for(0, in.height(), [&](int y) {
    for (int x = 0; x < in.width(); ++x) {
      const T* s = in.pixel<T>(x, y);
      T* d = out.pixel<T>(x, y);
      std::copy(s, s + c, d);
      d[c] = static_cast<T>(SampleTraits<T>::kMax);
    }
  });
}
}  // namespace

PixelBuffer with_alpha(const PixelBuffer& in) {
  PixelLayout layout = in.layout();
  layout.channels += 1;
  PixelBuffer out(layout);
  switch (layout.type) {
    case SampleType::U8: append_alpha<std::uint8_t>(in, out); break;
    case SampleType::U16: append_alpha<std::uint16_t>(in, out); break;
    case SampleType::F32: append_alpha<float>(in, out); break;
    case SampleType::F64: append_alpha<double>(in, out); break;
  }
  return out;
}

}  // namespace deflect::warp
