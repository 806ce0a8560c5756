"""The paper's scenarios, defined once: components, parameter values, connections.

Everything else (the SSP files, the engine runs, the figures, the summary and the tests)
is derived from `SCENARIOS`. Values are the paper's (Lee & Ha, Secs. 4.1-4.2, Figs. 3, 5-7)
as fixed in the scenarios table of docs/design.md, section 5:

- plant: m = 1 kg, J = diag(0.02, 0.02, 0.04) kg m^2, d = (0.3, 0, -0.2) m, g = 9.81;
- every controller carries its own estimates: m^ = 1.03 m, J^ = 1.03 J (3 % model error)
  and a force sensor that reads 1.05 f_e (5 % sensor error); d^ = d;
- communication step 1 ms.

Only values that differ from an FMU's own start value need to be listed here, but the
paper's numbers are spelled out even where they equal the FMU defaults, so that this file
alone says what is simulated. The SSP writer adds every other parameter of every FMU with
its start value from the FMU's modelDescription, so the `.ssp` files hold every value.
"""

from __future__ import annotations

import math
import dataclasses
from dataclasses import dataclass, field

from . import registry

STEP_SIZE = 1e-3
"""Communication step of every scenario, s."""

G = 9.81
MASS = 1.0
INERTIA_DIAGONAL = (0.02, 0.02, 0.04)
TOOL_OFFSET = (0.3, 0.0, -0.2)
MODEL_ERROR = 1.03
"""Controllers' estimates of m and J are 3 % high."""
FORCE_SENSOR_GAIN = 1.05
"""The controllers' force sensor reads 5 % high."""

# Model identifiers of the FMUs by their role in the scenarios (dist/<id>.fmu).
PLANT_FMU = "QuadrotorTool"
TRACKER_FMU = "ToolTipTracker"
ROTATOR_FMU = "ToolRotator"
TRAJECTORY_FMU = "ToolTipTrajectory"
WORKSITE_FMU = "Worksite"
MIXER_FMU = "RotorMixer"
FMU_IDS = registry.MODEL_IDENTIFIERS
"""Every FMU of the registry fmu-src/fmus.txt, in its order."""

ROTORS = {"arm_length": 0.2, "yaw_coefficient": 0.016, "f_min": 0.0, "f_max": 6.0,
          "motor_time_constant": 0.02}
"""The rotor scenarios' mixer (issue #12): l = 0.2 m, c_tau = 0.016 m, 0 to 6 N per rotor
(24 N in all, 2.4 times the hover thrust), motors with T_m = 20 ms."""

# The vehicles of the vehicle study (issue 20, build-scripts/vehicles_study.py, docs/vehicles.md):
# RotorMixer values for real multirotors, each with its source. The plant (the paper's mass,
# inertia and tool) is the same for all: only what the rotors deliver changes.
FIREFLY_ROTORS = {"arm_length": 0.215, "yaw_coefficient": 0.016, "f_min": 0.0, "f_max": 6.0,
                  "motor_time_constant": 0.0125, "motor_time_constant_down": 0.025}
"""The AscTec Firefly hexarotor of RotorS (ethz-asl/rotors_simulator, rotors_description/urdf/
firefly.xacro): arm 0.215 m at 30 + 60 (i - 1) deg, moment_constant 0.016 m, motor_constant
8.54858e-6 N/(rad/s)^2 at max_rot_velocity 838 rad/s (6.0 N), time constants 12.5 ms up,
25 ms down."""
VEHICLES: dict[str, tuple[str, dict[str, float | int]]] = {
    "quad_x_6": ("quad X, 6 N per rotor", dict(ROTORS)),
    "quad_x_12": ("quad X, 12.5 N per rotor",
                  # RotorPy's AscTec Hummingbird (spencerfolk/rotorpy, rotorpy/vehicles/hummingbird_params.py):
                  # d = 0.17 m, k_eta = 5.57e-6 N/(rad/s)^2 at 1500 rad/s (12.53 N), k_m = 1.36e-7 N m/(rad/s)^2
                  # (c_tau = k_m / k_eta = 0.0244 m), tau_m = 5 ms.
                  {"arm_length": 0.17, "yaw_coefficient": 1.36e-7 / 5.57e-6, "f_min": 0.0,
                   "f_max": 5.57e-6 * 1500.0 ** 2, "motor_time_constant": 0.005}),
    "hexa_x": ("hexa X (Firefly)", {"layout": 2, "allocation": 2, **FIREFLY_ROTORS}),
    **{f"tilted_hexa_{t}": (f"tilted hexa {t} deg (Firefly)",
                            {"layout": 3, "allocation": 2, "tilt": math.radians(t), **FIREFLY_ROTORS})
       for t in (15, 25, 35)},
}


def rotor_count(mixer_values: dict) -> int:
    """How many rotors a RotorMixer with these values has."""
    layout = int(mixer_values.get("layout", 1))
    return {1: 4, 2: 6, 3: 6}.get(layout) or int(mixer_values.get("rotor_count", 4))


# Signal shapes of Interfaces v1 and v2 (docs/design.md, section 4): a vector is name[1..3], a
# matrix name[i,j]; the rotor thrusts are f_rotor[1..4].
VECTORS = {"x", "v", "w", "y", "y_dot", "tau", "f_e", "tau_e", "y_d", "y_d_dot",
           "y_d_ddot", "u", "e", "w_dot_d", "d", "center", "target", "y_s", "tau_d", "body_force"}
MATRICES = {"R", "J"}
ROTOR_VECTORS = {"f_rotor"}


def expand(signal: str) -> list[str]:
    """The FMI scalar names of an Interface-v1 signal: `y` -> `y[1]`, `y[2]`, `y[3]`."""
    if signal in VECTORS:
        return [f"{signal}[{i}]" for i in (1, 2, 3)]
    if signal in ROTOR_VECTORS:
        return [f"{signal}[{i}]" for i in (1, 2, 3, 4)]
    if signal in MATRICES:
        return [f"{signal}[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]
    return [signal]


def vector(name: str, values) -> dict[str, float]:
    return {f"{name}[{i + 1}]": float(v) for i, v in enumerate(values)}


def diagonal(name: str, values) -> dict[str, float]:
    return {f"{name}[{i},{j}]": (float(values[i - 1]) if i == j else 0.0)
            for i in (1, 2, 3) for j in (1, 2, 3)}


@dataclass(frozen=True)
class Component:
    """One FMU instance of a scenario."""

    name: str
    """Instance name in the SSD; parameter paths are `<name>.<variable>`."""
    fmu: str
    """Model identifier: the FMU is `dist/<fmu>.fmu`, `resources/<fmu>.fmu` in the SSP."""
    values: dict[str, float | int] = field(default_factory=dict)
    """Parameter and initial-state values set by the scenario (the rest keep their start)."""


@dataclass(frozen=True)
class Connection:
    start_element: str
    start_connector: str
    end_element: str
    end_connector: str


@dataclass(frozen=True)
class Scenario:
    id: str
    title: str
    figure: str
    """The paper figure (or proposition) the scenario reproduces."""
    stop_time: float
    components: tuple[Component, ...]
    connections: tuple[Connection, ...]
    expected: str = "complete"
    """What the run must do: "complete", "escape" (plant's fmi2Discard) or "refused"."""
    step_size: float = STEP_SIZE
    description: str = ""

    def component(self, name: str) -> Component:
        return next(c for c in self.components if c.name == name)


def connect(start: str, end: str, *signals: str) -> list[Connection]:
    """Connections of same-named signals, expanded to FMI scalars (names are the contract)."""
    return [Connection(start, s, end, s) for signal in signals for s in expand(signal)]


def plant(d=TOOL_OFFSET, x0=None) -> Component:
    """The plant with the paper's vehicle, at rest with R = I at `x0` (default y(0) = (0,0,-1))."""
    if x0 is None:
        x0 = (-d[0], -d[1], -1.0 - d[2])  # y(0) = x(0) + d = (0, 0, -1)
    values: dict[str, float | int] = {"m": MASS, **diagonal("J", INERTIA_DIAGONAL), **vector("d", d), "g": G,
                                      "roll_start": 0.0, "pitch_start": 0.0, "yaw_start": 0.0}
    # The initial state through the parameters x_start, v_start, w_start, which every SSP
    # engine's bindings reach (the outputs x, v, w only some engines set).
    values.update(vector("x_start", x0))
    values.update(vector("v_start", (0, 0, 0)))
    values.update(vector("w_start", (0, 0, 0)))
    return Component("plant", PLANT_FMU, values)


def estimates(d=TOOL_OFFSET) -> dict[str, float]:
    """A controller's model: 3 % high mass and inertia, 5 % high force sensor, exact d."""
    return {"m": MODEL_ERROR * MASS,
            **diagonal("J", [MODEL_ERROR * j for j in INERTIA_DIAGONAL]),
            **vector("d", d), "g": G, "force_sensor_gain": FORCE_SENSOR_GAIN}


def tracking_system(id: str, title: str, figure: str, d3: float, expected: str,
                    description: str) -> Scenario:
    d = (TOOL_OFFSET[0], TOOL_OFFSET[1], d3)
    tracker = Component("tracker", TRACKER_FMU, {
        **estimates(d), "k": 4.0, "b": 4.0, "alpha": 10.0, "beta": 0.02, "yaw_acceleration": 0.0})
    trajectory = Component("trajectory", TRAJECTORY_FMU, {
        "shape": 1, **vector("center", (0, 0, -1)), "radius": 0.5, "omega": 1.0, "amplitude": 0.2})
    connections = (connect("plant", "tracker", "y", "y_dot", "R", "w")
                   + connect("trajectory", "tracker", "y_d", "y_d_dot", "y_d_ddot")
                   + connect("tracker", "plant", "lambda", "tau"))
    return Scenario(id, title, figure, 20.0, (plant(d), tracker, trajectory), tuple(connections),
                    expected, description=description)


def rotation_system(tool: str, axis: int, theta_max: float, omega_ratio: float) -> Scenario:
    label = "1" if omega_ratio == 1.0 else str(omega_ratio).replace(".", "")
    figure = {1: "Fig. 6", 2: "Fig. 7"}[axis]
    axis_name = {1: "N", 2: "E"}[axis]
    rotator = Component("rotator", ROTATOR_FMU, {
        "axis": axis, "theta_max": theta_max, "omega_ratio": omega_ratio,
        **estimates(), "alpha": 20.0, "beta": 100.0})
    worksite = Component("worksite", WORKSITE_FMU, {
        "K": 500.0, "B": 20.0, **vector("y_s", (0, 0, 0)), "B_rot": 0.0})
    connections = (connect("plant", "worksite", "y", "y_dot", "R", "w")
                   + connect("worksite", "plant", "f_e", "tau_e")
                   + connect("plant", "rotator", "R", "w")
                   + connect("worksite", "rotator", "f_e", "tau_e")
                   + connect("rotator", "plant", "lambda", "tau"))
    x0 = tuple(-c for c in TOOL_OFFSET)  # y(0) = 0: the tool tip in the work site
    return Scenario(
        f"{tool}_w{label}",
        f"{tool}: rotation about the {axis_name}-axis, theta_max = {math.degrees(theta_max):.0f} deg, "
        f"omega = {omega_ratio:g} w_n",
        figure, 10.0, (plant(x0=x0), rotator, worksite), tuple(connections),
        description=f"Sec. 4.2, {'(17)-(19)' if axis == 1 else '(20)'}: tool tip held in the work site "
                    f"(K = 500 N/m, B = 20 N s/m at the origin) while the vehicle rotates the tool "
                    f"by theta_d = theta_max sin(omega t) about {axis_name}^O")


def controller_of(scenario: Scenario) -> str:
    """The component whose `lambda`, `tau` drive the plant (directly or through the mixer)."""
    names = {c.name for c in scenario.components}
    return "tracker" if "tracker" in names else "rotator"


def has_rotors(scenario: Scenario) -> bool:
    return any(c.fmu == MIXER_FMU for c in scenario.components)


def with_rotors(base: Scenario, id: str | None = None, **mixer_values) -> Scenario:
    """`base` with the RotorMixer between its controller and the plant (controller lambda,
    tau -> mixer lambda_d, tau_d; mixer lambda, tau -> plant), every other FMU unchanged."""
    controller = controller_of(base)
    values = {**ROTORS, **mixer_values}
    kept = tuple(c for c in base.connections if not (c.start_element == controller and c.end_element == "plant"))
    commands = tuple(Connection(controller, s, "mixer", s.replace("lambda", "lambda_d").replace("tau", "tau_d"))
                     for s in expand("lambda") + expand("tau"))
    return dataclasses.replace(
        base, id=id or f"{base.id}_rotors", title=f"{base.title}, through four rotors",
        components=base.components + (Component("mixer", MIXER_FMU, values),),
        connections=kept + commands + tuple(connect("mixer", "plant", "lambda", "tau")),
        description=f"{base.description}; the commands go through the RotorMixer (X layout, l = "
                    f"{values['arm_length']:g} m, c_tau = {values['yaw_coefficient']:g} m, f_i in "
                    f"[{values['f_min']:g}, {values['f_max']:g}] N, T_m = {values['motor_time_constant'] * 1e3:g} ms)")


def with_vehicle(base: Scenario, vehicle: str, id: str | None = None, **mixer_values) -> Scenario:
    """`base` through the RotorMixer of `VEHICLES[vehicle]` (Interface v3): as `with_rotors`,
    and the mixer's `body_force` into the plant (0 unless the rotors are tilted)."""
    label, values = VEHICLES[vehicle]
    values = {**values, **mixer_values}
    scenario = with_rotors(base, id=id or f"{base.id}_{vehicle}")
    mixer = Component("mixer", MIXER_FMU, values)
    return dataclasses.replace(
        scenario, title=f"{base.title}, through the rotors of a {label}",
        components=scenario.components[:-1] + (mixer,),
        connections=scenario.connections + tuple(connect("mixer", "plant", "body_force")),
        description=f"{base.description}; the commands go through the RotorMixer of a {label} "
                    f"({', '.join(f'{k} = {v:g}' for k, v in values.items())})")


PAPER_SCENARIOS: tuple[Scenario, ...] = (
    tracking_system(
        "tracking", "tool-tip tracking of the saddle", "Fig. 5", TOOL_OFFSET[2], "complete",
        "Sec. 4.1, (14), (8), (15): y_d = (r cos t, r sin t, -1 - a cos 2t), r = 0.5, a = 0.2; "
        "start at rest with R = I and y(0) = (0, 0, -1)"),
    tracking_system(
        "escape", "finite-time escape with d3 = +0.2", "Fig. 3", +0.2, "escape",
        "Prop. 2: as tracking, with the tool tip below the centre of mass (d3 = +0.2 in plant "
        "and tracker); the internal dynamics escape in finite time, the plant returns fmi2Discard"),
    tracking_system(
        "singular", "d3 = 0 refused", "Prop. 1", 0.0, "refused",
        "Prop. 1: as tracking with d3 = 0; the tracking law cannot produce an arbitrary u, "
        "so the tracker refuses fmi2ExitInitializationMode"),
    rotation_system("screwdriver", 1, math.pi / 6, 1.0),
    rotation_system("screwdriver", 1, math.pi / 6, 0.5),
    rotation_system("jack", 2, math.pi / 4, 0.5),
    rotation_system("jack", 2, math.pi / 4, 1.0),
)

ROTOR_SCENARIOS: tuple[Scenario, ...] = tuple(
    with_rotors(s) for s in PAPER_SCENARIOS
    if s.id in ("tracking", "screwdriver_w1", "screwdriver_w05", "jack_w05", "jack_w1"))

ROTATION_IDS = ("screwdriver_w1", "screwdriver_w05", "jack_w05", "jack_w1")
"""The paper's four rotation scenarios, which the motion-command scenarios vary."""

MOTION_COMMANDS = {"smooth": 2, "least_force": 3}
"""ToolRotator `reference` codes of the motion-command scenarios (issue 21, docs/motion.md):
2 = (18) under a smooth start over `ramp_time`, 3 = the swing of least lateral contact force."""

RAMP_TIME = 1.0
"""Start envelope of the motion-command scenarios, s: over by the summary's transient (1 s)."""

LAMBDA_MIN = 0.5
"""The governor's thrust floor in the motion-command scenarios, N."""

MOTION_STOP_TIME = 5.0
"""Horizon of the motion-command scenarios, s: the swing is periodic after the 1 s envelope, and
4 s cover two or more periods at w_n/2 (1.8 s); half of (18)'s 10 s keeps the suite cheap."""


def with_motion(base: Scenario, command: str) -> Scenario:
    """`base` with the ToolRotator's `reference` set to a motion command and its governor on
    (lambda >= LAMBDA_MIN); everything else unchanged."""
    code = MOTION_COMMANDS[command]
    components = tuple(
        dataclasses.replace(c, values={**c.values, "reference": code, "ramp_time": RAMP_TIME,
                                       "governor": 1, "lambda_min": LAMBDA_MIN})
        if c.name == "rotator" else c for c in base.components)
    words = {"smooth": "(18) with a smooth start", "least_force": "the least-force swing"}[command]
    return dataclasses.replace(
        base, id=f"{base.id}_{command}", title=f"{base.title}; {words}", components=components,
        stop_time=MOTION_STOP_TIME,
        figure=f"{base.figure} (issue 21)",
        description=f"{base.description}; reference = {code} ({words}, ramp_time = {RAMP_TIME:g} s), "
                    f"governor on (lambda >= {LAMBDA_MIN:g} N)")


MOTION_SCENARIOS: tuple[Scenario, ...] = tuple(
    with_motion(s, command) for command in MOTION_COMMANDS for s in PAPER_SCENARIOS if s.id in ROTATION_IDS)

MOTION_ROTOR_SCENARIOS: tuple[Scenario, ...] = tuple(
    with_rotors(s) for s in MOTION_SCENARIOS if s.id in ("screwdriver_w1_smooth", "jack_w1_least_force"))


VEHICLE_SCENARIOS: tuple[Scenario, ...] = (
    with_vehicle(next(s for s in PAPER_SCENARIOS if s.id == "screwdriver_w1"), "tilted_hexa_35"),
    with_vehicle(next(s for s in PAPER_SCENARIOS if s.id == "jack_w05"), "hexa_x"),
)
"""Rotor scenarios with the layouts of Interface v3 (issue 20; docs/vehicles.md)."""


SCENARIOS: tuple[Scenario, ...] = (PAPER_SCENARIOS + ROTOR_SCENARIOS + MOTION_SCENARIOS
                                   + MOTION_ROTOR_SCENARIOS + VEHICLE_SCENARIOS)

BY_ID = {s.id: s for s in SCENARIOS}


def base_id(id: str) -> str:
    """The paper scenario a rotor or vehicle scenario puts rotors under."""
    return max((s.id for s in PAPER_SCENARIOS if id.startswith(s.id)), key=len, default=id)


def scenario(id: str) -> Scenario:
    try:
        return BY_ID[id]
    except KeyError:
        raise KeyError(f"unknown scenario {id!r}; known: {', '.join(BY_ID)}") from None
