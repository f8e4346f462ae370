#!/usr/bin/env python3
"""Writes data/studies/online_kf.json, the step experiments of the online
stiffness estimators (docs/identify.md, "Online estimators"): every case
runs the same five estimators and a fixed k̂_f, so the file is generated.

Usage: scripts/make_online_kf_study.py data/studies/online_kf.json
"""
import json
import sys

# The desired normal force [N]: small enough that a tenfold stiffening
# keeps the planar arm's contact torque within its 10 N m bounds.
F = 2.0



def estimator_runs(k0, prior_sd=None):
    sd = prior_sd if prior_sd else 10 * k0
    runs = []
    specs = [
      ("rls", "recursive least squares, forgetting 0.995", {"type": "rls", "forgetting": 0.995}),
      ("rls_reset", "the same with covariance resetting at a 0.5 N prediction error", {"type": "rls", "forgetting": 0.995, "reset_innovation_N": 0.5}),
      ("kalman", "Kalman filter on a random walk", {"type": "kalman", "force_sd_N": 0.02}),
      ("adaptive", "indirect adaptive law (normalised gradient)", {"type": "adaptive"}),
      ("hunt_crossley", "real-time Hunt–Crossley, two stages, resetting at 0.5 N", {"type": "hunt_crossley", "forgetting": 0.995, "reset_innovation_N": 0.5}),
    ]
    for name, desc, e in specs:
        e = dict(e); e["prior_sd_N_per_m"] = sd; e["min_force_N"] = 0.1
        runs.append({"name": name, "description": desc, "controller": {"k_f_N_per_m": k0, "k_f_estimator": e}})
    runs.append({"name": "fixed", "description": "k̂_f fixed at the prior's value", "controller": {"k_f_N_per_m": k0}})
    return runs

def step(k0, k1, t): return {"stiffness_N_per_m": k0, "stiffness_schedule": [{"t_s": t, "stiffness_N_per_m": k1}]}
press_ref = {"type": "fixed_point", "x_d": [0.3, 0.0], "force_N": F, "force_amplitude": 0.25, "force_omega_rad_per_s": 3.14159}
line_ref = {"type": "trajectory", "center": [0.3, 0.0], "sin_amplitude": [0.08, 0.0], "omega_rad_per_s": 0.5,
            "force_N": F, "force_amplitude": 0.25, "force_omega_rad_per_s": 3.14159}

def press(name, k0, k1, desc, tau=None):
    c = {"name": name, "description": desc, "plant": step(k0, k1, 5.0), "reference": press_ref, "runs": estimator_runs(k0)}
    if tau: c["limits"] = {"tau_max": [tau]*4}
    return c

def line(name, k0, k1, desc, tau=None):
    c = {"name": name, "description": desc, "plant": step(k0, k1, 12.0), "reference": line_ref,
            "duration_s": 24, "settle_s": 8, "runs": estimator_runs(k0)}
    if tau: c["limits"] = {"tau_max": [tau]*4}
    return c

def prior(name, k, k0, desc):
    return {"name": name, "description": desc, "plant": {"stiffness_N_per_m": k}, "reference": press_ref, "runs": estimator_runs(k0, 10 * max(k, k0))}
study = {
 "study": "online_kf",
 "description": "Online stiffness estimation in the loop: steps of the material's stiffness under a fixed-point press and along a line (one and two decades, both ways), a path across two materials, a prior off tenfold; each estimator against k̂_f fixed at the prior and the offline fit of the same log (docs/identify.md, \"Online estimators\").",
 "defaults": {
  "control_rate_hz": 1000,
  "controller": {"formulation": "conditioned", "mode": "converged", "rho": 0.05},
  "gains": {"alpha": 10, "beta": 10, "eps": 0.005, "k": 8},
  "limits": {"dq_max": [2]*4, "q_max": [2]*4, "q_min": [-2]*4, "tau_max": [10]*4},
  "plant": {"damping_Ns_per_m": 0, "gravity_m_per_s2": [0, -9.81, 0], "tracking": "prescribed"},
  "robot": {"task_space": "xy", "tool_link": "tool", "urdf": "../robots/planar4.urdf"},
  "surface": {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0]},
  "sensors": {"force_noise_N": 0.02},
  "q0": {"ik": {"seed": [1.57, -1.26, -0.52, -0.52]}},
  "duration_s": 12, "settle_s": 4, "seed": 1,
  "report": {"run_figures": False, "animation": False, "k_f_segments": True},
  "frames_s": []
 },
 "cases": [
  press("press_soft_to_hard", 1000, 10000, "A fixed-point press with a varying force; at 5 s the material stiffens tenfold."),
  press("press_hard_to_soft", 10000, 1000, "The same press; at 5 s the material softens tenfold."),
  press("press_soft_to_hard_2dec", 1000, 100000, "The press; at 5 s the material stiffens a hundredfold. The torque bounds are 100 N m here: the step puts 200 N on the tool before any controller can act, about 60 N m at the joints.", 100),
  press("press_hard_to_soft_2dec", 100000, 1000, "The press; at 5 s the material softens a hundredfold (torque bounds 100 N m, as in the stiffening case).", 100),
  line("line_soft_to_hard", 1000, 10000, "Along a line on the plane (F_d varying); at 12 s the material stiffens tenfold."),
  line("line_hard_to_soft", 10000, 1000, "Along the line; at 12 s the material softens tenfold."),
  line("line_soft_to_hard_2dec", 1000, 100000, "Along the line; at 12 s the material stiffens a hundredfold (torque bounds 100 N m, as for the press).", 100),
  line("line_hard_to_soft_2dec", 100000, 1000, "Along the line; at 12 s the material softens a hundredfold (torque bounds 100 N m).", 100),
  {"name": "line_two_materials", "description": "Along the line across two materials: 1000 N/m for x < 0.33 m, 5000 N/m beyond; the tool crosses the boundary every half period.",
   "plant": {"stiffness_N_per_m": 1000, "stiffness_regions": [{"min_m": [0.33, -1, -1], "max_m": [1, 1, 1], "stiffness_N_per_m": 5000}]},
   "reference": line_ref, "duration_s": 30, "settle_s": 8, "runs": estimator_runs(1000)},
  prior("prior_tenth", 3000, 300, "A press on a 3000 N/m material with a prior of 300 N/m (0.1 times)."),
  prior("prior_tenfold", 3000, 30000, "The press with a prior of 30000 N/m (10 times)."),
  {"name": "press_hunt_crossley", "description": "A press on a Hunt–Crossley material, F = k δ^1.5 (no damping); at 5 s k grows tenfold (2e4 to 2e5 N/m^1.5).",
   "plant": {"contact_law": "hunt_crossley", "exponent": 1.5, "stiffness_N_per_m": 20000, "stiffness_schedule": [{"t_s": 5.0, "stiffness_N_per_m": 200000}]}, "reference": press_ref,
   "runs": estimator_runs(1400)},
 ]
}
with open(sys.argv[1], "w") as out:
    json.dump(study, out, indent=1, ensure_ascii=False)
    out.write("\n")
