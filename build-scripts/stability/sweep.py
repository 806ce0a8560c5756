"""The sweep on Dask: a LocalCluster by default, a user's cluster given its scheduler address
(`quadtool_scenarios.cluster`, which also ships the code to a user's workers).

Every point is one `task.run_point` future; the FMU bytes go to every worker once (`cluster.share`).
A user's workers need the project's Python requirements (requirements.txt) installed, and for
the default engine the `ssp_master` module (the wheel build-scripts/python-env.sh builds into
target/wheels/: `pip install` it on each worker).
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

from quadtool_scenarios import cluster

from .grid import Point
from .task import read_fmus, run_point

COLUMNS = ("law", "k", "b", "c", "d3", "status", "flipped", "escape_time", "last_time", "late_rms_error",
           "late_max_error", "late_swing", "late_max_relative_speed", "least_thrust", "late_least_thrust",
           "final_up", "engine", "stop_time", "late_window", "wall_time")


def run_sweep(client, points: list[Point], fmu_dir: Path, engine: str = "ssp-master",
              stop_time: float = 60.0, late_window: float = 20.0, progress: bool = True) -> list[dict]:
    """Runs every point on the client's cluster; returns the results in the order of `points`."""
    from distributed import as_completed
    from tqdm import tqdm

    fmus = cluster.share(client, read_fmus(fmu_dir))
    futures = [client.submit(run_point, p, fmus, engine, stop_time, late_window, pure=False,
                             key=f"stability-{p.id}-{engine}-{stop_time:g}-{os.getpid()}-{i}")
               for i, p in enumerate(points)]
    index = {f.key: i for i, f in enumerate(futures)}
    results: list[dict | None] = [None] * len(points)
    with tqdm(total=len(points), unit="run", desc=f"stability map ({engine}, {stop_time:g} s)",
              disable=not progress, dynamic_ncols=True) as bar:
        for future in as_completed(futures):
            result = future.result()
            results[index[future.key]] = result
            bar.set_postfix_str(f"{result['law']} k={result['k']:g} d3={result['d3']:+g}: {result['status']}")
            bar.update()
    return results  # type: ignore[return-value]


def write_csv(results: list[dict], path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        writer.writeheader()
        for r in results:
            writer.writerow({k: (repr(v) if isinstance(v, float) and not math.isnan(v) else
                                 ("" if isinstance(v, float) else v)) for k, v in r.items()})


def read_csv(path: Path) -> list[dict]:
    numeric = set(COLUMNS) - {"law", "status", "engine"}
    with path.open() as f:
        return [{k: (float(v) if v != "" else math.nan) if k in numeric else v for k, v in row.items()}
                for row in csv.DictReader(f)]
