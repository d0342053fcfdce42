#pragma once
// Files that must not outlive an interrupted run. A command that writes
// (bake, voxelize, warp) can be stopped by Ctrl-C or SIGTERM at any point,
// deep inside a library that never polls for it; its temporary outputs are
// registered here, and the handler that install_cleanup_on_signal() sets
// removes them and ends the process with 128 + the signal. The render command
// replaces that handler with its own (render/interrupt.h), which stops between
// tiles so a partial image can be kept.
#include <filesystem>

namespace deflect {

namespace detail {
struct SignalCleanupEntry;  // signal_cleanup.cpp
}

// While it lives, the path is removed if SIGINT, SIGTERM or SIGHUP ends the process.
class RemovedOnSignal {
 public:
  explicit RemovedOnSignal(const std::filesystem::path& path);
  ~RemovedOnSignal();
  RemovedOnSignal(const RemovedOnSignal&) = delete;
  RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;

 private:
  detail::SignalCleanupEntry* entry_;
};

// While one lives, SIGINT, SIGTERM and SIGHUP wait: around the renames that put
// finished outputs in place (and move earlier files aside), which a signal
// must not cut in half. When the last one ends, a signal that came meanwhile
// takes effect (removing what is still temporary, exiting).
class DeferredSignals {
 public:
  DeferredSignals();
  ~DeferredSignals();
  DeferredSignals(const DeferredSignals&) = delete;
  DeferredSignals& operator=(const DeferredSignals&) = delete;
};

// Handlers for SIGINT, SIGTERM and SIGHUP that remove every registered path, say so on
// standard error and _exit(128 + signal), as render's stop does. A signal the
// process inherited as ignored stays ignored.
void install_cleanup_on_signal();

}  // namespace deflect
