"""Simulate an FMU with fmpy and write results.csv in guideway's layout (time first, one column
per output, header = variable names) and, when the modelDescription tells the unit system, the
results.meta.json sidecar `guideway metrics` and `guideway plot` read; compare with a native
results.csv if given.

    python scripts/lib/fmpy_run.py MODEL.fmu OUT.csv [--native results.csv]
"""
import argparse
import csv
import hashlib
import json
import os
import sys

import fmpy
import numpy as np


def unit_of(v):
    """A variable's unit: its own, or its declared type's."""
    if getattr(v, "unit", None):
        return v.unit
    t = getattr(v, "declaredType", None)
    return getattr(t, "unit", None) if t is not None else None


def write_meta(out, fmu, md, outputs):
    """OUT.meta.json beside OUT.csv: the unit system from the length unit the FMU declares (in:
    lbf-in-s, m: SI); none written when it declares neither, so that `guideway metrics` asks
    for --units instead of guessing."""
    units = {v.name: unit_of(v) for v in md.modelVariables if v.name in outputs}
    declared = {u.name for u in (md.unitDefinitions or [])} | {u for u in units.values() if u}
    if "in" in declared:
        system = "lbf-in-s"
    elif "m" in declared:
        system = "SI"
    else:
        print(f"fmpy: {fmu} declares no length unit: no {out} sidecar")
        return
    with open(fmu, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    meta = {
        "units": system,
        "model": {"path": fmu, "sha256": sha},
        "created_by": f"fmpy {fmpy.__version__}",
        "command": " ".join(sys.argv),
        "channels": {n: u for n, u in units.items() if u},
    }
    path = os.path.splitext(out)[0] + ".meta.json"
    with open(path, "w") as f:
        json.dump(meta, f, indent=2)
        f.write("\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fmu")
    ap.add_argument("out")
    ap.add_argument("--native")
    a = ap.parse_args()
    md = fmpy.read_model_description(a.fmu)
    de = md.defaultExperiment
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    res = fmpy.simulate_fmu(a.fmu, start_time=float(de.startTime), stop_time=float(de.stopTime),
                            output_interval=float(de.stepSize), output=outputs)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + outputs)
        for row in res:
            w.writerow([repr(float(row["time"]))] + [repr(float(row[n])) for n in outputs])
    write_meta(a.out, a.fmu, md, outputs)
    print(f"fmpy: {len(res)} samples x {len(outputs)} outputs -> {a.out}")
    if a.native:
        with open(a.native) as f:
            rows = list(csv.reader(f))
        names = rows[0]
        data = np.array([[float(x) for x in r] for r in rows[1:]])
        worst = 0.0
        for n in outputs:
            if n not in names:
                continue
            nat = data[:, names.index(n)]
            k = min(len(nat), len(res))
            d = float(np.max(np.abs(nat[:k] - res[n][:k])))
            worst = max(worst, d)
        same = "bit-identical" if worst == 0.0 else f"max |difference| = {worst:.3e}"
        print(f"fmpy vs native guideway: {same} over {len(outputs)} outputs")


if __name__ == "__main__":
    sys.exit(main())
