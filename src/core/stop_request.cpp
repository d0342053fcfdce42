#include "core/stop_request.h"

#include <atomic>

namespace deflect {
namespace {

std::atomic<int> requested{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler needs a lock-free atomic");

}  // namespace

void request_stop(int signal) { requested.store(signal, std::memory_order_relaxed); }
int stop_signal() { return requested.load(std::memory_order_relaxed); }
void clear_stop_request() { requested.store(0, std::memory_order_relaxed); }

}  // namespace deflect
