#!/usr/bin/python3
"""Reference values for the hover-6dof study (issue 5), computed independently of quadlab.

Tools: Python 3.11 (/usr/bin/python3), numpy 1.24, scipy 1.10.1 (the versions are written into the
JSON as well). Run from the repository root:

    /usr/bin/python3 tests/golden/hover/make_golden.py > tests/golden/hover/hover_golden.json

What it computes, for the bundled study (examples/hover-6dof/study.yaml: Table 4.1 vehicle with
the script's Iyy, the script's Bryson maxima, and the study's `redesign:` maxima):
  * the hover Jacobians A (12x12), B (12x4) of eq. 2.33, written out by hand (eq. 3.16 with the
    gyroscopic coupling Jr·Omega), not by differentiating code;
  * the three LQR-with-integral gains and closed-loop poles. scipy's solve_continuous_are refuses
    the attitude model (rank 9 of 11: not stabilizable), so the attitude gain is the exact limit:
    Riccati equation of the controllable part (from an SVD of the controllability matrix) plus a
    Sylvester equation for its coupling to the two marginal uncontrollable modes;
  * the 18-state linear cascade (XY loop feeding the attitude references) and its poles, for the
    thesis gains and for the redesign (R_xy scaled by rho so that the x bandwidth is the attitude
    phi bandwidth divided by the bandwidth ratio; rho by bisection on log10 rho to 1e-13);
  * step metrics (overshoot, 10-90 % rise, 0-100 % rise, peak time) from the exact step response
    y(t) = C A^-1 (e^{At} - I) B, with crossings and the peak refined by root finding;
  * ramp lags T = C A^-2 B (stable loops with unit DC gain) and the sine amplitude ratio and
    phase lag |G(jw)|, -arg G(jw) at the study's w = 1 rad/s.
"""
import json
import os
import sys

# Tiny matrices: BLAS threads only add contention (a 100x slowdown on a loaded machine).
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.linalg as sl  # noqa: E402
from scipy.optimize import brentq, minimize_scalar  # noqa: E402

g, m = 9.81, 1.03
Ixx, Iyy, Izz = 0.01683, 0.01638, 0.02834
Jr, Om = 5e-5, 250.0
h = Jr * Om
pi = np.pi
X, Y, Z, VX, VY, VZ, PHI, TH, PSI, P, Q, R = range(12)

THESIS = {
    "attitude": ([10 / 3.6, 10 / 3.6, pi * 10 / 180, pi * 10 / 180, pi * 360 / 180, pi, pi, pi,
                  pi * 10 * 0.1 / 180, pi * 10 * 0.1 / 180, pi * 360 * 0.1 / 180], [2, 10, 1]),
    "altitude": ([1000, 10 / 3.6, 0.1], [10]),
    "xy": ([100, 100, pi * 10 / 180, pi * 10 / 180, 0.01, 0.01], [10, 10]),
}
REDESIGN = {
    "altitude": ([1000, 1.0, 0.2], [10]),
    "xy": ([100, 100, pi * 10 / 180, pi * 10 / 180, 0.05, 0.05], [10, 10]),
}
BANDWIDTH_RATIO = 5.0
OMEGA = 1.0


def hover_AB():
    A = np.zeros((12, 12))
    B = np.zeros((12, 4))
    A[X, VX] = A[Y, VY] = A[Z, VZ] = 1
    A[VX, TH] = -g
    A[VY, PHI] = g
    A[PHI, P] = A[TH, Q] = A[PSI, R] = 1
    A[P, Q] = -h / Ixx
    A[Q, P] = h / Iyy
    B[VZ, 0] = -1 / m
    B[P, 1] = 1 / Ixx
    B[Q, 2] = 1 / Iyy
    B[R, 3] = 1 / Izz
    return A, B


def subsystems():
    A, B = hover_AB()
    s = lambda M, r, c: M[np.ix_(r, c)]
    alt, att, xy = [Z, VZ], [VX, VY, PHI, TH, PSI, P, Q, R], [X, Y, VX, VY]
    Calt = np.zeros((1, 2)); Calt[0, 0] = 1
    Catt = np.zeros((3, 8)); Catt[0, 2] = Catt[1, 3] = Catt[2, 4] = 1
    Cxy = np.zeros((2, 4)); Cxy[0, 0] = Cxy[1, 1] = 1
    return {"altitude": (s(A, alt, alt), s(B, alt, [0]), Calt),
            "attitude": (s(A, att, att), s(B, att, [1, 2, 3]), Catt),
            "xy": (s(A, xy, xy), s(A, xy, [PHI, TH]), Cxy)}


def lqr_marginal(A, B, Qm, Rm):
    n = A.shape[0]
    Cm = np.hstack([np.linalg.matrix_power(A, k) @ B for k in range(n)])
    U, sv, _ = np.linalg.svd(Cm)
    r = int((sv > sv[0] * 1e-10).sum())
    if r == n:
        return np.linalg.solve(Rm, B.T @ sl.solve_continuous_are(A, B, Qm, Rm))
    T = U
    At, Bt, Qt = T.T @ A @ T, T.T @ B, T.T @ Qm @ T
    Ac, A12, Au, Bc = At[:r, :r], At[:r, r:], At[r:, r:], Bt[:r]
    assert np.abs(At[r:, :r]).max() < 1e-9 and np.abs(Bt[r:]).max() < 1e-9 and np.abs(Au).max() < 1e-9
    Pc = sl.solve_continuous_are(Ac, Bc, Qt[:r, :r], Rm)
    Acl = Ac - Bc @ np.linalg.solve(Rm, Bc.T @ Pc)
    P12 = sl.solve_sylvester(Acl.T, Au, -(Pc @ A12 + Qt[:r, r:]))
    return np.linalg.solve(Rm, np.hstack([Bc.T @ Pc, Bc.T @ P12])) @ T.T


def lqi(plant, spec, rho=1.0):
    A, B, C = plant
    xm, um = spec
    Qm = np.diag(1 / np.asarray(xm, float) ** 2)
    Rm = np.diag(1 / np.asarray(um, float) ** 2) * rho
    n, p = A.shape[0], C.shape[0]
    Aa = np.block([[A, np.zeros((n, p))], [-C, np.zeros((p, p))]])
    Ba = np.vstack([B, np.zeros((p, B.shape[1]))])
    K = lqr_marginal(Aa, Ba, Qm, Rm)
    Acl = Aa - Ba @ K
    Br = np.vstack([np.zeros((n, p)), np.eye(p)])
    Ccl = np.hstack([C, np.zeros((p, p))])
    return K, (Acl, Br, Ccl)


def cascade(Katt, Kalt, Kxy):
    """18 states: 12 plant, then d_phi d_theta d_psi d_z d_x d_y (the study's order)."""
    A, B = hover_AB()
    M = np.zeros((18, 18))
    M[:12, :12] = A
    # u = [dU1, L, M, N]; attitude references phi_c, theta_c = -Kxy [x y vx vy dx dy].
    att_idx = [VX, VY, PHI, TH, PSI, P, Q, R, 12, 13, 14]
    xy_idx = [X, Y, VX, VY, 16, 17]
    alt_idx = [Z, VZ, 15]
    Ku = np.zeros((4, 18))
    Ku[0, alt_idx] = -Kalt[0]
    Ku[1:, att_idx] = -Katt
    M[:12] += B @ Ku
    Kref = np.zeros((2, 18))
    Kref[:, xy_idx] = -Kxy
    M[12, :] += Kref[0]; M[12, PHI] -= 1
    M[13, :] += Kref[1]; M[13, TH] -= 1
    M[14, PSI] = -1; M[15, Z] = -1; M[16, X] = -1; M[17, Y] = -1
    Br = np.zeros((18, 2)); Br[16, 0] = Br[17, 1] = 1
    C = np.zeros((2, 18)); C[0, X] = C[1, Y] = 1
    return M, Br, C


def freq(sys, w, i=0, o=0):
    A, B, C = sys
    return (C[o] @ np.linalg.solve(1j * w * np.eye(A.shape[0]) - A, B[:, i]))


def bandwidth(sys, i=0, o=0):
    g0 = abs(freq(sys, 1e-6, i, o))
    f = lambda lw: abs(freq(sys, 10 ** lw, i, o)) - g0 / np.sqrt(2)
    grid = np.linspace(-3, 5, 2001)
    vals = [f(x) for x in grid]
    k = next(k for k in range(len(grid)) if vals[k] < 0)
    return 10 ** brentq(f, grid[k - 1], grid[k], xtol=1e-15)


def step_exact(sys, i=0, o=0):
    A, B, C = sys
    Ainv_b = np.linalg.solve(A, B[:, i])
    return lambda t: float(C[o] @ (sl.expm(A * t) @ Ainv_b - Ainv_b))


def step_metrics(sys, i=0, o=0, T=20.0):
    A, B, C = sys
    yf = float(-C[o] @ np.linalg.solve(A, B[:, i]))
    y = step_exact(sys, i, o)
    t = np.linspace(0, T, 4001)
    ys = np.array([y(x) for x in t])
    def cross(level):
        k = int(np.argmax(ys >= level * yf))
        return brentq(lambda x: y(x) - level * yf, t[k - 1], t[k], xtol=1e-14)
    k = int(np.argmax(ys))
    res = minimize_scalar(lambda x: -y(x), bracket=(t[k - 1], t[k], t[k + 1]), tol=1e-12)
    return {"final": yf, "overshoot_percent": 100 * (-res.fun - yf) / yf, "peak_time_s": float(res.x),
            "rise_time_s": cross(0.9) - cross(0.1), "rise_time_0to100_s": cross(1.0)}


def ramp_lag(sys, i=0, o=0):
    A, B, C = sys
    return float(C[o] @ np.linalg.solve(A, np.linalg.solve(A, B[:, i])))


def main():
    sub = subsystems()
    A, B = hover_AB()
    thesis = {k: lqi(sub[k], THESIS[k]) for k in ("attitude", "altitude", "xy")}
    Katt, Kalt, Kxy = thesis["attitude"][0], thesis["altitude"][0], thesis["xy"][0]
    poles = {k: np.linalg.eigvals(v[1][0]) for k, v in thesis.items()}

    Mth, _, _ = cascade(Katt, Kalt, Kxy)
    cascade_thesis_poles = np.linalg.eigvals(Mth)

    alt_re_K, alt_re_sys = lqi(sub["altitude"], REDESIGN["altitude"])

    inner_bw = bandwidth(thesis["attitude"][1], 0, 0)
    target = inner_bw / BANDWIDTH_RATIO
    outer = lambda lr: bandwidth(lqi(sub["xy"], REDESIGN["xy"], 10 ** lr)[1], 0, 0)
    lo, hi = -6.0, 12.0
    while hi - lo > 1e-13:
        mid = 0.5 * (lo + hi)
        if outer(mid) > target:
            lo = mid
        else:
            hi = mid
    log_rho = 0.5 * (lo + hi)
    Kxy_re, _ = lqi(sub["xy"], REDESIGN["xy"], 10 ** log_rho)
    Mre, Br, Cc = cascade(Katt, alt_re_K, Kxy_re)
    cascade_re_poles = np.linalg.eigvals(Mre)
    cascade_re = (Mre, Br, Cc)

    # The study's single-loop scenario channels: (loop, input, output). The attitude loop has two
    # marginal (uncontrollable) modes, so its A is singular; yaw is decoupled from them: its
    # states psi, r, d_psi (indices 4, 7, 10 of the 11) form a closed 3-state loop by themselves.
    Aat, Bat, Cat = thesis["attitude"][1]
    yaw = [4, 7, 10]
    assert np.abs(np.delete(Aat[np.ix_(yaw, range(11))], yaw, axis=1)).max() < 1e-9  # rounding of the SVD basis
    thesis["yaw"] = (None, (Aat[np.ix_(yaw, yaw)], Bat[yaw][:, [2]], Cat[[2]][:, yaw]))
    chan = {"psi": ("yaw", 0, 0), "x": ("xy", 0, 0), "y": ("xy", 1, 1), "z": ("altitude", 0, 0)}
    sine = {}
    for name, (loop, i, o) in list(chan.items()) + [("phi", ("attitude", 0, 0)), ("theta", ("attitude", 1, 1))]:
        G = freq(thesis[loop][1], OMEGA, i, o)
        sine[name] = {"amplitude_ratio": abs(G), "phase_lag": -float(np.angle(G))}

    cz = lambda v: [[float(c.real), float(c.imag)] for c in sorted(v, key=lambda c: (c.real, c.imag))]
    out = {
        "generator": "tests/golden/hover/make_golden.py",
        "tools": {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__},
        "study": "examples/hover-6dof/study.yaml",
        "linearization": {"A": A.tolist(), "B": B.tolist()},
        "loops": {k: {"K": thesis[k][0].tolist(), "poles": cz(poles[k])} for k in ("attitude", "altitude", "xy")},
        "cascade": {
            "thesis_poles": cz(cascade_thesis_poles),
            "inner_bandwidth_rad_s": inner_bw,
            "bandwidth_ratio": BANDWIDTH_RATIO,
            "rho": 10 ** log_rho,
            "K_xy": Kxy_re.tolist(),
            "poles": cz(cascade_re_poles),
            "step_x": step_metrics(cascade_re, 0, 0, T=30.0),
        },
        "redesign_altitude": {"K": alt_re_K.tolist(), "poles": cz(np.linalg.eigvals(alt_re_sys[0])),
                              "step": step_metrics(alt_re_sys)},
        "step": {n: step_metrics(thesis[l][1], i, o) for n, (l, i, o) in chan.items()},
        "ramp_lag": {n: ramp_lag(thesis[l][1], i, o) for n, (l, i, o) in chan.items()},
        "sine": {"omega": OMEGA, **sine},
    }
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
