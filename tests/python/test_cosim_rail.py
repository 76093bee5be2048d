"""Active wheelset steering by co-simulation (examples/cosim/rail_active_steering.py): the
guideway coach FMU (examples/rail/coach_active.json) and a pythonfmu steering controller, driven
by an fmpy master loop, against the same law built from guideway's elements in one native run.

Run from the repository root after `cargo build --release`:
    python -m pytest tests/python/test_cosim_rail.py -s
"""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples" / "cosim"))
import rail_active_steering as ras  # noqa: E402
from cosim_common import GUIDEWAY  # noqa: E402

if not GUIDEWAY.is_file():
    pytest.skip(f"{GUIDEWAY} missing: run `cargo build --release`", allow_module_level=True)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    work = tmp_path_factory.mktemp("cosim_rail")
    model = json.loads(ras.MODEL.read_text())
    plant, ctl = ras.build_all(work / "fmus")
    return {
        "model": model,
        "passive": ras.angle_of_attack(ras.simulate(model, work, "passive"), model),
        "mono": ras.angle_of_attack(ras.simulate(ras.monolithic(model), work, "monolithic"), model),
        "cosim": {h: ras.angle_of_attack(ras.run_cosim(plant, ctl, model, h), model)
                  for h in (2e-3, 1e-3)},
    }


def on_native_times(cosim, native_t):
    t, aoa = cosim
    pick = np.searchsorted(t, native_t - 1e-9)
    assert np.allclose(t[pick], native_t, atol=1e-9, rtol=0)
    return aoa[:, pick]


def test_cosim_converges_to_the_monolithic_steering_law(runs):
    """(a) The co-simulated controller against the monolithic model over the whole run
    (tangent, transition, curve). The torque over [t_k, t_k + h] is the law at t_k, held: an
    error O(h), so halving h halves the difference; at 1 ms it is below 1e-3 of the largest
    angle of attack."""
    tm, am = runs["mono"]
    peak = np.abs(am).max()
    errs = {h: np.abs(on_native_times(c, tm) - am).max() for h, c in runs["cosim"].items()}
    print(f"\nmax |aoa co-sim - aoa monolithic| (peak {peak * 1e3:.3f} mrad): "
          + ", ".join(f"{e * 1e3:.2e} mrad at {h * 1e3:g} ms" for h, e in errs.items()))
    assert errs[1e-3] < 1e-3 * peak
    order = np.log2(errs[2e-3] / errs[1e-3])
    assert 0.8 < order < 1.3, order


def test_active_steering_lowers_the_angle_of_attack_in_the_curve(runs):
    """(b) In the steady curve, the largest angle of attack of the four wheelsets with the
    co-simulated controller is lower than the passive coach's by the factor the monolithic model
    gives (to 0.1 %), and that factor is a real improvement (> 2): the primary yaw springs hold
    the passive wheelsets away from the radial position, the law cancels their moment there."""
    tp, ap = runs["passive"]
    tm, am = runs["mono"]
    tc, ac = runs["cosim"][1e-3]
    sp, sm, sc = (np.abs(ras.steady(t, a)).max() for t, a in ((tp, ap), (tm, am), (tc, ac)))
    f_mono, f_cosim = sp / sm, sp / sc
    print(f"\nsteady |aoa| max: passive {sp * 1e3:.3f}, monolithic {sm * 1e3:.3f}, co-sim {sc * 1e3:.3f} mrad;"
          f" factor {f_cosim:.3f} (monolithic {f_mono:.3f})")
    assert abs(f_cosim / f_mono - 1) < 1e-3
    assert f_mono > 2.0
    # Every wheelset gains, not only the worst one (the passive trailing axles run at about
    # three times the leading ones' angle, the active ones alike).
    assert np.all(np.abs(ras.steady(tc, ac)) < np.abs(ras.steady(tp, ap)).max() / 2)


def test_the_example_writes_its_figure(tmp_path):
    ras.main(tmp_path)
    svg = (tmp_path / "angle_of_attack.svg").read_text()
    assert svg.startswith("<svg") or "<svg" in svg[:200]
    assert "active_cosim.aoa1" in svg and "passive.aoa4" in svg
