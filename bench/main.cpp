// Entry point of deflect_bench; the benchmarks live in the other files here.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
