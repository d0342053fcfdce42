// One libFuzzer binary per target: the build compiles this file once for each,
// with DEFLECT_FUZZ_TARGET naming the entry (fuzz/entries/targets.cpp).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>
#include <string_view>

#include "entries/fuzz_entry.h"

#ifndef DEFLECT_FUZZ_TARGET
#error "DEFLECT_FUZZ_TARGET names the target to build"
#endif

namespace {

deflect::fuzz::Entry entry() {
  for (const auto& t : deflect::fuzz::targets())
    if (t.name == std::string_view(DEFLECT_FUZZ_TARGET)) return t.entry;
  std::fprintf(stderr, "no fuzz target named %s\n", DEFLECT_FUZZ_TARGET);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const deflect::fuzz::Entry run = entry();
  try {
    (void)run({data, size});
  } catch (const std::exception& e) {
    // Not the reader's own error: an internal failure, which the user would
    // see as "deflect: error: ..." without a location. Abort so libFuzzer
    // keeps the input.
    std::fprintf(stderr, "uncaught %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}
