// Benchmarks of the design module. Run: build/release/bench/design_bench
// The plant is the deterministic one of bench/compare_design.sh (which times Octave's lqr and
// scipy's solve_continuous_are on the same matrices in the same run):
//   A(i, j) = 0.5·sin(0.9·(i+1)(j+1) + 0.3·i), B(i, k) = cos(0.7·(i+1)(k+1) + 0.2·k)
//   (0-based i, j, k), Q = I₁₆, R = I₄: full rank, controllable, three unstable modes.
#include <benchmark/benchmark.h>

#include <cmath>

#include "quadlab/design/lqr.h"
#include "quadlab/design/pole_placement.h"
#include "quadlab/design/riccati.h"

namespace {

using quadlab::Matrix;

struct Plant {
  Matrix A, B, Q, R;
};

Plant plant(int n, int m) {
  Plant p{Matrix(n, n), Matrix(n, m), Matrix::Identity(n, n), Matrix::Identity(m, m)};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) p.A(i, j) = 0.5 * std::sin(0.9 * (i + 1) * (j + 1) + 0.3 * i);
    for (int k = 0; k < m; ++k) p.B(i, k) = std::cos(0.7 * (i + 1) * (k + 1) + 0.2 * k);
  }
  return p;
}

// The full user-facing call: validation, staircase controllability analysis, Schur CARE with
// Newton refinement, gain, closed-loop poles and residual.
void BM_Lqr16x4(benchmark::State& state) {
  const Plant p = plant(16, 4);
  for (auto _ : state) {
    auto r = quadlab::design::lqr(p.A, p.B, p.Q, p.R);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Lqr16x4)->Unit(benchmark::kMicrosecond);

// The Riccati solver alone (what scipy's solve_continuous_are does).
void BM_Care16x4(benchmark::State& state) {
  const Plant p = plant(16, 4);
  for (auto _ : state) {
    auto r = quadlab::design::solve_care(p.A, p.B, p.Q, p.R, Matrix(0, 0));
    benchmark::DoNotOptimize(r.X.data());
  }
}
BENCHMARK(BM_Care16x4)->Unit(benchmark::kMicrosecond);

void BM_Dlqr16x4(benchmark::State& state) {
  Plant p = plant(16, 4);
  p.A *= 0.3;  // spectral radius near 1
  for (auto _ : state) {
    auto r = quadlab::design::dlqr(p.A, p.B, p.Q, p.R);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Dlqr16x4)->Unit(benchmark::kMicrosecond);

void BM_Place16x4(benchmark::State& state) {
  const Plant p = plant(16, 4);
  quadlab::ComplexVector poles(16);
  for (int i = 0; i < 16; ++i) poles(i) = -1.0 - 0.5 * i;
  for (auto _ : state) {
    auto r = quadlab::design::place(p.A, p.B, poles);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Place16x4)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
