"""The sweeps' engine `ssp-master` (fmu-src/ssp-master: a Rust master over the `fmi` crate)
gives libcosim's results: the same samples bit for bit, the same ending (escape time and
message, refusal), and so the same stability-map figures.

libcosim's observer samples Reals and Integers; ssp-master also records the Booleans
(plant.diverged), which only it and FMPy/Ecos have.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import definition, engines, ssp  # noqa: E402
from stability import grid, task  # noqa: E402

DIST = ROOT / "dist"
pytest.importorskip("ssp_master", reason="the ssp_master module is built by ./build-scripts/python-env.sh")


def tracking_with_damping(c: float):
    """The tracking scenario with the tracker's swing damping c (the damped law at c > 0)."""
    base = definition.scenario("tracking")
    components = tuple(
        dataclasses.replace(comp, values={**comp.values, "swing_damping": c}) if comp.name == "tracker" else comp
        for comp in base.components)
    return dataclasses.replace(base, id=f"tracking_c{c:g}", components=components)


CASES = {
    "tracking c = 0": lambda: definition.scenario("tracking"),
    "tracking c = 4": lambda: tracking_with_damping(4.0),
    "escape": lambda: definition.scenario("escape"),
    "screwdriver_w1": lambda: definition.scenario("screwdriver_w1"),
}
HORIZON = 5.0  # s: long enough for the escape (< 0.6 s) and the loops' settling


@pytest.mark.parametrize("case", list(CASES))
def test_ssp_master_gives_libcosims_samples_bit_for_bit(ssp_dir, case):
    path = ssp.write_ssp(CASES[case](), DIST, ssp_dir)
    fast, reference = engines.run("ssp-master", path, HORIZON), engines.run("libcosim", path, HORIZON)
    assert (fast.status, fast.last_time) == (reference.status, reference.last_time), fast.message
    assert fast.message == reference.message
    assert np.array_equal(fast.steps, reference.steps)
    assert np.array_equal(fast.time, reference.time)
    assert set(reference.data) <= set(fast.data)
    for name, values in reference.data.items():
        assert np.array_equal(fast.data[name], values), name
    if case == "escape":
        assert fast.status == "escape" and fast.last_time < 0.6
        assert fast.data["plant.diverged"][-1] == 0.0  # the last sample is the last good point
    else:
        assert fast.status == "complete" and fast.steps[-1] == round(HORIZON / fast.step_size)


def test_ssp_master_refuses_as_the_fmu_does(ssp_dir):
    """d3 = 0: the tracker refuses initialization (Prop. 1); the run has no samples and the
    tracker's reason, and the process goes on (libcosim would abort it)."""
    run = engines.run("ssp-master", ssp.write_ssp(definition.scenario("singular"), DIST, ssp_dir))
    assert run.status == "refused"
    assert "Prop. 1" in run.message and "d[3]" in run.message
    assert len(run.steps) == 0


POINTS = [grid.Point("paper", 4.0, grid.critical_damping(4.0), 0.0, -0.2),
          grid.Point("damped", 16.0, grid.critical_damping(16.0), 4.0, -0.3),
          grid.Point("paper", 32.0, grid.critical_damping(32.0), 0.0, -0.1),
          grid.Point("paper", 4.0, grid.critical_damping(4.0), 0.0, 0.1)]


@pytest.mark.parametrize("point", POINTS, ids=[p.id for p in POINTS])
def test_the_stability_map_figures_are_libcosims(point):
    fmus = task.read_fmus(DIST)
    fast = task.run_point(point, fmus, "ssp-master", stop_time=8.0, late_window=4.0)
    reference = task.run_point(point, fmus, "libcosim", stop_time=8.0, late_window=4.0)
    assert fast["status"] == reference["status"]
    figures = [k for k, v in reference.items() if isinstance(v, float) and k not in ("wall_time",)]
    assert "late_rms_error" in figures and "escape_time" in figures
    for name in figures:
        a, b = fast[name], reference[name]
        if math.isnan(b):
            assert math.isnan(a), name
        else:
            assert abs(a - b) <= 1e-12 * abs(b), (name, a, b)
