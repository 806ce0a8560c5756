"""One task of the Monte Carlo: one (draw, case) co-simulation through the FMUs, one CSV row.

Self-contained, as the stability map's tasks: it receives the FMU files as bytes, builds the
case's SSP for its draw with the scenario runner and runs it in the chosen engine. A run that
fails (an FMU refuses or errs, the engine breaks) is a row with its status and message, not an
exception: the sweep goes on. The row holds no wall-clock figure, so that the same (seed, draw,
case, engine) gives the same row, byte for byte, in a sweep or alone (`--only`).
"""

from __future__ import annotations

import math
import os
import shutil
import signal
import tempfile
from pathlib import Path

import numpy as np

from quadtool_scenarios import analysis, cluster, definition, engines, ssp

from . import draws

FMUS = definition.FMU_IDS
"""Every FMU (the tracking cases need three, the screwdriver three others)."""


def ssp_engine(name: str):
    """A runner over an existing engine of the scenario runner: writes the scenario's SSP, runs it."""

    def run(scenario: definition.Scenario, fmu_dir: Path) -> engines.Run:
        workdir = Path(tempfile.mkdtemp(prefix="quadtool-montecarlo-"))
        try:
            return engines.run(name, ssp.write_ssp(scenario, fmu_dir, workdir), scenario.stop_time)
        finally:
            shutil.rmtree(workdir, ignore_errors=True)

    return run


ENGINES = {name: ssp_engine(name) for name in engines.ENGINES}
"""Engine name -> runner (scenario, FMU directory) -> `engines.Run`; a new engine is one entry."""
DEFAULT_ENGINE = "ssp-master"
"""The fast path (docs/benchmarks.md): the Rust SSP master over the `fmi` crate, equal to
libcosim sample for sample (tests/test_fast_engine.py) at a fraction of its cost per step.
libcosim, FMPy and Ecos stay selectable with --engine."""

COLUMNS = draws.COLUMNS[:1] + ("case",) + draws.COLUMNS[1:] + (
    "engine", "stop_time", "status", "message", "escape_time", "last_time", "rms_tip_error", "max_contact_force")


def _late(time: np.ndarray, case: draws.Case, stop_time: float) -> np.ndarray:
    """After the transient, as out/summary.md: the same fraction of a shortened run."""
    nominal = definition.scenario(case.scenario)
    transient = analysis.ROTATION_TRANSIENT if case.controller == "rotator" else analysis.TRACKING_TRANSIENT
    return time >= transient * stop_time / nominal.stop_time


def figures(case: draws.Case, scenario: definition.Scenario, run: engines.Run) -> dict[str, float]:
    """RMS tip error after the transient (|y - y_d| tracking, |y - y_s| at the work site) and the
    largest contact force |f_e| of the whole run (the summary's max_force; none when tracking)."""
    out = {"rms_tip_error": math.nan, "max_contact_force": math.nan}
    if run.status != "complete" or not len(run.time):
        return out
    late = _late(run.time, case, scenario.stop_time)
    if case.controller == "rotator":
        site = np.array([scenario.component("worksite").values[f"y_s[{i}]"] for i in (1, 2, 3)])
        error = run.vector("plant.y") - site
        out["max_contact_force"] = float(np.max(np.linalg.norm(run.vector("worksite.f_e"), axis=1)))
    else:
        error = run.vector("plant.y") - run.vector("trajectory.y_d")
    out["rms_tip_error"] = float(np.sqrt(np.mean(np.sum(error[late] ** 2, axis=1))))
    return out


def draw_row(seed: int, index: int, case_id: str, engine: str, **figures) -> dict:
    """The row's draw columns (and `figures`)."""
    return {**draws.draw(seed, index).as_row(), "case": case_id, "engine": engine, **figures}


def run_case(seed: int, index: int, case_id: str, fmus: dict[str, bytes], engine: str = DEFAULT_ENGINE,
             stop_time: float | None = None, testing: dict | None = None) -> dict:
    """Runs case `case_id` of draw `index`; returns its CSV row. `testing` (the tests' hooks):
    `kill_marker`: a file whose existence makes this task delete it and kill its own worker
    process, once; `crash`: the (index, case_id)s that kill their worker process every time;
    `overrides`: {(index, case_id): {"component.variable": value}}."""
    testing = testing or {}
    marker = testing.get("kill_marker")
    if (index, case_id) in testing.get("crash", ()):
        os.kill(os.getpid(), signal.SIGKILL)
    if marker is not None:
        try:
            os.remove(marker)  # atomic: of two workers that see the marker, one removes it
        except FileNotFoundError:
            pass
        else:
            os.kill(os.getpid(), signal.SIGKILL)
    case = draws.BY_ID[case_id]
    d = draws.draw(seed, index)
    row = draw_row(seed, index, case_id, engine)
    try:
        scenario = draws.scenario(case, d, stop_time, testing.get("overrides", {}).get((index, case_id)))
        row["stop_time"] = scenario.stop_time
        run = ENGINES[engine](scenario, cluster.fmu_directory(fmus))
        row.update(status=run.status, message=run.message,
                   escape_time=run.last_time if run.status == "escape" else math.nan,
                   last_time=run.last_time, **figures(case, scenario, run))
    except Exception as error:  # noqa: BLE001 - recorded in the row, the sweep goes on
        row.update(status="failed", message=f"{type(error).__name__}: {error}")
    return row
