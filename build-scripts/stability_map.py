#!/usr/bin/env python3
"""The stability map of the tool-tip tracking law (issue 7): where the paper's law (14) and the
swing-damped law stay bounded over a grid of position gains k and tool offsets d3.

Each point is one co-simulation of the tracking scenario (Fig. 5: the saddle, the paper's 3 % / 5 %
estimate errors, start at rest) through the FMUs in a co-simulation engine (by default ssp-master, the project's Rust master
over the fmi crate with libcosim's coupling semantics, ~2 us per step; or libcosim, or FMPy's
simulate_ssp, with --engine), 60 s long; b = 2 sqrt(m k). The sweep runs on Dask: a LocalCluster on this
machine by default, or the cluster whose scheduler you give with --scheduler tcp://host:8786.

  .venv/bin/python build-scripts/stability_map.py            # full map (528 runs)
  .venv/bin/python build-scripts/stability_map.py --small    # the main job's map (40 runs)
  .venv/bin/python build-scripts/stability_map.py --scheduler tcp://host:8786

Writes out/stability_map.csv (one row per run) and out/stability_map.png, and prints the headline
figures (largest bounded k of each law at d3 = -0.2 m).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from quadtool_scenarios import cluster  # noqa: E402
from stability import grid, plot, sweep  # noqa: E402


def numbers(text: str) -> tuple[float, ...]:
    return tuple(float(x) for x in text.split(","))


def parse(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    size = p.add_mutually_exclusive_group()
    size.add_argument("--small", action="store_true", help="the main job's small map (%d runs)" % len(grid.points(**grid.SMALL)))
    size.add_argument("--full", action="store_true", help="the full-resolution map (default, %d runs)" % len(grid.points(**grid.FULL)))
    p.add_argument("--ks", type=numbers, help="position gains k, comma-separated (overrides the grid's)")
    p.add_argument("--d3s", type=numbers, help="tool offsets d3, m, comma-separated (write --d3s=-0.2,0.1)")
    p.add_argument("--cs", type=numbers, help="swing dampings c > 0 of the damped law, 1/s (the paper's c = 0 is always run)")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786); default: a LocalCluster")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    p.add_argument("--engine", choices=("ssp-master", "libcosim", "fmpy"), default="ssp-master",
                   help="co-simulation engine (ssp-master: the fast one, libcosim's results bit for bit)")
    p.add_argument("--stop-time", type=float, default=60.0, help="length of each co-simulation, s (60)")
    p.add_argument("--late-window", type=float, default=20.0, help="window at the end for error and swing, s (20)")
    p.add_argument("--fmu-dir", type=Path, default=ROOT / "dist", help="where the built FMUs are (dist/)")
    p.add_argument("--out", type=Path, default=ROOT / "out", help="output directory (out/)")
    p.add_argument("--name", default="stability_map", help="output file stem (stability_map)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse(argv)
    chosen = dict(grid.SMALL if args.small else grid.FULL)
    for name in ("ks", "d3s", "cs"):
        if getattr(args, name) is not None:
            chosen[name] = getattr(args, name)
    points = grid.points(**chosen)
    where = args.scheduler or f"a LocalCluster ({args.workers or 'one worker per core'})"
    print(f"stability map: {len(points)} co-simulations of {args.stop_time:g} s in {args.engine} on {where}", flush=True)
    started = time.perf_counter()
    with cluster.dask_client(args.scheduler, args.workers) as client:
        results = sweep.run_sweep(client, points, args.fmu_dir, args.engine, args.stop_time, args.late_window,
                                  progress=not args.no_progress)
    elapsed = time.perf_counter() - started
    csv_path, png_path = args.out / f"{args.name}.csv", args.out / f"{args.name}.png"
    sweep.write_csv(results, csv_path)
    plot.draw(results, png_path)
    for line in plot.headline(results):
        print("  " + line)
    print(f"wrote {csv_path.relative_to(ROOT) if csv_path.is_relative_to(ROOT) else csv_path} and "
          f"{png_path.relative_to(ROOT) if png_path.is_relative_to(ROOT) else png_path} "
          f"({len(results)} runs, {elapsed:.0f} s wall, {sum(r['wall_time'] for r in results):.0f} s of runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
