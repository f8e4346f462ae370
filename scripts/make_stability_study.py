#!/usr/bin/env python3
"""Writes data/studies/stability.json, the stability maps of the force loop
(docs/stability.md): every case sweeps the same grid of k_f / k_hat_f and
delays, so the file is generated.

Usage: scripts/make_stability_study.py data/studies/stability.json
"""
import json
import sys

# The material's stiffness [N/m]: stiff enough that at the boundary the
# normal row's speed (k F_d r / k_f) stays within the joints' speed bounds.
KF = 1e5
# k_f / k_hat_f from 1 to 1000, 8 values per decade.
R = [round(10 ** (i / 8), 4) for i in range(25)]
DELAYS = [0, 1, 2, 5]
# k_hat_f = k_f / r, to six digits.
khat = [float('%.6g' % (KF / r)) for r in R]
grid = {"controller.k_f_N_per_m": khat, "plant.delay.measurement_ticks": DELAYS}
# A case: the grid over the defaults, one run unless `runs` says otherwise.
def case(name, desc, **over):
    c = {"name": name, "description": desc, "sweep": {"grid": grid}, "runs": [{"name": "rnn"}]}
    c.update(over)
    return c
study = {
 "study": "stability",
 "description": "Where the force loop goes unstable: the planar arm presses a fixed point of a stiff plane (k_f = 1e5 N/m) with the controller's stiffness estimate off by r = k_f / k_hat_f from 1 to 1000 (8 values per decade) and the force reading 0, 1, 2 or 5 ticks late, at 1 kHz and 100 Hz, on ideal joints and on the PI velocity servo; and the same mismatches with RLS estimating k_f online. Each map is drawn against the loop model's boundary. docs/stability.md.",
 "defaults": {
  "robot": {"urdf": "../robots/planar4.urdf", "tool_link": "tool", "task_space": "xy"},
  "limits": {"q_min": [-2]*4, "q_max": [2]*4, "dq_max": [2]*4, "tau_max": [10]*4},
  "plant": {"tracking": "prescribed", "stiffness_N_per_m": KF, "damping_Ns_per_m": 0,
            "gravity_m_per_s2": [0, -9.81, 0]},
  "surface": {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0]},
  "reference": {"type": "fixed_point", "x_d": [0.3, 0.0], "force_N": 10},
  # The elbow the torque term settles in at this target: from the paper's
  # start its null-space sweep at the speed bounds, on a pose 20-50 ms old
  # (100 Hz, 2 or 5 ticks late), lifts the tool off at any r.
  "q0": {"ik": {"seed": [0.0825, 0.157, 0.4593, -1.99]}},
  "gains": {"alpha": 10, "beta": 10, "eps": 0.005, "k": 8},
  "controller": {"formulation": "conditioned", "mode": "converged", "rho": 0.05},
  "control_rate_hz": 1000,
  "duration_s": 2,
  "settle_s": 1,
  "log": {"csv": False},
  "seed": 1
 },
 "cases": [
  case("prescribed_1khz", "Ideal joints at 1 kHz: the loop gain per tick is a = 0.008 r."),
  case("prescribed_100hz", "Ideal joints at 100 Hz: a = 0.08 r.", control_rate_hz=100),
  case("servo_1khz", "The PI velocity servo (40 Hz, updated at 1 kHz) at a 1 kHz control rate.",
       plant={"tracking": "servo"}),
  case("servo_100hz", "The PI velocity servo (40 Hz, updated at 1 kHz) at a 100 Hz control rate.",
       plant={"tracking": "servo"}, control_rate_hz=100),
  case("servo_1khz_model", "As servo_1khz with what the loop model assumes: no torque term (rnn_noopt: no null-space motion) and an error-controlled integrator (Runge-Kutta-Merson) for the stiff contact.",
       plant={"tracking": "servo", "integrator": "runge_kutta_merson"}, runs=[{"name": "rnn_noopt", "controller": {"variant": "rnn_noopt"}}]),
  case("rls_1khz", "Ideal joints at 1 kHz, k_f estimated online by RLS with covariance resetting, starting from k_f / r.",
       controller={"k_f_estimator": {"type": "rls", "reset_innovation_N": 1}}),
 ]
}
with open(sys.argv[1], "w") as f:
    json.dump(study, f, indent=1)
    f.write("\n")
