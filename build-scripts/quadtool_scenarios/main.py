"""The main job's scenario run: SSPs -> libcosim, FMPy and Ecos -> out/ (CSVs, figures, summary)."""

from __future__ import annotations

import argparse
import sys
import time as clock
from pathlib import Path

import numpy as np

from . import analysis, definition, engines, figures, ssp, summary

ROOT = Path(__file__).resolve().parents[2]


class Progress:
    """One line per run; on a terminal the line counts up while the run goes."""

    def __init__(self, total: int, stream=None):
        stream = sys.stdout if stream is None else stream
        self.total, self.count, self.stream = total, 0, stream
        self.tty = stream.isatty()
        self.label = ""
        self.last_reported = -1

    def start(self, engine: str, scenario: str, stop_time: float) -> None:
        self.count += 1
        self.label = f"[{self.count:2d}/{self.total}] {engine:8s} {scenario:16s}"
        self.last_reported = -1
        self.stream.write(f"{self.label} 0/{stop_time:g} s" + ("\r" if self.tty else "\n"))
        self.stream.flush()

    def update(self, t: float, stop_time: float) -> None:
        quarter = int(4 * t / stop_time) if stop_time else 4
        if self.tty:
            self.stream.write(f"{self.label} {t:.1f}/{stop_time:g} s\r")
        elif quarter > self.last_reported and quarter < 4:
            self.stream.write(f"{self.label} {t:.1f}/{stop_time:g} s\n")
        self.last_reported = max(self.last_reported, quarter)
        self.stream.flush()

    def done(self, run: engines.Run) -> None:
        tail = {"complete": "complete", "escape": f"escape at t = {run.last_time:.3f} s (plant fmi2Discard)",
                "refused": "refused at initialization", "failed": f"FAILED: {run.message}"}[run.status]
        self.stream.write(f"{self.label} {run.last_time:g} s simulated in {run.wall_time:.1f} s: {tail}"
                          + (" " * 10 if self.tty else "") + "\n")
        self.stream.flush()


def check_expected(scenario: definition.Scenario, run: engines.Run) -> str | None:
    if run.status != scenario.expected:
        return f"{run.engine} {scenario.id}: expected {scenario.expected}, got {run.status}: {run.message}"
    if run.data and any(not np.all(np.isfinite(v.astype(float))) for v in run.data.values()):
        return f"{run.engine} {scenario.id}: non-finite values in the result"
    return None


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--fmus", type=Path, default=ROOT / "dist", help="directory of the built FMUs")
    parser.add_argument("--ssp-dir", type=Path, default=ROOT / "dist" / "ssp", help="where the SSPs go")
    parser.add_argument("--out", type=Path, default=ROOT / "out", help="CSVs, figures, summary.md")
    parser.add_argument("--scenarios", nargs="*", default=[s.id for s in definition.SCENARIOS],
                        help="scenario ids (default: all)")
    parser.add_argument("--no-fmpy", action="store_true", help="skip the FMPy cross-check")
    parser.add_argument("--no-ecos", action="store_true", help="skip the Ecos cross-check")
    parser.add_argument("--stop-time", type=float, help="shorter horizon for every scenario (a quick look)")
    args = parser.parse_args(argv)
    started = clock.perf_counter()
    chosen = [definition.scenario(i) for i in args.scenarios]

    print(f"== SSP files ({len(chosen)}) -> {args.ssp_dir}")
    paths = {}
    for scenario in chosen:
        path = ssp.write_ssp(scenario, args.fmus, args.ssp_dir)
        errors = ssp.validate_ssp(path)
        if errors:
            print(f"{path}: not valid SSP 1.0:\n  " + "\n  ".join(errors), file=sys.stderr)
            return 1
        paths[scenario.id] = path
        print(f"   {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}: valid SSP 1.0 "
              f"({len(scenario.components)} FMUs, {len(scenario.connections)} connections)")

    engine_list = ["libcosim"] + ([] if args.no_fmpy else ["fmpy"]) + ([] if args.no_ecos else ["ecos"])
    print(f"\n== runs ({', '.join(engine_list)})")
    progress = Progress(len(chosen) * len(engine_list))
    runs: dict[tuple[str, str], engines.Run] = {}
    problems = []
    for engine in engine_list:
        for scenario in chosen:
            stop = args.stop_time or scenario.stop_time
            progress.start(engine, scenario.id, stop)
            run = engines.run(engine, paths[scenario.id], stop, progress=progress.update)
            progress.done(run)
            runs[engine, scenario.id] = run
            problem = check_expected(scenario, run)
            if problem:
                problems.append(problem)

    args.out.mkdir(parents=True, exist_ok=True)
    print(f"\n== results -> {args.out}")
    rows, pairs, ecos_pairs = [], [], []
    for scenario in chosen:
        run = runs["libcosim", scenario.id]
        csv_path = args.out / f"{scenario.id}.csv"
        run.write_csv(csv_path)
        other = runs.get(("fmpy", scenario.id))
        rows.append((scenario, run, analysis.metrics(scenario, run), other))
        if other is not None:
            pairs.append((scenario, run, other))
        if ("ecos", scenario.id) in runs:
            ecos_pairs.append((scenario, run, runs["ecos", scenario.id]))
        print(f"   {csv_path.name}: {len(run.steps)} rows")

    by_id = {s.id: runs["libcosim", s.id] for s in chosen}
    made = []
    if "tracking" in by_id and by_id["tracking"].status == "complete":
        made.append(figures.fig5_tracking(by_id["tracking"], args.out / "fig5_tracking.png"))
    if "escape" in by_id and len(by_id["escape"].steps):
        threshold = float(next(v for n, t, v in engines.read_system(paths["escape"]).bindings["plant"]
                               if n == "max_angular_rate"))
        made.append(figures.fig3_escape(by_id["escape"], args.out / "fig3_escape.png", threshold))
    for tool, axis, number, title, radius in (
            ("screwdriver", 1, 6, "tool rotation about the N-axis (screwdriver), θ₁ᵈ = π/6 sin ωt", 0.2),
            ("jack", 2, 7, "tool rotation about the E-axis (vertical jack), θ₂ᵈ = π/4 sin ωt", float(np.hypot(0.3, 0.2)))):
        chosen_runs = [(("ω = ω_n" if s.id.endswith("_w1") else "ω = ω_n/2"), by_id[s.id])
                       for s in chosen if s.id.startswith(tool) and not definition.has_rotors(s)
                       and by_id[s.id].status == "complete"]
        chosen_runs.sort(key=lambda lr: 0 if lr[0] == "ω = ω_n" else 1)
        if chosen_runs:
            made.append(figures.fig_rotation(chosen_runs, axis, number, title,
                                             args.out / f"fig{number}_{tool}.png", radius))
    rotor_runs = [(s.id, by_id[s.id]) for s in chosen if definition.has_rotors(s) and len(by_id[s.id].steps)]
    if rotor_runs:
        mixer = next(s for s in chosen if definition.has_rotors(s)).component("mixer").values
        made.append(figures.fig_rotors(rotor_runs, (mixer["f_min"], mixer["f_max"]), args.out / "rotors.png"))
    for path in made:
        print(f"   {path.name}")

    text = summary.render(rows, pairs, chosen[0].step_size, ecos_pairs)
    (args.out / "summary.md").write_text(text)
    print(f"   summary.md\n\n{text}")
    print(f"scenarios done in {clock.perf_counter() - started:.1f} s")
    if problems:
        print("\nUNEXPECTED OUTCOMES:\n  " + "\n  ".join(problems), file=sys.stderr)
        return 1
    return 0
