// Benchmarks of the design module. Run: build/release/bench/design_bench
// LQR/CARE baseline vs. new algorithm in one run:
//   build/release/bench/design_bench --benchmark_filter='16x4' --benchmark_repetitions=5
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

// The previous CARE algorithm, kept callable as the baseline of the same run: ordered complex
// Schur form of the Hamiltonian, Newton refinement down to rounding level (4ε).
quadlab::design::RiccatiOptions baseline_riccati() {
  quadlab::design::RiccatiOptions o;
  o.care_method = quadlab::design::CareMethod::kSchur;
  o.refinement_threshold = 0.0;
  return o;
}

// The full user-facing call: validation, staircase controllability analysis, CARE (default:
// sign function, refinement only above the residual threshold), gain, closed-loop poles and
// residual.
void BM_Lqr16x4(benchmark::State& state) {
  const Plant p = plant(16, 4);
  for (auto _ : state) {
    auto r = quadlab::design::lqr(p.A, p.B, p.Q, p.R);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Lqr16x4)->Unit(benchmark::kMicrosecond);

// Same call with the baseline CARE algorithm.
void BM_Lqr16x4_BaselineSchur(benchmark::State& state) {
  const Plant p = plant(16, 4);
  quadlab::design::LqrOptions o;
  o.riccati = baseline_riccati();
  for (auto _ : state) {
    auto r = quadlab::design::lqr(p.A, p.B, p.Q, p.R, Matrix(0, 0), o);
    benchmark::DoNotOptimize(r.K.data());
  }
}
BENCHMARK(BM_Lqr16x4_BaselineSchur)->Unit(benchmark::kMicrosecond);

// The Riccati solver alone (what scipy's solve_continuous_are does), default options.
void BM_Care16x4(benchmark::State& state) {
  const Plant p = plant(16, 4);
  for (auto _ : state) {
    auto r = quadlab::design::solve_care(p.A, p.B, p.Q, p.R, Matrix(0, 0));
    benchmark::DoNotOptimize(r.X.data());
  }
}
BENCHMARK(BM_Care16x4)->Unit(benchmark::kMicrosecond);

// The Riccati solver alone, baseline algorithm.
void BM_Care16x4_BaselineSchur(benchmark::State& state) {
  const Plant p = plant(16, 4);
  const auto o = baseline_riccati();
  for (auto _ : state) {
    auto r = quadlab::design::solve_care(p.A, p.B, p.Q, p.R, Matrix(0, 0), o);
    benchmark::DoNotOptimize(r.X.data());
  }
}
BENCHMARK(BM_Care16x4_BaselineSchur)->Unit(benchmark::kMicrosecond);

// Schur method with the default refinement threshold (isolates the algorithm from the skipped
// refinement step).
void BM_Care16x4_SchurThreshold(benchmark::State& state) {
  const Plant p = plant(16, 4);
  quadlab::design::RiccatiOptions o;
  o.care_method = quadlab::design::CareMethod::kSchur;
  for (auto _ : state) {
    auto r = quadlab::design::solve_care(p.A, p.B, p.Q, p.R, Matrix(0, 0), o);
    benchmark::DoNotOptimize(r.X.data());
  }
}
BENCHMARK(BM_Care16x4_SchurThreshold)->Unit(benchmark::kMicrosecond);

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
