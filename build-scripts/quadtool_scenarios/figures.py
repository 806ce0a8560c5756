"""The paper's figures, laid out like its panels, from scenario runs.

Fig. 3: 1) tool-tip trajectory y until the escape, 2) angular rate w.
Fig. 5: 1) y_d and y in 3-D, 2) control action lambda and tau, 3) tracking error e and w.
Fig. 6 (screwdriver, N-axis) and Fig. 7 (jack, E-axis): per omega ratio, 1) x in the rotation
plane, 2) lambda and tau, 3) contact force f_1 = f_e1 and f_p = sqrt(f_e2^2 + f_e3^2).
Axes are NED: D points down; 3-D and in-plane plots draw D downward.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import ROTATION_PLANE, saturated as saturated_points  # noqa: E402
from .engines import Run  # noqa: E402

AXIS_NAMES = ("N", "E", "D")
COLOURS = ("tab:blue", "tab:orange", "tab:green")


def _components(ax, t, values, name, unit, labels=None):
    for i in range(values.shape[1]):
        label = labels[i] if labels else f"{name}$_{i + 1}$"
        ax.plot(t, values[:, i], color=COLOURS[i], lw=1.0, label=label)
    ax.set_ylabel(f"{name} [{unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=7, ncol=values.shape[1])


def _control_action(fig, cell, t, run, controller, mark_negative_thrust=False):
    """Panel 2: the controller's thrust lambda over its torque tau, sharing the time axis;
    with `mark_negative_thrust`, a red zero line when lambda goes below 0."""
    middle = cell.subgridspec(2, 1, hspace=0.08)
    a1 = fig.add_subplot(middle[0])
    lam = run[f"{controller}.lambda"]
    a1.plot(t, lam, color="k", lw=1.0, label=r"$\lambda$")
    if mark_negative_thrust and lam.min() < 0:
        a1.axhline(0, color="r", lw=0.8, ls="--")
    a1.set_ylabel(r"$\lambda$ [N]")
    a1.grid(True, alpha=0.3)
    a1.legend(loc="upper right", fontsize=7)
    a1.set_title(r"2) control action $\lambda$, $\tau$", fontsize=10)
    a2 = fig.add_subplot(middle[1], sharex=a1)
    _components(a2, t, run.vector(f"{controller}.tau"), r"$\tau$", "N m")
    a2.set_xlabel("t [s]")
    plt.setp(a1.get_xticklabels(), visible=False)


def _three_d(ax, curves, title):
    for points, style, label in curves:
        ax.plot(points[:, 0], points[:, 1], points[:, 2], style, lw=1.0, label=label)
    ax.set_xlabel("N [m]")
    ax.set_ylabel("E [m]")
    ax.set_zlabel("D [m]")
    ax.invert_zaxis()  # D points down
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper left", fontsize=8)


def fig5_tracking(run: Run, path: Path) -> Path:
    t = run.time
    y = run.vector("plant.y")
    yd = run.vector("trajectory.y_d")
    fig = plt.figure(figsize=(16, 5.2))
    grid = fig.add_gridspec(1, 3, width_ratios=[1.15, 1, 1], wspace=0.28)
    ax = fig.add_subplot(grid[0], projection="3d")
    _three_d(ax, [(yd, "--", "$y_d$"), (y, "-", "$y$")], "1) trajectory of $y_d$ and $y$")
    ax.plot(*y[0], "ko", ms=4)
    _control_action(fig, grid[1], t, run, "tracker")
    right = grid[2].subgridspec(2, 1, hspace=0.08)
    b1 = fig.add_subplot(right[0])
    _components(b1, t, y - yd, "$e$", "m")
    b1.set_title("3) tracking error $e = y - y_d$ and angular rate $w$", fontsize=10)
    b2 = fig.add_subplot(right[1], sharex=b1)
    _components(b2, t, run.vector("plant.w"), "$w$", "rad/s")
    b2.set_xlabel("t [s]")
    plt.setp(b1.get_xticklabels(), visible=False)
    fig.suptitle(f"Fig. 5 — tool-tip trajectory tracking, d = (0.3, 0, -0.2) m "
                 f"({run.engine}, h = {run.step_size * 1e3:g} ms)", fontsize=11)
    return _save(fig, path)


def fig3_escape(run: Run, path: Path, threshold: float = 50.0) -> Path:
    t = run.time
    y = run.vector("plant.y")
    w = run.vector("plant.w")
    fig = plt.figure(figsize=(12, 5))
    grid = fig.add_gridspec(1, 2, width_ratios=[1, 1.1], wspace=0.25)
    ax = fig.add_subplot(grid[0], projection="3d")
    _three_d(ax, [(y, "-", "$y$")], "1) trajectory of the tool-tip position $y$")
    ax.plot(*y[0], "ko", ms=4, label="start")
    ax.plot(*y[-1], "rx", ms=8, label="escape")
    b = fig.add_subplot(grid[1])
    _components(b, t, w, "$w$", "rad/s")
    b.plot(t, np.linalg.norm(w, axis=1), "k:", lw=1.0, label="|w|")
    b.axhline(threshold, color="r", lw=0.8, ls="--")
    b.axhline(-threshold, color="r", lw=0.8, ls="--")
    b.axvline(run.last_time, color="r", lw=0.8)
    b.text(run.last_time, threshold * 0.9, f" escape at t = {run.last_time:.3f} s\n |w| > {threshold:g} rad/s",
           color="r", fontsize=8, va="top", ha="right")
    b.legend(loc="upper left", fontsize=8)
    b.set_xlabel("t [s]")
    b.set_title("2) angular rate $w$", fontsize=10)
    fig.suptitle(f"Fig. 3 — finite-time escape with $d_3$ = +0.2 m ({run.engine}, stopped at the plant's "
                 f"fmi2Discard)", fontsize=11)
    return _save(fig, path)


def fig_rotation(runs: list[tuple[str, Run]], axis: int, number: int, title: str, path: Path,
                 expected_radius: float) -> Path:
    """`runs`: (label, run) per omega ratio, one row each."""
    plane = ROTATION_PLANE[axis]
    fig = plt.figure(figsize=(16, 4.6 * len(runs)))
    rows = fig.add_gridspec(len(runs), 3, width_ratios=[0.8, 1, 1], wspace=0.3, hspace=0.35)
    for row, (label, run) in enumerate(runs):
        t = run.time
        x = run.vector("plant.x")
        ax = fig.add_subplot(rows[row, 0])
        ax.plot(x[:, plane[0]], x[:, plane[1]], lw=1.0, label="$x$")
        ax.plot(x[0, plane[0]], x[0, plane[1]], "ko", ms=4, label="x(0)")
        ax.plot(0, 0, "r+", ms=10, label="work site (tool tip)")
        arc = np.linspace(-np.pi, np.pi, 400)
        ax.plot(expected_radius * np.sin(arc), expected_radius * np.cos(arc), "k:", lw=0.7,
                label=f"radius {expected_radius:.3f} m")
        # Frame the path and the work site it turns about.
        box = np.vstack([x[:, list(plane)], [[0.0, 0.0]]])
        low, high = box.min(axis=0), box.max(axis=0)
        pad = 0.08 * max(high - low)
        ax.set_xlim(low[0] - pad, high[0] + pad)
        ax.set_ylim(high[1] + pad, low[1] - pad)  # D points down
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(f"$x_{plane[0] + 1}$ ({AXIS_NAMES[plane[0]]}) [m]")
        ax.set_ylabel(f"$x_{plane[1] + 1}$ ({AXIS_NAMES[plane[1]]}, down) [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=7)
        ax.set_title(f"{label}: 1) centre of mass $x$", fontsize=10)
        _control_action(fig, rows[row, 1], t, run, "rotator", mark_negative_thrust=True)
        c = fig.add_subplot(rows[row, 2])
        f = run.vector("worksite.f_e")
        c.plot(t, f[:, 0], color=COLOURS[0], lw=1.0, label="$f_1 = f_{e1}$")
        c.plot(t, np.hypot(f[:, 1], f[:, 2]), color=COLOURS[1], lw=1.0,
               label=r"$f_p = \sqrt{f_{e2}^2 + f_{e3}^2}$")
        c.set_xlabel("t [s]")
        c.set_ylabel("contact force [N]")
        c.grid(True, alpha=0.3)
        c.legend(loc="upper right", fontsize=7)
        c.set_title("3) contact force $f_e$", fontsize=10)
        # The start transient dwarfs the steady contact: show it clipped, say so.
        after = t >= 0.5
        top = max(1.3 * np.abs(f[after]).max(), 0.1)
        bottom = min(1.3 * f[after, 0].min(), -0.1 * top)
        if np.abs(f).max() > top:
            c.set_ylim(bottom, top)
            c.text(0.02, 0.96, f"start transient clipped (peak {np.linalg.norm(f, axis=1).max():.1f} N)",
                   transform=c.transAxes, fontsize=7, va="top")
    fig.suptitle(f"Fig. {number} — {title} ({runs[0][1].engine}, h = {runs[0][1].step_size * 1e3:g} ms)",
                 fontsize=11)
    return _save(fig, path)


def fig_rotors(runs: list[tuple[str, Run]], limits: tuple[float, float], path: Path) -> Path:
    """The rotor thrusts f_1..f_n of each rotor scenario, one panel each, with the limits
    [f_min, f_max] drawn and the intervals in which the allocation saturated shaded."""
    fig, axes = plt.subplots(len(runs), 1, figsize=(12, 2.6 * len(runs)), squeeze=False)
    for ax, (label, run) in zip(axes[:, 0], runs):
        t = run.time
        saturated = saturated_points(run)
        # Shade each saturated interval [t_a, t_b) of communication points.
        edges = np.flatnonzero(np.diff(np.concatenate([[0], saturated.astype(int), [0]])))
        for a, b in zip(edges[::2], edges[1::2]):
            ax.axvspan(t[a], t[min(b, len(t) - 1)], color="tab:red", alpha=0.15, lw=0)
        # Rotors 5..8 only where the layout has them (f_rotor is 0 past the rotor count).
        shown = [i for i in range(1, 9) if f"mixer.f_rotor[{i}]" in run.data and (i <= 4 or run[f"mixer.f_rotor[{i}]"].any())]
        colours = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")
        for i in shown:
            ax.plot(t, run[f"mixer.f_rotor[{i}]"], color=colours[i - 1], lw=0.9, label=f"$f_{i}$")
        for limit in limits:
            ax.axhline(limit, color="k", lw=0.8, ls="--")
        ax.set_ylabel("rotor thrust [N]")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7, ncol=4)
        ax.set_title(f"{label}: saturated {100 * np.mean(saturated):.1f} % of the time (shaded)", fontsize=10)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"Rotor thrusts through the RotorMixer, limits {limits[0]:g} to {limits[1]:g} N dashed "
                 f"({runs[0][1].engine}, h = {runs[0][1].step_size * 1e3:g} ms)", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path
