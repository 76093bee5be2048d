"""More importers of guideway's FMUs (issue 15):

- fmu-manipulation-toolbox 2.0: its checker (`fmutool -check`: generic conformity and semantic
  checks) on EVERY example's FMU must say compliant with no error or warning; its container
  (`fmucontainer`) of two guideway FMUs runs, and each inner FMU's outputs equal the native run's.
- ecospy (ecos, an independent C++ master): in-process and out-of-process (its proxyfmu
  binary), compared with the native run within 1e-9 of the channel's peak.

scripts/lib/env.sh installs what ecospy needs beyond pip: Debian's libtbb12 and the run bit on
the proxyfmu binary it ships.

    python -m pytest tests/python/test_importers.py
"""

import csv
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
GUIDEWAY = Path(os.environ.get("GUIDEWAY_BIN", REPO / "target" / "release" / "guideway"))
VENV_BIN = Path(os.sys.executable).parent
EXAMPLES = sorted(
    p
    for pattern in ("*.json", "*/*.json")
    for p in (REPO / "examples").glob(pattern)
)

if not GUIDEWAY.is_file():
    pytest.skip(f"{GUIDEWAY} missing: run `cargo build --release`", allow_module_level=True)


def export(model: Path, out: Path) -> Path:
    subprocess.run([str(GUIDEWAY), "export", str(model), "-o", str(out)],
                   check=True, capture_output=True, text=True)
    return out


def native(model: Path, out: Path):
    subprocess.run([str(GUIDEWAY), "simulate", str(model), "-o", str(out), "--quiet"],
                   check=True, capture_output=True)
    with open(out / "results.csv", newline="") as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {n: data[:, j] for j, n in enumerate(names)}


def tool(name: str) -> str:
    exe = shutil.which(name) or str(VENV_BIN / name)
    if not Path(exe).exists():
        pytest.skip(f"{name} missing: fmu-manipulation-toolbox (tests/requirements.txt)")
    return exe


@pytest.mark.parametrize("model", EXAMPLES, ids=lambda p: str(p.relative_to(REPO / "examples")))
def test_fmutool_checker_finds_every_fmu_compliant(model, tmp_path):
    fmu = export(model, tmp_path / f"{model.stem}.fmu")
    r = subprocess.run([tool("fmutool"), "-input", str(fmu), "-check"],
                       capture_output=True, text=True, timeout=120)
    log = r.stdout + r.stderr
    assert r.returncode == 0, log
    assert "This FMU seems to be compliant with FMI-2.0." in log, log
    assert "No semantic error against the FMI-2 standard." in log, log
    bad = [ln for ln in log.splitlines() if ln.split("|")[0].strip() in ("ERROR", "WARNING", "CRITICAL")]
    assert bad == [], log


def test_fmucontainer_of_two_guideway_fmus_runs_as_the_natives(tmp_path):
    """problem 2 and the ISO 8608 quarter car side by side in one container FMU (1 ms steps),
    run by fmpy: each exposed output equals the native run's at every native sample."""
    fmpy = pytest.importorskip("fmpy")
    p2 = REPO / "examples" / "problem2_elevated_guideway.json"
    qc = REPO / "examples" / "quarter_car_iso8608.json"
    export(p2, tmp_path / "p2.fmu")
    export(qc, tmp_path / "qc.fmu")
    (tmp_path / "pair.csv").write_text(
        "rule;from_fmu;from_port;to_fmu;to_port\n"
        "FMU;p2.fmu;;;\nFMU;qc.fmu;;;\n"
        "OUTPUT;p2.fmu;body.z;;p2_body_z\nOUTPUT;p2.fmu;left_span1.midspan;;p2_midspan\n"
        "OUTPUT;qc.fmu;body.z;;qc_body_z\nOUTPUT;qc.fmu;body.z.acc;;qc_body_acc\n")
    h, stop = 1e-3, 2.0
    r = subprocess.run([tool("fmucontainer"), "-container", f"pair.csv:{h}", "-fmu-directory", str(tmp_path)],
                       capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert r.returncode == 0 and (tmp_path / "pair.fmu").is_file(), r.stdout + r.stderr
    res = fmpy.simulate_fmu(str(tmp_path / "pair.fmu"), stop_time=stop, step_size=h, output_interval=h,
                            output=["p2_body_z", "p2_midspan", "qc_body_z", "qc_body_acc"])
    for model, pairs in ((p2, [("p2_body_z", "body.z"), ("p2_midspan", "left_span1.midspan")]),
                         (qc, [("qc_body_z", "body.z"), ("qc_body_acc", "body.z.acc")])):
        nat = native(model, tmp_path / model.stem)
        for mine, theirs in pairs:
            t = nat["time"]
            keep = t <= stop + 1e-12
            idx = np.searchsorted(res["time"], t[keep] - 1e-9)
            assert np.allclose(res["time"][idx], t[keep], atol=1e-9), "container grid is not the native one"
            got = res[mine][idx]
            want = nat[theirs][keep]
            scale = np.abs(want).max()
            err = np.abs(got - want).max() / scale
            print(f"\ncontainer {mine} vs native {model.stem} {theirs}: max |d| / peak = {err:.1e}")
            assert err <= 1e-9, (mine, err)


ECOS_CASES = [("problem2_elevated_guideway.json", ["body.z", "left_span1.midspan", "body.z.acc"], 1e-3),
              ("quarter_car_iso8608.json", ["body.z", "body.z.acc"], 1e-3)]


@pytest.mark.parametrize("proxy", [False, True], ids=["in-process", "out-of-process"])
@pytest.mark.parametrize("case", ECOS_CASES, ids=[c[0] for c in ECOS_CASES])
def test_ecospy_master_agrees_with_native(case, proxy, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # ecos writes logs/ into the current folder
    ecospy = pytest.importorskip("ecospy", reason="ecospy missing (tests/requirements.txt)")
    name, channels, h = case
    model = REPO / "examples" / name
    fmu = export(model, tmp_path / "m.fmu")
    nat = native(model, tmp_path / "native")
    uri = f"proxyfmu://localhost?file={fmu}" if proxy else str(fmu)
    ss = ecospy.EcosSimulationStructure()
    ss.add_model("m", uri)
    sim = ecospy.EcosSimulation(structure=ss, step_size=h)
    try:
        sim.init()
        t = nat["time"]
        # The native samples on the master's grid (every sample here: both write every 1 ms).
        marks = [k for k in range(1, len(t)) if abs(t[k] / h - round(t[k] / h)) < 1e-9][:1500]
        got = {c: [] for c in channels}
        step = 0
        for k in marks:
            while step < round(t[k] / h):
                sim.step()
                step += 1
            assert abs(sim.get_time() - t[k]) < 1e-9, (sim.get_time(), t[k])
            for c in channels:
                got[c].append(sim.get_real(f"m::{c}"))
    finally:
        sim.terminate()
        sim.free()
    for c in channels:
        want = nat[c][marks]
        err = np.abs(np.array(got[c]) - want).max() / np.abs(nat[c]).max()
        print(f"\necos {'proxyfmu' if proxy else 'in-process'} {name} {c}: {len(marks)} points, max |d| / peak = {err:.1e}")
        assert err <= 1e-9, (c, err)
