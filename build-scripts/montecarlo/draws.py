"""The draws of the Monte Carlo and the scenario each (draw, case) runs (docs/design.md, section 5;
README, "Monte Carlo over the paper's uncertainty").

A draw perturbs the controllers' model of the vehicle, independently and uniformly: m, each
J[i,i] and each d[i] within +-3 % of the plant's value, the force sensor's gain in [0.95, 1.05];
and the start: the tool tip off its nominal start by N(0, (0.05 m)^2) per axis, roll and pitch
N(0, (2 deg)^2). Draw i comes from `numpy.random.SeedSequence([seed, i])` alone, so any draw
reruns alone with the same numbers, on any machine.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from quadtool_scenarios import definition

ESTIMATE_ERROR = 0.03
"""Half-width of the controllers' relative error in m, J[i,i], d[i]."""
FORCE_SENSOR_GAIN = (0.95, 1.05)
TIP_SCATTER = 0.05
"""Standard deviation of the tool tip's start offset per axis, m."""
TILT_SCATTER = math.radians(2.0)
"""Standard deviation of the start roll and pitch, rad."""


@dataclass(frozen=True)
class Draw:
    seed: int
    index: int
    m_hat: float
    J_hat: tuple[float, float, float]
    d_hat: tuple[float, float, float]
    force_sensor_gain: float
    tip_offset: tuple[float, float, float]
    """Tool tip's start minus its nominal start, in {O}, m."""
    roll_start: float
    pitch_start: float

    def as_row(self) -> dict:
        """The draw's numbers as CSV columns."""
        row = {"draw": self.index, "seed": self.seed, "m_hat": self.m_hat}
        for name in ("J_hat", "d_hat", "tip_offset"):
            row.update({f"{name}_{i + 1}": v for i, v in enumerate(getattr(self, name))})
        row.update(force_sensor_gain=self.force_sensor_gain, roll_start=self.roll_start,
                   pitch_start=self.pitch_start)
        return row


COLUMNS = ("draw", "seed", "m_hat", "J_hat_1", "J_hat_2", "J_hat_3", "d_hat_1", "d_hat_2", "d_hat_3",
           "force_sensor_gain", "tip_offset_1", "tip_offset_2", "tip_offset_3", "roll_start", "pitch_start")
"""`Draw.as_row`'s columns, in order."""


def draw(seed: int, index: int) -> Draw:
    """Draw `index` of the sweep seeded `seed`: a function of (seed, index) alone."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, index]))

    def around(values):
        return tuple(float(v * (1.0 + e)) for v, e in zip(values, rng.uniform(-ESTIMATE_ERROR, ESTIMATE_ERROR, len(values))))

    m_hat, = around((definition.MASS,))
    J_hat = around(definition.INERTIA_DIAGONAL)
    d_hat = around(definition.TOOL_OFFSET)
    gain = float(rng.uniform(*FORCE_SENSOR_GAIN))
    tip = tuple(float(v) for v in rng.normal(0.0, TIP_SCATTER, 3))
    roll, pitch = (float(v) for v in rng.normal(0.0, TILT_SCATTER, 2))
    return Draw(seed, index, m_hat, J_hat, d_hat, gain, tip, roll, pitch)


@dataclass(frozen=True)
class Case:
    """What every draw runs: one of the paper's scenarios, with the tracker's swing damping."""

    id: str
    scenario: str
    controller: str
    """The controller's component: it gets the draw's estimates."""
    swing_damping: float | None = None


CASES = (Case("tracking_c0", "tracking", "tracker", 0.0),
         Case("tracking_c4", "tracking", "tracker", 4.0),
         Case("screwdriver_w1", "screwdriver_w1", "rotator"))
BY_ID = {c.id: c for c in CASES}


def rotation(roll: float, pitch: float) -> np.ndarray:
    """R = Rz(0) Ry(pitch) Rx(roll): the plant's ZYX Euler start attitude with yaw 0."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    return np.array([[cp, sp * sr, sp * cr], [0.0, cr, -sr], [-sp, cp * sr, cp * cr]])


def scenario(case: Case, d: Draw, stop_time: float | None = None,
             overrides: dict[str, float] | None = None) -> definition.Scenario:
    """The case's scenario with the draw's estimates in its controller and the draw's start in
    the plant: x(0) = y(0) - R(0) d, with y(0) the scenario's tool-tip start plus the offset.
    `overrides` (`component.variable` -> value) are set last (the tests' fault injection)."""
    base = definition.scenario(case.scenario)
    plant = base.component("plant").values
    d_plant = np.array([plant[f"d[{i}]"] for i in (1, 2, 3)])
    x0 = np.array([plant[f"x_start[{i}]"] for i in (1, 2, 3)])
    tip0 = x0 + d_plant  # the nominal start is at R = I
    R0 = rotation(d.roll_start, d.pitch_start)
    x0 = tip0 + np.array(d.tip_offset) - R0 @ d_plant
    changes = {
        "plant": {**definition.vector("x_start", x0), "roll_start": d.roll_start, "pitch_start": d.pitch_start},
        case.controller: {"m": d.m_hat, **definition.diagonal("J", d.J_hat), **definition.vector("d", d.d_hat),
                          "force_sensor_gain": d.force_sensor_gain},
    }
    if case.swing_damping is not None:
        changes[case.controller]["swing_damping"] = case.swing_damping
    for path, value in (overrides or {}).items():
        component, variable = path.split(".", 1)
        changes.setdefault(component, {})[variable] = value
    components = tuple(dataclasses.replace(c, values={**c.values, **changes.get(c.name, {})})
                       for c in base.components)
    unknown = set(changes) - {c.name for c in components}
    if unknown:
        raise KeyError(f"{case.id} has no component {', '.join(sorted(unknown))}")
    return dataclasses.replace(base, id=f"montecarlo_{case.id}", components=components,
                               stop_time=base.stop_time if stop_time is None else stop_time)
