#include "render/interrupt.h"

#include <csignal>

#include "core/stop_request.h"

namespace deflect {
namespace {

extern "C" void record_signal(int signal) { request_stop(signal); }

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

int interrupt_signal() { return stop_signal(); }
bool interrupted() { return stop_requested(); }
void clear_interrupt() { clear_stop_request(); }

}  // namespace deflect
