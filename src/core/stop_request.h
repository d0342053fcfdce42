#pragma once
// A request to stop long work, set from a signal handler (render/interrupt.h
// installs them) and polled by loops that can run long: the renderer between
// samples, and the flattening of one curved ray, which through tens of
// thousands of fields along it can take minutes by itself.
namespace deflect {

// Async-signal-safe: one lock-free atomic store.
void request_stop(int signal);
// The signal of the request, or 0 when none is pending.
int stop_signal();
inline bool stop_requested() { return stop_signal() != 0; }
void clear_stop_request();

}  // namespace deflect
