"""The Monte Carlo on Dask, and DIR/monte_carlo.csv: one row per (draw, case), appended and
flushed as each run finishes, so that an interrupted sweep keeps every finished row and
`--resume` runs exactly the missing ones.

Every (draw, case) is one `task.run_case` future. A worker that dies mid-run costs nothing: the
scheduler runs its tasks again elsewhere (up to `distributed.scheduler.allowed-failures` times)
and the row is written once, when its future completes. A task that was running on every one of
those dying workers (an FMU that crashes its process, as FMPy runs it in the worker) is a failed
row with Dask's message. Any other lost future (the cluster went away) leaves its row missing,
for `--resume`; the sweep reports it.
"""

from __future__ import annotations

import csv
import math
import uuid
from pathlib import Path

from quadtool_scenarios import cluster

from . import draws, task

NUMERIC = set(task.COLUMNS) - {"case", "engine", "status", "message"}
INTEGER = {"draw", "seed"}
FAILURES = ("refused", "failed")
"""Statuses of a run that did not end as the dynamics made it end (complete or escape)."""


def cell(value) -> str:
    """A CSV field: a float as the shortest decimal that reads back to it, NaN as empty."""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return str(value)


def format_row(row: dict) -> dict:
    return {k: cell(row.get(k, math.nan)) for k in task.COLUMNS}


def parse_row(raw: dict) -> dict:
    out = {}
    for k, v in raw.items():
        if k in INTEGER:
            out[k] = int(v)
        elif k in NUMERIC:
            out[k] = float(v) if v != "" else math.nan
        else:
            out[k] = v
    return out


def read_csv(path: Path) -> list[dict]:
    """The rows of a monte_carlo.csv (a last line cut short by a kill is left out)."""
    if not path.exists():
        return []
    text = path.read_text()
    if text and not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    rows = list(csv.DictReader(text.splitlines()))
    if rows and tuple(rows[0]) != task.COLUMNS:
        raise ValueError(f"{path}: columns {tuple(rows[0])} are not the Monte Carlo's {task.COLUMNS}")
    return [parse_row(r) for r in rows]


class RowWriter:
    """Appends rows to the CSV, each flushed as it is written."""

    def __init__(self, path: Path, fresh: bool):
        path.parent.mkdir(parents=True, exist_ok=True)
        if not fresh and path.exists():
            text = path.read_text()
            if text and not text.endswith("\n"):  # cut short by a kill: drop the partial row
                path.write_text(text[:text.rfind("\n") + 1])
        header = fresh or not path.exists() or path.stat().st_size == 0
        self.file = path.open("w" if fresh else "a", newline="")
        self.writer = csv.DictWriter(self.file, fieldnames=task.COLUMNS, lineterminator="\n")
        if header:
            self.writer.writeheader()
            self.file.flush()

    def write(self, row: dict) -> None:
        self.writer.writerow(format_row(row))
        self.file.flush()

    def close(self) -> None:
        self.file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def keys(runs: int) -> list[tuple[int, str]]:
    """Every (draw, case) of a sweep of `runs` draws, draw by draw."""
    return [(i, c.id) for i in range(runs) for c in draws.CASES]


def missing(runs: int, rows: list[dict]) -> list[tuple[int, str]]:
    done = {(r["draw"], r["case"]) for r in rows}
    return [k for k in keys(runs) if k not in done]


def run_sweep(client, seed: int, todo: list[tuple[int, str]], fmu_dir: Path, writer: RowWriter,
              engine: str = task.DEFAULT_ENGINE, stop_time: float | None = None, testing: dict | None = None,
              progress: bool = True) -> list[tuple[tuple[int, str], str]]:
    """Runs every (draw, case) of `todo` on the client's cluster, writing each row as it
    finishes; returns the ones whose future failed, with why (their rows are missing)."""
    from distributed import KilledWorker, as_completed
    from tqdm import tqdm

    fmus = cluster.share(client, cluster.read_fmus(fmu_dir, task.FMUS))
    token = uuid.uuid4().hex[:8]
    # One graph for all (a `map`, not a `submit` each): the scheduler sees the whole group at once,
    # queues it and hands each worker one run at a time from the first run on.
    submitted = client.map(task.run_case, [seed] * len(todo), [i for i, _ in todo], [c for _, c in todo],
                           key=[f"montecarlo-{seed}-{i}-{case}-{token}" for i, case in todo], pure=False,
                           fmus=fmus, engine=engine, stop_time=stop_time, testing=testing)
    futures = dict(zip(submitted, todo))
    lost, escapes, failures = [], 0, 0
    with tqdm(total=len(todo), unit="run", desc=f"Monte Carlo ({engine})", disable=not progress,
              dynamic_ncols=True) as bar:
        for future in as_completed(futures):
            try:
                row = future.result()
            except KilledWorker as error:
                i, case = futures[future]
                row = task.draw_row(seed, i, case, engine, status="failed",
                                    message=f"KilledWorker: every worker that ran it died: {error}")
            except Exception as error:  # noqa: BLE001 - the row stays missing, for --resume
                lost.append((futures[future], f"{type(error).__name__}: {error}"))
                row = None
            if row is not None:
                writer.write(row)
                escapes += row["status"] == "escape"
                failures += row["status"] in FAILURES
            bar.set_postfix_str(f"escapes {escapes}" + (f", failed {failures}" if failures else "")
                                + (f", lost {len(lost)}" if lost else ""))
            bar.update()
    return lost
