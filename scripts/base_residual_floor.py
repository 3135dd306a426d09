#!/usr/bin/python3
"""The base collision detector's residual in logged runs (docs/collision.md,
"Not solved: the base pushing slowly"): r = v_model - v, v_model the
first-order model of the base's velocity loop (time constant T) fed the logged
base command, as estimation/base_collision_detector.cpp computes it. For each
contact-free run it reports the largest |r| (disturbance windows left out),
and it searches thresholds scheduled on the model's speed and an envelope of
its acceleration, c0 + cv |v_m| + ca env(|a_m|), for the earliest detection
(two cycles above) of the slow push in CONTACT_CSV with no run above 0.8 of it.

  scripts/base_residual_floor.py CONTACT_CSV RUN_CSV...    (logs at 1 kHz)

The CSVs come from `omniwbc sim FILE --engine mujoco` with
`outputs: {log_rate_hz: 1000}`; CONTACT_CSV has a contact_force column."""
import csv
import sys

import numpy as np

T, DT = 0.01, 1e-3  # the MuJoCo wheel servos' time constant (mujoco.model.wheel_time_constant), the step


def load(path):
    rows = list(csv.reader(open(path)))
    head = rows[0]
    data = np.array([[float(x) if x not in ("", "nan") else np.nan for x in r] for r in rows[1:]])
    return {name: data[:, i] for i, name in enumerate(head)}


def residual(log):
    v = np.stack([log["qd_base_x"], log["qd_base_y"]], 1)
    cmd = np.stack([log["base_cmd_x"], log["base_cmd_y"]], 1)
    vm, gain = np.zeros(2), 1 - np.exp(-DT / T)
    r, speed, accel = [], [], []
    for k in range(len(v)):
        accel.append(np.linalg.norm(cmd[k] - vm) / T)
        vm = vm + gain * (cmd[k] - vm)
        r.append(np.linalg.norm(vm - v[k]))
        speed.append(np.linalg.norm(vm))
    return np.array(r), np.array(speed), np.array(accel)


def envelope(a, tau):
    out, x, f = np.zeros_like(a), 0.0, np.exp(-DT / tau)
    for k, ak in enumerate(a):
        x = max(ak, x * f)
        out[k] = x
    return out


def main(contact_csv, run_csvs):
    runs = []
    for path in run_csvs:
        log = load(path)
        r, v, a = residual(log)
        keep = log["t"] > 0.05
        # Leave out each applied disturbance (the logged wrench) and the 0.3 s after it.
        pushed = np.abs(np.stack([log["wrench_f" + a] for a in "xyz"], 1)).sum(1) > 0
        keep &= np.convolve(pushed, np.ones(300), mode="full")[: len(pushed)] == 0
        k = int(np.argmax(np.where(keep, r, 0)))
        print("%-60s max |r| %.4f m/s at t = %.2f s (|v_m| %.3f m/s)" % (path[-60:], r[k], log["t"][k], v[k]))
        runs.append((r, v, a, keep))
    c = load(contact_csv)
    rc, vc, ac = residual(c)
    force, t = c["contact_force"], c["t"]
    i0 = int(np.argmax(force > 0))
    best = None
    for tau in (0.05, 0.1, 0.2):
        env_runs = [envelope(a, tau) for _, _, a, _ in runs]
        env_c = envelope(ac, tau)
        for c0 in (0.006, 0.008, 0.01, 0.012):
            for cv in (0.0, 0.03, 0.05, 0.08):
                for ca in (0.005, 0.01, 0.015, 0.02, 0.03):
                    worst = max((r / (c0 + cv * v + ca * e))[keep].max() for (r, v, _, keep), e in zip(runs, env_runs))
                    above = rc > c0 + cv * vc + ca * env_c
                    k = next((k for k in range(i0 + 1, len(t)) if above[k] and above[k - 1]), len(t) - 1)
                    if worst <= 0.8 and (best is None or k < best[0]):
                        best = (k, c0, cv, ca, tau, worst)
    if best is None:
        print("no schedule keeps every run below 0.8 of its threshold")
        return
    k, c0, cv, ca, tau, worst = best
    print("contact at %.3f s; the earliest detection with every run below 0.8 of the threshold: %.0f ms after it, "
          "at %.0f N (c0 %.3f m/s, cv %.2f, ca %.3f s, envelope %.2f s; worst run %.2f of it)"
          % (t[i0], 1000 * (t[k] - t[i0]), force[k], c0, cv, ca, tau, worst))


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
