#!/usr/bin/env python3
"""Monte Carlo over the paper's uncertainty (issue 13): how often the tracking law escapes, and
how well the tool tip tracks and holds, when the controllers' model is off by the paper's 3 %
and the vehicle starts 5 cm / 2 degrees off.

Every draw runs three cases through the FMUs: tracking with the paper's law (c = 0) and with
swing damping c = 4 (20 s each), and screwdriver_w1 (10 s). The sweep runs on Dask: a LocalCluster
on this machine by default, or the cluster whose scheduler you give with --scheduler.

  .venv/bin/python build-scripts/monte_carlo.py                  # 1000 draws, 3000 runs
  .venv/bin/python build-scripts/monte_carlo.py --runs 40        # the main job's
  .venv/bin/python build-scripts/monte_carlo.py --resume         # finish an interrupted sweep
  .venv/bin/python build-scripts/monte_carlo.py --only 17        # draw 17 alone, same numbers

Writes DIR/monte_carlo.csv (one row per (draw, case), appended as each run finishes),
DIR/monte_carlo.md (the table) and DIR/monte_carlo.png; --only I writes DIR/monte_carlo_draw_I.csv.
"""

from __future__ import annotations

import argparse
import ast
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from montecarlo import draws, report, sweep, task  # noqa: E402
from quadtool_scenarios import cluster  # noqa: E402

SUMMARY_SECTION = "## Monte Carlo over the paper's uncertainty"


def parse(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("--runs", type=int, default=1000, help="number of draws (1000); each runs every case")
    p.add_argument("--seed", type=int, default=0, help="the sweep's seed (0); draw i comes from (seed, i)")
    p.add_argument("--out", type=Path, default=ROOT / "out", metavar="DIR", help="output directory (out/)")
    what = p.add_mutually_exclusive_group()
    what.add_argument("--only", type=int, metavar="I", help="run draw I alone (its rows as in a full sweep)")
    what.add_argument("--resume", action="store_true", help="run only the (draw, case) rows missing from DIR/monte_carlo.csv")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786); default: a LocalCluster")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--engine", choices=tuple(task.ENGINES), default=task.DEFAULT_ENGINE,
                   help=f"co-simulation engine ({task.DEFAULT_ENGINE})")
    p.add_argument("--fmu-dir", type=Path, default=ROOT / "dist", help="where the built FMUs are (dist/)")
    p.add_argument("--summary", type=Path, help="also put the table into this Markdown file (the main job's out/summary.md)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    # The tests' hooks: shorter runs, a worker that kills itself once, an FMU error.
    p.add_argument("--stop-time", type=float, help=argparse.SUPPRESS)
    p.add_argument("--testing", type=ast.literal_eval, help=argparse.SUPPRESS)
    return p.parse_args(argv)


def shown(path: Path) -> str:
    return str(path.relative_to(ROOT) if path.is_relative_to(ROOT) else path)


def update_summary(path: Path, text: str) -> None:
    """Puts `text` (starting with SUMMARY_SECTION) in place of that section of `path`, or at its end."""
    old = path.read_text() if path.exists() else ""
    if SUMMARY_SECTION in old:
        head, rest = old.split(SUMMARY_SECTION, 1)
        tail = rest[rest.find("\n## "):] if "\n## " in rest else ""
        old = head.rstrip("\n") + "\n\n" + tail.lstrip("\n") if tail else head
    path.write_text(old.rstrip("\n") + "\n\n" + text)


def only(args) -> int:
    """Draw `args.only` alone, in this process, with the rows a sweep writes."""
    fmus = cluster.read_fmus(args.fmu_dir, task.FMUS)
    path = args.out / f"monte_carlo_draw_{args.only}.csv"
    with sweep.RowWriter(path, fresh=True) as writer:
        for case in draws.CASES:
            row = task.run_case(args.seed, args.only, case.id, fmus, args.engine, args.stop_time, args.testing)
            writer.write(row)
            print(f"draw {args.only} {case.id}: {row['status']}" + (f": {row['message']}" if row["message"] else ""))
    print(f"wrote {shown(path)}")
    return 0


def main(argv=None) -> int:
    args = parse(argv)
    if args.only is not None:
        return only(args)
    csv_path = args.out / "monte_carlo.csv"
    previous = sweep.read_csv(csv_path) if args.resume else []
    if previous:
        other = {(r["seed"], r["engine"]) for r in previous} - {(args.seed, args.engine)}
        if other:
            print(f"{shown(csv_path)} holds rows of (seed, engine) {sorted(other)}, not ({args.seed}, {args.engine}): "
                  "resume with those, or start afresh without --resume", file=sys.stderr)
            return 2
    todo = sweep.missing(args.runs, previous)
    where = args.scheduler or f"a LocalCluster ({args.workers or 'one worker per core'})"
    print(f"Monte Carlo: {len(todo)} runs ({args.runs} draws x 3 cases"
          + (f", {len(previous)} rows already in {shown(csv_path)}" if args.resume else "")
          + f") in {args.engine} on {where}", flush=True)
    started = time.perf_counter()
    lost = []
    with sweep.RowWriter(csv_path, fresh=not args.resume) as writer:
        if todo:
            with cluster.dask_client(args.scheduler, args.workers) as client:
                lost = sweep.run_sweep(client, args.seed, todo, args.fmu_dir, writer, args.engine, args.stop_time,
                                       args.testing, progress=not args.no_progress)
    elapsed = time.perf_counter() - started
    rows = [r for r in sweep.read_csv(csv_path) if r["draw"] < args.runs]
    text = report.render(rows, args.seed, args.engine)
    (args.out / "monte_carlo.md").write_text(text)
    report.draw_figure(rows, args.out / "monte_carlo.png")
    if args.summary is not None:
        update_summary(args.summary, report.render(rows, args.seed, args.engine, heading="##"))
    print(text)
    done = len(todo) - len(lost)
    print(f"wrote {shown(csv_path)}, {shown(args.out / 'monte_carlo.md')}, {shown(args.out / 'monte_carlo.png')}: "
          f"{done} runs in {elapsed:.0f} s wall" + (f" ({elapsed / done * 3:.1f} s per draw)" if done else ""))
    for key, why in lost:
        print(f"LOST draw {key[0]} {key[1]}: {why}", file=sys.stderr)
    if lost:
        print(f"{len(lost)} rows missing: run again with --resume", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
