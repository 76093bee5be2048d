"""Active suspension by co-simulation: a guideway quarter car and a skyhook controller FMU.

    python examples/cosim/active_suspension.py [OUT_DIR]

1. exports the quarter car (examples/cosim/quarter_car_active.json: actuator force input u_act
   between axle and body; outputs body.z.vel, body.z.acc, suspension.deflection) with guideway;
2. builds the skyhook controller (tests/python/controllers/skyhook.py, force = -c_sky v_body)
   with pythonfmu;
3. runs three cars on the same ISO 8608 class C road: passive (u_act = 0), active by
   co-simulation (the fmpy master loop below), and the monolithic reference in which the same law
   is an ideal damper from the body to the inertial frame (c = c_sky) inside the model;
4. writes OUT_DIR/*.csv and a plot of passive vs active body acceleration (`guideway plot`).

The master loop, at each communication point t_k:
    v_k = plant.body.z.vel(t_k);  controller.v_body = v_k;  u_k = controller.force
    plant.u_act = u_k  (held constant over [t_k, t_k + h]);  doStep both
so the force over a step uses the velocity of the step's start: an error O(h) against the
monolithic reference, which the test checks.
"""

import copy
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cosim_common import CONTROLLERS, GUIDEWAY, Slave, build_controller, export, write_csv  # noqa: E402

HERE = Path(__file__).resolve().parent
MODEL = HERE / "quarter_car_active.json"
C_SKY = 4000.0   # N s/m
T_END = 5.0      # s


def reference_model(model: dict, c_sky: float) -> dict:
    """The monolithic skyhook car: the actuator input replaced by a damper body -> ground."""
    m = copy.deepcopy(model)
    m["title"] = f"Quarter car with an ideal skyhook damper c = {c_sky} N s/m (monolithic)"
    m["elements"].append({"type": "damper", "name": "skyhook", "b": {"node": "body"},
                          "direction": "z", "c": c_sky})
    m["fmi"]["inputs"] = []
    m["fmi"]["parameters"] = []
    return m


def build_all(work: Path):
    """Plant FMU, monolithic reference FMU, controller FMU, in `work`."""
    work.mkdir(parents=True, exist_ok=True)
    plant = export(MODEL, work / "quarter_car_active.fmu")
    ref_json = work / "quarter_car_skyhook_reference.json"
    # The model has no data files, so it can live outside examples/.
    ref_json.write_text(json.dumps(reference_model(json.loads(MODEL.read_text()), C_SKY)))
    ref = export(ref_json, work / "quarter_car_skyhook_reference.fmu")
    ctl = build_controller(CONTROLLERS / "skyhook.py", work / "controllers")
    return plant, ref, ctl


OUTS = ("body.z.vel", "body.z.acc", "suspension.deflection")


def run_alone(fmu: Path, h: float, t_end: float = T_END):
    """Run an FMU with its inputs at their start values; outputs at every communication point."""
    s = Slave(fmu, "alone")
    s.init()
    n = int(round(t_end / h))
    rec = np.empty((n + 1, 1 + len(OUTS)))
    for k in range(n + 1):
        t = k * h
        rec[k] = [t, *s.get(*OUTS)]
        if k < n:
            s.step(t, h)
    s.close()
    return rec


def run_cosim(plant_fmu: Path, ctl_fmu: Path, h: float, t_end: float = T_END, c_sky: float = C_SKY,
              target: str = "u_act", scheme: str = "gauss-seidel"):
    """The fmpy master: plant and skyhook controller, communication step h.

    `target` is the plant input the controller's force drives: "u_act", the actuator between
    axle and body (its reaction loads the axle), or "f_sky", a force on the body alone against the
    inertial frame (the ideal skyhook, which the monolithic damper body -> ground reproduces).

    scheme "gauss-seidel" (the default): at t_k the controller sees v(t_k) and the plant gets its
    force at once, so the force over [t_k, t_k + h] is -c v(t_k). "jacobi" is what libcosim's
    fixed-step algorithm does: step every FMU, read every output, then set every input; the
    controller's output is read before its new input is set, so the force over
    [t_k, t_k + h] is -c v(t_{k-1}), one step more delay.

    Returns rows [t, body.z.vel, body.z.acc, suspension.deflection, force] at each communication
    point; with "gauss-seidel" read after the new force is set (so the acceleration is the one of
    that force), with "jacobi" before (the force of the step just taken).
    """
    plant = Slave(plant_fmu, "plant")
    ctl = Slave(ctl_fmu, "skyhook")
    plant.init()
    ctl.init(c_sky=c_sky)
    n = int(round(t_end / h))
    rec = np.empty((n + 1, 2 + len(OUTS)))
    for k in range(n + 1):
        t = k * h
        (v,) = plant.get("body.z.vel")
        if scheme == "jacobi":
            (u,) = ctl.get("force")   # the force of the velocity set at the previous point
            # Recorded before the new input is set, as libcosim's observers do after a step.
            rec[k] = [t, *plant.get(*OUTS), u]
            ctl.set("v_body", v)
            plant.set(target, u)
        else:
            ctl.set("v_body", v)
            (u,) = ctl.get("force")
            plant.set(target, u)
            rec[k] = [t, *plant.get(*OUTS), u]
        if k < n:
            plant.step(t, h)
            ctl.step(t, h)
    plant.close()
    ctl.close()
    return rec


def rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def main(out: Path, h: float = 1e-3):
    plant, ref, ctl = build_all(out / "fmus")
    passive = run_alone(plant, h)
    active = run_cosim(plant, ctl, h)
    mono = run_alone(ref, h)
    t = passive[:, 0]
    csv = write_csv(out / "body_acc.csv", {
        "time": t,
        "passive.body.z.acc": passive[:, 2],
        "skyhook_cosim.body.z.acc": active[:, 2],
        "skyhook_monolithic.body.z.acc": mono[:, 2],
    })
    subprocess.run([str(GUIDEWAY), "plot", str(csv), "-c", "passive.body.z.acc",
                    "-c", "skyhook_cosim.body.z.acc", "-o", str(out / "body_acc.svg"),
                    "--title", "Body acceleration: passive quarter car and skyhook damper (co-simulation)",
                    "--y-label", "body acceleration [m/s2]"], check=True)
    a_p, a_a, a_m = rms(passive[:, 2]), rms(active[:, 2]), rms(mono[:, 2])
    print(f"rms body acceleration: passive {a_p:.4f}, skyhook co-sim {a_a:.4f} "
          f"({100 * (1 - a_a / a_p):.1f}% lower), skyhook monolithic {a_m:.4f} m/s^2")
    print(f"wrote {csv} and {out / 'body_acc.svg'}")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "runs/cosim"))
