"""The points of the stability map: one co-simulation of the tracking scenario each."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

MASS = 1.0
"""The plant's mass, kg (the scenario's vehicle)."""


@dataclass(frozen=True)
class Point:
    law: str
    """"paper" (c = 0: the paper's law (14)) or "damped" (c > 0: swing damping)."""
    k: float
    """Position gain of (14), N/m."""
    b: float
    """Velocity gain of (14), N s/m."""
    c: float
    """Swing damping, 1/s."""
    d3: float
    """Tool offset along D^B, m, in plant and tracker alike (Prop. 2: d3 < 0 is needed)."""

    @property
    def id(self) -> str:
        return f"{self.law}-k{self.k:g}-b{self.b:.4g}-c{self.c:g}-d{self.d3:+g}"

    def as_dict(self) -> dict:
        return asdict(self)


def critical_damping(k: float, m: float = MASS) -> float:
    """`b = 2 sqrt(m k)`: the tip loop `m ë + b ė + k e = 0` critically damped. It is the
    scenario's b = 4 at k = 4 and the issue's b = 8 at k = 16."""
    return 2.0 * math.sqrt(m * k)


def points(ks, d3s, cs) -> list[Point]:
    """The paper's law (c = 0) and the damped law for each c > 0 in `cs`, on the grid ks x d3s,
    with b = critical_damping(k)."""
    out = []
    for c in [0.0] + [c for c in cs if c != 0.0]:
        law = "paper" if c == 0.0 else "damped"
        for d3 in d3s:
            for k in ks:
                out.append(Point(law, float(k), critical_damping(k), float(c), float(d3)))
    return out


RECOMMENDED_C = 4.0
"""The swing damping recommended for the scenario's vehicle (docs/swing-damping.md), 1/s."""

SMALL = dict(ks=(2.0, 4.0, 8.0, 16.0, 32.0), d3s=(-0.3, -0.2, -0.1, 0.1), cs=(RECOMMENDED_C,))
"""The main job's map: 40 runs (the d3 > 0 ones escape in well under a second)."""

FULL = dict(ks=(1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 48.0, 64.0),
            d3s=(-0.5, -0.4, -0.3, -0.25, -0.2, -0.15, -0.1, -0.05, 0.05, 0.1, 0.2),
            cs=(2.0, RECOMMENDED_C, 8.0))
"""The full-resolution map: 12 x 11 points for each of 4 laws, 528 runs."""
