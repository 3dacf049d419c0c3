#!/usr/bin/env python3
# Fits the odd 5th-degree polynomial of embedded/quadlab_embedded/fast_math.h to atan on
# [0, h] (minimax by Lawson's iteratively reweighted least squares) and prints its coefficients in
# degrees, the approximation error and the error of its float32 evaluation.
# Tools: /usr/bin/python3 3.11, numpy 1.24.2.  Run: /usr/bin/python3 embedded/tools/fit_atan.py
import numpy as np

# Sector thresholds on tan² as the integer code uses them (fast_math.h): 1/16 − 1/128, 1/2 + 1/64.
t1 = np.sqrt(1 / 16 - 1 / 128)
t2 = np.sqrt(1 / 2 + 1 / 64)
a1, a2, ac = (np.degrees(np.arctan(v)) for v in (t1, t2, 0.5))
h_needed = max(t1, np.tan(np.radians(ac - a1)), np.tan(np.radians(a2 - ac)),
               np.tan(np.radians(45 - a2)))
print(f"sector 0: [0, {a1:.4f}°], 1: centre atan(1/2) = {ac:.4f}° up to {a2:.4f}°, 2: centre 45°")
print(f"largest |z| needed: {h_needed:.6f}")
h = 0.2386  # a little beyond h_needed
z = np.linspace(0, h, 40001)[1:]
f = np.arctan(z)
V = np.stack([z ** (2 * k + 1) for k in range(3)], axis=1)
w = np.ones_like(z) / len(z)
for _ in range(5000):
    W = np.sqrt(w)
    c, *_ = np.linalg.lstsq(V * W[:, None], f * W, rcond=None)
    e = np.abs(V @ c - f)
    w = w * e
    w /= w.sum()
err = np.max(np.abs(V @ c - f))
print(f"approximation error on [0, {h}]: {err:.3e} rad = {np.degrees(err):.3e} deg")
cd = c * 180 / np.pi
print("coefficients (deg):", ", ".join(f"{x:.10e}" for x in cd))
z32 = z.astype(np.float32)
c32 = cd.astype(np.float32)
t = z32 * z32
r = z32 * (c32[0] + t * (c32[1] + t * c32[2]))
print(f"float32 evaluation error: {np.max(np.abs(r.astype(np.float64) - np.degrees(f))):.3e} deg")
