#include "render/interrupt.h"

#include <atomic>
#include <csignal>

namespace deflect {
namespace {

std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free atomic");

extern "C" void record_signal(int signal) { received.store(signal, std::memory_order_relaxed); }

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGHUP, SIGINT, SIGTERM}) {  // SIGTERM last: tests wait for it
    // An ignored signal stays ignored (`cmd &` in a script: Ctrl-C is for the
    // foreground job). The cleanup handler main() set is not "ignored".
    struct sigaction old {};
    if (sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(signal, &action, nullptr);
  }
}

int interrupt_signal() { return received.load(std::memory_order_relaxed); }
bool interrupted() { return interrupt_signal() != 0; }
void clear_interrupt() { received.store(0, std::memory_order_relaxed); }

}  // namespace deflect
