"""The issue-8 sim6dof workload (include/quadlab/sim/hover_lqi_loop.h) written in plain numpy, as a
notebook user would: the thesis-001 nonlinear quadrotor (eq. 2.33, small-angle kinematics, z down)
under u = [m g, 0, 0, 0] − K (s − s_ref(t_k)), ZOH over each 1 ms step, RK4, the integrators
ξ̇ = [x − x_r, y − y_r, z − z_r, ψ] evaluated at each stage time, helix x_r = sin 0.1t,
y_r = cos 0.1t, z_r = −0.3t.

Used by python/tests (equality with the bindings) and python/bench_sim6dof.py (speed). The
parameters and the gain come from the bindings' workload object, so both sides run exactly the
same workload; the dynamics and the integrator are independent of the C++ code.
"""
import numpy as np


def simulate(workload, steps=None, s0=None):
    """Returns the 16-entry loop state after `steps` steps (default workload.steps) from s0 (0)."""
    P = workload.params
    m, g = P.mass_kg, P.gravity_m_s2
    Ixx, Iyy, Izz = P.Ixx_kg_m2, P.Iyy_kg_m2, P.Izz_kg_m2
    h = P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s
    K = np.array(workload.K)
    dt = workload.dt_s
    n = workload.steps if steps is None else steps
    s = np.zeros(16) if s0 is None else np.array(s0, dtype=float)
    u0 = np.array([m * g, 0.0, 0.0, 0.0])

    def f(tau, z, u):
        x, y, zz, vx, vy, vz, ph, th, ps, p, q, r = z[:12]
        cph, sph, cth, sth, cps, sps = np.cos(ph), np.sin(ph), np.cos(th), np.sin(th), np.cos(ps), np.sin(ps)
        T = u[0] / m
        return np.array([
            vx, vy, vz,
            -(cph * sth * cps + sph * sps) * T,
            -(cph * sth * sps - sph * cps) * T,
            g - cph * cth * T,
            p, q, r,
            (-q * r * (Izz - Iyy) - q * h + u[1]) / Ixx,
            (-p * r * (Ixx - Izz) + p * h + u[2]) / Iyy,
            (-p * q * (Iyy - Ixx) + u[3]) / Izz,
            x - np.sin(0.1 * tau), y - np.cos(0.1 * tau), zz + 0.3 * tau, ps,
        ])

    ref = np.zeros(16)
    for k in range(n):
        t = k * dt
        st, ct = np.sin(0.1 * t), np.cos(0.1 * t)
        ref[0], ref[1], ref[2] = st, ct, -0.3 * t
        ref[3], ref[4], ref[5] = 0.1 * ct, -0.1 * st, -0.3
        u = u0 - K @ (s - ref)
        k1 = f(t, s, u)
        k2 = f(t + dt / 2, s + dt / 2 * k1, u)
        k3 = f(t + dt / 2, s + dt / 2 * k2, u)
        k4 = f(t + dt, s + dt * k3, u)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return s
