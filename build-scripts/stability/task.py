"""One task of the sweep: one co-simulation of the tracking scenario through the FMUs.

A task is self-contained, so that it runs on any Dask worker, local or remote: it receives the
FMU files as bytes (sent once to every worker), writes them into a directory of its own
worker process (once per process: no FMU file or instance is shared between processes), builds
the scenario's SSP for its point with the scenario runner (`quadtool_scenarios`), runs it in the
engine and returns plain numbers.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import tempfile
import time as clock
from pathlib import Path

from quadtool_scenarios import cluster

from .grid import Point
from .metrics import tracking_metrics

FMUS = ("QuadrotorTool", "ToolTipTracker", "ToolTipTrajectory")
"""The tracking scenario's FMUs."""


def read_fmus(fmu_dir: Path) -> dict[str, bytes]:
    """The tracking scenario's FMU files, as the bytes every task receives."""
    return cluster.read_fmus(fmu_dir, FMUS)


def scenario_for(point: Point, stop_time: float):
    """The tracking scenario (Fig. 5; docs/design.md, section 5) with the point's d3 in plant and
    tracker, gains k, b and swing damping c, run for `stop_time`."""
    from quadtool_scenarios import definition

    base = definition.tracking_system(
        "stability", "tracking scenario for the stability map", "Fig. 5", point.d3, "complete",
        f"stability map point {point.id}")
    components = []
    for component in base.components:
        values = dict(component.values)
        if component.name == "tracker":
            values.update({"k": point.k, "b": point.b, "swing_damping": point.c})
        components.append(dataclasses.replace(component, values=values))
    return dataclasses.replace(base, id="stability", components=tuple(components), stop_time=stop_time)


def run_point(point: Point, fmus: dict[str, bytes], engine: str = "ssp-master", stop_time: float = 60.0,
              late_window: float = 20.0) -> dict:
    """Runs one point; returns the point, how the run ended and its figures of merit."""
    from quadtool_scenarios import engines, ssp

    started = clock.perf_counter()
    scenario = scenario_for(point, stop_time)
    workdir = Path(tempfile.mkdtemp(prefix="quadtool-stability-"))
    try:
        path = ssp.write_ssp(scenario, cluster.fmu_directory(fmus), workdir)
        run = engines.run(engine, path, stop_time)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    escaped = run.status == "escape"
    if run.status not in ("complete", "escape"):
        raise RuntimeError(f"{point.id}: the {engine} run {run.status}: {run.message}")
    omega = float(scenario.component("trajectory").values.get("omega", 1.0))
    result = point.as_dict()
    result.update(
        engine=engine, stop_time=stop_time, late_window=late_window, status=run.status,
        escape_time=run.last_time if escaped else float("nan"), last_time=run.last_time,
        **tracking_metrics(run.time, run.data, stop_time, late_window, escaped, omega),
        wall_time=clock.perf_counter() - started, worker_pid=os.getpid())
    return result
