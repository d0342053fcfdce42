#pragma once
// Ctrl-C and SIGTERM during long work: the handler only records the signal;
// the render loop polls it between tiles and stops within a fraction of a second,
// so the command can remove its temporary file and exit 128 + signal.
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
// The signal received since installation, or 0.
int interrupt_signal();
bool interrupted();

}  // namespace deflect
