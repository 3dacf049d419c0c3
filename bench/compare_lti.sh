#!/usr/bin/env bash
# Times the LTI benchmarks of issue 2 in quadlab, GNU Octave (control package) and scipy on this
# machine, in one run:
#   * ZOH c2d of a 16-state, 4-input continuous system (Ts = 0.01 s)
#   * lsim of a 16-state, 6-input, 6-output continuous system over 20,001 samples (ZOH hold,
#     t = 0:1e-3:20 s, a sine per input)
# The systems are random stable systems of these sizes (A = R − (max Re λ(R) + 1)·I, R uniform in
# [−1, 1]); each tool draws its own, the cost does not depend on the values.
#   bench/compare_lti.sh [BUILD_DIR]      (default build/release)
# Reports CPU time per operation (quadlab: Google Benchmark cpu_time; Octave: cputime; scipy:
# time.process_time), so that other load on the shared machine affects the numbers less.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build/release}
bench="$build/bench/lti_bench"
[[ -x "$bench" ]] || { echo "compare_lti.sh: $bench not found (build the lti_bench target)" >&2; exit 2; }

echo "load average: $(cut -d" " -f1-3 /proc/loadavg) on $(nproc) cores"
echo "== quadlab ($bench)"
"$bench" --benchmark_filter='BM_C2dZoh_16x4|BM_LsimZoh_16x6_20001|BM_LsimFoh_16x6_20001' \
  --benchmark_min_time=1 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>/dev/null |
  awk '/_median/ {printf "  %-34s cpu %s %s\n", $1, $4, $5}'

if command -v octave-cli >/dev/null; then
  echo "== GNU Octave $(octave-cli --version | head -1 | awk '{print $NF}')"
  octave-cli --no-gui --eval '
    pkg load control; v = ver("control"); printf("  control %s\n", v.Version);
    rand("seed", 1);
    A = 2*rand(16) - 1; A = A - (max(real(eig(A))) + 1)*eye(16);
    sys = ss(A, 2*rand(16,4) - 1, 2*rand(4,16) - 1, zeros(4,4));
    c2d(sys, 0.01, "zoh");
    n = 2000; t0 = cputime; for i = 1:n, d = c2d(sys, 0.01, "zoh"); end
    printf("  c2d zoh 16x4                       cpu %.1f us\n", (cputime - t0)/n*1e6);
    A = 2*rand(16) - 1; A = A - (max(real(eig(A))) + 1)*eye(16);
    sys = ss(A, 2*rand(16,6) - 1, 2*rand(6,16) - 1, zeros(6,6));
    t = transpose(0:1e-3:20); u = sin(t * (1:6));
    y = lsim(sys, u, t);  % warm-up (with an output: no plot)
    n = 10; t0 = cputime; for i = 1:n, y = lsim(sys, u, t); end
    printf("  lsim 16x6, 20001 samples           cpu %.1f ms\n", (cputime - t0)/n*1e3);
  ' 2>&1 | grep -v "execution_exception"
fi

if /usr/bin/python3 -c 'import scipy' 2>/dev/null; then
  echo "== scipy $(/usr/bin/python3 -c 'import scipy; print(scipy.__version__)')"
  /usr/bin/python3 - <<'PY'
import time
import numpy as np
from scipy import signal
rng = np.random.default_rng(1)
def stable(nx, nu, ny):
    A = rng.uniform(-1, 1, (nx, nx))
    A -= (np.linalg.eigvals(A).real.max() + 1) * np.eye(nx)
    return A, rng.uniform(-1, 1, (nx, nu)), rng.uniform(-1, 1, (ny, nx)), np.zeros((ny, nu))
def cpu(f, n):
    f()
    t0 = time.process_time()
    for _ in range(n):
        f()
    return (time.process_time() - t0) / n
s = stable(16, 4, 4)
print("  cont2discrete zoh 16x4             cpu %.1f us" % (cpu(lambda: signal.cont2discrete(s, 0.01, "zoh"), 5000) * 1e6))
s = stable(16, 6, 6)
t = np.arange(20001) * 1e-3
u = np.sin(np.outer(t, np.arange(1, 7)))
print("  signal.lsim 16x6, 20001 samples    cpu %.1f ms" % (cpu(lambda: signal.lsim(s, u, t), 10) * 1e3))
PY
fi
