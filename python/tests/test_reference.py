"""Every binding that computes a quantity against the library called directly
from C++ (omniwbc_python_reference, 17 significant digits) at random states
of both shipped robots: the same numbers to 1e-12."""
import json
import os
import subprocess

import numpy as np
import pytest

import omniwbc as ow
from conftest import ROBOTS, assert_close as same, fmt, random_state

REFERENCE = os.environ.get("OMNIWBC_PYTHON_REFERENCE", "")


@pytest.mark.skipif(not REFERENCE, reason="OMNIWBC_PYTHON_REFERENCE not set (ctest sets it)")
@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("seed", [11, 12, 13])
def test_every_quantity_equals_the_library(name, seed):
    m = ow.load_robot(ROBOTS[name])
    rng = np.random.default_rng(seed)
    q, qd = random_state(m, rng)
    qdd = rng.normal(size=m.nv)
    F = rng.normal(size=6) * 20
    point = np.array([0.01, -0.02, 0.05])
    out = subprocess.run([REFERENCE, ROBOTS[name], fmt(q), fmt(qd), fmt(qdd), fmt(F), fmt(point)],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    ref = json.loads(out.stdout)
    d = ow.Data(m)
    body = m.nv - 1
    ow.forward_kinematics(m, d, q, qd)
    same(ow.frame_pose(m, d, m.tool_frame), ref["tool_pose"])
    same(ow.frame_jacobian(m, d, m.tool_frame), ref["tool_jacobian"])
    same(ow.frame_jacobian(m, d, m.tool_frame, local=True), ref["tool_jacobian_local"])
    same(ow.point_jacobian(m, d, body, point), ref["point_jacobian"])
    same(ow.frame_jdot_qd(m, d, m.tool_frame, qd), ref["tool_jdot_qd"])
    same(ow.wrench_torques(m, d, body, point, F), ref["wrench_torques"])
    tau = ow.rnea(m, d, q, qd, qdd)
    same(tau, ref["rnea"])
    same(ow.forward_dynamics(m, d, q, qd, tau), ref["forward_dynamics"])
    same(ow.crba(m, d, q), ref["mass_matrix"])
    same(ow.mass_matrix(m, d, q), ref["mass_matrix"])
    same(ow.non_linear_effects(m, d, q, qd), ref["non_linear_effects"])
    same(ow.gravity(m, d, q), ref["gravity"])
    same(ow.coriolis_matrix(m, d, q, qd), ref["coriolis_matrix"])
    opt = ow.TaskSpaceOptions()
    opt.damping = 0.05
    for key, bodies in (("whole", ow.Bodies.Whole), ("arm", ow.Bodies.Arm)):
        Lam, Jbar, N, mu = ow.task_space(m, d, m.tool_frame, ow.TaskSpace(m, bodies), q, qd, opt)
        r = ref["task_space_" + key]
        same(Lam, r["Lambda"])
        same(Jbar, r["Jbar"])
        same(N, r["N"])
        same(mu, r["mu"])
        mass = ow.reflected_mass(m, d, body, point, [1, 0, 0], ow.TaskSpace(m, bodies), q)
        same(mass, ref["reflected_mass_" + key])
    same(ow.wheel_matrix(m, q[2]), ref["wheel_matrix"])
    same(ow.inertial_regressor(m, d, body, np.eye(4), q, qd, qdd), ref["inertial_regressor"])
