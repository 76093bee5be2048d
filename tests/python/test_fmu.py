"""guideway FMUs driven by fmpy, the way users load them.

Run from the repository root after `cargo build --release` (binary and runtime library):
    python -m pytest tests/python/test_fmu.py
The `guideway` binary is REPO/target/release/guideway (override with GUIDEWAY_BIN); every FMU is
exported into pytest's tmp dir.
"""

import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

REPO = Path(__file__).resolve().parents[2]
GUIDEWAY = Path(os.environ.get("GUIDEWAY_BIN", REPO / "target" / "release" / "guideway"))
# The paper's problems and the rail vehicles (examples/rail: wheelsets, curved track, actuators).
EXAMPLES = sorted((REPO / "examples").glob("*.json")) + sorted((REPO / "examples" / "rail").glob("*.json"))

if not GUIDEWAY.is_file():
    pytest.skip(f"{GUIDEWAY} missing: run `cargo build --release`", allow_module_level=True)

# A single-DOF oscillator with a force input: m z'' + c z' + k z = F, closed form below.
M, K, C, Z0 = 2.0, 200.0, 4.0, 0.01
MSD = {
    "title": "Mass-spring-damper with a force input",
    "units": "SI",
    "nodes": [{"name": "body", "components": ["z"]}],
    "elements": [
        {"type": "mass", "name": "body_mass", "node": "body", "mass": M},
        {"type": "spring", "name": "spring", "b": {"node": "body"}, "direction": "z", "k": K},
        {"type": "damper", "name": "damper", "b": {"node": "body"}, "direction": "z", "c": C},
    ],
    "options": {"integrator": {"method": "rk4"}, "step": 0.001, "end_time": 2.0, "gravity": False},
    "initial": {"type": "values", "displacements": {"body.z": Z0}},
    "outputs": {"interval": 0.01, "channels": ["body.z", "body.z.acc"]},
    "fmi": {
        "parameters": [
            {"name": "k", "path": "elements.spring.k"},
            {"name": "c", "path": "elements.damper.c", "tunable": True},
        ],
        "inputs": [{"type": "force", "name": "F", "node": "body", "direction": "z"}],
    },
}


def closed_form(t, k=K, c=C, m=M, z0=Z0, a=0.0):
    """m z'' + c z' + k z = a t, z(0) = z0, z'(0) = 0 (underdamped)."""
    w = math.sqrt(k / m)
    zeta = c / (2.0 * math.sqrt(k * m))
    wd = w * math.sqrt(1.0 - zeta**2)
    xp = lambda t: a * t / k - a * c / k**2  # noqa: E731 (particular solution of the ramp)
    A = z0 - xp(0.0)
    B = (-a / k + zeta * w * A) / wd
    t = np.asarray(t)
    return np.exp(-zeta * w * t) * (A * np.cos(wd * t) + B * np.sin(wd * t)) + xp(t)


# RK4 at h = 1 ms with omega = 10 rad/s: global error about (omega h)^4 / 120 * omega t * z0,
# below 1e-11 m over 2 s; 1e-9 m (1e-7 of the amplitude) leaves room for shortened last steps.
TOL_CLOSED = 1e-9


def export(model: Path, out_dir: Path, identifier=None) -> Path:
    fmu = out_dir / (model.stem + ".fmu")
    cmd = [str(GUIDEWAY), "export", str(model), "-o", str(fmu)]
    if identifier:
        cmd += ["--model-identifier", identifier]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return fmu


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("fmu")


@pytest.fixture(scope="module")
def msd_fmu(workdir):
    model = workdir / "msd.json"
    model.write_text(json.dumps(MSD))
    return export(model, workdir)


@pytest.fixture(scope="module")
def example_fmus(workdir):
    d = workdir / "examples"
    d.mkdir()
    return {m.stem: export(m, d) for m in EXAMPLES}


class Slave:
    """An FMU2Slave with the vr lookup and the usual set-up."""

    def __init__(self, fmu: Path, name="inst", unzipdir=None):
        self.md = read_model_description(str(fmu))
        self.unzipdir = unzipdir or extract(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.s = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.s.instantiate()

    def init(self, **params):
        self.s.setupExperiment(startTime=0.0)
        for k, v in params.items():
            self.s.setReal([self.vr[k]], [v])
        self.s.enterInitializationMode()
        self.s.exitInitializationMode()
        return self

    def get(self, name):
        return self.s.getReal([self.vr[name]])[0]

    def run(self, t0, steps, name="body.z"):
        """Step through `steps` (list of h) from t0; return the values of `name` after each."""
        out, t = [], t0
        for h in steps:
            self.s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            out.append(self.get(name))
        return np.array(out), t

    def close(self):
        self.s.terminate()
        self.s.freeInstance()


# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", [m.stem for m in EXAMPLES] + ["msd"])
def test_validate_finds_no_problem(name, example_fmus, msd_fmu):
    fmu = msd_fmu if name == "msd" else example_fmus[name]
    assert validate_fmu(str(fmu)) == []


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, deletechars="", dtype=float)


@pytest.mark.parametrize("model", EXAMPLES, ids=[m.stem for m in EXAMPLES])
def test_simulate_matches_native(model, example_fmus, workdir):
    out = workdir / ("native_" + model.stem)
    subprocess.run([str(GUIDEWAY), "simulate", str(model), "--out", str(out), "--quiet"], check=True, capture_output=True)
    nat = read_csv(out / "results.csv")
    cfg = json.loads(model.read_text())
    dt = cfg["outputs"].get("interval", cfg["options"]["step"])
    res = fmpy.simulate_fmu(str(example_fmus[model.stem]), output_interval=dt, stop_time=cfg["options"]["end_time"])
    assert len(res) == len(nat)
    # Not bit-identical: the native run records at its accumulated internal time (t += h, off
    # k*dt by ~1e-13 s after thousands of steps) while the FMU lands exactly on fmpy's
    # start + k*dt and shortens its last internal step. The difference is rounding of the time
    # grid: |delta| <~ rate * 1e-12 s + accumulated rounding, far below 1e-8 of each channel's
    # range. (tests/fmi_import.rs checks bit-identity against advance_to on the same targets.)
    assert np.max(np.abs(res["time"] - nat["time"])) < 1e-9
    common = [n for n in res.dtype.names if n != "time" and n in nat.dtype.names]
    assert common, "the FMU's outputs are native channels"
    for n in common:
        scale = np.max(np.abs(nat[n]))
        err = np.max(np.abs(res[n] - nat[n]))
        # + 1e-15 absolute: channels that are zero by symmetry (problem 2's roll) carry only
        # rounding noise of order 1e-17, whose relative difference means nothing.
        assert err <= 1e-8 * scale + 1e-15, f"{n}: max difference {err:g} (scale {scale:g})"


def test_closed_form_and_variable_steps(msd_fmu):
    s = Slave(msd_fmu).init()
    # Steps that are not multiples of the 1 ms internal step, one far below it.
    steps = [0.0137, 0.25, 1e-6, 0.3, 0.0004, 0.4362, 0.1]
    z, t = s.run(0.0, steps)
    ts = np.cumsum(steps)
    assert abs(t - ts[-1]) < 1e-15
    assert np.max(np.abs(z - closed_form(ts))) < TOL_CLOSED
    assert s.s.getRealStatus(2) == pytest.approx(ts[-1], abs=1e-12)  # fmi2LastSuccessfulTime
    s.close()


def test_start_value_of_a_parameter_changes_the_physics(msd_fmu):
    # k = 4 K doubles the natural frequency; compare with the closed form for that k.
    res = fmpy.simulate_fmu(str(msd_fmu), start_values={"k": 4 * K}, output_interval=0.01, stop_time=1.0)
    assert np.max(np.abs(res["body.z"] - closed_form(res["time"], k=4 * K))) < TOL_CLOSED
    assert np.max(np.abs(res["body.z"] - closed_form(res["time"]))) > 1e-3, "and differs from k = K"


def test_tunable_parameter_after_initialization(msd_fmu):
    a, b = Slave(msd_fmu, "a").init(), Slave(msd_fmu, "b").init()
    a.run(0.0, [0.01] * 50)
    b.run(0.0, [0.01] * 50)
    a.s.setReal([a.vr["c"]], [40.0])  # tunable: ten times the damping from t = 0.5
    za, _ = a.run(0.5, [0.01] * 50)
    zb, _ = b.run(0.5, [0.01] * 50)
    # More damping: the late amplitude is clearly smaller.
    assert np.max(np.abs(za[-20:])) < 0.5 * np.max(np.abs(zb[-20:]))
    a.close(), b.close()


def test_tunable_stiffness_set_after_init_is_a_rebuilt_model_bit_for_bit(workdir):
    """fmi2SetReal of a tunable k mid-run patches the spring in place, exactly as a model rebuilt
    with that k (a fresh instance given the state: it rebuilds for the state's parameters)."""
    m = json.loads(json.dumps(MSD))
    m["fmi"]["parameters"][0]["tunable"] = True
    model = workdir / "msd_tunable_k.json"
    model.write_text(json.dumps(m))
    fmu = export(model, workdir)
    patched = Slave(fmu, "patched").init()
    patched.run(0.0, [0.01] * 30)
    st = patched.s.getFMUstate()
    before = patched.s.serializeFMUstate(st)
    patched.s.freeFMUstate(st)
    patched.s.setReal([patched.vr["k"]], [2.0 * K])  # patched in place
    st = patched.s.getFMUstate()
    blob = patched.s.serializeFMUstate(st)
    patched.s.freeFMUstate(st)
    za, _ = patched.run(0.3, [0.01] * 70)
    runs = []
    for b in (blob, before):
        rebuilt = Slave(fmu, "rebuilt")  # fresh: builds the model for the state's k
        st = rebuilt.s.deSerializeFMUstate(b)
        rebuilt.s.setFMUstate(st)
        runs.append(rebuilt.run(0.3, [0.01] * 70)[0])
        rebuilt.s.freeFMUstate(st)
        rebuilt.close()
    assert za.tobytes() == runs[0].tobytes()
    assert np.max(np.abs(za - runs[1])) > 1e-4, "k = 2 K differs from k = K"
    patched.close()


def test_input_derivative_extrapolates_a_ramp(msd_fmu):
    s = Slave(msd_fmu).init()
    slope = 50.0  # N/s, given once at t = 0 as value 0 and derivative 50
    s.s.setRealInputDerivatives([s.vr["F"]], [1], [slope])
    steps = [0.05] * 20
    z, _ = s.run(0.0, steps)
    assert np.max(np.abs(z - closed_form(np.cumsum(steps), a=slope))) < TOL_CLOSED
    s.close()


def test_rollback_is_identical(msd_fmu):
    s = Slave(msd_fmu).init()
    s.run(0.0, [0.01] * 30)
    st = s.s.getFMUstate()
    z1, _ = s.run(0.3, [0.01] * 30)
    s.s.setFMUstate(st)
    z2, _ = s.run(0.3, [0.01] * 30)
    assert z1.tobytes() == z2.tobytes()
    s.s.freeFMUstate(st)
    s.close()


def test_serialized_state_continues_in_a_fresh_instance(msd_fmu):
    a = Slave(msd_fmu, "a").init()
    a.s.setReal([a.vr["F"]], [3.0])
    a.run(0.0, [0.01] * 37)
    st = a.s.getFMUstate()
    blob = a.s.serializeFMUstate(st)
    a.s.freeFMUstate(st)
    za, _ = a.run(0.37, [0.01] * 40)
    b = Slave(msd_fmu, "b")  # fresh, only instantiated
    st = b.s.deSerializeFMUstate(blob)
    b.s.setFMUstate(st)
    assert b.get("F") == 3.0
    zb, _ = b.run(0.37, [0.01] * 40)
    assert za.tobytes() == zb.tobytes()
    b.s.freeFMUstate(st)
    a.close(), b.close()


def test_two_instances_and_two_fmus_in_one_process(msd_fmu, example_fmus):
    p2 = example_fmus.get("problem2_elevated_guideway")
    if p2 is None:
        pytest.skip("problem 2 example missing")
    alone = Slave(msd_fmu, "alone").init()
    ref, _ = alone.run(0.0, [0.01] * 20)
    alone.close()
    x, y, g = Slave(msd_fmu, "x").init(), Slave(msd_fmu, "y").init(k=4 * K), Slave(p2, "g").init()
    zx, zy, t = [], [], 0.0
    for _ in range(20):
        for s in (x, y, g):
            s.s.doStep(currentCommunicationPoint=t, communicationStepSize=0.01)
        t += 0.01
        zx.append(x.get("body.z"))
        zy.append(y.get("body.z"))
    assert np.array(zx).tobytes() == ref.tobytes(), "interleaving changes nothing"
    assert np.max(np.abs(np.array(zy) - closed_form(np.arange(1, 21) * 0.01, k=4 * K))) < TOL_CLOSED
    assert math.isfinite(g.get("body.z"))
    for s in (x, y, g):
        s.close()


def test_reset_returns_to_start_values(msd_fmu):
    s = Slave(msd_fmu).init(k=4 * K)
    z1, _ = s.run(0.0, [0.01] * 10)
    s.s.reset()
    s.init()
    z2, _ = s.run(0.0, [0.01] * 10)
    assert np.max(np.abs(z2 - closed_form(np.arange(1, 11) * 0.01))) < TOL_CLOSED
    assert np.max(np.abs(z1 - z2)) > 1e-4
    s.close()


def misuse_cases():
    def before_init(s):
        s.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)

    def wrong_point(s):
        s.init().s.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.01)

    def negative_step(s):
        s.init().s.doStep(currentCommunicationPoint=0.0, communicationStepSize=-0.01)

    def nan_input(s):
        s.init().s.setReal([s.vr["F"]], [float("nan")])

    def unknown_vr(s):
        s.init().s.setReal([999], [1.0])

    def fixed_after_init(s):
        s.init().s.setReal([s.vr["k"]], [1.0])

    def set_output(s):
        s.init().s.setReal([s.vr["body.z"]], [1.0])

    def corrupted_blob(s):
        s.init()
        st = s.s.getFMUstate()
        blob = bytearray(s.s.serializeFMUstate(st))
        blob[len(blob) // 2] ^= 0x01
        s.s.deSerializeFMUstate(bytes(blob))

    def truncated_blob(s):
        s.init()
        st = s.s.getFMUstate()
        s.s.deSerializeFMUstate(s.s.serializeFMUstate(st)[:-3])

    def exit_without_enter(s):
        s.s.exitInitializationMode()

    def cancel_step(s):
        s.init().s.cancelStep()

    return [before_init, wrong_point, negative_step, nan_input, unknown_vr, fixed_after_init, set_output,
            corrupted_blob, truncated_blob, exit_without_enter, cancel_step]


@pytest.mark.parametrize("case", misuse_cases(), ids=lambda f: f.__name__)
def test_misuse_answers_error(case, msd_fmu):
    s = Slave(msd_fmu)
    with pytest.raises(FMICallException) as e:
        case(s)
    assert e.value.status == 3, "fmi2Error"
    # The instance is in the Error state now: a step is refused too.
    with pytest.raises(FMICallException):
        s.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    s.s.freeInstance()


def test_wrong_guid_and_edited_model_are_refused(msd_fmu, workdir):
    md = read_model_description(str(msd_fmu))
    d = extract(str(msd_fmu))
    bad = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=d,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bad")
    with pytest.raises(Exception, match="instantiate"):
        bad.instantiate()
    # Editing resources/model.json inside the FMU breaks the GUID check.
    model = Path(d) / "resources" / "model.json"
    model.write_text(model.read_text().replace("200.0", "300.0"))
    edited = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="e")
    with pytest.raises(Exception, match="instantiate"):
        edited.instantiate()


def test_unzip_dir_with_spaces_and_non_ascii(msd_fmu, workdir):
    d = workdir / "a dir with spaces €ü"
    shutil.unpack_archive(str(msd_fmu), str(d), "zip")
    s = Slave(msd_fmu, unzipdir=str(d)).init()
    z, _ = s.run(0.0, [0.1])
    assert abs(z[0] - closed_form(0.1)) < TOL_CLOSED
    s.close()


def test_model_identifier_option(workdir):
    model = workdir / "msd_id.json"
    model.write_text(json.dumps(MSD))
    fmu = export(model, workdir, identifier="Custom_ID")
    md = read_model_description(str(fmu))
    assert md.coSimulation.modelIdentifier == "Custom_ID"
    res = fmpy.simulate_fmu(str(fmu), output_interval=0.01, stop_time=0.1)
    assert abs(res["body.z"][-1] - closed_form(0.1)) < TOL_CLOSED


def test_failed_step_discards_with_the_last_successful_time(msd_fmu):
    # k = 1e9 N/m: omega h = 22 at the 1 ms internal step, far beyond RK4's stability limit
    # (|omega h| < 2.8), so the engine's divergence check stops the step early.
    s = Slave(msd_fmu)
    s.init(k=1e9)
    with pytest.raises(FMICallException) as e:
        s.s.doStep(currentCommunicationPoint=0.0, communicationStepSize=2.0)
    assert e.value.status == 2, "fmi2Discard"
    t_ok = s.s.getRealStatus(2)  # fmi2LastSuccessfulTime
    assert 0.0 <= t_ok < 2.0
    assert math.isfinite(s.get("body.z"))
    s.close()  # fmi2Terminate is allowed in StepFailed


def test_running_comfort_meter_continues_across_serialization(example_fmus, workdir):
    """The quarter car's ISO 2631-1 meter (seat.*) is FMU state: a serialized state continues
    it bit for bit in a fresh instance, and its end values are the native run's."""
    fmu = example_fmus["quarter_car_iso8608"]
    names = ["seat.aw", "seat.aw_running", "seat.mtvv", "seat.vdv"]
    dt = 0.002
    a = Slave(fmu, "a").init()
    t = 0.0
    for _ in range(2000):  # to 4 s
        a.s.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
        t += dt
    st = a.s.getFMUstate()
    blob = a.s.serializeFMUstate(st)
    a.s.freeFMUstate(st)

    def rest(s, t):
        rows = []
        for _ in range(3000):  # to 10 s
            s.s.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
            t += dt
            rows.append(s.s.getReal([s.vr[n] for n in names]))
        return np.array(rows)

    ra = rest(a, t)
    b = Slave(fmu, "b")
    st = b.s.deSerializeFMUstate(blob)
    b.s.setFMUstate(st)
    rb = rest(b, t)
    assert ra.tobytes() == rb.tobytes()
    assert np.all(ra[:, 0] > 0.0)
    out = workdir / "native_meter"
    model = REPO / "examples" / "quarter_car_iso8608.json"
    subprocess.run([str(GUIDEWAY), "simulate", str(model), "--out", str(out), "--quiet"], check=True, capture_output=True)
    nat = read_csv(out / "results.csv")
    for k, n in enumerate(names):
        assert abs(ra[-1, k] - nat[n][-1]) <= 1e-9 * abs(nat[n][-1]), n
    b.s.freeFMUstate(st)
    a.close(), b.close()
