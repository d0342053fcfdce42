#include "core/signal_cleanup.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>

namespace deflect {

// The handler may only read memory that no thread frees or moves under it, so
// entries form a list that only grows (reachable from `head` for as long as
// the process runs): a released entry is reused, never freed. A path is
// copied in before its entry is marked live. As many entries exist as paths
// were ever registered at once (an animation's frames wait together).
struct detail::SignalCleanupEntry {
  enum : int { kFree = 0, kFilling = 1, kLive = 2 };
  std::atomic<int> state{kFilling};
  std::size_t capacity = 0;
  char* path = nullptr;
  SignalCleanupEntry* next = nullptr;
};

namespace {

using Entry = detail::SignalCleanupEntry;
std::atomic<Entry*> head{nullptr};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<void*>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void remove_and_exit(int signal) {
  for (Entry* e = head.load(std::memory_order_acquire); e; e = e->next)
    if (e->state.load(std::memory_order_acquire) == Entry::kLive) ::unlink(e->path);
  static const char message[] = "deflect: interrupted; no output written\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
  ::_exit(128 + signal);
}

}  // namespace

RemovedOnSignal::RemovedOnSignal(const std::filesystem::path& path) : entry_(nullptr) {
  const std::string& text = path.native();
  for (Entry* e = head.load(std::memory_order_acquire); e && !entry_; e = e->next) {
    int expected = Entry::kFree;
    if (e->capacity > text.size() && e->state.compare_exchange_strong(expected, Entry::kFilling)) entry_ = e;
  }
  if (!entry_) {
    entry_ = new Entry;
    entry_->capacity = std::max<std::size_t>(256, text.size() + 1);
    entry_->path = new char[entry_->capacity];
    entry_->next = head.load(std::memory_order_relaxed);
    std::memcpy(entry_->path, text.c_str(), text.size() + 1);
    entry_->state.store(Entry::kLive, std::memory_order_release);
    while (!head.compare_exchange_weak(entry_->next, entry_, std::memory_order_release)) {
    }
    return;
  }
  std::memcpy(entry_->path, text.c_str(), text.size() + 1);
  entry_->state.store(Entry::kLive, std::memory_order_release);
}

RemovedOnSignal::~RemovedOnSignal() { entry_->state.store(Entry::kFree, std::memory_order_release); }

void install_cleanup_on_signal() {
  struct sigaction action {};
  action.sa_handler = remove_and_exit;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace deflect
