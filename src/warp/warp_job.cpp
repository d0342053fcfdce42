#include "warp/warp_job.h"

#include <fmt/format.h>

#include <exception>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "image/temporary_file.h"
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

// Renames every frame over its target, all or nothing: files the targets
// held are moved aside first and put back if any rename fails (a failed
// third frame used to delete the first two, with what they held before).
// Targets that are not files are refused before anything moves.
std::vector<std::filesystem::path> commit_all(std::vector<std::unique_ptr<FrameWriter>>& writers) {
  namespace fs = std::filesystem;
  const DeferredSignals renaming;  // a signal must not leave targets moved aside
  for (const auto& w : writers) {
    std::error_code ec;
    if (!replaceable_by_a_file(w->target()))
      throw InputError(fmt::format("{}: error: cannot replace it: it is not a file{}", w->target().string(),
                                   fs::is_directory(w->target(), ec) ? " but a folder" : ""));
  }
  std::vector<std::pair<fs::path, fs::path>> aside;  // target, where its old file waits
  std::vector<fs::path> written;
  const auto restore = [&] {
    std::error_code ec;
    for (const auto& p : written) fs::remove(p, ec);
    for (const auto& [target, backup] : aside) fs::rename(backup, target, ec);
  };
  try {
    for (const auto& w : writers) {
      std::error_code ec;
      if (!fs::exists(fs::symlink_status(w->target(), ec))) continue;
      const fs::path backup = temporary_sibling(w->target());
      fs::rename(w->target(), backup, ec);
      if (ec)
        throw InputError(fmt::format("{}: error: cannot replace the file ({})", w->target().string(), ec.message()));
      aside.emplace_back(w->target(), backup);
    }
    for (auto& w : writers) {
      w->commit();
      written.push_back(w->target());
    }
  } catch (...) {
    restore();
    throw;
  }
  for (const auto& [target, backup] : aside) {
    std::error_code ec;
    fs::remove(backup, ec);
  }
  return written;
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
  report.written = commit_all(writers);
  return report;
}

}  // namespace deflect::warp
