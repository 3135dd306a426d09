#!/usr/bin/env python3
"""The default demo from Python: the whole-body push of thesis Fig. 5.12
(100 N along y from 3 s to 7 s) for K = 500 N/m, and the position error in D
plotted with matplotlib.

    /usr/bin/python3 examples/python/run_demo.py [out.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import omniwbc as ow  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "..", "scenarios", "thesis", "whole_body_push.yaml")


def main(out="demo_error.png"):
    scenario = ow.load_scenario(SCENARIO, "K=500")
    sim = ow.Simulator(scenario)
    result = sim.run()
    metrics = sim.metrics()
    print(f"{scenario.label}: {result.end}, deflection {metrics['disturbance_deflection_m']:.4f} m "
          f"(F/K = {100 / 500:.4f} m), final error {metrics['final_position_error_m']:.2e} m")
    log = sim.log_columns()
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for axis in "xyz":
        ax.plot(log["t"], log[f"error_{axis}"], label=f"{axis} in D")
    ax.axvspan(3, 7, color="0.9", label="100 N push along y")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position error [m]")
    ax.set_title("Whole-body push, K = 500 N/m (omniwbc from Python)")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main(*sys.argv[1:])
