"""out/stability_map.png: for each law, where the tracking loop stays bounded for the whole run."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def laws(results: list[dict]) -> list[float]:
    """The swing dampings c of the map, the paper's law (c = 0) first."""
    return sorted({float(r["c"]) for r in results})


def bounded(r: dict) -> bool:
    """Complete, and not by turning over (see metrics: `flipped`)."""
    return r["status"] == "complete" and not r.get("flipped")


def flipped(r: dict) -> bool:
    return r["status"] == "complete" and bool(r.get("flipped"))


SETTLED = 1e-2
"""Residual swing, m/s, under which a bounded run counts as settled."""


def largest_settled_k(results: list[dict], c: float, d3: float) -> float:
    """The largest k at (c, d3) below which every run stayed bounded and settled (swing < SETTLED)."""
    rows = sorted((r for r in results if r["c"] == c and math.isclose(r["d3"], d3)), key=lambda r: r["k"])
    best = math.nan
    for r in rows:
        if not (bounded(r) and r["late_swing"] < SETTLED):
            break
        best = r["k"]
    return best


def largest_bounded_k(results: list[dict], c: float, d3: float) -> float:
    """The largest k of the grid at (c, d3) below which every run stayed bounded (NaN if none)."""
    rows = sorted((r for r in results if r["c"] == c and math.isclose(r["d3"], d3)), key=lambda r: r["k"])
    best = math.nan
    for r in rows:
        if not bounded(r):
            break
        best = r["k"]
    return best


def label(c: float) -> str:
    return "paper's law (c = 0)" if c == 0 else f"swing damping c = {c:g} 1/s"


def headline(results: list[dict], d3: float = -0.2) -> list[str]:
    lines = []
    for c in laws(results):
        k = largest_bounded_k(results, c, d3)
        row = [r for r in results if r["c"] == c and math.isclose(r["d3"], d3) and r["k"] == k]
        extra = ""
        if row and bounded(row[0]):
            extra = (f": late RMS |e| = {row[0]['late_rms_error']:.4f} m, residual swing "
                     f"{row[0]['late_swing']:.2e} m/s")
        settled = largest_settled_k(results, c, d3)
        row = [r for r in results if r["c"] == c and math.isclose(r["d3"], d3) and r["k"] == settled]
        settled_text = "none" if math.isnan(settled) else f"{settled:g} N/m"
        if row:
            settled_text += (f" (late RMS |e| = {row[0]['late_rms_error']:.4f} m, swing "
                             f"{row[0]['late_swing']:.2e} m/s)")
        lines.append(f"{label(c)}: largest bounded k at d3 = {d3:g} m is "
                     f"{'none' if math.isnan(k) else f'{k:g} N/m'}{extra}; largest settled k "
                     f"(swing < {SETTLED:g} m/s): {settled_text}")
    return lines


def draw(results: list[dict], path: Path, title: str = "") -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm, Normalize

    cs = laws(results)
    ks = sorted({r["k"] for r in results})
    d3s = sorted({r["d3"] for r in results})
    stop = max(r["stop_time"] for r in results)
    swings = [r["late_swing"] for r in results if bounded(r) and r["late_swing"] > 0]
    swing_norm = LogNorm(vmin=max(min(swings, default=1e-4), 1e-5), vmax=max(max(swings, default=1.0), 1e-3))
    escape_norm = Normalize(vmin=0.0, vmax=stop)
    swing_map, escape_map = plt.get_cmap("summer"), plt.get_cmap("Reds_r")

    width = 3.0 + 3.6 * len(cs)
    fig = plt.figure(figsize=(width, 5.2))
    layout = fig.add_gridspec(2, len(cs), height_ratios=(1, 0.045), hspace=0.42, wspace=0.08)
    axes = [fig.add_subplot(layout[0, i]) for i in range(len(cs))]
    for ax in axes[1:]:
        ax.sharey(axes[0])
        ax.tick_params(labelleft=False)
    small_text = 7 if len(ks) <= 6 else 5
    for ax, c in zip(axes, cs):
        image = np.ones((len(d3s), len(ks), 4))
        for r in results:
            if r["c"] != c:
                continue
            i, j = d3s.index(r["d3"]), ks.index(r["k"])
            if bounded(r):
                image[i, j] = swing_map(swing_norm(max(r["late_swing"], swing_norm.vmin)))
            elif flipped(r):
                image[i, j] = (0.55, 0.55, 0.55, 1.0)
                ax.text(j, i, "flip", ha="center", va="center", fontsize=small_text, color="white")
            else:
                image[i, j] = escape_map(escape_norm(r["escape_time"]))
                t = r["escape_time"]
                ax.text(j, i, f"{t:.1f}" if t < 10 else f"{t:.0f}", ha="center", va="center",
                        fontsize=small_text, color="white" if t < 0.6 * stop else "black")
        ax.imshow(image, origin="lower", aspect="auto", interpolation="nearest")
        # Prop. 2's boundary: d3 = 0, between the last negative and the first positive row.
        below = [i for i, d in enumerate(d3s) if d < 0]
        if below and len(below) < len(d3s):
            ax.axhline(below[-1] + 0.5, color="black", lw=2)
            ax.text(-0.45, below[-1] + 0.5, "d3 = 0 (Prop. 2)", ha="left", va="center", fontsize=7,
                    bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor="black", lw=0.5))
        ax.set_xticks(range(len(ks)), [f"{k:g}" for k in ks], rotation=90 if len(ks) > 8 else 0)
        ax.set_yticks(range(len(d3s)), [f"{d:+g}" for d in d3s])
        ax.set_xlabel("position gain k, N/m   (b = 2√(m k))", fontsize=8)
        k_max, k_settled = largest_bounded_k(results, c, -0.2), largest_settled_k(results, c, -0.2)
        bounded_text = "bounded at no k" if math.isnan(k_max) else f"bounded for k ≤ {k_max:g}"
        settled_text = "settled at no k" if math.isnan(k_settled) else f"settled for k ≤ {k_settled:g}"
        ax.set_title(f"{label(c)}\nd3 = -0.2: {bounded_text}, {settled_text}", fontsize=8)
    half = max(1, len(cs) // 2)
    bar_swing = fig.add_subplot(layout[1, :half] if len(cs) > 1 else layout[1, 0])
    fig.colorbar(plt.cm.ScalarMappable(norm=swing_norm, cmap=swing_map), cax=bar_swing, orientation="horizontal",
                 label=f"bounded {stop:g} s: residual swing of ẋ−ẏ, m/s")
    if len(cs) > 1:
        bar_escape = fig.add_subplot(layout[1, half:])
        fig.colorbar(plt.cm.ScalarMappable(norm=escape_norm, cmap=escape_map), cax=bar_escape,
                     orientation="horizontal", label="escaped: escape time, s (in the cell)")
    axes[0].set_ylabel("tool offset d3, m   (d3 < 0: tool above the centre of mass)", fontsize=8)
    fig.suptitle(title or f"Tool-tip tracking of the saddle (Fig. 5), {stop:g} s co-simulations; grey \"flip\": "
                          "bounded only by turning upside down (λ < 0 at the end)", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
