#!/usr/bin/python3
"""Issue 10: the issue-8 sim6dof workload from Python — through the quadlab bindings
(quadlab.Sim6dof, the C++ fast engine) against a numpy RK4 of the same workload (the same
parameters and gain object, python/numpy_sim6dof.py) in the same process; checks that both end in
the same 16-entry loop state and prints the speed ratio.

    PYTHONPATH=build/<dir>/python /usr/bin/python3 python/bench_sim6dof.py [--steps N] [--min-time S]

numpy runs the full run once (20,000 steps, about 2 s); the bindings repeat the identical run until
--min-time seconds have passed, as `quadlab bench sim6dof` does.
"""
import argparse
import os
import platform
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
import numpy_sim6dof  # noqa: E402  (beside this script)
# python/quadlab/ (the sources, without the extension) must not shadow the built package.
sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != HERE]
import quadlab  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--min-time", type=float, default=1.0)
    args = ap.parse_args()

    w = quadlab.issue8_workload()
    w.steps = args.steps
    sim = quadlab.Sim6dof(w)
    final = sim.run()  # warm-up and the answer
    repeats, t0 = 0, time.perf_counter()
    while True:
        s = sim.run()
        repeats += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= args.min_time:
            break
    assert np.array_equal(s, final)
    q_sps = args.steps * repeats / elapsed
    # One call of a single step: the per-call overhead of the bindings.
    one, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < 0.2:
        sim.run(steps=1)
        one += 1
    call_us = (time.perf_counter() - t0) / one * 1e6

    t0 = time.perf_counter()
    ref = numpy_sim6dof.simulate(w)
    n_sps = args.steps / (time.perf_counter() - t0)
    diff = float(np.max(np.abs(ref - final)))

    print(f"python {platform.python_version()}, numpy {np.__version__}, quadlab {quadlab.__version__}")
    print(f"final state (bindings, {args.steps} steps): " + " ".join(f"{v:.10g}" for v in final))
    print(f"{'implementation':32s} {'steps/s':>14s} {'ratio':>10s}")
    print(f"{'quadlab bindings (Sim6dof.run)':32s} {q_sps:14.0f} {q_sps / n_sps:10.1f}")
    print(f"{'numpy RK4 (same workload)':32s} {n_sps:14.0f} {1.0:10.1f}")
    print(f"per-call overhead of Sim6dof.run(steps=1): {call_us:.2f} µs")
    ok = diff < 1e-8
    print(f"max |Δ final state| = {diff:.3g}; same final state (< 1e-8): {'yes' if ok else 'NO'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
