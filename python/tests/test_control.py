"""The controller, trajectories and the plant from Python: a closed loop
driven step by step from Python converges, and equals the C++ simulator's
run of the same loop."""
import numpy as np
import pytest

import omniwbc as ow
from conftest import ROBOTS, source


def start_state(m):
    q = np.zeros(m.nv)
    if m.name == "rbkairos_panda":
        q[3:] = [0, -0.6, 0, -2.2, 0, 1.6, 0.8]
    else:
        q[3:] = [0, -1.2, 1.4, -1.8, -1.57, 0]
    return q


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("mode", [ow.Bodies.Whole, ow.Bodies.Arm])
def test_closed_loop_from_python_reaches_a_goal_5_cm_away(name, mode):
    m = ow.load_robot(ROBOTS[name])
    d = ow.Data(m)
    q = start_state(m)
    ow.forward_kinematics(m, d, q)
    X = ow.frame_pose(m, d, m.tool_frame)
    goal = ow.DesiredPose.from_matrix(X)
    goal.p = X[:3, 3] + [0.05, -0.03, 0.02]
    cfg = ow.ControllerConfig(mode=mode)
    cfg.K = np.diag([800, 800, 800, 60, 60, 60])
    cfg.posture.kp = np.r_[0, 0, 0, np.full(m.nv - 3, 20.0)]
    cfg.posture.kd = np.r_[np.full(3, 5.0), np.full(m.nv - 3, 5.0)]
    ctl = ow.Controller(m, cfg)
    pc = ow.PlantConfig()
    if mode == ow.Bodies.Arm:
        pc.base_drive = ow.BaseDrive.Locked  # what the simulator does: the base is held
    plant = ow.Plant(m, pc)
    plant.reset(q, np.zeros(m.nv))
    ctl.reset(q, np.zeros(m.nv))
    for _ in range(3000):
        assert ctl.update(plant.q, plant.qd, goal) == ow.Status.Ok, ctl.output.fault
        out = ctl.output
        assert plant.step(out.tau, out.base_velocity) == ow.Status.Ok
    ow.forward_kinematics(m, d, plant.q)
    err = np.linalg.norm(ow.frame_pose(m, d, m.tool_frame)[:3, 3] - goal.p)
    assert err < 1e-3, err
    assert np.linalg.norm(ctl.output.error.x[:3]) < 1e-3
    if mode == ow.Bodies.Arm:
        assert np.array_equal(plant.q[:3], np.zeros(3))
        assert np.array_equal(ctl.output.base_velocity, np.zeros(3))  # the arm alone does the task


def test_bad_state_gives_the_documented_safe_output():
    m = ow.default_robot()
    ctl = ow.Controller(m, ow.ControllerConfig())
    q = start_state(m)
    d = ow.Data(m)
    ow.forward_kinematics(m, d, q)
    X = ow.frame_pose(m, d, m.tool_frame)
    goal = ow.DesiredPose.from_matrix(X)
    assert ctl.update(q, np.zeros(m.nv), goal) == ow.Status.Ok
    bad = q.copy()
    bad[6] = np.inf
    assert ctl.update(bad, np.zeros(m.nv), goal) == ow.Status.NonFinite
    out = ctl.output
    assert out.safe_output and out.fault == "input q" and out.fault_index == 6
    assert np.all(np.isfinite(out.tau)) and np.array_equal(out.base_velocity, np.zeros(3))
    assert np.allclose(out.tau[3:], ow.gravity(m, d, q)[3:], atol=1e-9)  # holding with gravity
    with pytest.raises(ValueError):
        ctl.update(np.zeros(3), np.zeros(m.nv), goal)
    with pytest.raises(ow.Error):
        bad_cfg = ow.ControllerConfig()
        bad_cfg.K = -np.eye(6)
        ow.Controller(m, bad_cfg)


def test_trajectory_and_time_scaling():
    tr = ow.PoseTrajectory([0, 0, 0], [1, 0, 0], law=ow.TimeLaw.Quintic, duration=2.0)
    assert tr.duration == 2.0 and tr.path_length == pytest.approx(1.0)
    assert np.allclose(tr.at(0.0).p, [0, 0, 0]) and np.allclose(tr.at(2.0).p, [1, 0, 0])
    mid = tr.at(1.0)
    assert mid.p[0] == pytest.approx(0.5) and mid.v[0] > 0
    clock = ow.TimeScaling(2.0)
    for _ in range(1000):
        clock.step(1e-3, 0.5)  # the safety unit asks for half speed
    assert clock.rate == pytest.approx(0.5, abs=1e-9)
    assert 0.5 < clock.tau < 1.0


def test_python_loop_equals_the_cpp_simulator():
    # The same loop (controller every 1 ms, plant 1 ms, ideal sensors) driven
    # from Python and by the C++ Simulator. The set point is held (the file's
    # motion starts at 0.5 s) and the arm starts moving, so the loop brakes it.
    sc = ow.load_scenario(source("scenarios", "thesis", "whole_body.yaml"))
    sc.duration = 0.45
    qd0 = np.zeros(sc.model.nv)
    qd0[3:] = 0.3
    sc.qd0 = qd0
    sim = ow.Simulator(sc)
    assert sim.run().completed
    cols = sim.log_columns()
    m = sim.model
    ctl = ow.Controller(m, sc.controller)
    plant = ow.Plant(m, sc.plant)
    plant.reset(sc.q0, sc.qd0)
    ctl.reset(sc.q0, sc.qd0)
    q_names = [n for n in sim.log_names if n.startswith("q_")]
    tau_names = [n for n in sim.log_names if n.startswith("tau_")]
    assert len(q_names) == m.nv and len(tau_names) == m.nv
    moved = 0.0
    for k in range(len(cols["t"])):
        desired = ow.DesiredPose([cols[f"desired_{a}"][k] for a in "xyz"],
                                 [cols[f"desired_q{a}"][k] for a in "wxyz"])
        q_log = np.array([cols[n][k] for n in q_names])
        assert np.max(np.abs(plant.q - q_log)) <= 1e-12, (k, plant.q - q_log)
        moved = max(moved, float(np.max(np.abs(plant.q - sc.q0))))
        assert ctl.update(plant.q, plant.qd, desired) == ow.Status.Ok
        tau_log = np.array([cols[n][k] for n in tau_names])
        assert np.max(np.abs(ctl.output.tau - tau_log)) <= 1e-9 * max(1.0, np.max(np.abs(tau_log))), k
        assert plant.step(ctl.output.tau, ctl.output.base_velocity) == ow.Status.Ok
    assert moved > 0.01  # the comparison covers a real motion
