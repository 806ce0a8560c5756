"""Figures of merit of one tracking run, from the recorded FMU outputs.

The same definitions as `quadtool_analysis::run_tracking` (Rust), so that the model
core's numbers and the co-simulations' can be compared:

- `late_rms_error`, `late_max_error`: RMS and largest |e| = |y - y_d| (the tracker's output e)
  over the late window [stop - late_window, stop], m;
- `late_swing`: the residual swing, m/s: the largest |(x_dot - y_dot) - p(t)| over the late
  window, with x_dot - y_dot = plant.v - plant.y_dot the centre of mass's velocity relative to
  the tool tip and p the least-squares fit of it by the saddle's harmonics 0..5 (k omega): what
  the path forces is taken out, the free swing of the internal mode is left;
- `late_max_relative_speed`: the largest |x_dot - y_dot| over the window, forced part included;
- `least_thrust`: the smallest commanded thrust lambda over the whole run, N (a real quadrotor
  cannot push, lambda < 0);
- `late_least_thrust`: the same over the late window; `final_up`: R[3,3] at the end (the cosine
  of the tilt); `flipped`: 1 if the run ended upside down (`final_up < 0`) or still needed
  lambda < 0 in the late window. Such a run is bounded only because the vehicle turned over and
  now carries the tool above its centre of mass: the map does not count it as bounded.
"""

from __future__ import annotations

import math

import numpy as np

FORCED_HARMONICS = 5


def swing_amplitude(time: np.ndarray, relative: np.ndarray, omega: float) -> tuple[float, float]:
    """(residual, max) of an (n, 3) signal: see the module documentation."""
    columns = [np.ones_like(time)]
    for j in range(1, FORCED_HARMONICS + 1):
        columns += [np.cos(j * omega * time), np.sin(j * omega * time)]
    design = np.column_stack(columns)
    coefficients, *_ = np.linalg.lstsq(design, relative, rcond=None)
    residual = relative - design @ coefficients
    return float(np.max(np.linalg.norm(residual, axis=1))), float(np.max(np.linalg.norm(relative, axis=1)))


def vector(data: dict[str, np.ndarray], name: str) -> np.ndarray:
    return np.column_stack([np.asarray(data[f"{name}[{i}]"], dtype=float) for i in (1, 2, 3)])


def tracking_metrics(time: np.ndarray, data: dict[str, np.ndarray], stop_time: float,
                     late_window: float, escaped: bool, omega: float = 1.0) -> dict[str, float]:
    """The figures of merit of a run (NaN where an escaped run has no late window)."""
    nan = math.nan
    thrust = np.asarray(data.get("tracker.lambda", []), dtype=float)
    out = {"least_thrust": float(np.min(thrust)) if len(thrust) else nan,
           "late_rms_error": nan, "late_max_error": nan, "late_swing": nan,
           "late_max_relative_speed": nan, "late_least_thrust": nan, "final_up": nan, "flipped": 0}
    if escaped or not len(time):
        return out
    late = time >= stop_time - late_window - 1e-9
    error = np.linalg.norm(vector(data, "tracker.e")[late], axis=1)
    relative = (vector(data, "plant.v") - vector(data, "plant.y_dot"))[late]
    swing, largest = swing_amplitude(time[late], relative, omega)
    late_least_thrust = float(np.min(thrust[late])) if len(thrust) == len(time) else nan
    final_up = float(np.asarray(data["plant.R[3,3]"], dtype=float)[-1])
    out.update(late_rms_error=float(np.sqrt(np.mean(error ** 2))), late_max_error=float(np.max(error)),
               late_swing=swing, late_max_relative_speed=largest, late_least_thrust=late_least_thrust,
               final_up=final_up, flipped=int(final_up < 0 or late_least_thrust < 0))
    return out
