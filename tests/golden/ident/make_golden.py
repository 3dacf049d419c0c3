#!/usr/bin/python3
"""Golden values for quadlab::ident (least squares, thrust curves, inertia).

Run:  /usr/bin/python3 tests/golden/ident/make_golden.py > tests/golden/ident/ident_golden.json
Tools: numpy (numpy.polyfit, degree 1, cov='unscaled' for the weighted fit as eq. 2.38 and the
scaled default for OLS) and scipy.stats.linregress (OLS standard errors, r).
The thesis tables are read from examples/rig-1dof/thrust_motor{4,2}.csv (transcribed from
Quadros 5 and 6). The grouped data set is synthetic: 30 noisy samples around the thesis means,
numpy.random.default_rng(20240601); its rows are stored in the JSON so the C++ test needs no
random generator of its own.
"""
import json, os, sys
import numpy as np
import scipy
from scipy import stats

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.abspath(os.path.join(here, "..", "..", ".."))


def load(name):
    d = np.loadtxt(os.path.join(root, "examples", "rig-1dof", name), delimiter=",", comments="#",
                   skiprows=3)
    return d[:, 0], d[:, 1]


def ols(x, y):
    p, cov = np.polyfit(x, y, 1, cov=True)  # cov scaled by SSR/(n-2)
    lr = stats.linregress(x, y)
    r = y - np.polyval(p, x)
    return {"x": x.tolist(), "y": y.tolist(), "slope": p[0], "intercept": p[1],
            "slope_se": float(np.sqrt(cov[0, 0])), "intercept_se": float(np.sqrt(cov[1, 1])),
            "linregress_slope_se": lr.stderr, "linregress_intercept_se": lr.intercept_stderr,
            "r2": lr.rvalue ** 2, "residuals": r.tolist()}


def wls(x, y, s):
    # numpy.polyfit weights multiply the residuals: w = 1/sigma gives eq. 2.38's 1/sigma^2.
    p, cov = np.polyfit(x, y, 1, w=1.0 / s, cov="unscaled")
    # eq. 2.38 literally, as an independent check of the same numbers
    W = 1.0 / s ** 2
    M = np.array([[W.sum(), (W * x).sum()], [(W * x).sum(), (W * x * x).sum()]])
    a, b = np.linalg.solve(M, [(W * y).sum(), (W * x * y).sum()])
    Minv = np.linalg.inv(M)
    assert abs(b - p[0]) < 1e-9 * abs(b) and abs(a - p[1]) < 1e-9 * abs(a)
    r = y - np.polyval(p, x)
    ym = (W * y).sum() / W.sum()
    r2 = 1.0 - (W * r ** 2).sum() / (W * (y - ym) ** 2).sum()
    return {"x": x.tolist(), "y": y.tolist(), "sigma": s.tolist(), "slope": p[0],
            "intercept": p[1], "slope_se": float(np.sqrt(cov[0, 0])),
            "intercept_se": float(np.sqrt(cov[1, 1])), "eq238_slope_se": float(np.sqrt(Minv[1, 1])),
            "eq238_intercept_se": float(np.sqrt(Minv[0, 0])), "r2": r2,
            "chi2": float((W * r ** 2).sum()), "residuals": r.tolist()}


out = {"tools": {"python": sys.version.split()[0], "numpy": np.__version__,
                 "scipy": scipy.__version__}}
x4, y4 = load("thrust_motor4.csv")
x2, y2 = load("thrust_motor2.csv")
out["thesis_motor4_mN"] = ols(x4, y4)
out["thesis_motor2_mN"] = ols(x2, y2)

rng = np.random.default_rng(20240601)
rows_x, rows_y = [], []
for xi, yi in zip(x4, y4):
    sd = 5.0 + 0.02 * yi  # noise that grows with thrust, so the weights matter
    for v in yi + sd * rng.standard_normal(30):
        rows_x.append(xi)
        rows_y.append(float(v))
rows_x, rows_y = np.array(rows_x), np.array(rows_y)
gx = np.unique(rows_x)
gm = np.array([rows_y[rows_x == v].mean() for v in gx])
gs = np.array([rows_y[rows_x == v].std(ddof=1) / np.sqrt((rows_x == v).sum()) for v in gx])
g = wls(gx, gm, gs)
g["rows_x"] = rows_x.tolist()
g["rows_y"] = rows_y.tolist()
out["grouped_motor4_mN"] = g

s = 2.0 + 0.01 * y2
out["wls_motor2_sigma"] = wls(x2, y2, s)

m, R, M, l = 0.352, 0.235, 0.067, 0.21
out["inertia"] = {"m": m, "R": R, "M": M, "l": l, "Jx": 2 / 5 * m * R ** 2 + 2 * l ** 2 * M}
json.dump(out, sys.stdout, indent=1)
print()
