#include "core/signal_cleanup.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>

namespace deflect {

// The handler may only read memory that no thread frees, moves or rewrites
// under it, so entries form a list that only grows (reachable from `head` for
// as long as the process runs) and are never reused: a path is copied in
// before its entry is marked live, and a released entry only turns dead.
struct detail::SignalCleanupEntry {
  enum : int { kLive = 1, kDead = 2 };
  std::atomic<int> state{kLive};
  char* path = nullptr;
  SignalCleanupEntry* next = nullptr;
};

namespace {

using Entry = detail::SignalCleanupEntry;
std::atomic<Entry*> head{nullptr};
// While outputs are being renamed into place (DeferredSignals), a signal only
// records itself here; the last one to finish acts on it.
std::atomic<int> renaming{0}, pending{0};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<void*>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

[[noreturn]] void remove_and_exit(int signal) {
  for (Entry* e = head.load(std::memory_order_acquire); e; e = e->next)
    if (e->state.load(std::memory_order_acquire) == Entry::kLive) ::unlink(e->path);
  static const char message[] = "deflect: interrupted; no output written\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
  ::_exit(128 + signal);
}

extern "C" void on_signal(int signal) {
  if (renaming.load(std::memory_order_acquire) > 0) {
    pending.store(signal, std::memory_order_release);
    return;
  }
  remove_and_exit(signal);
}

void install(int signal) {
  struct sigaction old {};
  // A signal the parent told us to ignore stays ignored: a shell starts
  // `cmd &` with SIGINT ignored, so a Ctrl-C for the foreground job spares it.
  if (sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) return;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(signal, &action, nullptr);
}

}  // namespace

RemovedOnSignal::RemovedOnSignal(const std::filesystem::path& path) : entry_(new Entry) {
  const std::string& text = path.native();
  entry_->path = new char[text.size() + 1];
  std::memcpy(entry_->path, text.c_str(), text.size() + 1);
  entry_->next = head.load(std::memory_order_relaxed);
  while (!head.compare_exchange_weak(entry_->next, entry_, std::memory_order_release)) {
  }
}

RemovedOnSignal::~RemovedOnSignal() { entry_->state.store(Entry::kDead, std::memory_order_release); }

DeferredSignals::DeferredSignals() { renaming.fetch_add(1, std::memory_order_acq_rel); }

DeferredSignals::~DeferredSignals() {
  if (renaming.fetch_sub(1, std::memory_order_acq_rel) == 1)
    if (const int signal = pending.exchange(0, std::memory_order_acq_rel)) remove_and_exit(signal);
}

void install_cleanup_on_signal() {
  install(SIGHUP);  // a closed terminal or a dropped ssh session
  install(SIGINT);
  install(SIGTERM);  // last: tests wait for this one's handler as the sign that all are in
}

}  // namespace deflect
