#!/usr/bin/env python3
"""Writes the example CSV files of `microcomp fit` (validation/examples/fit/).

Each file is made from known parameters plus Gaussian noise from a fixed seed
(Python's random.Random(seed).gauss), so the files are reproducible and the
fits have a known answer. Run from anywhere: python3 make_examples.py
Geometry and gas are those of the built-in device le-single-stage
(Table 3-6: r1 = 0.5 mm, r2 = 0.8 mm; Appendix B air: mu = 1.983e-5 Pa s,
rho = 1.225 kg/m^3; valve k_v = 473 N/m). See README.md for each file.
"""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
R1, R2 = 0.5e-3, 0.8e-3
MU, RHO = 1.983e-5, 1.225
K_V = 473.0
SCCM = 1.2929e-6 / 60.0  # kg/s per sccm (0 degC, 101.325 kPa air)
L = math.log(R2 / R1)
S = math.pi * (R2 * R2 - R1 * R1) / (2.0 * L)  # W = S p (Eq. 3-19)


def write(name, header, rows, fmt):
    with open(os.path.join(HERE, name), "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(fmt % v for v in r) + "\n")


def loss_factors():
    # p_L = xi1 6 mu L Q/(pi h^3) + xi2 rho Q^2/(4 pi^2 h^2 (r2+r1)^2)  (Eq. 3-22..3-24)
    # Table 3-7's printed xi at 10, 20, 30 um; 15 flows up to where the inertial
    # term is twice the viscous one; 1% noise on each pressure.
    rng = random.Random(61)
    rows = []
    for h, xi1, xi2 in [(10e-6, 0.97, 7.11), (20e-6, 0.78, 7.11), (30e-6, 0.59, 9.59)]:
        c1 = xi1 * 6.0 * MU * L / (math.pi * h ** 3)
        c2 = xi2 * RHO / (4.0 * math.pi ** 2 * h * h * (R2 + R1) ** 2)
        q_max = 2.0 * c1 / c2
        for i in range(1, 16):
            q = q_max * i / 15.0
            p = (c1 * q + c2 * q * q) * (1.0 + 0.01 * rng.gauss(0.0, 1.0))
            rows.append((h * 1e6, q * 6e7, p * 1e-3))  # um, mL/min, kPa
    write("loss_factors.csv", ["gap_height [um]", "flow [mL/min]", "pressure_drop [kPa]"], rows,
          "%.9g")


def ring_down():
    # x = A exp(-zeta w t) cos(w sqrt(1-zeta^2) t + phi) + x_inf, Table 3-10 under
    # load: zeta = 0.095, f = 4.0 kHz; A = 10 um, phi = 0.3 rad, x_inf = 2 um;
    # 8 periods x 50 samples; noise 1% of A.
    rng = random.Random(62)
    zeta, f, a, phi, x_inf = 0.095, 4000.0, 10e-6, 0.3, 2e-6
    w = 2.0 * math.pi * f
    rows = []
    for i in range(0, 401):
        t = i / (f * 50.0)
        x = a * math.exp(-zeta * w * t) * math.cos(w * math.sqrt(1 - zeta ** 2) * t + phi) + x_inf
        x += 0.01 * a * rng.gauss(0.0, 1.0)
        rows.append((t * 1e3, x * 1e6))  # ms, um
    write("ring_down.csv", ["time [ms]", "displacement [um]"], rows, "%.9g")


def leak():
    # M = beta dP, beta = 0.147 sccm/kPa (Table 3-8, 0.5 mm hole); 20 back
    # pressures 0.5..10 kPa; noise 1% of the full-scale leak flow.
    rng = random.Random(63)
    beta = 0.147  # sccm/kPa
    rows = []
    for i in range(1, 21):
        dp = 0.5 * i  # kPa
        rows.append((dp, beta * dp + 0.01 * beta * 10.0 * rng.gauss(0.0, 1.0)))
    write("leak.csv", ["back_pressure [kPa]", "leak_flow [sccm]"], rows, "%.9g")


def valve_curve():
    # Two-regime curve (Figure 3-32): gap h0 = 7 um (xi1 = 1) until p_lift = 2 kPa,
    # then h = h0 + S (p - p_lift)/(xi k_v) with xi = 0.9, k_v = 473 N/m;
    # Q = pi h^3 p / (6 mu L); 24 pressures 0.25..6 kPa; 1% noise on each flow;
    # written as a mass flow in sccm (m = rho Q, rho = 1.225 kg/m^3), with the
    # noise's sigma as the column flow_sigma: flows span two decades, so an
    # unweighted fit would misstate the uncertainty.
    rng = random.Random(64)
    h0, p_lift, xi = 7e-6, 2e3, 0.9
    rows = []
    for i in range(1, 25):
        p = 250.0 * i
        h = h0 + (S * (p - p_lift) / (xi * K_V) if p > p_lift else 0.0)
        q_true = math.pi * h ** 3 * p / (6.0 * MU * L)
        q = q_true * (1.0 + 0.01 * rng.gauss(0.0, 1.0))
        # kPa, sccm, and the 1-sigma of the flow (1% of reading) the fit weights by
        rows.append((p * 1e-3, q * RHO / SCCM, 0.01 * q_true * RHO / SCCM))
    write("valve_curve.csv", ["pressure [kPa]", "flow [sccm]", "flow_sigma [sccm]"], rows, "%.9g")


if __name__ == "__main__":
    loss_factors()
    ring_down()
    leak()
    valve_curve()
