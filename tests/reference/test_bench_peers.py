"""A short pass of the benchmark machinery (scripts/bench): the criterion code, the reference run
and the numba peer, on problem 2 cut to 0.3 s (two support crossings). No time is asserted.
Run: .venv/bin/python -m pytest tests/reference/test_bench_peers.py -q  (a few seconds once numba's
cache is warm; the first run compiles, about 15 s)
"""

import dataclasses
import os
import subprocess
import sys

import numpy as np
import pytest

import bench_peers
import problem2 as p2
import problem2_numba as nb

T_END = 0.3
HERE = os.path.dirname(os.path.abspath(__file__))


@pytest.fixture(scope="module")
def reference():
    params = dataclasses.replace(p2.Params(), t_end=T_END)
    t, ch, _ = p2.simulate_full(rtol=1e-12, atol=1e-14, params=params)
    return t, ch


def test_relative_errors_by_hand():
    """max |a - b| over the reference's peak-to-peak, per channel; the worst one named."""
    ref = {n: np.array([0.0, 2.0, 1.0]) for n in p2.CRITERION_CHANNELS}
    got = {n: ref[n].copy() for n in p2.CRITERION_CHANNELS}
    got["body.ry"] = ref["body.ry"] + np.array([0.0, 0.0, 3e-6])
    errs = p2.relative_errors(got, ref)
    assert errs["body.ry"] == pytest.approx(1.5e-6, rel=1e-9)
    assert all(errs[n] == 0.0 for n in p2.CRITERION_CHANNELS if n != "body.ry")
    assert p2.worst_error(got, ref) == (errs["body.ry"], "body.ry")


def test_reference_command_writes_what_the_rust_bench_reads(tmp_path):
    """`bench_peers.py reference` writes time + every criterion channel on the 1 ms grid, with
    full precision (the values read back equal a direct run's to the last bit), and its self-check
    against RK45 at rtol 1e-11 is far inside the criterion."""
    out = tmp_path / "ref.csv"
    r = subprocess.run(
        [sys.executable, os.path.join(HERE, "bench_peers.py"), "reference", "--out", str(out), "--t-end", "0.15"],
        capture_output=True,
        text=True,
        check=True,
    )
    check = float(next(ln for ln in r.stdout.splitlines() if ln.startswith("RESULT")).split("worst=")[1].split()[0])
    assert check < 1e-8
    t, ch = bench_peers.read_reference(str(out))
    np.testing.assert_array_equal(t, np.arange(151) * 1e-3)
    assert set(p2.CRITERION_CHANNELS) <= set(ch)
    params = dataclasses.replace(p2.Params(), t_end=0.15)
    _, direct, _ = p2.simulate_full(rtol=1e-12, atol=1e-14, params=params)
    np.testing.assert_array_equal(ch["rear_left_tire.force"], direct["rear_left_tire.force"])


@pytest.mark.parametrize("method,param", [("rk4", 2.5e-4), ("dp5", 1e-9)])
def test_numba_peer_meets_the_criterion(reference, method, param):
    """The numba model (its own right-hand side, sin/cos by recurrence, its own integrators)
    agrees with scipy's converged run of problem2.py within the criterion; rk4 costs exactly four
    evaluations per step."""
    _, ref = reference
    _, ch, st = nb.run(method, rtol=param, h=param, t_end=T_END)
    worst, name = p2.worst_error(ch, ref)
    assert worst < 1e-6, (worst, name)
    if method == "rk4":
        assert st["nfev"] == 4 * st["steps"]


def test_numba_sees_the_tires():
    """A wrong right-hand side would still agree with itself: the peer's tire force at rest is the
    static load of problem2.Model (lever rule), and it moves once the front contacts are on."""
    _, ch, _ = nb.run("rk4", h=5e-4, t_end=0.2)
    model = p2.Model()
    q0 = model.static_equilibrium()
    static = model.p.k_tire * (model.g_tire @ q0)
    assert ch["front_left_tire.force"][0] == pytest.approx(static[0], rel=1e-12)
    assert ch["rear_right_tire.force"][0] == pytest.approx(static[3], rel=1e-12)
    assert np.ptp(ch["front_left_tire.force"]) > 1.0


def test_numba_dp5_steps_are_not_capped_by_the_output_grid(reference):
    """The numba DP5 has dense output (issue 13: the peer the issue describes): it steps to the
    support crossings only, so a ten times finer output grid costs no evaluation more, and the
    points the two grids share agree to the interpolant's accuracy (well inside the criterion)."""
    _, ref = reference
    _, coarse, st1 = nb.run("dp5", rtol=1e-5, t_end=T_END, dt_out=1e-3)
    _, fine, st2 = nb.run("dp5", rtol=1e-5, t_end=T_END, dt_out=1e-4)
    assert st1["nfev"] == st2["nfev"], (st1, st2)
    assert st1["steps"] < T_END / 1e-3, st1  # fewer steps than output points
    for name in coarse:
        a, b = coarse[name], fine[name][::10]
        assert np.max(np.abs(a - b)) <= 1e-7 * np.ptp(ref[name]), name
