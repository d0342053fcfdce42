#include "render/progress.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace deflect {

bool ProgressBar::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::size_t total, bool enabled) : total_(total), enabled_(enabled) {
  if (!enabled_) return;
  drawer_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(200), [this] { return stop_; })) draw();
  });
}

ProgressBar::~ProgressBar() {
  if (!enabled_) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  drawer_.join();
  draw();
  std::fputc('\n', stderr);
}

void ProgressBar::draw() const {
  const std::size_t done = done_.load(std::memory_order_relaxed);
  const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  if (fraction > 0 && fraction < 1) {
    const double left = elapsed * (1 - fraction) / fraction;
    std::fprintf(stderr, "\r[%s] %5.1f%%  %.0fs left   ", bar.c_str(), 100 * fraction, left);
  } else {
    std::fprintf(stderr, "\r[%s] %5.1f%%  %.1fs        ", bar.c_str(), 100 * fraction, elapsed);
  }
  std::fflush(stderr);
}

}  // namespace deflect
