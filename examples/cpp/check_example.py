#!/usr/bin/python3
"""Runs one C++ example (examples/cpp/*.cc) and checks its printed numbers.

    check_example.py NAME BINARY SOURCE_DIR WORK_DIR

References: SPEC.md's recomputed thesis values (printed to 6 decimals → compared at 1e-6
absolute), closed forms, numpy (polyfit) and the example's own CSV read back here.
"""
import math
import os
import subprocess
import sys

import numpy as np


def run(args, cwd):
    p = subprocess.run(args, capture_output=True, text=True, cwd=cwd)
    sys.stdout.write(p.stdout)
    sys.stderr.write(p.stderr)
    if p.returncode != 0:
        raise SystemExit(f"{args[0]} exited with {p.returncode}")
    values = {}
    for line in p.stdout.splitlines():
        tok = line.split()
        # "key v v ... key v ..." : a key is a token that is not a number.
        key = None
        for t in tok:
            try:
                v = float(t)
            except ValueError:
                key = t
                values.setdefault(key, [])
                continue
            if key is not None:
                values[key].append(v)
    return values


def close(name, got, want, tol):
    got, want = np.atleast_1d(np.asarray(got, float)), np.atleast_1d(np.asarray(want, float))
    err = np.max(np.abs(got - want))
    print(f"check {name}: {got} vs {want}, |err| {err:.3g} (tol {tol:g})")
    if not (got.shape == want.shape and err <= tol):
        raise SystemExit(f"FAIL {name}")


def main():
    name, binary, src, work = sys.argv[1:5]
    os.makedirs(work, exist_ok=True)
    if name == "rig_controller":
        v = run([binary], work)
        close("K", v["K"], [1.796473, 0.183891, -2.084943, -0.213420], 1e-6)
        close("B", v["B"], [61.78827, -71.70997], 1e-5)
        z = -math.log(0.01) / math.sqrt(math.pi ** 2 + math.log(0.01) ** 2)
        close("zeta", v["zeta"], z, 1e-9)
        close("wn", v["wn"], 4 / (0.3 * z), 1e-8)
        poles = [complex(*v["pole"][i:i + 2]) for i in range(0, 4, 2)]
        close("poles", [p.real for p in poles] + sorted(p.imag for p in poles),
              [-13.333333, -13.333333, -9.095842, 9.095842], 1e-6)
        close("rank_B", v["rank_B"], 1, 0)
        close("settling", v["settling_time_s"], 0.246086, 1e-6)
        close("overshoot", v["overshoot_percent"], 1.0, 1e-4)
    elif name == "hover_altitude_lqi":
        v = run([binary], work)
        close("K", v["K"], [-45.437555, -10.322856, 100.0], 1e-6)
        p = v["pole"]
        close("poles re", sorted(p[0::2]), sorted([-5.106590, -2.457800, -2.457800]), 1e-6)
        close("poles |im|", sorted(abs(x) for x in p[1::2]), [0.0, 3.601582, 3.601582], 1e-6)
        close("equilibrium", v["equilibrium_residual"], 0.0, 1e-12)
        close("rank", v["controllability_rank"], 12, 0)
    elif name == "helix_nonlinear":
        csv = os.path.join(work, "helix.csv")
        if os.path.exists(csv):
            os.unlink(csv)
        duration = 60.0
        v = run([binary, os.path.join(src, "examples", "hover-6dof", "study.yaml"), csv, str(duration)], work)
        data = np.genfromtxt(csv, delimiter=",", names=True)
        close("samples", len(data), int(v["samples"][0]), 0)
        close("samples = duration/0.1 s + 1", len(data), duration / 0.1 + 1, 0)
        close("finite", v["finite"], 1, 0)
        t = data["t_s"]
        # The reference columns are eq. 4.2 exactly.
        close("x_ref", data["x_ref_m"], np.sin(0.1 * t), 1e-9)
        close("y_ref", data["y_ref_m"], np.sin(0.1 * t + math.pi / 2), 1e-9)
        close("z_ref", data["z_ref_m"], -0.3 * t, 1e-9)
        # It tracks: over the second half the position error stays small (here, from the CSV).
        half = t >= duration / 2
        err = np.sqrt((data["x_m"] - data["x_ref_m"]) ** 2 + (data["y_m"] - data["y_ref_m"]) ** 2
                      + (data["z_m"] - data["z_ref_m"]) ** 2)[half]
        close("printed max error = CSV max error", v["max_position_error_last_half_m"], err.max(), 1e-5)
        if not err.max() < 0.5:
            raise SystemExit(f"FAIL tracking: max error over the second half {err.max()} m")
        if not abs(data["z_m"][-1] + 0.3 * duration) < 0.5:
            raise SystemExit("FAIL: did not climb with the helix")
    elif name == "thrust_fit":
        csv = os.path.join(src, "examples", "rig-1dof", "thrust_motor4.csv")
        v = run([binary, csv, "signal_us", "thrust_mN", "mN"], work)
        rows = [l for l in open(csv) if l.strip() and not l.startswith("#")][1:]
        x = np.array([float(l.split(",")[0]) for l in rows])
        y = np.array([float(l.split(",")[1]) for l in rows]) * 1e-3  # mN → N
        slope, intercept = np.polyfit(x, y, 1)
        close("slope vs numpy.polyfit", v["slope_N_per_us"], slope, 1e-12)
        close("intercept vs numpy.polyfit", v["intercept_N"], intercept, 1e-9)
        close("slope (SPEC, mN/us)", np.array(v["slope_N_per_us"]) * 1e3, 4.026559, 1e-6)
        close("intercept (SPEC, mN)", np.array(v["intercept_N"]) * 1e3, -4791.070, 1e-3)
        close("r2 (SPEC)", v["r2"], 0.998395, 1e-6)
        close("rows", v["rows"], len(x), 0)
        # Bad input: a missing file is an input error (exit 2), not a crash.
        p = subprocess.run([binary, os.path.join(work, "no-such.csv")], capture_output=True, text=True)
        if p.returncode != 2 or "no-such.csv" not in p.stderr:
            raise SystemExit(f"FAIL: missing file gave exit {p.returncode}: {p.stderr}")
    elif name == "two_dof_rig":
        v = run([binary], work)
        close("A20 = -kg/Jx", v["A20"], -0.3 / 0.02, 1e-6)
        close("A31 = -kg/Jy", v["A31"], -0.3 / 0.025, 1e-6)
        close("B20 = l/Jx", v["B20"], 0.2 / 0.02, 1e-6)
        close("augmented nx", v["augmented_nx"], 6, 0)
        close("discrete", v["discrete"], 1, 0)
        if not v["max_abs_pole"][0] < 1.0:
            raise SystemExit("FAIL: sampled-data closed loop not stable")
        close("discrete plant Ts", v["discrete_plant_Ts"], 0.01, 1e-15)
        # Integral action: the nonlinear loop reaches the references exactly.
        close("final phi", v["final_phi"], 0.2, 1e-4)
        close("final theta", v["final_theta"], -0.1, 1e-4)
        if not (0 <= v["roll_overshoot_percent"][0] < 25 and 0 < v["roll_settling_time_s"][0] < 4):
            raise SystemExit("FAIL: roll step response outside the expected envelope")
    else:
        raise SystemExit(f"unknown example {name}")
    print("OK", name)


if __name__ == "__main__":
    main()
