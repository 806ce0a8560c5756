"""Renders the benchmark table from the JSON rows of the native driver and of the FMPy timing,
the criterion estimates, the valgrind heap summaries and the built files; prints it and
writes docs/benchmarks.md. Called by build-scripts/bench.sh.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

SECTIONS = [
    ("criterion", "Model core, no FMI (criterion: median estimate, 95 % interval)"),
    ("floor", "Plant: fmi2DoStep against the compute floor (one run)"),
    ("dostep", "Native C ABI: fmi2DoStep, h = 1 ms, each FMU against its no-work fixture"),
    ("values", "Native C ABI: fmi2GetReal / fmi2SetReal of the signals the scenarios exchange"),
    ("cycle", "Native C ABI: one communication step (fmi2SetReal inputs + fmi2DoStep + fmi2GetReal outputs)"),
    ("overhead", "Export layer's own overhead (no-work fixtures)"),
    ("scenario", "Tracking scenario (plant + tracker + trajectory, 1 ms) from a native Rust loop over the C ABI"),
    ("sweep", "The sweeps' engine (ssp-master: the fmi crate under a Rust master, libcosim's semantics) against the compute floor (one run)"),
    ("candidates", "Candidates for the sweeps' engine: tracking, 20 s, called from Python as the sweep calls it"),
    ("fmpy", "Tracking scenario in FMPy, 20 s = 20,000 steps, against the no-work fixtures (FMPy's floor)"),
    ("threads", "Scaling with threads: N tracking scenarios on N threads (2 cores)"),
    ("horizon", "Scaling with simulated time (tracking, swing damping on past 20 s)"),
    ("profile", "Where the tracking scenario's time goes (perf, cpu-clock samples)"),
    ("alloc", "Allocation in fmi2DoStep / fmi2GetReal / fmi2SetReal"),
    ("memory", "Memory"),
    ("sizes", "Sizes"),
]


def sh(*args: str) -> str:
    try:
        return subprocess.run(args, cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def machine(load: str) -> list[str]:
    cpu = "?"
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    commit = sh("git", "rev-parse", "--short=12", "HEAD")
    dirty = sh("git", "status", "--porcelain", "--untracked-files=no")
    if dirty and dirty != "?":
        commit += " (with uncommitted changes)"
    import fmpy

    return [
        f"Machine: {cpu}, {os.cpu_count()} cores, Linux {platform.release()}; load average (1, 5, 15 min) "
        f"at the start {load}, at the end {' '.join(Path('/proc/loadavg').read_text().split()[:3])}",
        f"Commit: {commit}; {sh('rustc', '--version')}; Python {platform.python_version()}, FMPy {fmpy.__version__}; "
        f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC",
    ]


def number(value: float, unit: str) -> str:
    if unit == "B":
        return f"{value:,.0f} B" if value < 10_000 else f"{value / 1024:,.1f} KiB"
    if unit in ("x", "%"):
        return f"{value:.2f}" + (" x" if unit == "x" else " %")
    if unit == "x real time":
        return f"{value:,.0f} x"
    if unit == "steps/s":
        return f"{value / 1e6:.3f} M steps/s"
    if abs(value) >= 100:
        text = f"{value:,.0f}"
    elif abs(value) >= 10:
        text = f"{value:.1f}"
    else:
        text = f"{value:.3g}"
    return f"{text} {unit}"


def spread(row: dict) -> str:
    if "min" not in row or row.get("n", 1) <= 1:
        return ""
    unit = row["unit"]
    lo, hi = number(row["min"], unit), number(row["max"], unit)
    return f"{lo.rsplit(' ', 1)[0] if ' ' in lo else lo} – {hi} (n = {row['n']})"


def criterion_rows(base: Path) -> list[dict]:
    rows = []
    for estimates in sorted(base.glob("*/new/estimates.json")):
        info = json.loads((estimates.parent / "benchmark.json").read_text())
        median = json.loads(estimates.read_text())["median"]
        interval = median["confidence_interval"]
        rows.append({"section": "criterion", "what": info.get("title") or info["full_id"], "unit": "ns",
                     "median": median["point_estimate"], "min": interval["lower_bound"],
                     "max": interval["upper_bound"], "n": 100})
    return rows


def valgrind_rows(path: Path) -> list[dict]:
    text = path.read_text() if path.exists() else ""
    counts = {}
    for line in text.splitlines():
        m = re.match(r"(\d+) .*total heap usage: ([\d,]+) allocs", line)
        if m:
            counts[int(m.group(1))] = int(m.group(2).replace(",", ""))
    if len(counts) != 2:
        return [{"section": "alloc", "what": "valgrind check of the shared objects", "text": text.strip() or "not run"}]
    (n1, a1), (n2, a2) = sorted(counts.items())
    per_step = (a2 - a1) / (n2 - n1)
    return [{"section": "alloc",
             "what": f"built .so files, tracking scenario (3 fmi2DoStep + 3 fmi2GetReal + 2 fmi2SetReal per step): "
                     f"valgrind heap summary after {n1 + 1:,} and {n2 + 1:,} steps: {a1:,} and {a2:,} allocations",
             "unit": "allocs/step", "median": per_step, "target": "0", "met": per_step == 0}]


def fmu_size_rows(fixtures: Path) -> list[dict]:
    rows = []
    for directory, label in ((ROOT / "dist", ""), (fixtures, " (bench fixture)")):
        for fmu in sorted(directory.glob("*.fmu")):
            rows.append({"section": "sizes", "what": f"{fmu.name}{label}", "unit": "B", "median": fmu.stat().st_size})
    return rows


def find(rows: list[dict], section: str, start: str) -> dict | None:
    return next((r for r in rows if r["section"] == section and r["what"].startswith(start) and "median" in r), None)


def targets(rows: list[dict]) -> list[str]:
    """One line per target row, with the reason where a target is out of reach by construction."""
    lines = []
    for r in rows:
        if "met" not in r:
            continue
        verdict = "met" if r["met"] else "MISSED"
        value = number(r["median"], r["unit"]) if r["unit"] != "allocs/step" else f"{r['median']:g} allocs/step"
        lines.append(f"- {verdict}: {r['what']}: {value} (target {r['target']})")
        if r["met"]:
            continue
        floor = find(rows, "floor", "compute floor")
        fixtures = find(rows, "scenario", "tracking: real-time factor, no-work fixtures")
        native_share = find(rows, "profile", "tracking, native loop: model equations: plant RK4")
        if r["section"] == "scenario" and floor and fixtures:
            lines.append(
                f"  - Why: at h = 1 ms, 20,000x real time leaves 50 ns per communication step for the three FMUs "
                f"and eight FMI calls. The compute floor of the plant alone (a plain RK4 step, no FMI) is "
                f"{number(floor['median'], 'ns')}, which caps any implementation of this plant at "
                f"{1e6 / floor['median']:,.0f}x real time; the no-work fixtures (the export layer alone, 8 calls and "
                f"62 values per step) run at {number(fixtures['median'], 'x real time')}."
                + (f" Profile: the plant's RK4 takes {native_share['median']:.0f} % of the samples, see the profile rows."
                   if native_share else ""))
        if r["section"] == "fmpy":
            label = r["what"].split(":")[0]
            floor_wall = find(rows, "fmpy", f"{label}: wall time, no-work fixtures")
            share = find(rows, "profile", "tracking, FMPy ctypes loop: Python")
            if floor_wall:
                lines.append(
                    f"  - Why: FMPy's own floor, the same loop on the no-work FMUs, runs at "
                    f"{20.0 / floor_wall['median']:,.0f}x real time: the importer alone is below the target."
                    + (f" Profile of the ctypes loop: Python, ctypes and libffi take {share['median']:.0f} % of the samples."
                       if share else ""))
        if r["section"] == "floor" and "fmi2GetReal" in r["what"]:
            side = "thread CPU time"
            step = find(rows, "floor", f"QuadrotorTool fmi2DoStep, 1 sub-step, {side}")
            read = find(rows, "floor", r["what"].split(" / ")[0] + f", {side}")
            floor_cpu = find(rows, "floor", f"compute floor: plain RK4 step ([f64; 13], same equations, no FMI), {side}")
            core = find(rows, "floor", "model core: plant::advance")
            if step and read and floor_cpu and core:
                lines.append(
                    f"  - Why: fmi2DoStep alone is {step['median'] / floor_cpu['median']:.2f} x the floor (the model "
                    f"core's plant::advance, which it runs, is {number(core['median'], 'ns')}); the read after it adds "
                    f"{number(read['median'] - step['median'], 'ns')} ({(read['median'] - step['median']) / floor_cpu['median']:.2f} "
                    f"x the floor): one getter call per value, R, y and y_dot computed at their first read.")
        if r["section"] in ("threads", "horizon"):
            lines.append("  - Why: see the load average in the header: this figure needs both cores and a steady "
                         "machine, and anything else running takes them; the FMUs share no mutable state between "
                         "instances and do the same work in every step. Run the command again on an idle machine.")
    return lines


def render(rows: list[dict], header: list[str]) -> str:
    by_section: dict[str, list[dict]] = {}
    for row in rows:
        by_section.setdefault(row["section"], []).append(row)
    lines = ["| | figure | median | spread (min – max) | target | |", "|---|---|---|---|---|---|"]
    for key, title in SECTIONS:
        section_rows = [r for r in by_section.get(key, []) if "median" in r or "text" in r]
        if not section_rows:
            continue
        lines.append(f"| **{title}** | | | | | |")
        for r in section_rows:
            if "median" not in r:
                lines.append(f"| | {r['what']}: {r['text']} | | | | |")
                continue
            verdict = "" if "met" not in r else ("met" if r["met"] else "**missed**")
            value = number(r["median"], r["unit"]) if r["unit"] != "allocs/step" else f"{r['median']:g} allocs/step"
            lines.append(f"| | {r['what']} | {value} | {spread(r)} | {r.get('target', '')} | {verdict} |")
    return "\n".join(header + [""] + lines) + "\n"


METHOD = """
## How the figures are made

- `./build-scripts/bench.sh` (this file is its output; `--quick` for a smoke run). Every figure is
  the median of repeated runs; the spread is the range of the runs (criterion: its 95 % interval
  of the median). Ratios are ratios of medians measured in the same run, their spread from the
  extremes.
- Native figures: `fmu-src/benches/src/bin/quadtool-bench/` (one module per section) loads the
  built `.so` files with `dlopen` through `fmu-src/fmu-host` and calls the raw C function
  pointers with preallocated arrays; the tracking scenario runs on the host's closed-loop master
  (`fmu_host::sim::Loop`, which allocates nothing per step). A run is a batch of calls of about 20 ms; 15 runs per figure.
- No-work fixtures (`fmu-src/bench-fixtures`): each FMU's own variable table (same value
  references, names, attributes and accessor functions) exported by the same layer under the
  model identifier `NoWork<Id>`, with `exit_initialization_mode`, `calculate_values` and
  `do_step` doing nothing: what the FMI export layer costs by itself. Packaged into
  `target/bench/fmus/`, never into `dist/`.
- Section "floor": the compute floor, `fmi2DoStep` alone, and `fmi2DoStep` followed by
  `fmi2GetReal` of `y` (issue 13's figure) and of `y`, `y_dot`, `R`, `w` (what the scenarios
  read), each run timing one batch of each of the four loops in turn, in the thread's CPU time;
  their ratios to the floor are taken run by run ("paired by run": the median of the runs'
  ratios and their range), so that a change of load falls on both sides of a ratio.
- Compute floor (`fmu-src/benches/src/floor.rs`): the plant's RK4 step written plainly on
  `[f64; 13]` arrays, the same equations, no FMI, checked against the model core in a test.
- FMPy (`build-scripts/bench/fmpy_bench.py`): the tracking scenario three ways: FMPy's
  `simulate_ssp` on the scenario runner's SSP file, a scripted master on FMPy's `FMU2Slave`
  list API, and the leanest FMPy loop (its ctypes bindings, preallocated arrays). Wall time from
  instantiation to `fmi2FreeInstance` (`simulate_ssp`: the whole call).
- Allocation: `cargo test -p quadtool-bench --test no_alloc` counts allocations of
  `fmi2DoStep`/`fmi2GetReal`/`fmi2SetReal` of all five models with a counting global allocator
  (the export layer linked into the test); here valgrind's heap summary of the built `.so` files
  after two step counts.
- Memory: glibc `mallinfo2()` (`uordblks + hblkhd`) before and after `fmi2Instantiate` of 16
  instances, every argument prepared beforehand, in the driver's process: the `.so` files
  allocate with the same malloc, so their own allocations are counted, malloc's chunk headers
  (8 B, 16 B granularity) included. It runs in a child process with glibc's tcache off
  (`GLIBC_TUNABLES=glibc.malloc.tcache_count=0`), because `mallinfo2` counts chunks parked in
  the tcache as in use. The boxed instance's `size_of` is shown beside it.
- The sweeps' engine (section "sweep", `quadtool-bench`'s `sweep_engine.rs`): `ssp-master`
  (fmu-src/ssp-master) runs the tracking scenario's SSP file (written by bench.sh with the
  scenario runner) for 20 s, the whole run timed (import of the three FMUs by the `fmi` crate,
  instantiation, initialization, 20,000 steps, every output recorded), each repetition back to
  back with 20,000 steps of the compute floor. Section "candidates"
  (`build-scripts/bench/sweep_candidates.py`): the same run through each candidate as the
  sweep calls it from Python.
- Why `ssp-master` is the sweeps' engine (issue 13): it is the only candidate that is fast
  and exact. Its results are libcosim's bit for bit (`tests/test_fast_engine.py`: every
  sample of tracking with c = 0 and c = 4, the escape, screwdriver_w1, and the stability
  map's figures), because it reproduces libcosim's coupling (`tests/test_engines.py` pins it:
  propagated initial outputs, Jacobi exchange, integer-nanosecond clock) over an importer we
  did not write (the rust-fmi project's `fmi` crate), and it runs in process (no child
  process, no thread pool). libcosim itself costs 35-95 us per step on an idle machine. Ecos
  (~11 us per step in process, issue 13) couples as libcosim does but on an accumulated clock
  (round-off differences, not equality), ignores every FMI status and logs to stdout, so each
  run needs a child process (section "candidates": the runner's cost with it). fmucontainer's
  container FMU in FMPy is near-native with a large outer step, but then FMPy samples only at
  the outer points (the metrics need every 1 ms sample of e, v, y_dot and lambda), its clock
  agrees with libcosim's only to round-off (~1e-12 m, docs/importers.md), it cannot pack the
  rotation systems (component named like its FMU), and an escape shows only as `diverged`;
  with a 1 ms outer step it is FMPy's per-call cost again.
- Profile: `perf record -e cpu-clock` (a software clock; this VM has no hardware counters) of
  the native tracking loop and of the FMPy ctypes loop, samples grouped by where they fall.
"""


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dir", type=Path, default=ROOT / "target" / "bench")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "benchmarks.md")
    parser.add_argument("--criterion", type=Path, default=ROOT / "target" / "criterion")
    parser.add_argument("--load", default="?")
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    rows = criterion_rows(args.criterion)
    for name in ("native.json", "candidates.json", "fmpy.json", "profile.json"):
        path = args.dir / name
        if path.exists():
            rows += json.loads(path.read_text())
    rows += valgrind_rows(args.dir / "valgrind.txt")
    rows += fmu_size_rows(args.dir / "fmus")
    header = machine(args.load)
    if args.quick:
        header.append("QUICK RUN (--quick): fewer and shorter runs; not the published figures")
    table = render([r for r in rows if r["section"] != "method"], header)
    summary = "\n".join(["Targets:"] + targets(rows)) + "\n"
    print(table)
    print(summary)
    doc = "# Benchmarks\n\n" + table + "\n## Targets\n\n" + "\n".join(targets(rows)) + "\n" + METHOD
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(doc)
    print(f"wrote {args.out.relative_to(ROOT) if args.out.is_relative_to(ROOT) else args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
