"""The Safe Motion Unit, identification, scenarios and the simulator from
Python against the CLI's results; the GIL is released during a run; the type
stubs list every name."""
import json
import os
import re
import subprocess
import threading
import time

import numpy as np
import pytest

import omniwbc as ow
from conftest import CLI, cli_json, source


def test_safety_check_matches_the_cli():
    path = source("examples", "safety", "person_near_tool.yaml")
    ref = cli_json("safety", "check", path, "--json")
    check = ow.load_safety_check(path)
    unit = ow.SafeMotionUnit(check.model, check.pois, check.curves, check.config)
    r = unit.evaluate(check.request)
    assert r.status == ow.Status.Ok
    assert r.scaling == pytest.approx(ref["scaling"], abs=1e-12)
    assert len(r.pois) == len(ref["pois"])
    for got, want in zip(r.pois, ref["pois"]):
        assert got.reflected_mass == pytest.approx(want["reflected_mass_kg"], rel=1e-12)
        assert got.v_safe == pytest.approx(want["v_safe_m_s"], rel=1e-12)
        assert got.active == want["active"]


def test_safety_unit_on_bad_input_stops_and_the_iso_curve():
    m = ow.default_robot()
    unit = ow.SafeMotionUnit(m)
    req = ow.SafetyRequest()
    req.q = np.zeros(3)  # wrong size
    r = unit.evaluate(req)
    assert r.status != ow.Status.Ok and r.scaling == 0.0
    # ISO/TS 15066 Annex A: v = F / sqrt(mu k), mu = (1/m_H + 1/m)^-1 (chest: 140 N, 25 N/mm, 40 kg).
    mu = 1 / (1 / 40 + 1 / 10)
    assert ow.SafetyCurve.iso("chest").speed(10.0) == pytest.approx(140 / np.sqrt(mu * 25e3), rel=1e-12)
    assert ow.SafetyCurve.iso(ow.BodyRegion.hand).speed(np.array([1.0, 2.0])).shape == (2,)
    with pytest.raises(KeyError, match="elbow"):
        ow.SafetyCurve.iso("elbow")


def test_safety_unit_measured_bound_and_protective_stop():
    # The conservative bound from Python: a base corner predicted still but
    # measured at 0.4 m/s (the base moved by the admittance), the clock already
    # at the unit's s: above the curve, so the unit stops (protective stop).
    m = ow.default_robot()
    unit = ow.SafeMotionUnit(m)
    names = [p.name for p in unit.pois]
    corner = names.index("base_front_left")
    req = ow.SafetyRequest()
    q = np.zeros(m.nv)
    q[3:] = [0, 0, 0, -2.3, 0, 2.4, 0]
    req.q = q
    req.moving = ow.Bodies.Whole
    req.twist = np.zeros(6)
    req.humans = np.array([[0.6, 0.0, 0.0]])
    rates = np.zeros(m.nv)
    rates[0] = 0.4
    req.measured_rates = rates
    req.time_rate = 0.5
    r = unit.evaluate(req)
    assert r.status == ow.Status.Ok
    assert r.pois[corner].v_predicted == pytest.approx(0.0, abs=1e-12)
    assert r.pois[corner].v_measured == pytest.approx(0.8, rel=1e-12)  # 0.4 m/s at half the nominal rate
    assert r.pois[corner].v_u == pytest.approx(0.8, rel=1e-12)
    # The clock already down to a crawl and the corner still far above its curve: the protective stop.
    req.time_rate = 0.04
    rates[0] = 2.0
    req.measured_rates = rates
    r2 = unit.evaluate(req)
    assert r2.protective_stop and r2.scaling == 0.0
    # Absurd input: a stop with its status.
    req.twist = np.array([1e155, 0, 0, 0, 0, 0])
    assert unit.evaluate(req).status == ow.Status.OutOfRange


def test_identify_com_matches_the_cli():
    path = source("examples", "identification", "thesis_wheel_loads.yaml")
    ref = cli_json("identify", "com", "--data", path, "--json")
    got = ow.identify_com(path)
    assert got["mass"] == pytest.approx(ref["mass_kg"], rel=1e-12)
    assert np.allclose(got["com"], ref["com_m"], rtol=0, atol=1e-12)
    assert set(got["uncertainty"]) == {"worst_case", "gum", "monte_carlo"}


def test_scenario_metrics_match_omniwbc_sim(tmp_path):
    path = source("scenarios", "thesis", "whole_body_push.yaml")
    out = tmp_path / "run"
    run = subprocess.run([CLI, "sim", path, "--variant", "K=500", "--out", str(out), "--quiet", "--no-plots"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    ref = json.loads((out / "metrics.json").read_text())
    ref_metrics = ref["variants"]["K=500"] if "variants" in ref else ref
    sim = ow.Simulator(ow.load_scenario(path, "K=500"))
    result = sim.run()
    assert result.completed, result.message
    got = sim.metrics()
    compared = 0
    for key, value in ref_metrics.items():
        if key in ("real_time_factor", "wall_seconds") or not isinstance(value, (int, float)) or isinstance(value, bool):
            continue
        assert got[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
        compared += 1
    assert compared >= 10
    # The push deflects the tool by F/K (docs: 0.197 m of 0.2 m).
    assert got["disturbance_deflection_m"] == pytest.approx(100 / 500, rel=0.05)
    log = sim.log
    assert log.shape[1] == len(sim.log_names) and log.shape[0] > 14000 and not log.flags.writeable
    cols = sim.log_columns()
    assert np.array_equal(cols["t"], log[:, 0])


def test_a_thinned_log_keeps_every_metric():
    # docs/simulator.md "Long runs": the in-memory log within its budget, the metrics from every step.
    scenario = ow.load_scenario(source("scenarios", "thesis", "whole_body_push.yaml"), "K=500")
    full = ow.Simulator(scenario)
    assert full.run().completed
    thin = ow.Simulator(scenario)
    thin.set_log_budget(200 * 8 * len(thin.log_names))
    assert thin.run().completed
    assert thin.log.shape[0] <= 202 and thin.log_stride > 1 and full.log_stride == 1
    assert thin.log[-1, 0] == full.log[-1, 0]
    stride = thin.log_stride
    assert np.array_equal(thin.log[:-1], full.log[:-1:stride][: thin.log.shape[0] - 1])
    a, b = full.metrics(), thin.metrics()
    for key, value in a.items():
        if key not in ("real_time_factor",):
            assert b[key] == value, key


def test_unknown_variant_and_engine_are_refused():
    path = source("scenarios", "thesis", "whole_body_push.yaml")
    with pytest.raises(KeyError, match="K=500"):
        ow.load_scenario(path, "K=7")
    with pytest.raises(ValueError, match="builtin, mujoco"):
        ow.Simulator(ow.load_scenario(path), "gazebo")


def test_a_run_releases_the_gil():
    sc = ow.load_scenario(source("scenarios", "thesis", "whole_body.yaml"))
    sc.duration = 3.0
    sim = ow.Simulator(sc)
    ticks = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    sim.run(record=False)
    wall = time.perf_counter() - t0
    done.set()
    t.join()
    # With the GIL held the counter could not move during the run.
    assert ticks[0] > 0.2 * wall / 0.001, (ticks[0], wall)


@pytest.mark.skipif(not ow.has_mujoco, reason="built without MuJoCo")
def test_mujoco_engine_from_python():
    sc = ow.load_scenario(source("scenarios", "thesis", "whole_body.yaml"))
    sc.duration = 0.3
    sim = ow.Simulator(sc, "mujoco")
    assert sim.engine == "mujoco"
    r = sim.run()
    assert r.completed, r.message
    assert np.all(np.isfinite(sim.log))


def test_the_type_stubs_name_every_public_name():
    import omniwbc._omniwbc as native
    stub = open(os.path.join(os.path.dirname(ow.__file__), "__init__.pyi")).read()
    declared = set(re.findall(r"^(?:class|def)\s+(\w+)|^(\w+)\s*:", stub, re.M))
    declared = {a or b for a, b in declared}
    public = {n for n in dir(native) if not n.startswith("_")}
    assert public - declared == set(), "missing from __init__.pyi"
    assert declared - public - {"__version__"} == set(), "in __init__.pyi but not in the module"


def test_identify_com_from_arrays_equals_the_file():
    path = source("examples", "identification", "thesis_wheel_loads.yaml")
    from_file = ow.identify_com(path)
    contacts = [[-0.215, -0.2675, -0.345], [0.215, -0.2675, -0.345], [0.215, 0.2675, -0.345], [-0.215, 0.2675, -0.345]]
    phases = [
        {"name": "level", "readings": [[54.6, 54.4], [51.4, 51.8], [58.6, 59.2], [41.7, 40.8]]},
        {"name": "tilted", "readings": [[41.9, 42.4], [67.2, 66.8], [64.5, 64.5], [29.2, 30.0]],
         "raised": [0, 3], "tilt_angle": float(np.arcsin(0.0908 / 0.430))},
    ]
    fixtures = [{"name": "bar_1", "mass": 3.2}, {"name": "bar_2", "mass": 1.4}]
    got = ow.identify_com_arrays(contacts, phases, 0.01, 0.45, fixtures, radii=[0.127] * 4)
    assert got["mass"] == pytest.approx(from_file["mass"], rel=1e-12)
    assert np.allclose(got["com"], from_file["com"], rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="contacts"):
        ow.identify_com_arrays(np.zeros((4, 2)), phases)
    # The round-wheel model (the default) needs the radii; the fixed-contact one does not.
    with pytest.raises(ow.Error, match="radius"):
        ow.identify_com_arrays(contacts, phases, 0.01, 0.45, fixtures)
    fixed = ow.identify_com_arrays(contacts, phases, 0.01, 0.45, fixtures, contact_model="fixed_contact")
    assert fixed["com"][2] == pytest.approx(got["com"][2] - 0.127, abs=1e-9)
