"""Shared fixtures of the Python tests: the source tree, the CLI (the C++
reference every binding is compared with), random states."""
import json
import os
import subprocess

import numpy as np
import pytest

import omniwbc as ow

SOURCE = os.environ.get("OMNIWBC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("OMNIWBC_CLI", os.path.join(SOURCE, "build", "omniwbc"))
ROBOTS = {
    "panda": os.path.join(SOURCE, "robots", "rbkairos_panda.yaml"),
    "ur5e": os.path.join(SOURCE, "robots", "rbkairos_ur5e.yaml"),
}


def source(*parts):
    return os.path.join(SOURCE, *parts)


def cli_json(*args):
    """Runs the omniwbc CLI (the C++ library) and parses its JSON output."""
    out = subprocess.run([CLI, *args], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def fmt(v):
    return " ".join(repr(float(x)) for x in v)


def assert_close(got, ref, scale=1.0, tol=1e-12):
    """Same shape, and every entry within tol x max(1, scale, max |ref|)."""
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    assert got.shape == ref.shape
    bound = tol * max(1.0, scale, float(np.max(np.abs(ref), initial=0.0)))
    err = float(np.max(np.abs(got - ref), initial=0.0))
    assert err <= bound, (err, bound)


def random_state(model, rng):
    lo, hi = model.lower_limits, model.upper_limits
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    q = lo + (hi - lo) * rng.uniform(0.1, 0.9, model.nv)
    q[:2] = rng.uniform(-2, 2, 2)
    qd = rng.uniform(-0.5, 0.5, model.nv)
    return q, qd


@pytest.fixture(params=sorted(ROBOTS))
def robot(request):
    return request.param, ow.load_robot(ROBOTS[request.param])
