"""After the contact, from Python: the generalized-momentum observer's
estimate of a push at the tool (applied to the plant as J^T F, the ground
truth), collision detection latched with the link named, a declared
interaction not detected, and the retract reaction moving the set point along
the estimated force. Both robots, whole-body and arm mode."""
import numpy as np
import pytest

import omniwbc as ow
from conftest import ROBOTS
from test_control import start_state

F = np.array([0.0, 30.0, -10.0])  # N at the tool, in S


def run_push(m, mode, expected_interaction):
    d = ow.Data(m)
    q = start_state(m)
    ow.forward_kinematics(m, d, q)
    hold = ow.DesiredPose.from_matrix(ow.frame_pose(m, d, m.tool_frame))
    cfg = ow.ControllerConfig(mode=mode)
    cfg.posture.kp = np.r_[0, 0, 0, np.full(m.nv - 3, 20.0)]
    cfg.posture.kd = np.r_[np.full(3, 5.0), np.full(m.nv - 3, 5.0)]
    cfg.observer.enabled = True
    cfg.observer.detection = True
    cfg.observer.detection_threshold = 5.0
    ctl = ow.Controller(m, cfg)
    ctl.set_expected_interaction(expected_interaction)
    pc = ow.PlantConfig()
    if mode == ow.Bodies.Arm:
        pc.base_drive = ow.BaseDrive.Locked
    plant = ow.Plant(m, pc)
    plant.reset(q, np.zeros(m.nv))
    ctl.reset(q, np.zeros(m.nv))
    before = after = None
    detected_at = None
    for k in range(1500):
        assert ctl.update(plant.q, plant.qd, hold) == ow.Status.Ok, ctl.output.fault
        out = ctl.output
        tau_ext = np.zeros(m.nv)
        if k >= 500:  # the push from t = 0.5 s on
            ow.forward_kinematics(m, d, plant.q)
            J = ow.frame_jacobian(m, d, m.tool_frame)
            tau_ext = J.T @ np.r_[F, 0, 0, 0]
        if k == 499:
            before = (out.external_wrench.copy(), out.collision)
        if out.collision and detected_at is None:
            detected_at = k
        assert plant.step(out.tau, out.base_velocity, tau_ext) == ow.Status.Ok
    after = ctl.output
    return before, after, detected_at, ctl


@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("mode", [ow.Bodies.Whole, ow.Bodies.Arm])
def test_the_observer_estimates_a_push_and_detection_latches_it(name, mode):
    m = ow.load_robot(ROBOTS[name])
    (w_before, collided_before), out, detected_at, ctl = run_push(m, mode, expected_interaction=False)
    assert not collided_before
    assert np.linalg.norm(w_before[:3]) < 1.0, w_before  # no push: no force estimated
    assert out.external_wrench_valid
    # One second into the push the robot has settled against it: the estimate is the push.
    err = np.linalg.norm(out.external_wrench[:3] - F) / np.linalg.norm(F)
    assert err < 0.05, (out.external_wrench, F)
    assert out.collision
    assert 500 <= detected_at <= 520, detected_at  # within 20 ms of the push (K_O = 100/s)
    assert m.nv - m.n_arm <= out.collision_joint < m.nv, out.collision_joint  # an arm joint


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_a_declared_interaction_is_estimated_but_not_detected(name):
    m = ow.load_robot(ROBOTS[name])
    _, out, detected_at, _ = run_push(m, ow.Bodies.Whole, expected_interaction=True)
    assert detected_at is None and not out.collision
    assert np.linalg.norm(out.external_wrench[:3] - F) / np.linalg.norm(F) < 0.05


def test_the_retract_reaction_moves_the_set_point_along_the_estimated_force():
    cfg = ow.CollisionReactionConfig()
    cfg.kind = ow.ReactionKind.Retract
    cfg.retract_distance = 0.05
    cfg.retract_time = 0.5
    r = ow.CollisionReaction(cfg)
    X = np.eye(4)
    X[:3, 3] = [0.4, -0.1, 0.9]
    r.trigger(X, np.zeros(3), np.r_[F, 0, 0, 0])
    assert r.active
    u = F / np.linalg.norm(F)
    assert np.allclose(r.direction, u, atol=1e-12)
    for _ in range(600):  # 0.6 s at 1 kHz, rate 1
        p = r.step(1e-3, 1.0, np.r_[F, 0, 0, 0]).p
    assert np.allclose(p, X[:3, 3] + 0.05 * u, atol=1e-6), p
    assert np.allclose(r.desired.v, 0, atol=1e-9)
    with pytest.raises(Exception):
        bad = ow.CollisionReactionConfig()
        bad.retract_time = -1.0
        ow.CollisionReaction(bad)


def test_the_base_backs_off_its_distance_and_rests():
    m = ow.default_robot()
    d = ow.Data(m)
    q = start_state(m)
    ow.forward_kinematics(m, d, q)
    hold = ow.DesiredPose.from_matrix(ow.frame_pose(m, d, m.tool_frame))
    cfg = ow.ControllerConfig(mode=ow.Bodies.Whole)
    cfg.posture.kp = np.r_[0, 0, 0, np.full(m.nv - 3, 20.0)]
    cfg.posture.kd = np.r_[np.full(3, 5.0), np.full(m.nv - 3, 5.0)]
    cfg.base_limits.a_max = np.array([0.5, 0.5, 1.0])
    ctl = ow.Controller(m, cfg)
    plant = ow.Plant(m)
    plant.reset(q, np.zeros(m.nv))
    ctl.reset(q, np.zeros(m.nv))
    ctl.base_brake = True
    ctl.back_off_base([-0.08, 0.0], 0.1)
    assert ctl.backing_off
    top = 0.0
    for _ in range(3000):
        assert ctl.update(plant.q, plant.qd, hold) == ow.Status.Ok
        top = max(top, np.linalg.norm(ctl.output.base_velocity[:2]))
        assert plant.step(ctl.output.tau, ctl.output.base_velocity) == ow.Status.Ok
    assert abs(plant.q[0] - q[0] + 0.08) < 5e-3 and abs(plant.q[1] - q[1]) < 5e-3, plant.q[:3]
    assert top <= 0.1 + 1e-9
    assert np.linalg.norm(ctl.output.base_velocity) < 1e-6
