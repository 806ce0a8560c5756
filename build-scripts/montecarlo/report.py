"""DIR/monte_carlo.md and DIR/monte_carlo.png from the rows of DIR/monte_carlo.csv."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import draws
from .sweep import FAILURES

Z95 = 1.959963984540054
"""The standard normal's 97.5 % quantile: a two-sided 95 % interval."""

TITLES = {"tracking_c0": "tracking, paper's law (c = 0)", "tracking_c4": "tracking, swing damping c = 4 1/s",
          "screwdriver_w1": "screwdriver, ω = ω_n"}


COLOURS = {"tracking_c0": "C0", "tracking_c4": "C1", "screwdriver_w1": "C2"}


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (Wilson 1927)."""
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (max(0.0, centre - half), min(1.0, centre + half))


def spread(values) -> tuple[float, float, float] | None:
    """(median, 5 %, 95 %) of the finite values, None if there are none."""
    v = np.asarray([x for x in values if math.isfinite(x)], dtype=float)
    if not len(v):
        return None
    return float(np.median(v)), float(np.percentile(v, 5)), float(np.percentile(v, 95))


def case_statistics(rows: list[dict], case: str) -> dict:
    """A case's runs, escapes (out of the runs that ended by their dynamics), failures, spreads."""
    mine = [r for r in rows if r["case"] == case]
    ended = [r for r in mine if r["status"] not in FAILURES]
    escapes = sum(r["status"] == "escape" for r in ended)
    complete = [r for r in ended if r["status"] == "complete"]
    return {"runs": len(mine), "ended": len(ended), "escapes": escapes,
            "failures": [r for r in mine if r["status"] in FAILURES],
            "escape_interval": wilson(escapes, len(ended)),
            "rms_tip_error": spread(r["rms_tip_error"] for r in complete),
            "max_contact_force": spread(r["max_contact_force"] for r in complete)}


def _spread_cell(s, scale: float = 1.0, digits: int = 3) -> str:
    if s is None:
        return "–"
    return f"{s[0] * scale:.{digits}f} [{s[1] * scale:.{digits}f}, {s[2] * scale:.{digits}f}]"


def table(rows: list[dict]) -> list[str]:
    lines = ["| case | runs | RMS tip error after the transient [mm]: median [5 %, 95 %] "
             "| max contact force [N]: median [5 %, 95 %] | escapes | escape fraction [95 % Wilson] | failed |",
             "|---|---|---|---|---|---|---|"]
    for case in draws.CASES:
        s = case_statistics(rows, case.id)
        if not s["runs"]:
            continue
        low, high = s["escape_interval"]
        fraction = (f"{s['escapes'] / s['ended']:.3f} [{low:.3f}, {high:.3f}]" if s["ended"] else "–")
        lines.append(f"| `{case.id}` | {s['runs']} | {_spread_cell(s['rms_tip_error'], 1e3, 1)} "
                     f"| {_spread_cell(s['max_contact_force'], 1.0, 2)} | {s['escapes']} / {s['ended']} "
                     f"| {fraction} | {len(s['failures'])} |")
    return lines


def render(rows: list[dict], seed: int, engine: str, heading: str = "#") -> str:
    runs = len({r["draw"] for r in rows})
    out = [f"{heading} Monte Carlo over the paper's uncertainty", "",
           f"{runs} draws (seed {seed}, engine {engine}), each run in every case (`build-scripts/monte_carlo.py`). "
           "A draw sets the controller's m̂, Ĵᵢᵢ and d̂ᵢ uniformly within ±3 % of the plant's values and its "
           "force-sensor gain in [0.95, 1.05], and starts the vehicle with the tool tip off its nominal start by "
           "N(0, (5 cm)²) per axis, roll and pitch N(0, (2°)²). Tip error: \\|y − y_d\\| when tracking, "
           "\\|y − y_s\\| at the work site, RMS after the transient (t ≥ 10 s tracking, t ≥ 1 s screwdriver) of the "
           "runs that completed; contact force: the largest \\|f_e\\| of a completed run. Escape fraction: of the "
           "runs that ended by their dynamics (complete or escape), with its 95 % Wilson score interval; failed "
           "runs (an FMU refused or erred) are counted apart.", ""]
    out += table(rows)
    failures = [r for r in rows if r["status"] in FAILURES]
    if failures:
        out += ["", "Failed runs:"]
        out += [f"- draw {r['draw']} `{r['case']}`: {r['status']}: {r['message']}" for r in failures[:10]]
        if len(failures) > 10:
            out.append(f"- … and {len(failures) - 10} more (monte_carlo.csv)")
    out.append("")
    return "\n".join(out)


def draw_figure(rows: list[dict], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def values(case, column, scale=1.0):
        return np.array([r[column] * scale for r in rows if r["case"] == case and r["status"] == "complete"
                         and math.isfinite(r[column])])

    fig = plt.figure(figsize=(13, 8))
    grid = fig.add_gridspec(2, 6)
    top = [fig.add_subplot(grid[0, :3])]
    top.append(fig.add_subplot(grid[0, 3:], sharex=top[0]))
    bottom = [fig.add_subplot(grid[1, 2 * j:2 * j + 2]) for j in range(3)]
    tracking = [values(c, "rms_tip_error", 1e3) for c in ("tracking_c0", "tracking_c4")]
    finite = np.concatenate(tracking)
    bins = np.linspace(finite.min(), finite.max(), 31) if len(finite) and np.ptp(finite) > 0 else 30
    for ax, case, data in zip(top, ("tracking_c0", "tracking_c4"), tracking):
        ax.hist(data, bins=bins, color=COLOURS[case])
        ax.set_title(f"{TITLES[case]}: {len(data)} bounded")
        ax.set_xlabel("RMS tip error, t ≥ 10 s [mm]")
        ax.set_ylabel("runs")
    screwdriver = (("rms_tip_error", 1e3, "RMS tip error at the work site, t ≥ 1 s [mm]"),
                   ("max_contact_force", 1.0, "max contact force |f_e| [N]"))
    for ax, (column, scale, label) in zip(bottom, screwdriver):
        data = values("screwdriver_w1", column, scale)
        ax.hist(data, bins=30, color=COLOURS["screwdriver_w1"])
        ax.set_title(f"{TITLES['screwdriver_w1']}: {len(data)} runs")
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
    ax = bottom[2]
    names, fractions, errors, colours = [], [], [[], []], []
    for case in draws.CASES:
        s = case_statistics(rows, case.id)
        if not s["ended"]:
            continue
        p = s["escapes"] / s["ended"]
        low, high = s["escape_interval"]
        names.append(case.id)
        fractions.append(p)
        errors[0].append(max(0.0, p - low))  # round-off may put p a hair outside its interval
        errors[1].append(max(0.0, high - p))
        colours.append(COLOURS[case.id])
    ax.bar(names, fractions, yerr=errors, capsize=6, color=colours)
    ax.set_ylim(0, 1)
    ax.set_ylabel("escape fraction (95 % Wilson interval)")
    ax.set_title("escapes")
    fig.suptitle(f"Monte Carlo: {len({r['draw'] for r in rows})} draws, ±3 % estimates, 5 cm / 2° start scatter")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
