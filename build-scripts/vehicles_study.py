#!/usr/bin/env python3
"""The vehicle study of docs/vehicles.md (issue 20): every paper task on every vehicle of
`definition.VEHICLES` (quad X at 6 and 12.5 N per rotor, hexa X, tilted hexa at 15, 25 and
35 deg), each with allocation 1 where it applies (the quad X) and allocation 2, against the
ideal-actuator run (the plain scenario: the plant takes the laws' lambda, tau directly).

Writes DIR/vehicles.csv (one row per run), DIR/vehicles.md (the table, and for each task the
smallest vehicle that does it, or why none does) and DIR/vehicles.png (task x vehicle).

    .venv/bin/python build-scripts/vehicles_study.py [--out DIR] [--engine ENGINE] [--only TASK ...]
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import analysis, definition, engines, ssp  # noqa: E402

TASKS = ("tracking", "screwdriver_w1", "screwdriver_w05", "jack_w05", "jack_w1")
# (vehicle, allocation), smallest first: by the total rotor thrust n f_max (24 N, 36 N, 50 N);
# among the 36 N hexas the untilted first (tilting costs thrust along -D).
RUNS = (("quad_x_6", 1), ("quad_x_6", 2), ("hexa_x", 2), ("tilted_hexa_15", 2), ("tilted_hexa_25", 2),
        ("tilted_hexa_35", 2), ("quad_x_12", 1), ("quad_x_12", 2))
TOLERANCE = 2.0
"""A task is done when the run completes with its after-transient figure (max |f_e|; tracking:
RMS tip error) at most this times the ideal-actuator run's."""
G = definition.G * definition.MASS  # hover thrust, N


def vehicle_label(vehicle: str, allocation: int) -> str:
    return f"{definition.VEHICLES[vehicle][0]}, allocation {allocation}"


def scenario_of(task: str, vehicle: str | None, allocation: int | None) -> definition.Scenario:
    base = definition.scenario(task)
    if vehicle is None:
        return base
    return definition.with_vehicle(base, vehicle, id=f"{task}_{vehicle}_a{allocation}", allocation=allocation)


def figures(scenario: definition.Scenario, run: engines.Run) -> dict:
    """What the table reports of one run."""
    row = {"status": run.status, "last_time": run.last_time}
    if run.status != "complete" or not len(run.steps):
        return row
    f = analysis.metrics(scenario, run).figures
    if "rms_error" in f:
        row.update(criterion=f["rms_error"], tip_error=f["rms_error"], max_force_after=0.0, swing=math.nan)
    else:
        row.update(criterion=f["max_force_after"], max_force_after=f["max_force_after"],
                   tip_error=f["max_tip_displacement_after"], swing=math.degrees(f["arc_angle"]))
    if "saturated_fraction" in f:
        row.update(saturated=f["saturated_fraction_after"], f_low=f["min_rotor_thrust"], f_high=f["max_rotor_thrust"])
    return row


def effectiveness(values: dict) -> np.ndarray:
    """B of the mixer with these values (rows lambda, tau1..3, F1, F2), from the geometry of
    rotor_mixer.rs (layouts 1-3)."""
    layout = int(values.get("layout", 1))
    count, first = (4, 45.0) if layout == 1 else (6, 30.0)
    tilt = float(values.get("tilt", 0.0)) if layout == 3 else 0.0
    l, c = values["arm_length"], values["yaw_coefficient"]
    columns = []
    for i in range(count):
        psi = math.radians(first + 360.0 / count * i)
        s = 1.0 if i % 2 == 0 else -1.0
        a = np.array([-math.sin(psi) * math.sin(s * tilt), math.cos(psi) * math.sin(s * tilt), -math.cos(s * tilt)])
        p = l * np.array([math.cos(psi), math.sin(psi), 0.0])
        torque = np.cross(p, a) - s * c * a
        columns.append([-a[2], *torque, a[0], a[1]])
    return np.array(columns).T


def at_hover(values: dict, channel: int) -> float:
    """The largest torque about axis `channel` (1 roll, 3 yaw) the rotors give at hover thrust
    with the other torques and the lateral force 0 (a linear programme)."""
    from scipy.optimize import linprog

    b = effectiveness(values)
    n = b.shape[1]
    rows = [r for r in range(6) if r != channel]
    result = linprog(-b[channel], A_eq=b[rows], b_eq=[G] + [0.0] * 4,
                     bounds=[(values["f_min"], values["f_max"])] * n, method="highs")
    return -result.fun if result.status == 0 else math.nan


def needed(task: str, run: engines.Run) -> dict:
    """The wrench the laws command in the ideal run: over the whole run (the start transient
    included) and after the transient."""
    scenario = definition.scenario(task)
    controller = definition.controller_of(scenario)
    out = {}
    for part, keep in (("all", run.time >= 0.0), ("after", run.time >= analysis.transient(scenario))):
        lam = run[f"{controller}.lambda"][keep]
        roll_pitch = np.hypot(run[f"{controller}.tau[1]"][keep], run[f"{controller}.tau[2]"][keep])
        yaw = run[f"{controller}.tau[3]"][keep]
        out[part] = {"lambda_min": float(lam.min()), "lambda_max": float(lam.max()),
                     "roll_pitch_max": float(roll_pitch.max()), "yaw_max": float(np.abs(yaw).max())}
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fmus", type=Path, default=ROOT / "dist")
    parser.add_argument("--out", type=Path, default=ROOT / "out")
    parser.add_argument("--engine", default="libcosim", choices=("libcosim", "fmpy", "ecos", "ssp-master"))
    parser.add_argument("--only", nargs="*", choices=TASKS, help="tasks to run (default: all)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    tasks = args.only or TASKS
    rows, wrench = [], {}
    started = time.monotonic()
    with tempfile.TemporaryDirectory() as directory:
        for task in tasks:
            for vehicle, allocation in ((None, None),) + RUNS:
                scenario = scenario_of(task, vehicle, allocation)
                run = engines.run(args.engine, ssp.write_ssp(scenario, args.fmus, Path(directory)))
                row = {"task": task, "vehicle": vehicle or "ideal", "allocation": allocation or 0,
                       **figures(scenario, run)}
                if vehicle is None:
                    wrench[task] = needed(task, run)
                rows.append(row)
                print(f"{time.monotonic() - started:7.1f} s  {task:16s} {row['vehicle']:15s} a{row['allocation']} "
                      f"{row['status']:9s} {row.get('criterion', math.nan):.4f}", flush=True)
    ideal = {r["task"]: r for r in rows if r["vehicle"] == "ideal"}
    for r in rows:
        base = ideal[r["task"]].get("criterion", math.nan)
        r["ratio"] = r.get("criterion", math.nan) / base if base else math.nan
        r["done"] = r["status"] == "complete" and r["vehicle"] != "ideal" and r["ratio"] <= TOLERANCE
    write_csv(rows, args.out / "vehicles.csv")
    (args.out / "vehicles.md").write_text(report(tasks, rows, wrench))
    figure(tasks, rows, args.out / "vehicles.png")
    print(f"wrote {args.out / 'vehicles.md'}, vehicles.csv, vehicles.png")
    return 0


COLUMNS = ("task", "vehicle", "allocation", "status", "last_time", "criterion", "ratio", "done", "max_force_after",
           "tip_error", "swing", "saturated", "f_low", "f_high")


def write_csv(rows, path: Path) -> None:
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)


def cell(value, fmt: str) -> str:
    return "–" if value is None or (isinstance(value, float) and math.isnan(value)) else format(value, fmt)


def report(tasks, rows, wrench) -> str:
    out = ["# Which vehicle can do which task", "",
           f"Each paper task through the rotors of each vehicle (`build-scripts/vehicles_study.py`). "
           f"Done: the run completes and its after-transient figure is at most {TOLERANCE:g}x the "
           "ideal-actuator run's: max |f_e| for t >= 1 s (rotations), RMS tip error for t >= 10 s "
           "(tracking, which has no contact). Saturated: fraction of communication points after the "
           "transient at which the allocation gave part of the command up.", "",
           "| task | vehicle | outcome | max \\|f_e\\| after [N] (x ideal) | tip error [mm] | θ swing [°] "
           "| saturated | rotor thrusts [N] | done |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        label = "ideal actuators" if r["vehicle"] == "ideal" else vehicle_label(r["vehicle"], r["allocation"])
        if r["status"] != "complete":
            out.append(f"| {r['task']} | {label} | {r['status']} at {r['last_time']:.3f} s | – | – | – | – | – | no |")
            continue
        force = ("–" if r["task"] == "tracking" else f"{r['max_force_after']:.2f} ({r['ratio']:.1f}x)")
        tip = f"{1e3 * r['tip_error']:.1f}" + (f" ({r['ratio']:.2f}x)" if r["task"] == "tracking" else "")
        thrusts = "–" if "f_low" not in r else f"{r['f_low']:.2f} to {r['f_high']:.2f}"
        done = "–" if r["vehicle"] == "ideal" else ("**yes**" if r["done"] else "no")
        out.append(f"| {r['task']} | {label} | complete | {force} | {tip} | {cell(r['swing'], '.0f')} "
                   f"| {cell(r.get('saturated'), '.0%')} | {thrusts} | {done} |")
    out += ["", "## The smallest vehicle for each task", ""]
    for task in tasks:
        done = [r for r in rows if r["task"] == task and r["done"]]
        if done:
            r = done[0]
            out.append(f"- **{task}**: {vehicle_label(r['vehicle'], r['allocation'])} "
                       f"({r['ratio']:.2f}x the ideal run)")
            continue
        a, w = wrench[task]["all"], wrench[task]["after"]
        out.append(f"- **{task}**: no vehicle. The laws command λ from {a['lambda_min']:.2f} to {a['lambda_max']:.2f} N, "
                   f"roll/pitch torque up to {a['roll_pitch_max']:.2f} N m and |τ3| up to {a['yaw_max']:.2f} N m over "
                   f"the run (after the transient: λ {w['lambda_min']:.2f} to {w['lambda_max']:.2f} N, "
                   f"{w['roll_pitch_max']:.2f} N m, {w['yaw_max']:.2f} N m).")
    out += ["", "What each vehicle can give at hover thrust (9.81 N), the other torques and the lateral "
            "force held at 0 (linear programmes over its rotor limits); no vehicle gives λ < 0 (its rotors only push):",
            "", "| vehicle | λ range [N] | roll torque [N m] | yaw torque [N m] |", "|---|---|---|---|"]
    for v in dict.fromkeys(v for v, _ in RUNS):
        label, values = definition.VEHICLES[v]
        top = float(effectiveness(values)[0].sum() * values["f_max"])
        out.append(f"| {label} | 0 to {top:.1f} | {at_hover(values, 1):.2f} | {at_hover(values, 3):.2f} |")
    return "\n".join(out) + "\n"


def figure(tasks, rows, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = [vehicle_label(v, a) for v, a in RUNS]
    ratio = np.full((len(tasks), len(RUNS)), np.nan)
    for r in rows:
        if r["vehicle"] == "ideal":
            continue
        i, j = tasks.index(r["task"]), RUNS.index((r["vehicle"], r["allocation"]))
        ratio[i, j] = r["ratio"] if r["status"] == "complete" else np.inf  # escaped or refused
    fig, ax = plt.subplots(figsize=(11, 4.8))
    shown = np.log10(np.clip(np.nan_to_num(ratio, nan=1e3, posinf=1e3), 0.5, 1e3))
    image = ax.imshow(shown, cmap="RdYlGn_r", vmin=0.0, vmax=2.0, aspect="auto")
    for i in range(len(tasks)):
        for j in range(len(RUNS)):
            value = ratio[i, j]
            text = "escape" if not np.isfinite(value) else f"{value:.1f}x" + ("\n✓" if value <= TOLERANCE else "")
            ax.text(j, i, text, ha="center", va="center", fontsize=8)
    ax.set_xticks(range(len(RUNS)), [label.replace(", allocation", "\nalloc.") for label in labels],
                  fontsize=7, rotation=30, ha="right")
    ax.set_yticks(range(len(tasks)), tasks)
    ax.set_title(f"After-transient max |f_e| (tracking: RMS tip error) against ideal actuators; "
                 f"✓ = done (≤ {TOLERANCE:g}x)", fontsize=10)
    bar = fig.colorbar(image, ax=ax)
    bar.set_label("log10(ratio to ideal)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
