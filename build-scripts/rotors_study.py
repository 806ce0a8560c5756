#!/usr/bin/env python3
"""The runs behind docs/rotors.md: each rotor scenario, and the changes that may restore a
task (a higher f_max, a slower motor, softer gains, a slower rotation), each run in libcosim
over the scenario's full horizon. Prints one Markdown table row per run.

    .venv/bin/python build-scripts/rotors_study.py [--out DIR] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import analysis, definition, engines, ssp  # noqa: E402


def changed(scenario: definition.Scenario, id: str, component: str, **values) -> definition.Scenario:
    """`scenario` named `id`, with `values` set on `component`."""
    return dataclasses.replace(scenario, id=id, components=tuple(
        dataclasses.replace(c, values={**c.values, **values}) if c.name == component else c
        for c in scenario.components))


def variants() -> list[tuple[str, definition.Scenario]]:
    s = definition.scenario
    r = definition.with_rotors
    return [
        ("tracking (plain)", s("tracking")),
        ("tracking_rotors", s("tracking_rotors")),
        ("tracking_rotors, f_max 12 N", r(s("tracking"), id="tracking_fmax12", f_max=12.0)),
        ("tracking_rotors, alpha 5", changed(s("tracking_rotors"), "tracking_alpha5", "tracker", alpha=5.0)),
        ("screwdriver_w1 (plain)", s("screwdriver_w1")),
        ("screwdriver_w1_rotors", s("screwdriver_w1_rotors")),
        ("screwdriver_w1_rotors, f_max 12 N", r(s("screwdriver_w1"), id="screwdriver_w1_fmax12", f_max=12.0)),
        ("screwdriver_w1_rotors, alpha 10, beta 25",
         changed(s("screwdriver_w1_rotors"), "screwdriver_w1_soft", "rotator", alpha=10.0, beta=25.0)),
        ("screwdriver_w1_rotors, alpha 10, beta 25, f_max 12 N",
         changed(r(s("screwdriver_w1"), id="screwdriver_w1_soft_fmax12", f_max=12.0), "screwdriver_w1_soft_fmax12",
                 "rotator", alpha=10.0, beta=25.0)),
        ("screwdriver_w05 (plain)", s("screwdriver_w05")),
        ("screwdriver_w05_rotors", s("screwdriver_w05_rotors")),
        ("screwdriver_w05_rotors, alpha 10, beta 25",
         changed(s("screwdriver_w05_rotors"), "screwdriver_w05_soft", "rotator", alpha=10.0, beta=25.0)),
        ("screwdriver_w05_rotors, yaw_coefficient 0.05 m, f_max 12 N",
         r(s("screwdriver_w05"), id="screwdriver_w05_yaw", yaw_coefficient=0.05, f_max=12.0)),
        ("screwdriver_w05_rotors, alpha 5, beta 10",
         changed(s("screwdriver_w05_rotors"), "screwdriver_w05_softer", "rotator", alpha=5.0, beta=10.0)),
        ("jack_w05 (plain)", s("jack_w05")),
        ("jack_w05_rotors", s("jack_w05_rotors")),
        ("jack_w1 (plain)", s("jack_w1")),
        ("jack_w1_rotors", s("jack_w1_rotors")),
        ("jack_w1_rotors, T_m 5 ms", r(s("jack_w1"), id="jack_w1_tm5", motor_time_constant=0.005)),
        ("jack_w1_rotors, f_max 12 N", r(s("jack_w1"), id="jack_w1_fmax12", f_max=12.0)),
        ("jack_w1_rotors, omega 0.75 w_n", r(changed(s("jack_w1"), "jack_w075", "rotator", omega_ratio=0.75))),
    ]


def row(label: str, scenario: definition.Scenario, run: engines.Run) -> str:
    m = analysis.metrics(scenario, run)
    f = m.figures
    if run.status != "complete":
        return f"| {label} | {run.status} at t = {run.last_time:.3f} s | – | – | – | – |"
    if "rms_error" in f:
        task = f"tip error RMS {f['rms_error']:.4f} m, max {f['max_error']:.4f} m"
    else:
        task = (f"max \\|f_e\\| {f['max_force_after']:.3f} N, tip within "
                f"{f['max_tip_displacement_after'] * 1e3:.1f} mm, θ swing {np.degrees(f['arc_angle']):.1f}°")
    peak = (f"{f['max_force']:.1f} N" if "max_force" in f else f"\\|w\\| {f['max_angular_rate']:.2f} rad/s")
    if "saturated_fraction" in f:
        saturation = (f"{100 * f['saturated_fraction']:.1f} % / {100 * f['saturated_fraction_after']:.1f} %"
                      f" (yaw {100 * f['yaw_fraction']:.1f}, roll-pitch {100 * f['roll_pitch_fraction']:.1f}, "
                      f"thrust {100 * f['thrust_fraction']:.1f} %; last at {f['last_saturated']:.2f} s)"
                      if f["saturated_fraction"] else "0 %")
        thrusts = f"{f['min_rotor_thrust']:.2f} to {f['max_rotor_thrust']:.2f}"
    else:
        saturation, thrusts = "–", "–"
    return f"| {label} | complete | {task} | {peak} | {saturation} | {thrusts} |"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--fmus", type=Path, default=ROOT / "dist")
    parser.add_argument("--only", nargs="*", help="labels to run (default: all)")
    args = parser.parse_args(argv)
    print("| run | outcome | task after the transient | start peak (force / rate) "
          "| saturated (all / after the transient) | rotor thrusts [N] |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as directory:
        for label, scenario in variants():
            if args.only and label not in args.only:
                continue
            run = engines.run_libcosim(ssp.write_ssp(scenario, args.fmus, Path(directory)))
            print(row(label, scenario, run), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
