"""Kinematics, dynamics and task space from Python against the C++ library
(the CLI's JSON, 17 significant digits) on random states of both robots."""
import numpy as np
import pytest

import omniwbc as ow
from conftest import ROBOTS, assert_close as close, cli_json, fmt, random_state


def test_kinematics_match_the_library(robot):
    name, m = robot
    d = ow.Data(m)
    rng = np.random.default_rng(1)
    for frame in (m.frame_names[m.tool_frame], m.frame_names[m.flange_frame]):
        for _ in range(4):
            q, qd = random_state(m, rng)
            ref = cli_json("kin", "--robot", ROBOTS[name], "--q", fmt(q), "--qd", fmt(qd), "--frame", frame, "--json")
            ow.forward_kinematics(m, d, q, qd)
            X = ow.frame_pose(m, d, frame)
            close(X[:3, 3], ref["position"])
            close(X[:3, :3], ref["rotation"])
            close(ow.frame_jacobian(m, d, frame), ref["jacobian"])
            close(ow.frame_jdot_qd(m, d, frame, qd), ref["jdot_qd"])


def test_dynamics_and_task_space_match_the_library(robot):
    name, m = robot
    d = ow.Data(m)
    ts = ow.TaskSpace(m, ow.Bodies.Whole)
    rng = np.random.default_rng(2)
    for _ in range(4):
        q, qd = random_state(m, rng)
        ref = cli_json("dyn", "--robot", ROBOTS[name], "--q", fmt(q), "--qd", fmt(qd), "--json")
        M = ow.crba(m, d, q)
        close(M, ref["mass_matrix"])
        close(ow.coriolis_matrix(m, d, q, qd), ref["coriolis_matrix"])
        close(ow.gravity(m, d, q), ref["gravity"])
        close(ow.non_linear_effects(m, d, q, qd), ref["bias"])
        Lam, Jbar, N, mu = ow.task_space(m, d, None, ts, q, qd)
        scale = np.max(np.abs(ref["lambda"]))
        close(Lam, ref["lambda"], scale)
        close(Jbar, ref["jbar"], np.max(np.abs(ref["jbar"])))
        close(N, ref["nullspace"], np.max(np.abs(ref["nullspace"])))
        close(mu, ref["mu"], np.max(np.abs(ref["mu"])))
        # compute_all_terms fills data in place: the read-only views see it.
        ow.compute_all_terms(m, d, q, qd)
        close(d.M, ref["mass_matrix"])
        close(d.bias, ref["bias"])


def test_data_arrays_are_read_only_views_that_follow_the_workspace():
    m = ow.default_robot()
    d = ow.Data(m)
    view = d.M
    assert not view.flags.writeable
    with pytest.raises(ValueError):
        view[0, 0] = 1.0
    q1 = np.zeros(m.nv)
    q2 = q1.copy()
    q2[4] = -1.0
    ow.crba(m, d, q1)
    m1 = np.array(view)
    ow.crba(m, d, q2)
    assert not np.allclose(view, m1)  # the same memory, updated
    assert np.array_equal(view, ow.crba(m, d, q2))


def test_rnea_forward_dynamics_round_trip_and_wrench_torques(robot):
    _, m = robot
    d = ow.Data(m)
    rng = np.random.default_rng(3)
    q, qd = random_state(m, rng)
    qdd = rng.normal(size=m.nv)
    tau = ow.rnea(m, d, q, qd, qdd)
    assert np.allclose(ow.forward_dynamics(m, d, q, qd, tau), qdd, atol=1e-9)
    # J^T F: the wrench's power equals F . (J qd) for any qd.
    ow.forward_kinematics(m, d, q)
    F = rng.normal(size=6)
    point = np.array([0.01, 0.02, 0.03])
    link = m.body_names[-1]
    J = ow.point_jacobian(m, d, link, point)
    tau_ext = ow.wrench_torques(m, d, link, point, F)
    assert np.isclose(tau_ext @ qd, F @ (J @ qd), atol=1e-12)


def test_mecanum_matrix_round_trip():
    m = ow.default_robot()
    H0 = ow.wheel_matrix(m, 0.0)
    assert np.array_equal(H0, m.wheel_matrix)
    twist = np.array([0.3, -0.2, 0.5])
    w = ow.wheel_speeds_from_body_twist(m, twist)
    assert np.allclose(w, H0 @ twist, atol=1e-15)
    assert np.allclose(ow.body_twist_from_wheel_speeds(m, w), twist, atol=1e-12)


def test_shapes_dtypes_and_statuses_raise_clear_errors():
    m = ow.default_robot()
    d = ow.Data(m)
    with pytest.raises(ValueError, match=r"q: expected shape \(10,\), got \(3,\)"):
        ow.crba(m, d, np.zeros(3))
    with pytest.raises(ValueError, match=r"expected shape \(10,\), got \(2, 5\)"):
        ow.crba(m, d, np.zeros((2, 5)))
    with pytest.raises(TypeError):
        ow.crba(m, d, np.array(["a"] * 10))
    assert ow.crba(m, d, np.zeros(10, dtype=np.int64)).shape == (10, 10)  # ints are converted
    q = np.zeros(10)
    q[5] = np.nan
    with pytest.raises(ow.StatusError, match="non-finite"):
        ow.crba(m, d, q)
    with pytest.raises(KeyError, match="unknown frame 'nope'"):
        ow.frame_jacobian(m, d, "nope")
    with pytest.raises(IndexError):
        ow.frame_jacobian(m, d, 99)
    other = ow.Data(ow.load_robot(ROBOTS["ur5e"]))
    with pytest.raises(ow.StatusError, match="check"):
        ow.crba(m, other, np.zeros(10))  # data of another robot


def test_bad_files_raise_the_library_message(tmp_path):
    with pytest.raises(ow.Error, match="cannot open"):
        ow.load_robot(str(tmp_path / "missing.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nbase:\n  chassis: {mass: -3}\n")
    with pytest.raises(ow.Error) as e:
        ow.load_robot(str(bad))
    assert str(bad) in str(e.value) and ":" in str(e.value).split(str(bad))[1]  # file:line:col
    with pytest.raises(ow.Error):
        ow.load_scenarios(str(bad))


def test_inertial_regressor_is_linear_in_each_bodys_parameters(robot):
    # Summed over the bodies, Y_b pi_b with every body's own parameters is the
    # whole inverse dynamics (tau is linear in the inertial parameters).
    _, m = robot
    d = ow.Data(m)
    rng = np.random.default_rng(4)
    q, qd = random_state(m, rng)
    qdd = rng.normal(size=m.nv)
    total = np.zeros(m.nv)
    for b in range(m.nv):
        mass, com, I = m.inertia(b)
        Y = ow.inertial_regressor(m, d, b, np.eye(4), q, qd, qdd)
        assert Y.shape == (m.nv, 10)
        total += Y @ ow.inertia_parameters(mass, com, I)
    assert np.allclose(total, ow.rnea(m, d, q, qd, qdd), atol=1e-9)
