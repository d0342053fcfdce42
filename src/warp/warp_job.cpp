#include "warp/warp_job.h"

#include <fmt/format.h>

#include <exception>
#include <memory>
#include <thread>

#include "scene/json/input_error.h"
#include "warp/warp_engine.h"

namespace deflect::warp {
namespace {

// Joins a thread on every way out of a scope, so an exception cannot leave a
// running thread behind (std::terminate) or skip its error.
class Joiner {
 public:
  explicit Joiner(std::thread& t) : t_(t) {}
  ~Joiner() {
    if (t_.joinable()) t_.join();
  }

 private:
  std::thread& t_;
};

// Warps one frame while a second thread encodes its finished rows.
void warp_frame(const PixelBuffer& in, PixelBuffer& out, RowProgress& in_ready, const DeflectorField2& field,
                const WarpOptions& options, FrameWriter& writer) {
  RowProgress out_done;
  std::exception_ptr write_error;
  std::thread encoder([&] {
    try {
      writer.write(out, &out_done);
    } catch (...) {
      write_error = std::current_exception();
    }
  });
  bool warped = false;
  {
    Joiner join(encoder);
    try {
      warped = warp_image(in, out, field, options, &in_ready, &out_done);
    } catch (...) {
      out_done.fail();
      throw;
    }
  }
  // A failed input fails the warp, which fails the encoder: report the cause,
  // which the caller has (the reader's error), before the consequence.
  if (!warped) return;
  if (write_error) std::rethrow_exception(write_error);
}

}  // namespace

std::vector<std::filesystem::path> frame_paths(const std::filesystem::path& output, int frames) {
  std::vector<std::filesystem::path> paths;
  for (int k = 0; k < frames; ++k) {
    std::filesystem::path p = output;
    p.replace_filename(fmt::format("{}_{:04d}{}", output.stem().string(), k, output.extension().string()));
    paths.push_back(p);
  }
  return paths;
}

double frame_factor(int k, int n) { return n <= 1 ? 1.0 : static_cast<double>(k) / (n - 1); }

WarpReport run_warp_job(const WarpJob& job) {
  const auto format = output_format_for(job.output);
  if (!format) throw InputError(job.output.string() + ": error: unsupported output format");
  ImageReader reader(job.input, job.options.border == Border::Transparent, job.max_memory);
  check_channels_fit(*format, reader.layout().channels, job.output);

  PixelBuffer in(reader.layout());
  PixelBuffer out(reader.layout());
  RowProgress in_ready;
  std::exception_ptr read_error;
  std::thread decoder([&] {
    try {
      reader.read(in, &in_ready);
    } catch (...) {
      read_error = std::current_exception();
    }
  });
  std::vector<std::unique_ptr<FrameWriter>> writers;
  {
    Joiner join(decoder);
    try {
      const std::vector<std::filesystem::path> targets =
          job.frames > 0 ? frame_paths(job.output, job.frames) : std::vector{job.output};
      const int n = static_cast<int>(targets.size());
      for (int k = 0; k < n; ++k) {
        const DeflectorField2 field = scaled_field(job.deflectors, frame_factor(k, n));
        WriteSettings settings = job.write;
        if (job.frames > 0)
          settings.metadata.emplace_back("deflect:frame",
                                         fmt::format("{} of {}, gravity x {}", k, n, frame_factor(k, n)));
        auto writer = std::make_unique<FrameWriter>(*format, targets[static_cast<std::size_t>(k)], reader, settings);
        warp_frame(in, out, in_ready, field, job.options, *writer);
        if (in_ready.failed()) break;  // the decoder's error is thrown below
        writers.push_back(std::move(writer));
      }
    } catch (...) {
      in_ready.fail();  // stops nothing that is running, but keeps waiters from blocking
      throw;
    }
  }
  if (read_error) std::rethrow_exception(read_error);

  // Everything is written: now rename, all or nothing.
  WarpReport report{reader.layout(), reader.alpha_added(), {}};
  try {
    for (auto& w : writers) {
      w->commit();
      report.written.push_back(w->target());
    }
  } catch (...) {
    for (const auto& p : report.written) {
      std::error_code ec;
      std::filesystem::remove(p, ec);
    }
    throw;
  }
  return report;
}

}  // namespace deflect::warp
