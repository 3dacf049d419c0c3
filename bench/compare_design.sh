#!/usr/bin/env bash
# Times LQR of the 16-state, 4-input plant of bench/design_bench.cc in quadlab, Octave and scipy,
# in the same run (numbers for docs/PERFORMANCE.md, section "Controller design").
#   bench/compare_design.sh [path/to/design_bench]     (default build/release/bench/design_bench)
# Plant: A(i,j) = 0.5·sin(0.9·(i+1)(j+1) + 0.3·i), B(i,k) = cos(0.7·(i+1)(k+1) + 0.2·k),
# Q = I16, R = I4 (0-based i, j, k). Needs octave-cli with the control package and
# /usr/bin/python3 with scipy (scripts/install-deps.sh --golden).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bench="${1:-$here/../build/release/bench/design_bench}"

echo "== quadlab (Google Benchmark, min of 5 repetitions) =="
"$bench" --benchmark_filter='BM_(Lqr|Care)16x4' --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true 2>/dev/null | grep -E '_(min|median) ' || \
  "$bench" --benchmark_filter='BM_(Lqr|Care)16x4' --benchmark_repetitions=5 2>/dev/null | grep BM_

echo "== Octave $(octave-cli --version | head -1 | awk '{print $4}'), control package: lqr (SLICOT SB02OD) =="
octave-cli --no-gui --eval '
pkg load control
n = 16; m = 4; [I, J] = ndgrid(0:n-1, 0:n-1);
A = 0.5 * sin(0.9 * (I + 1) .* (J + 1) + 0.3 * I);
[I2, K2] = ndgrid(0:n-1, 0:m-1);
B = cos(0.7 * (I2 + 1) .* (K2 + 1) + 0.2 * K2);
Q = eye(n); R = eye(m);
K = lqr(A, B, Q, R);
best = inf;
for rep = 1:5
  N = 200; t = tic; for k = 1:N, K = lqr(A, B, Q, R); end; best = min(best, toc(t) / N);
end
printf("octave lqr: %.1f us per call (best of 5 x 200)\n", best * 1e6);
printf("octave K(1,1:3) = %.10g %.10g %.10g\n", K(1,1), K(1,2), K(1,3));
' 2>&1 | grep -E '^octave'

echo "== scipy: solve_continuous_are + K = R^-1 B^T S =="
/usr/bin/python3 - <<'PY'
import timeit, numpy as np, scipy, scipy.linalg as sl
n, m = 16, 4
I, J = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
A = 0.5 * np.sin(0.9 * (I + 1) * (J + 1) + 0.3 * I)
I2, K2 = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
B = np.cos(0.7 * (I2 + 1) * (K2 + 1) + 0.2 * K2)
Q, R = np.eye(n), np.eye(m)
def run():
    S = sl.solve_continuous_are(A, B, Q, R)
    return np.linalg.solve(R, B.T @ S)
K = run()
best = min(timeit.repeat(run, number=200, repeat=5)) / 200
print(f"scipy {scipy.__version__} solve_continuous_are: {best * 1e6:.1f} us per call (best of 5 x 200)")
print("scipy K[0,:3] =", " ".join(f"{v:.10g}" for v in K[0, :3]))
PY
