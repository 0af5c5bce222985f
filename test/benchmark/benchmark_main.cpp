// The one main() of sca_benchmarks; every other test/benchmark/*.cpp only registers benchmarks.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
