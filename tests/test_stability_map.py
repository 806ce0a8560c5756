"""Swing damping and the stability map (issue 7), through the FMUs in an existing engine.

- the stiff-gain figures of the issue, co-simulated in libcosim (the Rust model core asserts
  the same figures for its own sampled loop, fmu-src/quadtool-analysis);
- the linear analysis (quadtool-analysis's `linear_stability` example) against co-simulations;
- the sweep itself on a small grid, on a local Dask cluster and through a scheduler address.

Needs the FMUs built (./build-scripts/build-fmus.sh).
"""

from __future__ import annotations

import csv
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "build-scripts"))

from stability import grid, metrics, plot, sweep, task  # noqa: E402

DIST = ROOT / "dist"


@pytest.fixture(scope="module")
def fmus() -> dict[str, bytes]:
    return task.read_fmus(DIST)


def run(fmus, law, k, c, d3=-0.2, stop_time=60.0, late_window=20.0):
    return task.run_point(grid.Point(law, k, grid.critical_damping(k), c, d3), fmus, "libcosim",
                          stop_time, late_window)


# -- the figures of the issue, through the FMUs -----------------------------------------

@pytest.fixture(scope="module")
def figures(fmus):
    """Four 60 s co-simulations of the tracking scenario (d3 = -0.2, the paper's 3 % / 5 %
    estimate errors) in libcosim: the paper's law and c = 4 1/s, at k = 4 and k = 16."""
    return {(k, c): run(fmus, "paper" if c == 0 else "damped", k, c) for k in (4.0, 16.0) for c in (0.0, 4.0)}


def test_stiff_gains_escape_with_the_paper_law_and_not_with_swing_damping(figures):
    paper_stiff, damped_stiff, paper = figures[16.0, 0.0], figures[16.0, 4.0], figures[4.0, 0.0]
    # Seen: escape at 1.316 s; bounded for 60 s with late RMS |e| = 0.0190 m against 0.0715 m.
    assert paper_stiff["status"] == "escape" and paper_stiff["escape_time"] < 3.0
    assert damped_stiff["status"] == "complete" and damped_stiff["last_time"] == pytest.approx(60.0)
    assert paper["status"] == "complete"
    assert damped_stiff["late_rms_error"] < 0.025
    assert damped_stiff["late_rms_error"] < paper["late_rms_error"] / 3.0
    assert damped_stiff["late_swing"] < 1e-3


def test_at_the_paper_gains_swing_damping_shrinks_the_late_swing_more_than_tenfold(figures):
    paper, damped = figures[4.0, 0.0], figures[4.0, 4.0]
    # Seen: 0.43 m/s against 2.8e-4 m/s over the last 20 s.
    assert damped["status"] == "complete"
    assert paper["late_swing"] > 0.1
    assert damped["late_swing"] * 10.0 < paper["late_swing"]
    # The tip keeps the static offset (m - m^) g / k = 7.4 cm of the mass estimate, plus < 2 cm.
    offset = 0.03 * 9.81 / 4.0
    assert damped["late_max_error"] < offset + 0.02
    # A real quadrotor cannot push: with c = 4 at k = 4 the thrust stays positive throughout.
    assert damped["least_thrust"] > 0.0


def test_the_fmus_agree_with_the_model_core(figures):
    # The model core's sampled loop (quadtool_analysis::run_tracking) gives RMS 0.01902 m and swing
    # 3.74e-4 m/s for k = 16, c = 4; the engine exchanges outputs one step later, which changes
    # these well-damped figures by far less than 1 %.
    damped_stiff = figures[16.0, 4.0]
    assert damped_stiff["late_rms_error"] == pytest.approx(0.01902, rel=0.01)
    assert damped_stiff["late_swing"] == pytest.approx(3.74e-4, rel=0.05)


# -- the linear analysis against the co-simulations --------------------------------------

AGREEMENT_POINTS = [  # (k, c, d3), b = 2 sqrt(m k)
    (4.0, 4.0, -0.2), (16.0, 4.0, -0.2), (16.0, 0.0, -0.2), (4.0, -0.5, -0.2), (4.0, 4.0, 0.2)]


def linear_stability(points) -> list[dict]:
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("cargo is not on PATH: the linear analysis is quadtool-analysis's example")
    args = [f"{k},{grid.critical_damping(k)!r},{c},{d3}" for k, c, d3 in points]
    out = subprocess.run([cargo, "run", "--release", "--locked", "-q", "-p", "quadtool-analysis", "--example",
                          "linear_stability", "--", *args], cwd=ROOT, check=True, capture_output=True,
                         text=True, timeout=600).stdout
    rows = list(csv.DictReader(out.splitlines()))
    assert len(rows) == len(points)
    return rows


def test_the_linear_analysis_agrees_with_the_co_simulations(fmus):
    rows = linear_stability(AGREEMENT_POINTS)
    for (k, c, d3), row in zip(AGREEMENT_POINTS, rows):
        growth = float(row["floquet_abscissa"] or row["hover_abscissa"])
        result = run(fmus, "damped" if c else "paper", k, c, d3, stop_time=30.0, late_window=10.0)
        if growth < 0:
            assert result["status"] == "complete", (k, c, d3, growth)
            assert result["late_swing"] < 1e-2, (k, c, d3, growth, result["late_swing"])
        else:
            assert result["status"] == "escape", (k, c, d3, growth)


# -- the sweep ---------------------------------------------------------------------------

def test_grid_ties_b_to_k_by_critical_damping():
    assert grid.critical_damping(4.0) == 4.0 and grid.critical_damping(16.0) == 8.0
    points = grid.points(ks=(4.0, 16.0), d3s=(-0.2,), cs=(4.0,))
    assert [(p.law, p.k, p.b, p.c) for p in points] == [
        ("paper", 4.0, 4.0, 0.0), ("paper", 16.0, 8.0, 0.0), ("damped", 4.0, 4.0, 4.0), ("damped", 16.0, 8.0, 4.0)]
    assert len(grid.points(**grid.SMALL)) == 40


def test_a_point_sets_its_gains_and_offset_in_plant_and_tracker():
    scenario = task.scenario_for(grid.Point("damped", 16.0, 8.0, 4.0, -0.3), 12.0)
    tracker, plant = scenario.component("tracker").values, scenario.component("plant").values
    assert (tracker["k"], tracker["b"], tracker["swing_damping"], tracker["d[3]"]) == (16.0, 8.0, 4.0, -0.3)
    assert plant["d[3]"] == -0.3 and plant["x_start[3]"] == pytest.approx(-1.0 + 0.3)  # y(0) = (0, 0, -1)
    assert scenario.stop_time == 12.0


def test_swing_amplitude_takes_out_the_forced_harmonics():
    t = np.arange(40.0, 60.0, 1e-3)
    forced = np.column_stack([0.3 * np.cos(t) + 0.1, 0.2 * np.sin(2 * t), 0.05 * np.cos(3 * t)])
    free = np.column_stack([np.zeros_like(t), 0.02 * np.sin(7.0 * t), np.zeros_like(t)])
    residual, largest = metrics.swing_amplitude(t, forced + free, 1.0)
    assert residual == pytest.approx(0.02, abs=2e-3)
    assert largest > 0.3


def small_sweep_args(out: Path) -> list[str]:
    # 8 runs of 8 s: the paper's law and c = 4 at k = 4, 16 and d3 = -0.2, +0.1.
    return ["--ks=4,16", "--d3s=-0.2,0.1", "--cs=4", "--stop-time", "8", "--late-window", "4",
            "--out", str(out), "--no-progress"]


def check_csv_reads_back(path: Path, rows: list[dict]) -> None:
    """out/stability_map.csv is RFC 4180 (csv module) and numpy reads it whole: no field needs
    quoting, so genfromtxt's names=True gets one name per column."""
    with path.open(newline="") as f:
        header, *raw = list(csv.reader(f))
    assert tuple(header) == sweep.COLUMNS and all(len(r) == len(header) for r in raw)
    table = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert len(table.dtype.names) == len(sweep.COLUMNS) and len(table) == len(rows)
    for i, name in enumerate(sweep.COLUMNS):
        column = table[table.dtype.names[i]]  # genfromtxt may rename a column; the order holds
        expected = [r[name] for r in rows]
        if isinstance(expected[0], str):
            assert list(column) == expected, name
        else:
            assert np.array_equal(column.astype(float), np.array(expected, dtype=float), equal_nan=True), name


def check_small_sweep(out: Path) -> None:
    rows = sweep.read_csv(out / "stability_map.csv")
    assert len(rows) == 8
    check_csv_reads_back(out / "stability_map.csv", rows)
    by = {(r["c"], r["k"], r["d3"]): r for r in rows}
    # Prop. 2: every run with the tool below the centre of mass escapes, fast.
    assert all(r["status"] == "escape" and r["escape_time"] < 1.0 for r in rows if r["d3"] > 0)
    assert by[0.0, 16.0, -0.2]["status"] == "escape" and by[0.0, 16.0, -0.2]["escape_time"] < 3.0
    for k in (4.0, 16.0):
        damped = by[4.0, k, -0.2]
        assert damped["status"] == "complete" and damped["last_time"] == pytest.approx(8.0)
        assert math.isfinite(damped["late_rms_error"]) and math.isfinite(damped["late_swing"])
    assert plot.largest_bounded_k(rows, 0.0, -0.2) == 4.0
    assert plot.largest_bounded_k(rows, 4.0, -0.2) == 16.0
    png = (out / "stability_map.png").read_bytes()
    assert png.startswith(b"\x89PNG")


def test_the_sweep_runs_on_a_local_dask_cluster(tmp_path):
    import stability_map

    assert stability_map.main(small_sweep_args(tmp_path) + ["--workers", "2"]) == 0
    check_small_sweep(tmp_path)


def test_the_sweep_runs_through_a_scheduler_address(tmp_path):
    """The --scheduler path (a user's cluster): the code is uploaded to the workers and the FMU
    bytes scattered to them. The cluster here is a LocalCluster on the loopback interface."""
    from distributed import LocalCluster

    import stability_map

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=":0") as cluster:
        assert stability_map.main(small_sweep_args(tmp_path) + ["--scheduler", cluster.scheduler_address]) == 0
    check_small_sweep(tmp_path)
