"""FMPy timing of the tracking scenario (Fig. 5; docs/design.md, section 5; plant + tracker
+ trajectory, h = 1 ms, 20 s = 20,000 steps): our FMUs against the same scenario on the no-work
fixture FMUs (the importer's own floor), in one run, three ways of driving FMPy:

- ``simulate_ssp``: FMPy's own SSP master, through the scenario runner's
  ``engines.run_fmpy`` on the scenario runner's SSP file (``ssp.write_ssp``). It sets and gets
  one scalar per FMI call (``FMU2Slave.getReal([vr])``) and records every connector;
- ``FMU2Slave``: a scripted master on FMPy's ``FMU2Slave`` API, one ``getReal``/``setReal``
  call per FMU and direction with the lists of value references;
- ``ctypes``: the leanest loop FMPy allows: its ctypes bindings (``FMU2Slave._functions``)
  called with preallocated arrays, the plant's and the trajectory's outputs read straight into
  the array that is the tracker's input.

Each figure is the median of repeated runs (real and fixture runs interleaved) with the range.
Writes JSON rows for ``report.py``.

    .venv/bin/python build-scripts/bench/fmpy_bench.py --fmus dist --fixtures target/bench/fmus \
        --out target/bench/fmpy.json [--runs 5] [--ssp-runs 3]
"""

from __future__ import annotations

import argparse
import ctypes
import dataclasses
import json
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import definition, engines, ssp  # noqa: E402
from quadtool_scenarios.definition import expand  # noqa: E402

STOP = 20.0
H = 1e-3
STEPS = int(round(STOP / H))


def fixture_id(fmu: str) -> str:
    return f"NoWork{fmu}"


def scenarios():
    """The tracking scenario as the scenario runner defines it, and the same on the fixtures."""
    real = definition.scenario("tracking")
    components = tuple(dataclasses.replace(c, fmu=fixture_id(c.fmu)) for c in real.components)
    fixture = dataclasses.replace(real, id="tracking_no_work", components=components)
    return real, fixture


def summary(values: list[float]) -> dict:
    return {"median": statistics.median(values), "min": min(values), "max": max(values), "n": len(values)}


def ratio(a: dict, b: dict) -> dict:
    return {"median": a["median"] / b["median"], "min": a["min"] / b["max"], "max": a["max"] / b["min"],
            "n": min(a["n"], b["n"])}


class Loaded:
    """An FMU extracted once, with what the scripted masters need from its modelDescription."""

    def __init__(self, path: Path, workdir: Path):
        from fmpy import extract, read_model_description

        self.path = path
        self.md = read_model_description(str(path))
        self.unzipdir = extract(str(path), unzipdir=str(workdir / path.stem))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}

    def vrs(self, signals: list[str]) -> list[int]:
        return [self.vr[n] for s in signals for n in expand(s)]

    def slave(self, name: str, values: dict):
        from fmpy.fmi2 import FMU2Slave

        s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                      modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for n, v in values.items():
            if self.types[n] == "Integer":
                s.setInteger([self.vr[n]], [int(v)])
            else:
                s.setReal([self.vr[n]], [float(v)])
        s.exitInitializationMode()
        return s


PLANT_OUT = ["y", "y_dot", "R", "w"]
TRAJECTORY_OUT = ["y_d", "y_d_dot", "y_d_ddot"]
COMMAND = ["lambda", "tau"]


def run_slave_api(fmus: dict[str, Loaded], scenario) -> float:
    """The scripted master on FMU2Slave's list API; returns the wall time, instantiate to free."""
    values = {c.name: c.values for c in scenario.components}
    plant_fmu, tracker_fmu, trajectory_fmu = fmus["plant"], fmus["tracker"], fmus["trajectory"]
    plant_out, trajectory_out = plant_fmu.vrs(PLANT_OUT), trajectory_fmu.vrs(TRAJECTORY_OUT)
    tracker_in = tracker_fmu.vrs(PLANT_OUT + TRAJECTORY_OUT)
    tracker_out, plant_in = tracker_fmu.vrs(COMMAND), plant_fmu.vrs(COMMAND)
    start = time.perf_counter()
    plant = plant_fmu.slave("plant", values["plant"])
    tracker = tracker_fmu.slave("tracker", values["tracker"])
    trajectory = trajectory_fmu.slave("trajectory", values["trajectory"])
    t = 0.0
    for _ in range(STEPS):
        tracker.setReal(tracker_in, plant.getReal(plant_out) + trajectory.getReal(trajectory_out))
        plant.setReal(plant_in, tracker.getReal(tracker_out))
        plant.doStep(t, H)
        tracker.doStep(t, H)
        trajectory.doStep(t, H)
        t += H
    for s in (plant, tracker, trajectory):
        s.terminate()
        s.freeInstance()
    return time.perf_counter() - start


def run_ctypes(fmus: dict[str, Loaded], scenario) -> float:
    """The same master on FMPy's ctypes bindings with preallocated arrays."""
    values = {c.name: c.values for c in scenario.components}
    plant_fmu, tracker_fmu, trajectory_fmu = fmus["plant"], fmus["tracker"], fmus["trajectory"]

    def array(kind, items):
        return (kind * len(items))(*items)

    vr = ctypes.c_uint
    plant_out = array(vr, plant_fmu.vrs(PLANT_OUT))
    trajectory_out = array(vr, trajectory_fmu.vrs(TRAJECTORY_OUT))
    tracker_in = array(vr, tracker_fmu.vrs(PLANT_OUT + TRAJECTORY_OUT))
    tracker_out = array(vr, tracker_fmu.vrs(COMMAND))
    plant_in = array(vr, plant_fmu.vrs(COMMAND))
    buffer = (ctypes.c_double * 27)()
    tail = (ctypes.c_double * 9).from_buffer(buffer, 18 * ctypes.sizeof(ctypes.c_double))
    command = (ctypes.c_double * 4)()
    start = time.perf_counter()
    plant = plant_fmu.slave("plant", values["plant"])
    tracker = tracker_fmu.slave("tracker", values["tracker"])
    trajectory = trajectory_fmu.slave("trajectory", values["trajectory"])
    p, c, r = plant.component, tracker.component, trajectory.component
    p_get, p_set, p_step = (plant._functions[f] for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
    c_get, c_set, c_step = (tracker._functions[f] for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
    r_get, r_step = (trajectory._functions[f] for f in ("fmi2GetReal", "fmi2DoStep"))
    t = 0.0
    for _ in range(STEPS):
        status = (p_get(p, plant_out, 18, buffer) | r_get(r, trajectory_out, 9, tail)
                  | c_set(c, tracker_in, 27, buffer) | c_get(c, tracker_out, 4, command)
                  | p_set(p, plant_in, 4, command)
                  | p_step(p, t, H, 1) | c_step(c, t, H, 1) | r_step(r, t, H, 1))
        if status:
            raise RuntimeError(f"a call returned {status} at t = {t}")
        t += H
    for s in (plant, tracker, trajectory):
        s.terminate()
        s.freeInstance()
    return time.perf_counter() - start


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmus", type=Path, default=ROOT / "dist")
    parser.add_argument("--fixtures", type=Path, default=ROOT / "target" / "bench" / "fmus")
    parser.add_argument("--out", type=Path, default=ROOT / "target" / "bench" / "fmpy.json")
    parser.add_argument("--runs", type=int, default=7, help="runs of each scripted loop")
    parser.add_argument("--ssp-runs", type=int, default=3, help="runs of simulate_ssp")
    parser.add_argument("--profile-loop", type=int, metavar="RUNS",
                        help="only run the ctypes loop on our FMUs RUNS times (for a sampling profiler)")
    args = parser.parse_args(argv)

    real, fixture = scenarios()
    if args.profile_loop:
        work = Path(tempfile.mkdtemp(prefix="quadtool-profile-"))
        try:
            loaded = {c.name: Loaded(args.fmus / f"{c.fmu}.fmu", work) for c in real.components}
            for _ in range(args.profile_loop):
                run_ctypes(loaded, real)
        finally:
            shutil.rmtree(work, ignore_errors=True)
        return 0
    rows = []
    work = Path(tempfile.mkdtemp(prefix="quadtool-bench-"))
    try:
        # simulate_ssp on the scenario runner's SSP files.
        ssps = {"real": ssp.write_ssp(real, args.fmus, work / "ssp"),
                "fixture": ssp.write_ssp(fixture, args.fixtures, work / "ssp")}
        walls = {"real": [], "fixture": []}
        for _ in range(args.ssp_runs):
            for kind in ("real", "fixture"):
                run = engines.run_fmpy(ssps[kind])
                if run.status != "complete" or len(run.steps) != STEPS:
                    raise RuntimeError(f"simulate_ssp on {kind}: {run.status} {run.message} ({len(run.steps)} steps)")
                walls[kind].append(run.wall_time)
            print(f"  simulate_ssp: {walls['real'][-1]:.2f} s (ours), {walls['fixture'][-1]:.2f} s (no-work)",
                  file=sys.stderr)
        # The scripted masters, on FMUs extracted once.
        loaded = {}
        for kind, scenario, directory in (("real", real, args.fmus), ("fixture", fixture, args.fixtures)):
            loaded[kind] = {c.name: Loaded(directory / f"{c.fmu}.fmu", work / kind) for c in scenario.components}
        loops = {"simulate_ssp": walls}
        for name, loop in (("FMU2Slave", run_slave_api), ("ctypes", run_ctypes)):
            walls = {"real": [], "fixture": []}
            loop(loaded["real"], real)  # warm-up
            for _ in range(args.runs):
                walls["real"].append(loop(loaded["real"], real))
                walls["fixture"].append(loop(loaded["fixture"], fixture))
            print(f"  {name}: {statistics.median(walls['real']):.3f} s (ours), "
                  f"{statistics.median(walls['fixture']):.3f} s (no-work)", file=sys.stderr)
            loops[name] = walls
    finally:
        shutil.rmtree(work, ignore_errors=True)

    labels = {
        "simulate_ssp": "FMPy simulate_ssp (its SSP master, one scalar per call)",
        "FMU2Slave": "FMPy FMU2Slave API (scripted master, list get/set)",
        "ctypes": "FMPy ctypes bindings, preallocated arrays (leanest FMPy loop)",
    }
    for name, walls in loops.items():
        section, label = "fmpy", labels[name]
        ours, floor = summary(walls["real"]), summary(walls["fixture"])
        rows.append({"section": section, "what": f"{label}: wall time, our FMUs", "unit": "s", **ours})
        rows.append({"section": section, "what": f"{label}: wall time, no-work fixtures (FMPy's floor)",
                     "unit": "s", **floor})
        added = ratio(ours, floor)
        added = {k: (v - 1.0) * 100.0 if k != "n" else v for k, v in added.items()}
        rows.append({"section": section, "what": f"{label}: our FMUs add to the floor", "unit": "%", **added,
                     "target": "<= 10 %", "met": added["median"] <= 10.0})
        rtf = summary([STOP / w for w in walls["real"]])
        rows.append({"section": section, "what": f"{label}: real-time factor, our FMUs", "unit": "x real time",
                     **rtf, "target": ">= 200x", "met": rtf["median"] >= 200.0})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
