#!/usr/bin/env python3
"""The paper's Eq. (12) model (`shao2022-reduced`, 8 DOF) as a user would script it with SciPy:
a NumPy right-hand side and `solve_ivp` RK45 bounded by ptolife's step (1/60 000 s). Prints the
wall time per simulated second, for the comparison with ptolife in docs/performance.md.

    python3 scripts/scipy_eq12.py MESH_STIFFNESS_CSV [SIMULATED_S]

MESH_STIFFNESS_CSV is the `mesh_stiffness.csv` of a ptolife run of the `shao2022-reduced`
network in group 6 of the 1000 position; its `loaded` curve of pair 2-4 is k(phi). The other
parameters are the `shao2022` preset's (pipeline/presets/shao2022.yaml), the gear bodies steel
rings from bore to pitch circle as in `GearGeometry::body_volume_m3`; the engine torque carries the
`diesel-6cyl` firing orders, the load is constant, the governor is ptolife's PI, and the friction
direction switches at mid-period (ptolife regularises it about the pitch point: a comparison
either way, the same cost). What is timed is the integration only (no set-up, no output).
"""

import csv
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

RHO = 7850.0


def ring(teeth, module_mm, width_mm, bore_mm, lumped_kg, lumped_j):
    r = teeth * module_mm * 1e-3 / 2
    rb = bore_mm * 1e-3 / 2
    body = RHO * np.pi * (r * r - rb * rb) * width_mm * 1e-3
    return body + lumped_kg, body * (r * r + rb * rb) / 2 + lumped_j


def main():
    path = sys.argv[1]
    simulated_s = float(sys.argv[2]) if len(sys.argv) > 2 else 0.05
    phase, k = [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            if row["pair"] == "2-4" and row["curve"] == "loaded":
                phase.append(float(row["mesh_phase"]))
                k.append(float(row["stiffness_n_per_m"]))
    assert phase, f"{path} has no loaded curve of pair 2-4"
    phase, k = np.array(phase), np.array(k)
    order = np.argsort(phase)
    phase, k = np.append(phase[order], 1.0), np.append(k[order], k[order][0])

    m2, j2 = ring(22, 6.0, 28.0, 50.0, 3.8, 0.00084)
    m4, j4 = ring(41, 6.0, 28.0, 70.0, 4.5, 0.0)
    m5, j5 = ring(24, 3.5, 22.0, 60.0, 3.0, 0.00135)
    m45, j45 = m4 + m5, j4 + j5
    je, jl = 2.5, 1.5
    kcl, ccl, kco, cco = 20000.0, 10.0, 30000.0, 20.0
    ks, cs = 5e8, 4e5
    zeta, mu = 0.07, 0.06
    rb2 = 22 * 6e-3 / 2 * np.cos(np.radians(20))
    rb4 = 41 * 6e-3 / 2 * np.cos(np.radians(20))
    me = m2 * m45 / (m2 + m45)
    ratio = 41 / 22
    omega = 1000 * ratio * 2 * np.pi / 60
    t_pto = 1460.0
    t_e = t_pto / ratio
    kp, ki = 20.0, 40.0
    inv_m = 1 / np.array([je, j2, j45, jl, m2, m2, m45, m45])

    def rhs(t, y):
        q, v, integral = y[:8], y[8:16], y[16]
        th_e, th2, th4, th_l, x2, y2, x4, y4 = q
        err = omega - v[0]
        a = th_e
        engine = t_e * (1 + 0.8 * np.sin(3 * a) + 0.25 * np.sin(6 * a) + 0.08 * np.sin(9 * a))
        engine += kp * err + ki * integral
        phi = (22 * th2 / (2 * np.pi)) % 1.0
        km = np.interp(phi, phase, k)
        delta = rb2 * th2 - rb4 * th4 + x2 - x4
        ddelta = rb2 * v[1] - rb4 * v[2] + v[4] - v[6]
        fm = km * delta + 2 * zeta * np.sqrt(me * km) * ddelta
        ff = mu * (1.0 if phi < 0.5 else -1.0) * fm
        f = np.empty(8)
        fcl = kcl * (th_e - th2) + ccl * (v[0] - v[1])
        fco = kco * (th4 - th_l) + cco * (v[2] - v[3])
        f[0] = engine - fcl
        f[1] = fcl - rb2 * fm
        f[2] = rb4 * fm - fco
        f[3] = fco - t_pto
        f[4] = -ks * x2 - cs * v[4] - fm
        f[5] = -ks * y2 - cs * v[5] + ff
        f[6] = -ks * x4 - cs * v[6] + fm
        f[7] = -ks * y4 - cs * v[7] - ff
        return np.concatenate([v, f * inv_m, [err]])

    # The static deflection of the loaded mesh, the nominal speeds, the governor's integral at
    # rest: the integration starts where ptolife's does, up to the supports' small offsets.
    y0 = np.zeros(17)
    y0[8:12] = [omega, omega, omega / ratio, omega / ratio]
    k0 = np.interp(0.0, phase, k)
    y0[1] = t_e / rb2 / k0 / rb2
    started = time.perf_counter()
    solution = solve_ivp(rhs, (0.0, simulated_s), y0, method="RK45", max_step=1 / 60000)
    elapsed = time.perf_counter() - started
    assert solution.success, solution.message
    print(
        f"scipy {__import__('scipy').__version__} solve_ivp RK45, max_step 1/60000 s: "
        f"{simulated_s} s simulated in {elapsed:.2f} s, {solution.t.size - 1} steps, "
        f"{elapsed / simulated_s:.1f} s per simulated second"
    )


if __name__ == "__main__":
    main()
