"""Tests of the Python bindings (python/quadlab_py.cc), run by ctest (python.unittest) as

    PYTHONPATH=build/<dir>/python /usr/bin/python3 -m unittest discover -s python/tests

References are independent of quadlab: closed forms computed here with numpy, and the thesis
values recomputed with Octave/scipy that SPEC.md prints (6 decimals, so those compare at 1e-6
absolute, the printed precision). Closed forms compare at 1e-9 relative unless noted.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import quadlab

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("QUADLAB_SOURCE_DIR", os.path.join(HERE, "..", ".."))
CLI = os.environ.get("QUADLAB_CLI", "")
sys.path.insert(0, os.path.join(HERE, ".."))
import numpy_sim6dof  # noqa: E402  (python/numpy_sim6dof.py)

# Thesis 000 rig (SPEC.md): Jx = 2/5 m R² + 2 l² M, B = [0 0; l k'/Jx, −l k''/Jx].
JX = 2 / 5 * 0.352 * 0.235 ** 2 + 2 * 0.21 ** 2 * 0.067
RIG_A = np.array([[0.0, 1.0], [0.0, 0.0]])
RIG_B = np.array([[0.0, 0.0], [0.21 * 4.026559 / JX, -0.21 * 4.673127 / JX]])
RIG_K_THESIS = np.array([[1.796473, 0.183891], [-2.084943, -0.213420]])
CLOSED_LOOP = quadlab.StateSpace([[0, 1], [-260.51213, -26.66667]], [[0], [260.51213]], [[1, 0]], [[0]])


def rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))


class Errors(unittest.TestCase):
    def test_hierarchy(self):
        self.assertTrue(issubclass(quadlab.InputError, ValueError))
        self.assertTrue(issubclass(quadlab.NumericalError, RuntimeError))
        self.assertFalse(issubclass(quadlab.NumericalError, ValueError))

    def test_bad_shapes_raise_input_error_naming_the_matrix(self):
        with self.assertRaises(quadlab.InputError) as cm:
            quadlab.StateSpace(np.eye(2), np.ones((3, 1)), [[1, 0]], [[0]])
        self.assertIn("B", str(cm.exception))
        with self.assertRaises(quadlab.InputError):
            quadlab.StateSpace([[0, 1], [0]], [[0], [1]], [[1, 0]], [[0]])  # ragged
        with self.assertRaises(quadlab.InputError):
            quadlab.StateSpace("abc", [[0]], [[1]], [[0]])
        with self.assertRaises(quadlab.InputError):
            quadlab.StateSpace(np.zeros((2, 2, 2)), [[0]], [[1]], [[0]])

    def test_non_finite_and_bad_options(self):
        with self.assertRaises(quadlab.InputError):
            quadlab.StateSpace([[float("nan")]], [[1]], [[1]], [[0]])
        with self.assertRaises(quadlab.InputError):
            quadlab.c2d(CLOSED_LOOP, 0.01, "bogus")
        with self.assertRaises(quadlab.InputError):
            quadlab.c2d(CLOSED_LOOP, -1.0)
        with self.assertRaises(quadlab.InputError):
            quadlab.step(CLOSED_LOOP, input=3)
        with self.assertRaises(quadlab.InputError):
            quadlab.stepinfo(CLOSED_LOOP, output=-1)
        with self.assertRaises(quadlab.InputError):
            quadlab.lsim(CLOSED_LOOP, np.ones(5), np.arange(4.0))  # u and t lengths differ
        with self.assertRaises(quadlab.InputError):
            quadlab.lsim(CLOSED_LOOP, np.ones(3), [0.0, 1.0, 1.0])  # t not increasing
        with self.assertRaises(quadlab.InputError):
            quadlab.place(RIG_A, RIG_B, [-1.0])  # wrong number of poles
        with self.assertRaises(quadlab.InputError):
            quadlab.place(RIG_A, RIG_B, [-1 + 1j, -2])  # not closed under conjugation
        with self.assertRaises(quadlab.InputError):
            quadlab.bryson([1.0, 0.0], [1.0])
        with self.assertRaises(quadlab.InputError):
            quadlab.fit_metrics([1, 2, 3], [1, 2])

    def test_numerical_error(self):
        # ẋ = x + 0·u: an unstable uncontrollable mode; not stabilizable.
        with self.assertRaises(quadlab.NumericalError) as cm:
            quadlab.lqr([[1.0]], [[0.0]], [[1.0]], [[1.0]])
        self.assertTrue(str(cm.exception))
        with self.assertRaises(quadlab.NumericalError):
            quadlab.place([[1.0, 0.0], [0.0, 2.0]], [[1.0], [0.0]], [-1.0, -2.0])

    def test_simulator_bad_input(self):
        w = quadlab.issue8_workload()
        with self.assertRaises(quadlab.InputError):
            w.K = np.zeros((4, 15))
        with self.assertRaises(quadlab.InputError):
            w.K = np.full((4, 16), np.inf)
        sim = quadlab.Sim6dof(w)
        with self.assertRaises(quadlab.InputError):
            sim.run(np.zeros(12))
        with self.assertRaises(quadlab.InputError):
            sim.run(steps=-1)
        bad = quadlab.issue8_workload()
        bad.params.mass_kg = -1.0
        with self.assertRaises(quadlab.InputError):
            quadlab.Sim6dof(bad)
        bad = quadlab.issue8_workload()
        bad.dt_s = 0.0
        with self.assertRaises(quadlab.InputError):
            quadlab.Sim6dof(bad)

    def test_study_errors(self):
        with self.assertRaises(quadlab.InputError):
            quadlab.run_study(os.path.join(tempfile.gettempdir(), "no-such-quadlab-study.yaml"))
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
            fh.write("study: rig-1dfo\n")
        try:
            with self.assertRaises(quadlab.InputError) as cm:
                quadlab.run_study(fh.name)
            self.assertIn("rig-1dof", str(cm.exception))  # the suggestion
        finally:
            os.unlink(fh.name)

    @unittest.skipUnless(CLI and os.path.exists(CLI), "QUADLAB_CLI not set")
    def test_same_message_as_the_cli(self):
        sys_json = os.path.join(SOURCE_DIR, "examples", "systems", "rig_closed_loop.json")
        cli = subprocess.run([CLI, "lti", "c2d", "--in", sys_json, "--ts", "-0.5"], capture_output=True, text=True)
        self.assertEqual(cli.returncode, 2)
        with self.assertRaises(quadlab.InputError) as cm:
            quadlab.c2d(CLOSED_LOOP, -0.5)
        self.assertIn(str(cm.exception), cli.stderr)


class Lti(unittest.TestCase):
    def test_state_space_round_trip(self):
        s = quadlab.StateSpace([[0, 1], [-2, -3]], [[0], [1]], [1, 0], 0)
        self.assertEqual((s.nx, s.nu, s.ny), (2, 1, 1))
        np.testing.assert_array_equal(s.C, [[1.0, 0.0]])
        self.assertFalse(s.is_discrete)
        p = quadlab.poles(s)
        np.testing.assert_allclose(p, [-2, -1], atol=1e-12)  # (s + 1)(s + 2)
        np.testing.assert_allclose(quadlab.dc_gain(s), [[0.5]], rtol=1e-12)

    def test_c2d_zoh_scalar(self):
        d = quadlab.c2d(quadlab.StateSpace([[-2.0]], [[3.0]], [[1.0]], [[0.0]]), 0.1, "zoh")
        self.assertAlmostEqual(d.A[0, 0], math.exp(-0.2), delta=1e-15)
        self.assertAlmostEqual(d.B[0, 0], 1.5 * (1 - math.exp(-0.2)), delta=1e-15)
        self.assertEqual(d.Ts, 0.1)

    def test_c2d_tustin_thesis(self):
        T = 0.01
        d = quadlab.c2d(CLOSED_LOOP, T, "tustin")
        A, B, C = CLOSED_LOOP.A, CLOSED_LOOP.B, CLOSED_LOOP.C
        M = np.linalg.inv(np.eye(2) - A * T / 2)  # scipy's realisation (c2d.h)
        self.assertLess(rel(d.A, M @ (np.eye(2) + A * T / 2)), 1e-12)
        self.assertLess(rel(d.B, M @ B * T), 1e-12)
        self.assertLess(rel(d.C, C @ M), 1e-12)
        # SPEC.md, thesis 000 (6 decimals printed).
        np.testing.assert_allclose(d.A, [[0.988572, 0.008773], [-2.285503, 0.754623]], atol=1e-6)
        np.testing.assert_allclose(d.D, [[0.0057138]], atol=1e-7)

    def test_step_lsim_impulse_first_order(self):
        s = quadlab.StateSpace([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
        t = np.linspace(0, 5, 501)
        r = quadlab.step(s, t=t)
        np.testing.assert_allclose(r.y[0], 1 - np.exp(-t), atol=1e-12)  # exact discretization
        self.assertEqual(r.x.shape, (1, 501))
        r = quadlab.lsim(s, np.sin(t), t, hold="foh")
        exact = (np.sin(t) - np.cos(t) + np.exp(-t)) / 2  # y' = −y + sin t, y(0) = 0
        np.testing.assert_allclose(r.y[0], exact, atol=2e-5)  # linear interpolation of sin: ≤ h²/8 = 1.25e-5
        r = quadlab.impulse(s, t_final=3.0, dt=0.01)
        np.testing.assert_allclose(r.y[0], np.exp(-r.t), atol=1e-12)
        r = quadlab.initial(s, [2.0], t_final=1.0, dt=0.1)
        np.testing.assert_allclose(r.y[0], 2 * np.exp(-r.t), atol=1e-12)

    def test_stepinfo_thesis_closed_loop(self):
        info = quadlab.stepinfo(CLOSED_LOOP)
        # SPEC.md: rise 0.159160, settling 0.246086, overshoot 1.0000 %, peak 1.010000 at 0.345390,
        # delay 0.094525 (printed to 6 decimals).
        self.assertAlmostEqual(info["RiseTime"], 0.159160, delta=1e-6)
        self.assertAlmostEqual(info["SettlingTime"], 0.246086, delta=1e-6)
        self.assertAlmostEqual(info["Overshoot"], 1.0, delta=1e-4)
        self.assertAlmostEqual(info["Peak"], 1.010000, delta=1e-6)
        self.assertAlmostEqual(info["PeakTime"], 0.345390, delta=5e-6)  # SPEC prints 0.345390 for 0.3453878
        self.assertAlmostEqual(info["DelayTime"], 0.094525, delta=1e-6)
        # Analytic peak time π/ω_d of the second-order loop.
        wd = math.sqrt(260.51213 - (26.66667 / 2) ** 2)
        self.assertAlmostEqual(info["PeakTime"], math.pi / wd, delta=1e-9)

    def test_stepinfo_missing_metric_is_none(self):
        integ = quadlab.StateSpace([[0.0]], [[1.0]], [[1.0]], [[0.0]])
        info = quadlab.stepinfo(integ)
        self.assertIsNone(info["SettlingTime"])
        self.assertTrue(info["notes"])

    def test_stepinfo_data(self):
        t = np.linspace(0, 10, 10001)
        y = 1 - np.exp(-t)
        info = quadlab.stepinfo_data(t, y, y_initial=0.0, y_final=1.0)
        self.assertAlmostEqual(info["RiseTime"], math.log(9), delta=1e-5)  # ln 0.9/0.1, linear interp.
        self.assertAlmostEqual(info["DelayTime"], math.log(2), delta=1e-5)

    def test_fit_metrics(self):
        f = quadlab.fit_metrics([1.0, 2.0, 3.0], [1.0, 2.0, 4.0])
        self.assertAlmostEqual(f["mae"], 1 / 3, delta=1e-15)
        self.assertAlmostEqual(f["rmse"], math.sqrt(1 / 3), delta=1e-15)
        self.assertAlmostEqual(f["fit_percent"], 100 * (1 - 1 / math.sqrt(2)), delta=1e-12)
        self.assertAlmostEqual(f["mae_percent_of_mean_abs"], 100 * (1 / 3) / 2, delta=1e-12)
        self.assertIsNone(quadlab.fit_metrics([2.0, 2.0], [2.0, 1.0])["fit_percent"])


class Design(unittest.TestCase):
    def test_specs_and_redundant_input_placement(self):
        sp = quadlab.poles_from_specs(0.3, 1.0)
        z = -math.log(0.01) / math.sqrt(math.pi ** 2 + math.log(0.01) ** 2)
        self.assertAlmostEqual(sp["zeta"], z, delta=1e-12)
        self.assertAlmostEqual(sp["wn_rad_s"], 4 / (z * 0.3), delta=1e-9)
        np.testing.assert_allclose(sp["poles"][0], -13.333333 + 9.095842j, atol=1e-6)
        r = quadlab.place(RIG_A, RIG_B, sp["poles"])
        self.assertEqual(r.rank_B, 1)
        # Independent: single virtual input with k = [ωn², 2ζωn], K = pinv(b)·k (SPEC.md).
        wn = sp["wn_rad_s"]
        k = np.array([[wn ** 2, 2 * z * wn]])
        K_ref = np.linalg.pinv(RIG_B[1:2, :]) @ k
        self.assertLess(rel(r.K, K_ref), 1e-9)
        np.testing.assert_allclose(r.K, RIG_K_THESIS, atol=1e-6)
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(RIG_A - RIG_B @ r.K)),
                                   np.sort_complex(sp["poles"]), atol=1e-9)

    def test_place_single_input_and_acker(self):
        A, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]])
        for f in (quadlab.place, quadlab.acker):
            K = f(A, B, [-2 + 1j, -2 - 1j]).K
            np.testing.assert_allclose(K, [[5.0, 4.0]], rtol=1e-12)  # s² + 4s + 5

    def test_lqr_dlqr_scalar(self):
        r = quadlab.lqr([[0.0]], [[1.0]], [[1.0]], [[1.0]])  # ẋ = u: S = K = 1
        self.assertAlmostEqual(r.K[0, 0], 1.0, delta=1e-12)
        self.assertAlmostEqual(r.S[0, 0], 1.0, delta=1e-12)
        np.testing.assert_allclose(r.poles, [-1.0], atol=1e-12)
        self.assertLess(r.residual, 1e-12)
        self.assertEqual(r.warnings, [])
        d = quadlab.dlqr([[1.0]], [[1.0]], [[1.0]], [[1.0]])  # s² − s − 1 = 0
        phi = (1 + math.sqrt(5)) / 2
        self.assertAlmostEqual(d.S[0, 0], phi, delta=1e-12)
        self.assertAlmostEqual(d.K[0, 0], phi / (1 + phi), delta=1e-12)

    def test_lqr_cross_term_and_not_stabilizable_but_marginal(self):
        # N given: completing the square, equivalent to Q − N R⁻¹ Nᵀ with A − B R⁻¹ Nᵀ.
        A, B, Q, R, N = np.array([[0.0]]), np.array([[1.0]]), np.array([[2.0]]), np.array([[1.0]]), np.array([[1.0]])
        r = quadlab.lqr(A, B, Q, R, N)
        r0 = quadlab.lqr(A - B @ N.T, B, Q - N @ N.T, R)
        self.assertAlmostEqual(r.K[0, 0], r0.K[0, 0] + 1.0, delta=1e-12)
        # Marginal uncontrollable mode (ẋ₂ = 0): solved, with a warning.
        m = quadlab.lqr([[0.0, 0.0], [0.0, 0.0]], [[1.0], [0.0]], np.eye(2), [[1.0]])
        self.assertTrue(m.warnings)
        self.assertEqual(m.n_controllable, 1)
        self.assertEqual(len(m.uncontrollable_modes), 1)

    def test_altitude_lqi_with_bryson(self):
        A, B = quadlab.linearize_hover(quadlab.QuadrotorParams())
        z, vz = 2, 5
        plant = quadlab.StateSpace(A[np.ix_([z, vz], [z, vz])], B[[z, vz]][:, [0]], [[1.0, 0.0]], [[0.0]])
        Q, R = quadlab.bryson([1000, 10 / 3.6, 0.1], [10])
        np.testing.assert_allclose(np.diag(Q), 1 / np.array([1000, 10 / 3.6, 0.1]) ** 2, rtol=1e-15)
        r = quadlab.lqi(plant, Q, R)
        # SPEC.md thesis 001 (Octave/scipy recomputation, 6 decimals).
        np.testing.assert_allclose(r.K, [[-45.437555, -10.322856, 100.0]], atol=1e-6)
        np.testing.assert_allclose(r.Kx, r.K[:, :2])
        np.testing.assert_allclose(r.Ki, r.K[:, 2:])
        np.testing.assert_allclose(np.sort_complex(r.lqr.poles),
                                   np.sort_complex([-5.106590, -2.457800 + 3.601582j, -2.457800 - 3.601582j]), atol=1e-6)
        self.assertEqual(r.augmented.nx, 3)
        rs = quadlab.lqi_sampled(plant, 1e-4, Q, R)  # → the continuous gain as Ts → 0
        self.assertLess(rel(rs.K, r.K), 1e-2)


class Models(unittest.TestCase):
    def test_hover_is_an_equilibrium_and_jacobian_matches_fd(self):
        P = quadlab.QuadrotorParams()
        x = np.zeros(12)
        u = np.array([P.hover_thrust_N(), 0, 0, 0])
        np.testing.assert_allclose(quadlab.quadrotor_derivative(P, x, u), np.zeros(12), atol=1e-15)
        A, B = quadlab.linearize_hover(P)
        self.assertAlmostEqual(A[3, 7], -P.gravity_m_s2, delta=1e-15)  # v̇x = −g θ (eq. 3.16)
        self.assertAlmostEqual(B[5, 0], -1 / P.mass_kg, delta=1e-15)
        h = 1e-6
        for j in range(12):
            e = np.zeros(12)
            e[j] = h
            fd = (quadlab.quadrotor_derivative(P, x + e, u) - quadlab.quadrotor_derivative(P, x - e, u)) / (2 * h)
            np.testing.assert_allclose(A[:, j], fd, atol=1e-6)
        with self.assertRaises(quadlab.InputError):
            quadlab.quadrotor_derivative(P, np.zeros(11), u)
        with self.assertRaises(quadlab.InputError):
            P.kinematics = "euler-ish"


class Simulator(unittest.TestCase):
    def test_matches_numpy_rk4_of_the_same_workload(self):
        w = quadlab.issue8_workload()
        self.assertEqual(w.K.shape, (4, 16))
        self.assertEqual((w.steps, w.dt_s), (20000, 1e-3))
        sim = quadlab.Sim6dof(w)
        n = 1500  # numpy takes ~0.1 ms per step; enough to leave the hover and follow the helix
        fast = sim.run(steps=n)
        ref = numpy_sim6dof.simulate(w, steps=n)
        # Same arithmetic up to the order of operations and the fast sincos (1 ulp-level):
        # the C++ test of the engine against its plain reference uses 1e-9.
        np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-9)
        self.assertGreater(np.max(np.abs(fast[:3])), 0.1)  # it moved

    def test_restart_equals_one_run_and_lqr_gain(self):
        w = quadlab.issue8_workload()
        sim = quadlab.Sim6dof(w)
        full = sim.run(steps=400)
        half = sim.run(sim.run(steps=200), first_step=200, steps=200)
        np.testing.assert_allclose(half, full, atol=1e-13)
        A, B = quadlab.sim6dof_augmented_model(w.params)
        r = quadlab.lqr(A, B, np.eye(16), np.eye(4))
        self.assertLess(rel(r.K, w.K), 1e-9)
        # A different gain through the setter changes the run.
        w.K = 1.01 * w.K
        self.assertGreater(np.max(np.abs(quadlab.Sim6dof(w).run(steps=400) - full)), 1e-9)


class Ident(unittest.TestCase):
    def test_thrust_curve_motor4(self):
        path = os.path.join(SOURCE_DIR, "examples", "rig-1dof", "thrust_motor4.csv")
        with open(path) as fh:
            lines = [l for l in fh if l.strip() and not l.startswith("#")]
        rows = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
        signal, thrust_mN = rows[:, 0], rows[:, 1]
        c = quadlab.fit_thrust_curve(signal, thrust_mN, unit="mN", group=False)
        # SPEC.md: polyfit degree 1 slope 4.026559 (intercept −4791.070) in the table's unit mN.
        self.assertAlmostEqual(c["slope_N_per_us"] * 1e3, 4.026559, delta=1e-6)
        self.assertAlmostEqual(c["intercept_N"] * 1e3, -4791.070, delta=1e-3)
        self.assertEqual(c["method"], "ols")
        slope, intercept = np.polyfit(signal, thrust_mN * 1e-3, 1)
        self.assertAlmostEqual(c["slope_N_per_us"], slope, delta=1e-9 * abs(slope))


class Studies(unittest.TestCase):
    def test_registry_and_rig_study(self):
        names = quadlab.registered_studies()
        self.assertIn("rig-1dof", names)
        self.assertIn("hover-6dof", names)
        with tempfile.TemporaryDirectory() as d:
            out = quadlab.run_study(os.path.join(SOURCE_DIR, "examples", "rig-1dof", "study.yaml"), out_dir=d)
            self.assertEqual(out["results"]["study"], "rig-1dof")
            # The pole-placement gain of the study is the thesis's K (SPEC.md, 6 decimals).
            np.testing.assert_allclose(out["results"]["design"]["K"], RIG_K_THESIS, atol=1e-6)
            self.assertTrue(out["files"])
            self.assertTrue(all(isinstance(v, bytes) for v in out["files"].values()))
            with open(os.path.join(d, "results.json")) as fh:
                self.assertEqual(json.load(fh), out["results"])
            for name, content in out["files"].items():
                with open(os.path.join(d, name), "rb") as fh:
                    self.assertEqual(fh.read(), content, name)

if __name__ == "__main__":
    unittest.main()
