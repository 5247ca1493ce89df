// The main() of every rcnav benchmark: Google Benchmark's flags, plus
// --rcnav_threads=N to set rcnav's thread count (default: all hardware threads).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string_view>

#include "rcnav/kernels/threading.hpp"

int main(int argc, char** argv) {
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.starts_with("--rcnav_threads="))
      rcnav::set_thread_count(std::atoi(argv[i] + 16));
    else
      argv[kept++] = argv[i];
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
