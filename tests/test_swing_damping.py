"""Swing damping (beyond the paper): `swing_damping = 0` must be the paper's law bit for bit."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from fmi2_harness import OK

GOLDEN = Path(__file__).parent / "data" / "tracker_tracking_3s.csv"
R_NAMES = [f"R[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]


def vec(name):
    return [f"{name}[{i}]" for i in (1, 2, 3)]


def closed_loop_tracker_outputs(fmu_cache, new_instance, steps, tracker_start_values):
    """Plant + tracker + saddle, exchanged at each 1 ms communication point (plant outputs
    and reference first, then the tracker's outputs to the plant), the tracking scenario's
    3 % / 5 % estimates; returns the tracker's outputs at every point."""
    plant = new_instance(fmu_cache.get("QuadrotorTool"), "plant")
    plant.initialize({"x[1]": -0.3, "x[3]": -0.8})
    estimates = {"m": 1.03, "force_sensor_gain": 1.05,
                 "J[1,1]": 1.03 * 0.02, "J[2,2]": 1.03 * 0.02, "J[3,3]": 1.03 * 0.04}
    tracker = new_instance(fmu_cache.get("ToolTipTracker"), "tracker")
    tracker.initialize({**estimates, **tracker_start_values})
    trajectory = new_instance(fmu_cache.get("ToolTipTrajectory"), "trajectory")
    trajectory.initialize()
    measured = vec("y") + vec("y_dot") + R_NAMES + vec("w")
    reference = vec("y_d") + vec("y_d_dot") + vec("y_d_ddot")
    outputs = ["lambda"] + vec("tau") + vec("w_dot_d") + vec("u") + vec("e")
    rows, h = [], 1e-3
    for n in range(steps):
        t = n * h
        assert tracker.set_real(measured, plant.real(measured)) == OK
        assert tracker.set_real(reference, trajectory.real(reference)) == OK
        row = tracker.real(outputs)
        rows.append(row)
        assert plant.set_real(["lambda"] + vec("tau"), row[:4]) == OK
        for instance in (plant, tracker, trajectory):
            assert instance.do_step(t, h) == OK, instance.log.dump()
    return outputs, rows


def test_zero_swing_damping_reproduces_the_recorded_paper_law_bit_for_bit(fmu_cache, new_instance):
    with GOLDEN.open() as f:
        lines = [line for line in f if not line.startswith("#")]
    header, *recorded = list(csv.reader(lines))
    names, rows = closed_loop_tracker_outputs(fmu_cache, new_instance, len(recorded), {"swing_damping": 0.0})
    assert names == header
    for n, (row, expected) in enumerate(zip(rows, recorded)):
        # repr() of a float reads back to the same bits.
        assert [v.hex() for v in row] == [float(x).hex() for x in expected], f"step {n}"


def test_swing_damping_changes_the_law(fmu_cache, new_instance):
    _, plain = closed_loop_tracker_outputs(fmu_cache, new_instance, 500, {})
    _, damped = closed_loop_tracker_outputs(fmu_cache, new_instance, 500, {"swing_damping": 2.0})
    assert plain[0] == damped[0], "at rest (w = 0) the extra term vanishes"
    assert plain[-1] != damped[-1]
