#pragma once
// Ctrl-C, SIGTERM and SIGHUP during long work: the handler only records the
// signal (core/stop_request.h); the render loop polls it before every sample,
// the flattening of a curved ray cuts the samples in flight short, and the
// render stops without finishing their pixels, so the command can remove its
// temporary file and exit 128 + signal. A program using the library installs the handlers itself
// (without them a signal does what it does by default), and clears a
// recorded signal before rendering again.
#include <stdexcept>

namespace deflect {

// Thrown by long operations that stopped because a signal arrived.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal) : std::runtime_error("interrupted"), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

// Installs handlers for SIGINT, SIGTERM and SIGHUP (idempotent).
void install_interrupt_handlers();
// The signal received since installation (or the last clear_interrupt), or 0.
int interrupt_signal();
bool interrupted();
// Forgets the recorded signal: until then every render stops at once.
void clear_interrupt();

}  // namespace deflect
