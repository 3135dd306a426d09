#!/usr/bin/env python3
"""Cost of calling omniwbc from Python (a benchmark, not a test).

Times Controller.update and compute_all_terms called from Python on the
smooth 1 kHz state sequence of the C++ benchmark (each joint a sine), and
the C++ figures of the same quantities from omniwbc_bench in the same run,
so the binding overhead per call is read beside them on the same machine
load:

    PYTHONPATH=build/python /usr/bin/python3 python/bench/bench_bindings.py build/omniwbc_bench
"""
import json
import subprocess
import sys
import time

import numpy as np

import omniwbc as ow


def states(m, n=2000):
    q0 = np.zeros(m.nv)
    q0[3:] = [0, -0.6, 0, -2.2, 0, 1.6, 0.8]
    t = np.arange(n)[:, None] * 1e-3
    i = np.arange(m.nv)[None, :]
    w = 2.0
    q = q0 + 0.3 * np.sin(w * t + i)
    qd = 0.3 * w * np.cos(w * t + i)
    return [np.ascontiguousarray(a) for a in q], [np.ascontiguousarray(a) for a in qd]


def per_call(fn, n, repeats=7):
    best = []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        fn(n)
        best.append((time.perf_counter_ns() - t0) / n)
    return float(np.median(best)), float(np.min(best))


def main():
    m = ow.default_robot()
    d = ow.Data(m)
    qs, qds = states(m)
    cfg = ow.ControllerConfig(mode=ow.Bodies.Whole)
    cfg.posture.kp = np.full(m.nv, 50.0)
    cfg.posture.kd = np.full(m.nv, 10.0)
    ctl = ow.Controller(m, cfg)
    ow.forward_kinematics(m, d, qs[0])
    X = ow.frame_pose(m, d, m.tool_frame)
    goal = ow.DesiredPose(X[:3, 3] + [0.05, 0, 0])
    ctl.reset(qs[0], qds[0])
    tool = m.tool_frame

    def run_ctl(n):
        upd = ctl.update
        for k in range(n):
            upd(qs[k % 2000], qds[k % 2000], goal)

    def run_all(n):
        cat = ow.compute_all_terms
        for k in range(n):
            cat(m, d, qs[k % 2000], qds[k % 2000], tool)

    def run_empty(n):
        f = ow.check
        for _ in range(n):
            f(m, d)

    rows = {
        "controller_update": per_call(run_ctl, 20000),
        "compute_all_terms": per_call(run_all, 20000),
        "check (a call that does ~nothing)": per_call(run_empty, 20000),
    }
    cpp = {}
    if len(sys.argv) > 1:
        out = subprocess.run([sys.argv[1], "--benchmark_filter=omniwbc/(controller_step|model_all)/rbkairos10$",
                              "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
                              "--benchmark_format=json"], capture_output=True, text=True, check=True)
        for b in json.loads(out.stdout)["benchmarks"]:
            if b.get("aggregate_name") == "median":
                cpp[b["run_name"].split("/")[1]] = b["real_time"] if b["time_unit"] == "ns" else b["real_time"] * 1e3
    print("| call from Python | median per call | best of 7 | C++ (same run, median) | overhead |")
    print("|---|---:|---:|---:|---:|")
    pairs = {"controller_update": "controller_step", "compute_all_terms": "model_all"}
    for name, (med, best) in rows.items():
        ref = cpp.get(pairs.get(name, ""), None)
        extra = f"{(med - ref) / 1e3:.2f} µs" if ref else "-"
        print(f"| `{name}` | {med / 1e3:.2f} µs | {best / 1e3:.2f} µs | {ref / 1e3:.2f} µs |" if ref else
              f"| `{name}` | {med / 1e3:.2f} µs | {best / 1e3:.2f} µs | - |", extra, "|")


if __name__ == "__main__":
    main()
