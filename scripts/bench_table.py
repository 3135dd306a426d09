#!/usr/bin/env python3
"""Runs omniwbc_bench (or reads its JSON output) and prints the README tables:
median time per call of omniwbc, KDL and MuJoCo for each quantity and robot,
with the ratios peer / omniwbc.

  python3 scripts/bench_table.py [build/omniwbc_bench | results.json]
"""
import json, subprocess, sys
from collections import defaultdict

src = sys.argv[1] if len(sys.argv) > 1 else "build/omniwbc_bench"
if src.endswith(".json"):
    data = json.load(open(src))
else:
    out = subprocess.run([src, "--benchmark_repetitions=10", "--benchmark_report_aggregates_only=true",
                          "--benchmark_enable_random_interleaving=true",
                          "--benchmark_min_time=0.2", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    data = json.loads(out)

median = {}
allocs = {}
percentiles = {}
rtf = {}
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    name = b["run_name"]
    median[name] = b["real_time"] * {"ns": 1, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]]
    if "allocs_per_iter" in b:
        allocs[name] = b["allocs_per_iter"]
    if "real_time_factor" in b:
        rtf[name] = b["real_time_factor"]
    if "p99_us" in b:
        percentiles[name] = (b["p50_us"], b["p99_us"])

rows = defaultdict(dict)
for name, t in median.items():
    lib, quantity, robot = name.split("/")
    rows[(robot, quantity)][lib] = t

def fmt(t):
    return f"{t:,.0f}" if t is not None else "-"

print(f"machine: {data['context'].get('num_cpus')} x {data['context'].get('mhz_per_cpu')} MHz, "
      f"{data['context'].get('date')}\n")
print("| robot | quantity | omniwbc (ns) | KDL (ns) | MuJoCo (ns) | KDL / omniwbc | MuJoCo / omniwbc | allocs/call |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
order = ["panda7", "rbkairos10", "chain7", "chain14", "chain28"]
quantities = ["jacobian", "jdot_qd", "mass_matrix", "bias", "gravity", "model_all", "coriolis_matrix", "task_space",
              "controller_step", "plant_step", "safety_8poi"]
for robot in order:
    for q in quantities:
        r = rows.get((robot, q))
        if not r or "omniwbc" not in r:
            continue
        o, k, m = r.get("omniwbc"), r.get("kdl"), r.get("mujoco")
        ratio = lambda p: f"{p / o:.2f}x" if p else "-"
        a = allocs.get(f"omniwbc/{q}/{robot}")
        print(f"| {robot} | {q} | {fmt(o)} | {fmt(k)} | {fmt(m)} | {ratio(k)} | {ratio(m)} | {a:g} |")

for name, (p50, p99) in sorted(percentiles.items()):
    print(f"\n{name}: per-call median {p50:.2f} us, 99th percentile {p99:.2f} us "
          f"(medians over the repetitions)")

for name, f in sorted(rtf.items()):
    print(f"\n{name}: {f:,.1f}x real time ({median[name] / 1e6:.1f} ms per run of the 14 s scenario)")
b, r = rtf.get("omniwbc/sim_whole_body/rbkairos10"), rtf.get("mujoco/sim_whole_body_rollers/rbkairos10")
if b and r:
    print(f"\nbuilt-in / MuJoCo with rollers, same scenario and controller: {b / r:.1f}x")
