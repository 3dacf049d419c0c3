#!/usr/bin/python3
"""Issue 8, "comparison in one run": the 6-DOF closed-loop workload (sim/hover_lqi_loop.h) in
quadlab, in a numpy RK4 implementation and, where installed, in GNU Octave m-code and in
python-control; checks that all end in the same 16-state vector and prints the speed ratios.
python-control has no Debian 12 package and PyPI is not reachable from the project's machines, so
its row (simulate_python_control) has not been run there; the script says so and goes on.

    /usr/bin/python3 bench/compare_sim6dof.py [--quadlab build/release/bin/quadlab]
                                              [--octave-steps N] [--no-octave] [--batch N]
                                              [--python-control-steps N] [--no-python-control]

With --batch N (default 64; 0 to skip) it also times `quadlab bench sim6dof --batch N` (the batch
engine, N copies of the trajectory in SIMD lanes) and reports its trajectory-steps/s against numpy.
The machine's load average is printed before and after: the ratios are only as good as the
machine's quietness (all implementations run one after another in the same process tree).

The Python and Octave implementations are written independently of the C++ code: the hover
Jacobians are the analytic eq. 3.16 (with the gyroscopic terms), the LQR gain comes from scipy's
solve_continuous_are (Octave: its own lqr), the model is eq. 2.33 with small-angle kinematics.
Octave is slow (issue 8 measured about 3,600 steps/s), so by default it runs the first 5,000 steps
and its state is compared with quadlab's at that step (`quadlab bench sim6dof --steps 5000`).
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy
import scipy.linalg

G, M, IXX, IYY, IZZ, JR, OMEGA = 9.81, 1.03, 0.01683, 0.01683, 0.02834, 5e-5, 250.0
DT, STEPS = 1e-3, 20000


def augmented_model():
    A = np.zeros((16, 16))
    B = np.zeros((16, 4))
    for i in range(3):
        A[i, 3 + i] = 1.0  # ẋ = v
        A[6 + i, 9 + i] = 1.0  # small-angle kinematics
    A[3, 7] = -G  # v̇x = −g θ
    A[4, 6] = G  # v̇y = g φ
    h = JR * OMEGA
    A[9, 10] = -h / IXX
    A[10, 9] = h / IYY
    B[5, 0] = -1.0 / M
    B[9, 1] = 1.0 / IXX
    B[10, 2] = 1.0 / IYY
    B[11, 3] = 1.0 / IZZ
    A[12, 0] = A[13, 1] = A[14, 2] = A[15, 8] = 1.0  # ξ̇ = [x y z ψ] − reference
    return A, B


def lqr_gain():
    A, B = augmented_model()
    Q, R = np.eye(16), np.eye(4)
    S = scipy.linalg.solve_continuous_are(A, B, Q, R)
    return np.linalg.solve(R, B.T @ S)


U0 = np.array([M * G, 0.0, 0.0, 0.0])


def derivative(tau, z, u):
    """ṡ of the loop state (eq. 2.33 small-angle, z down, then ξ̇) at time tau under input u."""
    x, y, zz, vx, vy, vz, ph, th, ps, p, q, r = z[:12]
    cph, sph, cth, sth, cps, sps = np.cos(ph), np.sin(ph), np.cos(th), np.sin(th), np.cos(ps), np.sin(ps)
    T = u[0] / M
    return np.array([
        vx, vy, vz,
        -(cph * sth * cps + sph * sps) * T,
        -(cph * sth * sps - sph * cps) * T,
        G - cph * cth * T,
        p, q, r,
        (-q * r * (IZZ - IYY) - q * JR * OMEGA + u[1]) / IXX,
        (-p * r * (IXX - IZZ) + p * JR * OMEGA + u[2]) / IYY,
        (-p * q * (IYY - IXX) + u[3]) / IZZ,
        x - np.sin(0.1 * tau), y - np.cos(0.1 * tau), zz + 0.3 * tau, ps,
    ])


def loop_step(K, t, s):
    """One closed-loop step from (t, s): control from the state and helix at t, held over RK4."""
    ref = np.zeros(16)
    ref[0], ref[1], ref[2] = np.sin(0.1 * t), np.cos(0.1 * t), -0.3 * t
    ref[3], ref[4], ref[5] = 0.1 * np.cos(0.1 * t), -0.1 * np.sin(0.1 * t), -0.3
    u = U0 - K @ (s - ref)
    k1 = derivative(t, s, u)
    k2 = derivative(t + DT / 2, s + DT / 2 * k1, u)
    k3 = derivative(t + DT / 2, s + DT / 2 * k2, u)
    k4 = derivative(t + DT, s + DT * k3, u)
    return s + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def simulate_numpy(K, steps):
    s = np.zeros(16)
    for k in range(steps):
        s = loop_step(K, k * DT, s)
    return s


def simulate_python_control(control, steps):
    """The same loop in python-control, where installed: K from control.lqr, the closed loop as a
    discrete-time NonlinearIOSystem (dt = 1 ms, its update is one held-input RK4 step) run by
    control.input_output_response. Returns (steps/s, final state, max |K − K_scipy|)."""
    A, B = augmented_model()
    K, _, _ = control.lqr(A, B, np.eye(16), np.eye(4))
    K = np.asarray(K)
    sys_cl = control.NonlinearIOSystem(lambda t, x, u, params: loop_step(K, t, x), None,
                                       inputs=1, outputs=16, states=16, dt=DT)
    T = np.arange(steps + 1) * DT
    t0 = time.perf_counter()
    res = control.input_output_response(sys_cl, T, np.zeros((1, steps + 1)), np.zeros(16))
    sps = steps / (time.perf_counter() - t0)
    states = np.asarray(res.states if hasattr(res, "states") else res[2])
    return sps, states[:, -1], float(np.max(np.abs(K - lqr_gain())))


OCTAVE_CODE = r"""
pkg load control;
g = 9.81; m = 1.03; Ixx = 0.01683; Iyy = 0.01683; Izz = 0.02834; Jr = 5e-5; Om = 250;
dt = 1e-3; N = %(steps)d;
A = zeros(16); B = zeros(16, 4);
A(1,4) = 1; A(2,5) = 1; A(3,6) = 1; A(7,10) = 1; A(8,11) = 1; A(9,12) = 1;
A(4,8) = -g; A(5,7) = g; A(10,11) = -Jr*Om/Ixx; A(11,10) = Jr*Om/Iyy;
B(6,1) = -1/m; B(10,2) = 1/Ixx; B(11,3) = 1/Iyy; B(12,4) = 1/Izz;
A(13,1) = 1; A(14,2) = 1; A(15,3) = 1; A(16,9) = 1;
K = lqr(A, B, eye(16), eye(4));
f = @(tau, z, u) [z(4); z(5); z(6);
  -(cos(z(7))*sin(z(8))*cos(z(9)) + sin(z(7))*sin(z(9)))*u(1)/m;
  -(cos(z(7))*sin(z(8))*sin(z(9)) - sin(z(7))*cos(z(9)))*u(1)/m;
  g - cos(z(7))*cos(z(8))*u(1)/m;
  z(10); z(11); z(12);
  (-z(11)*z(12)*(Izz - Iyy) - z(11)*Jr*Om + u(2))/Ixx;
  (-z(10)*z(12)*(Ixx - Izz) + z(10)*Jr*Om + u(3))/Iyy;
  (-z(10)*z(11)*(Iyy - Ixx) + u(4))/Izz;
  z(1) - sin(0.1*tau); z(2) - cos(0.1*tau); z(3) + 0.3*tau; z(9)];
s = zeros(16, 1); u0 = [m*g; 0; 0; 0];
tic;
for k = 0:N-1
  t = k*dt;
  ref = zeros(16, 1);
  ref(1:6) = [sin(0.1*t); cos(0.1*t); -0.3*t; 0.1*cos(0.1*t); -0.1*sin(0.1*t); -0.3];
  u = u0 - K*(s - ref);
  k1 = f(t, s, u); k2 = f(t + dt/2, s + dt/2*k1, u);
  k3 = f(t + dt/2, s + dt/2*k2, u); k4 = f(t + dt, s + dt*k3, u);
  s = s + dt/6*(k1 + 2*k2 + 2*k3 + k4);
end
el = toc;
printf("%%.17g ", N/el); printf("%%.17g ", s); printf("\n");
"""


def run_quadlab(binary, steps, batch=0):
    cmd = [binary, "bench", "sim6dof", "--steps", str(steps)]
    if batch > 0:
        cmd += ["--batch", str(batch)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    j = json.loads(out)
    return j["steps_per_second"], np.array(j["final_state"])


def load_average():
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quadlab", default=os.path.join(here, "..", "build", "release", "bin", "quadlab"))
    ap.add_argument("--octave-steps", type=int, default=5000)
    ap.add_argument("--no-octave", action="store_true")
    ap.add_argument("--python-control-steps", type=int, default=2000)
    ap.add_argument("--no-python-control", action="store_true")
    ap.add_argument("--batch", type=int, default=64)
    args = ap.parse_args()

    print(f"numpy {np.__version__}, scipy {scipy.__version__}, python {sys.version.split()[0]}")
    print(f"load average (1, 5, 15 min) before: {load_average()}")
    q_sps, q_state = run_quadlab(args.quadlab, STEPS)
    K = lqr_gain()
    t0 = time.perf_counter()
    n_state = simulate_numpy(K, STEPS)
    n_sps = STEPS / (time.perf_counter() - t0)
    diff = np.max(np.abs(n_state - q_state))
    rows = [("quadlab (fast engine)", q_sps, 0.0), ("numpy RK4", n_sps, diff)]
    if args.batch > 0:
        b_sps, b_state = run_quadlab(args.quadlab, STEPS, args.batch)
        rows.insert(1, (f"quadlab batch ({args.batch} traj.)", b_sps, np.max(np.abs(b_state - q_state))))

    octave = shutil.which("octave-cli")
    if octave and not args.no_octave:
        n = args.octave_steps
        with tempfile.NamedTemporaryFile("w", suffix=".m", delete=False) as fh:
            fh.write(OCTAVE_CODE % {"steps": n})
            path = fh.name
        try:
            out = subprocess.run([octave, "--no-gui", "-q", path], check=True, capture_output=True,
                                 text=True).stdout.split()
        finally:
            os.unlink(path)
        o_sps, o_state = float(out[0]), np.array([float(v) for v in out[1:17]])
        _, q_state_n = run_quadlab(args.quadlab, n)
        rows.append((f"Octave m-code ({n} steps)", o_sps, np.max(np.abs(o_state - q_state_n))))

    try:
        import control  # python-control: not packaged in Debian 12; used when installed
    except ImportError:
        control = None
        print("python-control: not installed (no Debian 12 package), no python-control row")
    if control is not None and not args.no_python_control:
        n = args.python_control_steps
        p_sps, p_state, dK = simulate_python_control(control, n)
        _, q_state_n = run_quadlab(args.quadlab, n)
        print(f"python-control {control.__version__}: max |K − K_scipy| = {dK:.3g}")
        rows.append((f"python-control ({n} steps)", p_sps, np.max(np.abs(p_state - q_state_n))))

    print(f"final state (quadlab, {STEPS} steps): " + " ".join(f"{v:.10g}" for v in q_state))
    print(f"{'implementation':28s} {'steps/s':>14s} {'quadlab ×':>10s} {'max |Δ state|':>14s}")
    ok = True
    for name, sps, d in rows:
        print(f"{name:28s} {sps:14.0f} {q_sps / sps:10.1f} {d:14.3g}")
        ok &= d < 1e-8  # the gains of scipy/Octave and quadlab agree to ~1e-12 relative
    if args.batch > 0:
        print(f"batch trajectory-steps/s ÷ numpy steps/s: {b_sps / n_sps:.1f}")
    print("same final state (max |Δ| < 1e-8):", "yes" if ok else "NO")
    print(f"load average (1, 5, 15 min) after: {load_average()}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
