#pragma once
// How many rows of an image are ready, shared between the threads of one warp:
// the reader publishes decoded input rows, the warp publishes finished output
// rows, and the writer encodes them as they come. Decoding, warping and
// encoding so overlap instead of running one after the other.
#include <condition_variable>
#include <mutex>

namespace deflect::warp {

class RowProgress {
 public:
  RowProgress() = default;
  explicit RowProgress(int rows) : rows_(rows) {}

  // Rows only ever grow; a smaller count is ignored.
  void publish(int rows) {
    {
      std::lock_guard lock(mutex_);
      if (rows <= rows_) return;
      rows_ = rows;
    }
    changed_.notify_all();
  }
  // The producer gave up: every waiter wakes and learns it.
  void fail() {
    {
      std::lock_guard lock(mutex_);
      failed_ = true;
    }
    changed_.notify_all();
  }
  // Blocks until `rows` are ready; false if the producer failed first.
  bool wait_for(int rows) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return failed_ || rows_ >= rows; });
    return !failed_ && rows_ >= rows;
  }
  int rows() const {
    std::lock_guard lock(mutex_);
    return rows_;
  }
  bool failed() const {
    std::lock_guard lock(mutex_);
    return failed_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  int rows_ = 0;
  bool failed_ = false;
};

}  // namespace deflect::warp
