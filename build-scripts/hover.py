"""Simulates the plant hovering through FMPy and writes out/hover.csv (a smoke run)."""
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

out = Path(__file__).resolve().parent.parent / "out"
out.mkdir(exist_ok=True)
result = simulate_fmu(str(out.parent / "dist" / "QuadrotorTool.fmu"), stop_time=10.0,
                      start_values={"lambda": 9.81}, output=["x[1]", "x[2]", "x[3]", "diverged"])
np.savetxt(out / "hover.csv", np.array(result.tolist(), dtype=float), delimiter=",",
           header="time,x[1],x[2],x[3],diverged", comments="")
drift = np.max(np.abs(result["x[3]"] + 1.0))
print(f"hover: 10 s at lambda = m g, max |x3 - x3(0)| = {drift:.3e} m -> out/hover.csv")
