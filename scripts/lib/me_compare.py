"""One line: an FMU run through fmpy's Model Exchange (CVode) against its own Co-Simulation run
(the native engine, bit-identical to `guideway simulate`).

    python scripts/lib/me_compare.py MODEL.fmu [RTOL]
prints the largest |ME - native| relative to the channel's peak-to-peak, over the outputs."""

import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu

fmu = sys.argv[1]
rtol = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-10
md = read_model_description(fmu)
outs = [v.name for v in md.modelVariables if v.causality == "output"]
me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                  output=outs, output_interval=float(md.defaultExperiment.stepSize))
cs = simulate_fmu(fmu, fmi_type="CoSimulation", output=outs)
worst, name = 0.0, ""
for n in outs:
    pp = np.ptp(cs[n])
    if pp <= 1e-12:
        continue  # zero by symmetry
    d = np.max(np.abs(np.interp(cs["time"], me["time"], me[n]) - cs[n])) / pp
    if d > worst:
        worst, name = d, n
print(f"Model Exchange (fmpy CVode, rtol {rtol:g}) vs native: max |diff| = {worst:.1e} of the "
      f"peak-to-peak ({name}); {len(md.derivatives)} states, "
      f"{md.numberOfEventIndicators} event indicators")
