"""Figures of merit of a scenario run, shared by the summary and the tests.

Conventions: "after the transient" means t >= TRACKING_TRANSIENT for the tracking run (half
of its 20 s) and t >= ROTATION_TRANSIENT for the rotation runs (the contact settles within
about 0.2 s; the first second is left out); the tool-tip error is |y - y_d| with y (plant) and
y_d (trajectory) taken at the same communication point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .definition import Scenario, rotor_count
from .engines import Run

TRACKING_TRANSIENT = 10.0
ROTATION_TRANSIENT = 1.0

ROTATION_PLANE = {1: (1, 2), 2: (0, 2)}
"""Indices (0-based, in {O}) of the plane a rotation about N (axis 1) or E (axis 2) moves x in."""


def values(scenario: Scenario, component: str) -> dict:
    return scenario.component(component).values


def roughness(signal: np.ndarray, h: float) -> float:
    """RMS of the signal's rate of change, per second: how jagged a command is."""
    return float(np.sqrt(np.mean((np.diff(signal) / h) ** 2)))


@dataclass
class Metrics:
    scenario: str
    status: str
    message: str = ""
    last_time: float = 0.0
    figures: dict[str, float] = field(default_factory=dict)
    ranges: dict[str, tuple[float, float]] = field(default_factory=dict)


def tracking(scenario: Scenario, run: Run) -> Metrics:
    m = Metrics(scenario.id, run.status, run.message, run.last_time)
    t = run.time
    e = run.vector("plant.y") - run.vector("trajectory.y_d")
    en = np.linalg.norm(e, axis=1)
    after = t >= TRACKING_TRANSIENT
    tracker = values(scenario, "tracker")
    m.figures.update(
        initial_error=float(en[0]),
        rms_error=float(np.sqrt(np.mean(en[after] ** 2))),
        max_error=float(np.max(en[after])),
        mean_vertical_error=float(np.mean(e[after, 2])),
        # The 3 % mass error leaves (m^ - m) g unbalanced against the gain k: e3 = -(m^ - m) g / k.
        predicted_vertical_offset=-(tracker["m"] - values(scenario, "plant")["m"]) * tracker["g"] / tracker["k"],
        max_horizontal_error=float(np.max(np.linalg.norm(e[after, :2], axis=1))),
        max_angular_rate=float(np.max(np.linalg.norm(run.vector("plant.w"), axis=1))),
        max_angular_rate_after=float(np.max(np.linalg.norm(run.vector("plant.w")[after], axis=1))),
    )
    m.ranges["lambda"] = (float(run["tracker.lambda"].min()), float(run["tracker.lambda"].max()))
    for i in (1, 2, 3):
        tau = run[f"tracker.tau[{i}]"]
        m.ranges[f"tau[{i}]"] = (float(tau.min()), float(tau.max()))
    return m


def escape(scenario: Scenario, run: Run) -> Metrics:
    m = Metrics(scenario.id, run.status, run.message, run.last_time)
    if len(run.steps):
        w = np.linalg.norm(run.vector("plant.w"), axis=1)
        m.figures.update(escape_time=run.last_time, last_angular_rate=float(w[-1]),
                         max_angular_rate=float(w.max()),
                         samples=float(len(run.steps)))
    return m


def rotation(scenario: Scenario, run: Run) -> Metrics:
    m = Metrics(scenario.id, run.status, run.message, run.last_time)
    t, h = run.time, run.step_size
    rotator = values(scenario, "rotator")
    plant = values(scenario, "plant")
    after = t >= ROTATION_TRANSIENT
    f = run.vector("worksite.f_e")
    fn = np.linalg.norm(f, axis=1)
    anchor = np.array([values(scenario, "worksite")[f"y_s[{i}]"] for i in (1, 2, 3)])
    plane = ROTATION_PLANE[rotator["axis"]]
    x = run.vector("plant.x")
    y = run.vector("plant.y")
    # x about the work site, in the rotation plane: an arc of radius |d3| (N-axis) or
    # sqrt(d1^2 + d3^2) (E-axis) if the tool tip stays in the work site.
    relative = (x - anchor)[:, list(plane)]
    distance = np.linalg.norm(relative, axis=1)
    angle = np.unwrap(np.arctan2(relative[:, 0], relative[:, 1]))
    d1, d3 = plant["d[1]"], plant["d[3]"]
    expected = abs(d3) if rotator["axis"] == 1 else math.hypot(d1, d3)
    lam = run["rotator.lambda"]
    theta = run["rotator.theta"]
    # The measured angle's total variation per period, over the whole periods after the
    # transient and the start envelope (4 theta_max for a full swing).
    omega = rotator["omega_ratio"] * math.sqrt(rotator["g"] / abs(rotator["d[3]"]))
    period = 2 * math.pi / omega
    start = max(ROTATION_TRANSIENT, rotator.get("ramp_time", 0.0) if rotator.get("reference", 1) != 1 else 0.0)
    cycles = math.floor((t[-1] - start) / period + 1e-9)
    counted = (t >= start - 1e-9) & (t <= start + cycles * period + 1e-9)
    swept = float(np.sum(np.abs(np.diff(theta[counted]))) / cycles) if cycles > 0 else math.nan
    m.figures.update(
        swept_per_cycle=swept, commanded_sweep=4 * rotator["theta_max"],
        max_force=float(fn.max()), max_force_time=float(t[np.argmax(fn)]),
        max_force_after=float(fn[after].max()),
        steady_force=float(np.sqrt(np.mean(fn[after] ** 2))),
        max_f1_after=float(np.abs(f[after, 0]).max()),
        max_fp_after=float(np.hypot(f[after, 1], f[after, 2]).max()),
        max_tip_displacement_after=float(np.linalg.norm(y[after] - anchor, axis=1).max()),
        circle_radius=float(np.mean(distance[after])), expected_radius=expected,
        radius_deviation=float(np.max(np.abs(distance[after] - expected))),
        x_arc_angle=float(np.ptp(angle[after])),
        arc_angle=float(theta[after].max() - theta[after].min()),
        commanded_arc=2 * rotator["theta_max"],
        lambda_roughness=roughness(lam[after], h),
        min_lambda=float(lam.min()),
        out_of_plane_motion=float(np.ptp(x[:, [i for i in range(3) if i not in plane][0]])),
    )
    m.ranges["lambda"] = (float(lam.min()), float(lam.max()))
    for i in (1, 2, 3):
        tau = run[f"rotator.tau[{i}]"]
        m.ranges[f"tau[{i}]"] = (float(tau.min()), float(tau.max()))
    return m


def refused(scenario: Scenario, run: Run) -> Metrics:
    return Metrics(scenario.id, run.status, run.message, run.last_time)


def saturated(run: Run) -> np.ndarray:
    """Where the mixer's allocation gave part of the command up (its `give_up` stage > 0;
    libcosim's observer records Integers but not the Boolean `saturated`)."""
    return run["mixer.give_up"] > 0


def rotors(scenario: Scenario, run: Run, m: Metrics) -> Metrics:
    """The mixer's figures: the fraction of communication points at which its allocation gave
    part of the command up, at which stage, and the range of the rotor thrusts."""
    count = rotor_count(scenario.component("mixer").values)
    f = np.column_stack([run[f"mixer.f_rotor[{i}]"] for i in range(1, count + 1)])
    stage = run["mixer.give_up"]
    given_up = saturated(run)
    m.figures.update(
        yaw_fraction=float(np.mean(stage == 1)), roll_pitch_fraction=float(np.mean(stage == 2)),
        thrust_fraction=float(np.mean(stage == 3)),
        saturated_fraction=float(np.mean(given_up)),
        saturated_fraction_after=float(np.mean(given_up[run.time >= transient(scenario)])),
        min_rotor_thrust=float(f.min()), max_rotor_thrust=float(f.max()),
        last_saturated=float(run.time[given_up].max()) if given_up.any() else math.nan,
    )
    return m


def transient(scenario: Scenario) -> float:
    return ROTATION_TRANSIENT if "rotator" in {c.name for c in scenario.components} else TRACKING_TRANSIENT


def metrics(scenario: Scenario, run: Run) -> Metrics:
    if run.status == "refused" or not len(run.steps):
        m = refused(scenario, run)
    elif run.status == "escape":
        m = escape(scenario, run)
    elif "rotator" in {c.name for c in scenario.components}:
        m = rotation(scenario, run)
    else:
        m = tracking(scenario, run)
    if len(run.steps) and "mixer.give_up" in run.data:
        rotors(scenario, run, m)
    return m

