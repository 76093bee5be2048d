"""Active wheelset steering by co-simulation: a guideway coach FMU and a pythonfmu controller.

    python examples/cosim/rail_active_steering.py [OUT_DIR]        (default runs/cosim_rail)

The plant is examples/rail/coach_active.json (a plan-view coach: car body, two bogies, four
wheelsets with SHE-saturated creep, through a transition into a 1200 m left curve at 30 m/s).
Its FMU takes a steering torque on each wheelset against its bogie (torsional `actuator`
inputs t_steer1..4) and gives each wheelset's yaw against its bogie (prim_yaw_i.deflection) and
the uncompensated lateral acceleration under it (ws_i_axle.lateral_acc). The controller
(tests/python/controllers/active_steering.py) computes

    T_i = k_psi kappa_i a_i + k_fb (kappa_i a_i - e_i),   kappa_i = a_lat_i / V²,

which steers the wheelsets towards the radial position. The reference is the same law built
from guideway's elements in one native model (`monolithic`): a torsional spring k_fb between
bogie and wheelset, and a torque pair (k_psi + k_fb) a_i kappa(x_i(t)) on wheelset and bogie, a
`ramp` in time because the curvature ramps linearly along the transition at constant speed.

The angle of attack of wheelset i is its yaw against the local track tangent,
psi_i - kappa_i x_i (x_i its position ahead of the car body's centre: the wheelset element reads
its rails turned by kappa x). The script runs the passive coach natively, the active one by
co-simulation (fmpy master, Gauss-Seidel: plant outputs -> controller -> plant inputs, held over
the step) and monolithically, writes OUT_DIR/angle_of_attack.csv and .svg (passive and
co-simulated active) and prints the steady-curve angles of attack.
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
MODEL = HERE.parent / "rail" / "coach_active.json"
K_FB = 2.0e7        # N m/rad, the controller's default
STEADY = 7.0        # s: every wheelset is well inside the curve from here on


def geometry(model: dict):
    """Wheelsets (name, bogie, position x_i, offset a_i in the bogie), speed, primary yaw
    stiffness, and the curvature ramp (s where it starts, s where it reaches 1/R, 1/R)."""
    el = {e["name"]: e for e in model["elements"]}
    wheelsets = []
    for i in range(1, 5):
        spring = el[f"prim_yaw{i}"]
        bogie = spring["a"]["node"]
        xb = el[f"{bogie}_frame"]["position"]
        x = el[f"ws{i}_wheels"]["position"]
        wheelsets.append((f"ws{i}", bogie, x, x - xb))
    tr = model["track"]
    seg = tr["segments"]
    assert [s["type"] for s in seg] == ["tangent", "transition", "curve"] and not tr.get("cant")
    s0 = tr["start"] + seg[0]["length"]
    ramp = (s0, s0 + seg[1]["length"], 1.0 / seg[2]["radius"])
    return wheelsets, model["options"]["speed"], el["prim_yaw1"]["k"], ramp


def monolithic(model: dict, k_fb: float = K_FB) -> dict:
    """The coach with the steering law built from elements (no inputs)."""
    m = copy.deepcopy(model)
    wheelsets, v, k_psi, (s0, s1, kappa) = geometry(model)
    m["title"] = f"{model['title']}; active steering built in (k_fb = {k_fb:e} N m/rad)"
    m.setdefault("forces", [])
    for i, (ws, bogie, x, a) in enumerate(wheelsets, start=1):
        m["elements"].append({"type": "spring", "name": f"steer_fb{i}", "direction": "rz", "k": k_fb,
                              "a": {"node": bogie}, "b": {"node": ws}})
        # kappa(x_i + v t) ramps from 0 to 1/R while x_i + v t crosses the transition.
        ramp = {"type": "ramp", "value": (k_psi + k_fb) * a * kappa, "start": (s0 - x) / v,
                "end": (s1 - x) / v}
        m["forces"].append({"name": f"steer_ff{i}", "node": ws, "direction": "rz", "history": ramp})
        m["forces"].append({"name": f"steer_re{i}", "node": bogie, "direction": "rz",
                            "history": dict(ramp, value=-ramp["value"])})
    m.pop("fmi")
    return m


def simulate(model: dict, work: Path, name: str):
    """`guideway simulate` of a model dict; the results as {channel: array}."""
    work.mkdir(parents=True, exist_ok=True)
    path = work / f"{name}.json"
    path.write_text(json.dumps(model, indent=1))   # no data files: it may live anywhere
    subprocess.run([str(GUIDEWAY), "simulate", str(path), "-o", str(work / name)],
                   check=True, capture_output=True, text=True)
    d = np.genfromtxt(work / name / "results.csv", delimiter=",", names=True, deletechars="")
    return {n: d[n] for n in d.dtype.names}


def angle_of_attack(res: dict, model: dict):
    """(time, [aoa_1..4]) from results with ws_i.rz and ws_i_axle.lateral_acc."""
    wheelsets, v, _, _ = geometry(model)
    return res["time"], np.array([res[f"{ws}.rz"] - res[f"{ws}_axle.lateral_acc"] / v ** 2 * x
                                  for ws, _, x, _ in wheelsets])


def run_cosim(plant_fmu: Path, ctl_fmu: Path, model: dict, h: float, k_fb: float = K_FB):
    """The fmpy master; {channel: array} at the communication points (the plant's outputs and
    the torques set on it)."""
    wheelsets, v, k_psi, _ = geometry(model)
    plant = Slave(plant_fmu, "coach")
    ctl = Slave(ctl_fmu, "steering")
    plant.init()
    ctl.init(k_psi=k_psi, k_fb=k_fb, speed=v, a=abs(wheelsets[0][3]))
    names = [f"{ws}.{c}" for ws, _, _, _ in wheelsets for c in ("y", "rz")]
    feed = [(f"prim_yaw{i}.deflection", f"ws{i}_axle.lateral_acc") for i in range(1, 5)]
    t_end = model["options"]["end_time"]
    n = int(round(t_end / h))
    rec = {k: np.empty(n + 1) for k in ["time", *names, *(f for p in feed for f in p),
                                         *(f"t_steer{i}" for i in range(1, 5))]}
    for k in range(n + 1):
        t = k * h
        rec["time"][k] = t
        for i, (e_name, a_name) in enumerate(feed, start=1):
            e, a_lat = plant.get(e_name, a_name)
            rec[e_name][k], rec[a_name][k] = e, a_lat
            ctl.set(f"e{i}", e)
            ctl.set(f"a_lat{i}", a_lat)
        for i in range(1, 5):
            (u,) = ctl.get(f"t_steer{i}")
            plant.set(f"t_steer{i}", u)
            rec[f"t_steer{i}"][k] = u
        for nm, val in zip(names, plant.get(*names)):
            rec[nm][k] = val
        if k < n:
            plant.step(t, h)
            ctl.step(t, h)
    plant.close()
    ctl.close()
    return rec


def build_all(work: Path):
    work.mkdir(parents=True, exist_ok=True)
    plant = export(MODEL, work / "coach_active.fmu")
    ctl = build_controller(CONTROLLERS / "active_steering.py", work / "controllers")
    return plant, ctl


def steady(t, aoa):
    """Mean angle of attack of each wheelset once all are in the curve."""
    return aoa[:, t >= STEADY].mean(axis=1)


def main(out: Path, h: float = 1e-3):
    model = json.loads(MODEL.read_text())
    plant, ctl = build_all(out / "fmus")
    passive = simulate(model, out, "passive")
    mono = simulate(monolithic(model), out, "monolithic")
    cosim = run_cosim(plant, ctl, model, h)
    tp, ap = angle_of_attack(passive, model)
    tm, am = angle_of_attack(mono, model)
    tc, ac = angle_of_attack(cosim, model)
    # The co-simulation's communication points include the native output times.
    pick = np.searchsorted(tc, tp - 1e-9)
    cols = {"time": tp}
    for i in range(4):
        cols[f"passive.aoa{i + 1}"] = ap[i] * 1e3
    for i in range(4):
        cols[f"active_cosim.aoa{i + 1}"] = ac[i, pick] * 1e3
    for i in range(4):
        cols[f"active_monolithic.aoa{i + 1}"] = am[i] * 1e3
    csv = write_csv(out / "angle_of_attack.csv", cols)
    plot = [a for i in range(1, 5) for a in ("-c", f"passive.aoa{i}")]
    plot += [a for i in range(1, 5) for a in ("-c", f"active_cosim.aoa{i}")]
    subprocess.run([str(GUIDEWAY), "plot", str(csv), *plot, "-o", str(out / "angle_of_attack.svg"),
                    "--title", "Angle of attack of the four wheelsets: passive and active steering (co-simulation)",
                    "--y-label", "angle of attack [mrad]"], check=True, capture_output=True)
    sp, sm, sc = steady(tp, ap), steady(tm, am), steady(tc, ac)
    print(f"steady-curve angle of attack (t >= {STEADY} s), mrad:")
    print(" wheelset | passive | active, co-sim | active, monolithic")
    for i in range(4):
        print(f"   {i + 1}      | {sp[i] * 1e3:7.3f} | {sc[i] * 1e3:14.3f} | {sm[i] * 1e3:8.3f}")
    print(f" largest |aoa|: passive {np.abs(sp).max() * 1e3:.3f}, active {np.abs(sc).max() * 1e3:.3f} mrad "
          f"(factor {np.abs(sp).max() / np.abs(sc).max():.2f}; monolithic {np.abs(sp).max() / np.abs(sm).max():.2f})")
    err = np.abs(ac[:, pick] - am).max()
    print(f" max |aoa co-sim - aoa monolithic| over the run: {err * 1e3:.2e} mrad (h = {h * 1e3:g} ms)")
    print(f"wrote {csv} and {out / 'angle_of_attack.svg'}")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "runs/cosim_rail"))
