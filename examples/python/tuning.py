#!/usr/bin/env python3
"""Tuning from Python: sweep the translational stiffness K of the whole-body
push and plot the measured deflection against F/K.

    /usr/bin/python3 examples/python/tuning.py [out.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import omniwbc as ow  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "..", "scenarios", "thesis", "whole_body_push.yaml")
FORCE = 100.0  # N, the scenario's push


def deflection(K):
    scenario = ow.load_scenario(SCENARIO, "K=500")
    k = np.array(scenario.controller.K)
    k[0, 0] = k[1, 1] = k[2, 2] = K
    scenario.controller.K = k
    sim = ow.Simulator(scenario)
    result = sim.run(record=True)
    m = sim.metrics()
    return m["disturbance_deflection_m"] if result.completed else np.nan


def main(out="tuning_deflection.png"):
    Ks = np.array([300, 500, 800, 1200, 2000, 3500, 5000])
    d = np.array([deflection(K) for K in Ks])
    for K, x in zip(Ks, d):
        print(f"K = {K:5.0f} N/m: deflection {x:.4f} m, F/K {FORCE / K:.4f} m, ratio {x * K / FORCE:.3f}")
    fig, ax = plt.subplots(figsize=(6, 3.4))
    ax.loglog(Ks, FORCE / Ks, "k--", label="F/K")
    ax.loglog(Ks, d, "o-", label="simulated (built-in engine)")
    ax.set_xlabel("K [N/m]")
    ax.set_ylabel("deflection under 100 N [m]")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main(*sys.argv[1:])
