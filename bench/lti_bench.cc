// Benchmarks of the LTI core. Run: build/release/bench/lti_bench
#include <benchmark/benchmark.h>

#include "quadlab/lti/analysis.h"

namespace {

quadlab::Matrix random_matrix(int r, int c, unsigned seed) {
  std::srand(seed);
  return quadlab::Matrix::Random(r, c);
}

void BM_Poles16(benchmark::State& state) {
  const quadlab::Matrix A = random_matrix(16, 16, 1);
  for (auto _ : state) benchmark::DoNotOptimize(quadlab::lti::sorted_eigenvalues(A));
}
BENCHMARK(BM_Poles16);

}  // namespace

BENCHMARK_MAIN();
