"""`guideway ssp` writes an SSP 1.0 archive (SystemStructure.ssd + FMUs under resources/): fmpy's
SSD reader reads it back and libcosim runs it (CosimExecution.from_ssp_file), with the
connections and the parameter binding in effect.

    python -m pytest tests/python/test_cosim_ssp.py -s
"""

import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples" / "cosim"))
import active_suspension as asus  # noqa: E402
from cosim_common import GUIDEWAY  # noqa: E402

if not GUIDEWAY.is_file():
    pytest.skip(f"{GUIDEWAY} missing: run `cargo build --release`", allow_module_level=True)

C_SKY_SSP = 2500.0  # not the controller's default (4000): the binding must take effect


@pytest.fixture(scope="module")
def system(tmp_path_factory):
    d = tmp_path_factory.mktemp("cosim_ssp")
    plant, _, ctl = asus.build_all(d)
    ssp = d / "quarter_car_skyhook.ssp"
    subprocess.run([str(GUIDEWAY), "ssp", "--fmu", f"plant={plant}", "--fmu", f"sky={ctl}",
                    "--connect", "plant.body.z.vel=sky.v_body", "--connect", "sky.force=plant.f_sky",
                    "--param", f"sky.c_sky={C_SKY_SSP}", "--stop-time", "2", "--step-size", "0.001",
                    "-o", str(ssp)],
                   check=True, capture_output=True, text=True)
    return plant, ctl, ssp


def test_archive_layout_and_fmpy_reads_it(system):
    plant, ctl, ssp = system
    with zipfile.ZipFile(ssp) as z:
        assert sorted(z.namelist()) == ["SystemStructure.ssd", "resources/plant.fmu",
                                        "resources/sky.fmu"]
        assert z.read("resources/sky.fmu") == ctl.read_bytes()
    from fmpy.ssp.ssd import read_ssd
    ssd = read_ssd(str(ssp))  # validates against the SSP 1.0 schema bundled with fmpy
    comps = {e.name: e for e in ssd.system.elements}
    assert {c.name: c.kind for c in comps["sky"].connectors} == {
        "c_sky": "parameter", "v_body": "input", "force": "output"}
    assert {"u_act", "f_sky", "body.z.vel", "body.z.acc"} <= {c.name for c in comps["plant"].connectors}
    conns = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
             for c in ssd.system.connections}
    assert conns == {("plant", "body.z.vel", "sky", "v_body"), ("sky", "force", "plant", "f_sky")}
    (pset,) = comps["sky"].parameterBindings[0].parameterValues
    assert [(p.name, float(p.value)) for p in pset.parameters] == [("c_sky", C_SKY_SSP)]


def test_ssp_refuses_an_input_as_a_connection_start(system):
    plant, ctl, ssp = system
    r = subprocess.run([str(GUIDEWAY), "ssp", "--fmu", f"plant={plant}", "--fmu", f"sky={ctl}",
                        "--connect", "sky.v_body=plant.f_sky", "-o", str(ssp.with_name("bad.ssp"))],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "not an output" in r.stderr


def test_libcosim_runs_the_ssp(system):
    libcosim = pytest.importorskip("libcosimpy")  # noqa: F841
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    plant, ctl, ssp = system
    log_output_level(CosimLogLevel.ERROR)
    h, t_end = 1e-3, 2.0
    # The step comes from the archive's OSP annotation (osp:FixedStepAlgorithm baseStepSize),
    # the one extra libcosim needs: without it and without step_size, libcosimpy 0.0.6 crashes.
    ex = CosimExecution.from_ssp_file(str(ssp))
    p = ex.slave_index_from_instance_name("plant")
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(p)}
    obs = CosimObserver.create_time_series()
    ex.add_observer(obs)
    obs.start_time_series(p, value_reference=vr["body.z.vel"], variable_type=CosimVariableType.REAL)
    ex.simulate_until(target_time=int(t_end * 1e9))
    n = int(round(t_end / h))
    _, _, v = obs.time_series_real_samples(p, vr["body.z.vel"], from_step=0, sample_count=n + 1)
    v = np.asarray(v)
    # Independent of the archive: the fmpy loop in libcosim's (Jacobi) order with the bound
    # c_sky, which test_cosim_libcosim shows equal to libcosim to round-off.
    ref = asus.run_cosim(plant, ctl, h, t_end=t_end, c_sky=C_SKY_SSP, target="f_sky",
                         scheme="jacobi")[: len(v), 1]
    other = asus.run_cosim(plant, ctl, h, t_end=t_end, target="f_sky", scheme="jacobi")[: len(v), 1]
    print(f"\nlibcosim from SSP vs fmpy Jacobi loop, c_sky = {C_SKY_SSP}: "
          f"max |dv| {np.abs(v - ref).max():.1e} m/s (vs c_sky = 4000: {np.abs(v - other).max():.1e})")
    assert np.abs(v - ref).max() < 1e-12           # round-off
    assert np.abs(v - other).max() > 1e-4          # the binding changed the run


SCHEMA = Path(__import__("fmpy").__file__).parent / "ssp" / "schema" / "SystemStructureDescription.xsd"


def xmllint_validate(ssd: bytes, tmp: Path) -> subprocess.CompletedProcess:
    """xmllint against the SSP 1.0 SystemStructureDescription schema fmpy ships (it imports
    SystemStructureCommon and SystemStructureParameterValues from beside it)."""
    f = tmp / "SystemStructure.ssd"
    f.write_bytes(ssd)
    return subprocess.run(["xmllint", "--noout", "--schema", str(SCHEMA), str(f)],
                          capture_output=True, text=True)


@pytest.mark.parametrize("connect", [True, False])
def test_ssd_is_valid_against_the_ssp_1_0_schema(system, tmp_path, connect):
    """With and without connections: an empty ssd:Connections (written when no --connect was
    given) is schema-invalid, and fmpy's reader refused the archive."""
    if not SCHEMA.is_file():
        pytest.skip(f"{SCHEMA} missing")
    import shutil
    if shutil.which("xmllint") is None:
        pytest.skip("xmllint missing (apt-get install libxml2-utils)")
    plant, ctl, _ = system
    ssp = tmp_path / "s.ssp"
    args = [str(GUIDEWAY), "ssp", "--fmu", f"plant={plant}", "--fmu", f"sky={ctl}",
            "--param", "sky.c_sky=1000", "--stop-time", "1", "--step-size", "0.001", "-o", str(ssp)]
    if connect:
        args += ["--connect", "plant.body.z.vel=sky.v_body"]
    subprocess.run(args, check=True, capture_output=True, text=True)
    with zipfile.ZipFile(ssp) as z:
        ssd = z.read("SystemStructure.ssd")
    r = xmllint_validate(ssd, tmp_path)
    assert r.returncode == 0, r.stderr
    assert (b"<ssd:Connections>" in ssd) == connect
    from fmpy.ssp.ssd import read_ssd
    got = read_ssd(str(ssp))  # fmpy validates too
    assert len(got.system.connections) == (1 if connect else 0)


@pytest.mark.parametrize("name", ["a\x01b", "a b", "a%41", "1st"])
def test_ssp_refuses_a_component_name_that_is_not_its_archive_entry(system, tmp_path, name):
    plant, _, _ = system
    out = tmp_path / "bad.ssp"
    r = subprocess.run([str(GUIDEWAY), "ssp", "--fmu", f"{name}={plant}", "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "component name" in r.stderr, r.stderr
    assert not out.exists()


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "NaN"])
def test_ssp_refuses_a_non_finite_parameter_value(system, tmp_path, value):
    plant, ctl, _ = system
    out = tmp_path / "bad.ssp"
    r = subprocess.run([str(GUIDEWAY), "ssp", "--fmu", f"plant={plant}", "--fmu", f"sky={ctl}",
                        "--param", f"sky.c_sky={value}", "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "sky.c_sky" in r.stderr and "must be finite" in r.stderr, r.stderr
    assert not out.exists()
