// Benchmarks of the LTI core. Run: build/release/bench/lti_bench
// The systems are the same as in bench/compare_lti.sh (Octave and scipy timings of the same
// operations): seeded random stable systems, see make_stable().
#include <benchmark/benchmark.h>

#include <random>

#include "quadlab/lti/analysis.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/response.h"

namespace {

using quadlab::Matrix;
using quadlab::Vector;
using quadlab::lti::StateSpace;

quadlab::Matrix random_matrix(int r, int c, unsigned seed) {
  std::srand(seed);
  return quadlab::Matrix::Random(r, c);
}

// A stable nx-state system: A = R − (max Re λ(R) + 1)·I with R uniform in [−1, 1].
StateSpace make_stable(int nx, int nu, int ny, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto rnd = [&](int r, int c) {
    Matrix M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = U(gen);
    return M;
  };
  Matrix A = rnd(nx, nx);
  const double shift = quadlab::lti::sorted_eigenvalues(A).real().maxCoeff() + 1.0;
  A -= shift * Matrix::Identity(nx, nx);
  return StateSpace(A, rnd(nx, nu), rnd(ny, nx), Matrix::Zero(ny, nu));
}

void BM_Poles16(benchmark::State& state) {
  const quadlab::Matrix A = random_matrix(16, 16, 1);
  for (auto _ : state) benchmark::DoNotOptimize(quadlab::lti::sorted_eigenvalues(A));
}
BENCHMARK(BM_Poles16);

// Target (issue 2): ≤ 10 µs for 16 states, 4 inputs.
void BM_C2dZoh_16x4(benchmark::State& state) {
  const StateSpace sys = make_stable(16, 4, 4, 42);
  for (auto _ : state) {
    benchmark::DoNotOptimize(quadlab::lti::c2d(sys, 0.01, quadlab::lti::Discretization::kZoh));
  }
}
BENCHMARK(BM_C2dZoh_16x4)->Unit(benchmark::kMicrosecond);

void BM_C2dTustin_16x4(benchmark::State& state) {
  const StateSpace sys = make_stable(16, 4, 4, 42);
  for (auto _ : state) {
    benchmark::DoNotOptimize(quadlab::lti::c2d(sys, 0.01, quadlab::lti::Discretization::kTustin));
  }
}
BENCHMARK(BM_C2dTustin_16x4)->Unit(benchmark::kMicrosecond);

void BM_Expm_20(benchmark::State& state) {
  const Matrix M = make_stable(20, 1, 1, 7).A() * 0.05;
  for (auto _ : state) benchmark::DoNotOptimize(quadlab::lti::expm(M));
}
BENCHMARK(BM_Expm_20)->Unit(benchmark::kMicrosecond);

// Target (issue 2): ≤ 2 ms for 16 states, 6 inputs, 20,001 samples (continuous, ZOH hold).
// Input: a sine per channel on t = 0 : 1e-3 : 20 s; 6 outputs.
void lsim_bench(benchmark::State& state, quadlab::lti::InputHold hold) {
  const StateSpace sys = make_stable(16, 6, 6, 43);
  const Eigen::Index N = 20001;
  const Vector t = Vector::LinSpaced(N, 0.0, 20.0);
  Matrix u(6, N);
  for (int i = 0; i < 6; ++i) u.row(i) = (t.array() * (i + 1.0)).sin().transpose();
  for (auto _ : state) {
    benchmark::DoNotOptimize(quadlab::lti::lsim(sys, u, t, {.hold = hold, .x0 = {}}));
  }
}
void BM_LsimZoh_16x6_20001(benchmark::State& state) {
  lsim_bench(state, quadlab::lti::InputHold::kZoh);
}
void BM_LsimFoh_16x6_20001(benchmark::State& state) {
  lsim_bench(state, quadlab::lti::InputHold::kFoh);
}
BENCHMARK(BM_LsimZoh_16x6_20001)->Unit(benchmark::kMillisecond);

// The same, reusing the output buffers between calls (no allocation, no first-touch page faults).
void BM_LsimZohReuse_16x6_20001(benchmark::State& state) {
  const StateSpace sys = make_stable(16, 6, 6, 43);
  const Eigen::Index N = 20001;
  const Vector t = Vector::LinSpaced(N, 0.0, 20.0);
  Matrix u(6, N);
  for (int i = 0; i < 6; ++i) u.row(i) = (t.array() * (i + 1.0)).sin().transpose();
  quadlab::lti::TimeResponse out;
  for (auto _ : state) {
    quadlab::lti::lsim(sys, u, t, {}, out);
    benchmark::DoNotOptimize(out.y.data());
  }
}
BENCHMARK(BM_LsimZohReuse_16x6_20001)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LsimFoh_16x6_20001)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
