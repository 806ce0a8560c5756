"""QuadrotorTool, the plant FMU, driven through FMPy: packaging, modelDescription, the
physics seen from outside (hover, free fall, a driven input, the escape), start values,
saved states, independence of instances and variable communication steps."""

from __future__ import annotations

import math
import shutil
import subprocess
import threading
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from fmi2_harness import (
    DISCARD,
    DRIVEN_INPUTS,
    DRIVEN_START,
    ERROR,
    FMI2_FUNCTIONS,
    LAST_SUCCESSFUL_TIME,
    OK,
    REPO,
    TERMINATED,
    VEC,
    Y_DOT,
    Instance,
    R,
    V,
    W,
    X,
    Y,
)
from fmi3_harness import FMI3_FUNCTIONS

G = 9.81
MASS = 1.0
INERTIA = np.diag([0.02, 0.02, 0.04])
TOOL_OFFSET = np.array([0.3, 0.0, -0.2])
H = 1e-3  # the scenarios' communication step (docs/design.md, section 5)

STATE = X + V + W + R
REAL_OUTPUTS = STATE + Y + Y_DOT + ["roll", "pitch", "yaw"]


def rotation_zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rz(yaw) Ry(pitch) Rx(roll), the ZYX convention of docs/design.md, section 1."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def driven_instance(new_instance, plant, name="driven", extra: dict | None = None) -> Instance:
    instance = new_instance(plant, name)
    start = {**DRIVEN_START, **DRIVEN_INPUTS, **(extra or {})}
    instance.initialize(start)
    return instance


# --------------------------------------------------------------------------------------
# Packaging


def test_fmpy_validate_reports_no_problem(plant):
    problems = validate_fmu(str(plant.path))
    assert problems == [], "\n".join(problems)


def test_archive_holds_model_description_binary_and_documentation(plant):
    names = plant.zip_names()
    for required in ("modelDescription.xml", "binaries/linux64/QuadrotorTool.so", "documentation/index.html"):
        assert required in names, f"{required} missing from {plant.path}: {names}"
    assert plant.md.coSimulation.modelIdentifier == "QuadrotorTool"
    # Both interfaces from one binary (issue #11): the same modelIdentifier.
    assert plant.md.modelExchange is not None, "the plant offers Model Exchange too"
    assert plant.md.modelExchange.modelIdentifier == "QuadrotorTool"
    with zipfile.ZipFile(plant.path) as archive:
        page = archive.read("documentation/index.html").decode("utf-8")
    assert "<html" in page.lower() and "QuadrotorTool" in page


def test_shared_object_exports_exactly_the_fmi2_and_fmi3_functions(plant):
    # One binary serves dist/QuadrotorTool.fmu (FMI 2.0 CS and ME) and
    # dist/fmi3/QuadrotorTool.fmu: the 44 fmi2 functions, the 75 fmi3 functions (different
    # names), and nothing else.
    nm = shutil.which("nm")
    assert nm, "nm (binutils) is needed to list the exported symbols"
    listing = subprocess.run(
        [nm, "-D", "--defined-only", str(plant.library)], check=True, capture_output=True, text=True
    ).stdout
    symbols = {}
    for line in listing.splitlines():
        parts = line.split()
        if len(parts) >= 2:
            symbols[parts[-1]] = parts[-2]
    expected = FMI2_FUNCTIONS | FMI3_FUNCTIONS
    assert set(symbols) == expected, (
        f"extra: {sorted(set(symbols) - expected)}, missing: {sorted(expected - set(symbols))}"
    )
    assert set(symbols.values()) == {"T"}, f"every export must be a function (T): {symbols}"


def test_types_platform_is_default_and_version_is_2_0(plant):
    slave = plant.slave()
    try:
        assert slave.fmi2GetTypesPlatform() == b"default"
        assert slave.fmi2GetVersion() == b"2.0"
    finally:
        slave.freeLibrary()


def test_packaged_model_description_is_the_repository_copy(plant):
    # modelDescription/ is the interface's reviewed copy; the build writes both from the
    # variable table, so they must never drift.
    with zipfile.ZipFile(plant.path) as archive:
        packaged = archive.read("modelDescription.xml")
    assert packaged == (REPO / "modelDescription" / "QuadrotorTool.xml").read_bytes()


# --------------------------------------------------------------------------------------
# modelDescription


def test_every_variable_is_described_and_its_unit_declared(plant):
    md = plant.md
    declared = {u.name for u in md.unitDefinitions}
    for variable in md.modelVariables:
        assert variable.description and variable.description.strip(), f"{variable.name} has no description"
        if variable.unit is not None:
            assert variable.unit in declared, f"{variable.name}: unit {variable.unit} not in <UnitDefinitions>"
    used = {v.unit for v in md.modelVariables if v.unit}
    assert used <= declared and used, used


def test_outputs_are_in_model_structure_without_direct_feedthrough(plant):
    with zipfile.ZipFile(plant.path) as archive:
        root = ET.fromstring(archive.read("modelDescription.xml"))
    variables = root.find("ModelVariables").findall("ScalarVariable")
    outputs = {i + 1 for i, sv in enumerate(variables) if sv.get("causality") == "output"}
    listed = root.find("ModelStructure").find("Outputs").findall("Unknown")
    assert {int(u.get("index")) for u in listed} == outputs
    derivatives = root.find("ModelStructure").find("Derivatives").findall("Unknown")
    states = {int(variables[int(u.get("index")) - 1].find("Real").get("derivative")) for u in derivatives}
    inputs = {i + 1 for i, sv in enumerate(variables) if sv.get("causality") == "input"}
    for unknown in listed:
        name = variables[int(unknown.get("index")) - 1].get("name")
        # dependencies present (absent would mean "all knowns"), and only continuous states
        # (Model Exchange's knowns), never an input: the plant's outputs are functions of its
        # state only.
        assert unknown.get("dependencies") is not None, f"{name}: no dependencies attribute"
        listed_dependencies = {int(d) for d in unknown.get("dependencies").split()}
        assert listed_dependencies <= states and not listed_dependencies & inputs, (
            f"{name}: dependencies={unknown.get('dependencies')!r}"
        )
        if name == "diverged":
            assert listed_dependencies == set()
        else:
            assert listed_dependencies, f"{name} depends on some state"
    # InitialUnknowns are exactly the outputs that the FMU calculates, the state derivatives
    # and the states without an exact start (q, from the *_start angles).
    calculated = {i + 1 for i, sv in enumerate(variables)
                  if sv.get("causality") == "output" and sv.get("initial") == "calculated"}
    calculated |= {int(u.get("index")) for u in derivatives}
    calculated |= {s for s in states if variables[s - 1].get("initial") != "exact"}
    initial = root.find("ModelStructure").find("InitialUnknowns").findall("Unknown")
    assert {int(u.get("index")) for u in initial} == calculated


def test_default_experiment_is_present(plant):
    experiment = plant.md.defaultExperiment
    assert experiment is not None
    assert float(experiment.startTime) == 0.0
    assert float(experiment.stopTime) > 0.0
    assert float(experiment.stepSize) == H


def _interface_v1():
    """(name, causality, variability or None, unit, start or None, initial or None)."""
    rows = [("m", "parameter", "fixed", "kg", MASS, None), ("g", "parameter", "fixed", "m/s2", G, None)]
    rows += [(f"J[{i},{j}]", "parameter", "fixed", "kg.m2", INERTIA[i - 1, j - 1], None) for i in VEC for j in VEC]
    rows += [(f"d[{i}]", "parameter", "fixed", "m", TOOL_OFFSET[i - 1], None) for i in VEC]
    rows += [(f"{a}_start", "parameter", "fixed", "rad", 0.0, None) for a in ("roll", "pitch", "yaw")]
    rows += [("max_angular_rate", "parameter", "fixed", "rad/s", 50.0, None),
             ("max_internal_step", "parameter", "fixed", "s", 1e-3, None)]
    rows += [("lambda", "input", None, "N", 0.0, None)]
    rows += [(f"{n}[{i}]", "input", None, u, 0.0, None) for n, u in (("tau", "N.m"), ("f_e", "N"), ("tau_e", "N.m")) for i in VEC]
    # Interface v3: the body force of tilted rotors, 0 by default.
    rows += [(f"body_force[{i}]", "input", None, "N", 0.0, None) for i in VEC]
    rows += [(n, "output", None, "m", s, "exact") for n, s in zip(X, (0.0, 0.0, -1.0))]
    rows += [(n, "output", None, "m/s", 0.0, "exact") for n in V]
    rows += [(n, "output", None, "rad/s", 0.0, "exact") for n in W]
    rows += [(n, "output", None, None, None, "calculated") for n in R]
    rows += [(n, "output", None, "m", None, "calculated") for n in Y]
    rows += [(n, "output", None, "m/s", None, "calculated") for n in Y_DOT]
    rows += [(n, "output", None, "rad", None, "calculated") for n in ("roll", "pitch", "yaw")]
    return rows


@pytest.mark.parametrize("name, causality, variability, unit, start, initial", _interface_v1(),
                         ids=[row[0] for row in _interface_v1()])
def test_interface_v1_variable(plant, name, causality, variability, unit, start, initial):
    assert name in plant.variables, f"Interface v1 name {name} missing"
    v = plant.variables[name]
    assert v.type == "Real"
    assert v.causality == causality
    if variability is not None:
        assert v.variability == variability
    if unit is not None:
        assert v.unit == unit
    if initial is not None:
        assert v.initial == initial
    if start is None:
        assert v.start is None, f"{name} is calculated and must not carry a start value"
    else:
        assert v.start is not None and float(v.start) == start


def test_diverged_is_a_boolean_output(plant):
    v = plant.variables["diverged"]
    assert (v.type, v.causality, v.initial) == ("Boolean", "output", "calculated")


def test_start_values_of_the_xml_are_those_of_the_binary(plant, new_instance):
    instance = new_instance(plant)
    assert instance.setup_experiment() == OK
    assert instance.enter_initialization_mode() == OK
    with_start = [v for v in plant.md.modelVariables if v.type == "Real" and v.start is not None]
    assert len(with_start) >= 30
    values = instance.real([v.name for v in with_start])
    for variable, value in zip(with_start, values):
        # The XML writes the shortest text that reads back to the same double: exact.
        assert value == float(variable.start), variable.name


# --------------------------------------------------------------------------------------
# Physics through simulate_fmu


def test_hover_stays_put(plant):
    result = simulate_fmu(plant.unzipdir, start_values={"lambda": MASS * G}, stop_time=2.0,
                          output_interval=H, output=X + V + W + ["diverged"])
    assert len(result) == 2001 and result["time"][-1] == pytest.approx(2.0, abs=1e-12)
    # Level, at rest, λ = m g: the acceleration −λ/m + g is 0 in floating point, so the
    # state should not move at all; 1e-12 leaves room for another order of operations.
    for name, start in zip(X + V + W, (0, 0, -1) + (0,) * 6):
        assert np.max(np.abs(result[name] - start)) <= 1e-12, name
    assert not result["diverged"].any()


def test_free_fall_is_exact_to_round_off(plant):
    result = simulate_fmu(plant.unzipdir, stop_time=2.0, output_interval=H, output=X + ["v[3]"])
    n = np.arange(len(result))
    t = n * H
    assert np.all(result["time"] == pytest.approx(t, abs=1e-12))
    # RK4 integrates the quadratic x3 = x3(0) + g t²/2 exactly; what remains is round-off of
    # the running sums, a few ulps of |x3| per step: 4 ε |x3| n bounds it (≈ 3e-11 at 2 s).
    tolerance = 4 * np.finfo(float).eps * n * np.maximum(np.abs(result["x[3]"]), 1.0) + 1e-15
    assert np.all(np.abs(result["x[3]"] - (-1.0 + 0.5 * G * t**2)) <= tolerance)
    assert np.all(np.abs(result["v[3]"] - G * t) <= tolerance)
    assert np.all(result["x[1]"] == 0.0) and np.all(result["x[2]"] == 0.0)


@pytest.mark.parametrize("sign", [1.0, -1.0], ids=["positive", "negative"])
def test_torque_ramp_input_spins_the_body_up_with_the_sign_of_the_torque(plant, sign):
    # τ1(t) = 0.01 t, ramped by FMPy's input table (linear interpolation, held over a step).
    signal = np.array([(0.0, 0.0), (1.0, sign * 0.01)], dtype=[("time", np.float64), ("tau[1]", np.float64)])
    result = simulate_fmu(plant.unzipdir, start_values={"lambda": MASS * G}, stop_time=1.0,
                          output_interval=H, input=signal, output=W + ["roll", "diverged"])
    w1 = result["w[1]"]
    # With w along e1 only, w × J w = 0, so J11 ẇ1 = τ1 and w1(t) = 0.01 t²/(2 J11) = 0.25 t².
    # The input is sampled at the start of each step and held: a left Riemann sum, short of
    # 0.25 t² by 0.25 h t = 2.5e-4 at t = 1 s (0.1 %); 1 % covers that and nothing else.
    assert sign * w1[-1] == pytest.approx(0.25, rel=1e-2)
    assert np.all(np.diff(sign * w1) >= 0.0), "w1 must grow monotonically with the torque's sign"
    assert np.max(np.abs(result["w[2]"])) <= 1e-12 and np.max(np.abs(result["w[3]"])) <= 1e-12
    assert sign * result["roll"][-1] > 0.0
    assert not result["diverged"].any()


# --------------------------------------------------------------------------------------
# The escape (Prop. 2's finite-time escape, here forced by a large torque)

# τ1 = 10 N m about a level body: ẇ1 = τ1/J11 = 500 rad/s² exactly (w × J w = 0), so
# |w| = 500 t passes max_angular_rate = 50 rad/s at t = 0.1 s.
ESCAPE_TORQUE = 10.0
ESCAPE_RATE = ESCAPE_TORQUE / INERTIA[0, 0]


def test_escape_ends_simulate_fmu_early_without_nan(plant):
    result = simulate_fmu(plant.unzipdir, start_values={"tau[1]": ESCAPE_TORQUE}, stop_time=1.0,
                          output_interval=H)
    end = result["time"][-1]
    assert end < 1.0
    # The last good time is the start of the first step whose end exceeds the limit.
    assert 0.1 - H - 1e-12 <= end <= 0.1 + 1e-12
    assert result["diverged"][-1]
    assert not result["diverged"][result["time"] < end].any(), "diverged only once the escape was reported"
    for name in result.dtype.names:
        if result[name].dtype.kind == "f":
            assert np.all(np.isfinite(result[name])), f"{name} has NaN or Inf"
    assert abs(result["w[1]"][-1]) <= 50.0


def test_escape_is_reported_as_discard_with_the_last_good_time(plant, new_instance):
    h = 0.03  # 30 internal RK4 steps of 1 ms per communication step
    instance = new_instance(plant, "escaping")
    instance.initialize({"tau[1]": ESCAPE_TORQUE})
    t, _ = instance.run(0.0, h, 3)  # to 0.09 s, |w| = 45 rad/s
    instance.log.clear()

    assert instance.do_step(t, h) == DISCARD
    status, terminated = instance.boolean_status(TERMINATED)
    assert (status, terminated) == (OK, True)
    status, last = instance.real_status(LAST_SUCCESSFUL_TIME)
    assert status == OK
    assert t < last < t + h, "the step stopped inside the communication step"
    # The last good state is the end of the last internal step within the limit: on the
    # 1 ms grid, with |w| = 500 t ≤ 50 rad/s there and > 50 one internal step later.
    assert (last - t) / 1e-3 == pytest.approx(round((last - t) / 1e-3), abs=1e-9)
    values = instance.real([v.name for v in plant.select(type="Real")])
    assert all(math.isfinite(v) for v in values)
    w1 = instance.real(["w[1]"])[0]
    # Constant ẇ1: RK4 is exact, so w1 = 500 t to round-off.
    assert w1 == pytest.approx(ESCAPE_RATE * last, abs=1e-9)
    assert ESCAPE_RATE * (last + 1e-3) > 50.0 >= w1
    assert instance.get_boolean(["diverged"]) == (OK, [True])
    record = instance.log.expect("logStatusDiscard", "fmi2DoStep", "max_angular_rate")
    assert record.status == DISCARD and "50" in record.message

    instance.log.clear()
    assert instance.do_step(last, h) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "not allowed in state StepFailed")
    assert instance.do_step(t, h) == ERROR
    assert instance.terminate() == OK
    assert instance.boolean_status(TERMINATED) == (OK, True)
    instance.free()  # fmi2FreeInstance after an escape: must not crash


def test_a_saved_state_rolls_back_an_escape(plant, new_instance):
    instance = new_instance(plant, "rollback")
    instance.initialize({"tau[1]": ESCAPE_TORQUE})
    t, _ = instance.run(0.0, 0.03, 3)
    status, before = instance.get_state()
    assert status == OK
    assert instance.do_step(t, 0.03) == DISCARD
    assert instance.set_state(before) == OK
    assert instance.boolean_status(TERMINATED) == (OK, False)
    assert instance.get_boolean(["diverged"]) == (OK, [False])
    assert instance.set_real(["tau[1]"], [0.0]) == OK
    assert instance.do_step(t, 0.03) == OK
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t + 0.03)
    # Torque off after 0.09 s at 500 rad/s²: w1 stays at 45 rad/s.
    assert instance.real(["w[1]"])[0] == pytest.approx(45.0, abs=1e-9)


# Values inside the declared min/max that the plant's checks refuse (strict > 0, J's symmetry).
@pytest.mark.parametrize("name, value, phrase", [
    ("m", 0.0, "m = 0 must be a finite number > 0"),
    ("J[1,2]", 1e-3, "J"),
    ("max_angular_rate", 0.0, "max_angular_rate = 0"),
])
def test_an_invalid_parameter_is_refused_at_initialization_and_can_be_corrected(plant, new_instance, name, value, phrase):
    instance = new_instance(plant)
    assert instance.setup_experiment() == OK
    default = float(plant.variables[name].start)
    assert instance.set_real([name], [value]) == OK
    assert instance.enter_initialization_mode() == OK
    assert instance.exit_initialization_mode() == ERROR
    record = instance.log.expect("logStatusError", "fmi2ExitInitializationMode", f"parameter {name.split('[')[0]}", phrase)
    assert "InitializationMode" in record.message
    # Still in InitializationMode: the parameter can be corrected and initialization retried.
    assert instance.set_real([name], [default]) == OK
    assert instance.exit_initialization_mode() == OK
    assert instance.do_step(0.0, H) == OK


@pytest.mark.parametrize("name, value", [
    ("m", -1.0), ("g", -9.81), ("max_internal_step", 0.0), ("max_internal_step", 1e-300),
    ("max_angular_rate", -1.0),
])
def test_a_value_below_the_declared_min_is_refused_when_set(plant, new_instance, name, value):
    minimum = float(plant.variables[name].min)
    assert value < minimum
    instance = new_instance(plant)
    assert instance.setup_experiment() == OK
    assert instance.set_real([name], [value]) == ERROR
    instance.log.expect("logStatusError", "fmi2SetReal", name, "below its minimum")
    assert instance.enter_initialization_mode() == OK
    assert instance.get_real([name]) == (OK, [float(plant.variables[name].start)])
    assert instance.exit_initialization_mode() == OK


def test_outputs_do_not_depend_on_the_inputs_until_a_step(plant, new_instance):
    # dependencies="" in <ModelStructure>: setting inputs at a communication point must not
    # change any output before the next fmi2DoStep (the plant has no direct feedthrough).
    instance = driven_instance(new_instance, plant)
    t, _ = instance.run(0.0, H, 10)
    before = instance.real(REAL_OUTPUTS)
    inputs = [v.name for v in plant.select(causality="input")]
    assert instance.set_real(inputs, [7.0] * len(inputs)) == OK
    assert instance.real(REAL_OUTPUTS) == before
    assert instance.do_step(t, H) == OK
    assert instance.real(REAL_OUTPUTS) != before


def test_the_outputs_are_kinematically_consistent(plant, new_instance):
    instance = driven_instance(new_instance, plant)
    h = 1e-3
    _, trace = instance.run(0.0, h, 400, REAL_OUTPUTS)
    data = {name: np.array([row[i] for row in trace]) for i, name in enumerate(REAL_OUTPUTS)}
    # Central differences of x and y against v and y_dot. The quotient is off by
    # h^2 |x^(3)(xi)| / 6; the jerk is measured from the samples themselves (third
    # differences, whose round-off eps |x| / h^3 is 1e-7 m/s^3), and a factor 2 covers the
    # estimate. A frame or sign slip in y_dot would be off by |w| |d|, about 0.3 m/s.
    for position, velocity in list(zip(X, V)) + list(zip(Y, Y_DOT)):
        p = data[position]
        jerk = np.max(np.abs(p[4:] - 2 * p[3:-1] + 2 * p[1:-3] - p[:-4])) / (2 * h**3)
        tolerance = 2 * jerk * h**2 / 6 + 1e-9
        assert tolerance < 1e-3
        difference = (p[2:] - p[:-2]) / (2 * h)
        assert np.max(np.abs(difference - data[velocity][1:-1])) <= tolerance, (position, velocity)
    for k in (0, len(trace) // 2, len(trace) - 1):
        rotation = np.array([data[name][k] for name in R]).reshape(3, 3)
        # The FMU normalizes its quaternion each step: R is orthonormal to round-off.
        assert np.max(np.abs(rotation.T @ rotation - np.eye(3))) <= 1e-13
        assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-13)
        euler = [data[name][k] for name in ("roll", "pitch", "yaw")]
        assert np.max(np.abs(rotation_zyx(*euler) - rotation)) <= 1e-13
        x = np.array([data[name][k] for name in X])
        assert np.max(np.abs(np.array([data[name][k] for name in Y]) - (x + rotation @ TOOL_OFFSET))) <= 1e-13


# One short step from rest: the initial rates of (1), (2), (4) with w = 0. Over h = 0.1 ms
# the attitude turns by O(h^2) and w x J w is O(h^2), so dw/h and dv/h match the rates at
# t = 0 to a relative O(h |w_dot|), 1e-4 at most; the tolerance is 1e-3.
FRAMES = [
    # An upward force at the tool tip: tau_c = d x f_e = (0.3, 0, -0.2) x (0, 0, -1) = (0, 0.3, 0).
    ("f_e up at the tool tip", {"lambda": MASS * G, "f_e[3]": -1.0},
     {"w[2]": 0.3 / 0.02, "v[3]": -1.0 / MASS}),
    # tau_e in {O} along N with the body yawed by 90 degrees: in {B} it is R^T e1 = (0, -1, 0).
    ("tau_e in {O}, yawed body", {"lambda": MASS * G, "tau_e[1]": 0.02, "yaw_start": math.pi / 2},
     {"w[2]": -0.02 / 0.02}),
    # tau in {B}, the same yaw: about the body axis, whatever the attitude.
    ("tau in {B}, yawed body", {"lambda": MASS * G, "tau[1]": 0.02, "yaw_start": math.pi / 2},
     {"w[1]": 0.02 / 0.02}),
    # Thrust along -D of {B}, rolled by 0.1 rad: x_ddot = -lambda R e3 / m + g e3, R e3 = (0, -sin, cos).
    ("thrust along -D of {B}, rolled", {"lambda": 10.0, "roll_start": 0.1},
     {"v[2]": 10.0 * math.sin(0.1) / MASS, "v[3]": G - 10.0 * math.cos(0.1) / MASS}),
]


@pytest.mark.parametrize("case, start, rates", FRAMES, ids=[row[0] for row in FRAMES])
def test_inputs_act_in_their_documented_frames(plant, new_instance, case, start, rates):
    h = 1e-4
    instance = new_instance(plant)
    instance.initialize(start)
    assert instance.do_step(0.0, h) == OK
    values = dict(zip(V + W, instance.real(V + W)))
    for name, rate in rates.items():
        assert values[name] / h == pytest.approx(rate, rel=1e-3), name
    for name in sorted(set(V + W) - set(rates)):
        assert abs(values[name]) / h <= 1e-3 * max(abs(r) for r in rates.values()) + 1e-9, name


# --------------------------------------------------------------------------------------
# Start values


def test_start_values_set_before_initialization_are_reflected_in_the_outputs(plant, new_instance):
    x0, v0, w0 = np.array([1.0, 2.0, -3.0]), np.array([0.1, -0.2, 0.3]), np.array([0.4, -0.5, 0.6])
    roll, pitch, yaw = 0.1, -0.2, 0.3
    instance = new_instance(plant)
    instance.initialize({**dict(zip(X, x0)), **dict(zip(V, v0)), **dict(zip(W, w0)),
                         "roll_start": roll, "pitch_start": pitch, "yaw_start": yaw})
    assert instance.real(X + V + W) == list(x0) + list(v0) + list(w0)
    rotation = np.array(instance.real(R)).reshape(3, 3)
    expected = rotation_zyx(roll, pitch, yaw)
    # R comes from a unit quaternion in the FMU and from trigonometry here: both are a few
    # ulps from the exact rotation, whose entries are at most 1.
    assert np.max(np.abs(rotation - expected)) <= 1e-14
    assert instance.real(["roll", "pitch", "yaw"]) == pytest.approx([roll, pitch, yaw], abs=1e-14)
    # y = x + R d and ẏ = v + R (w × d): a few ulps of |x| ≈ 3.
    assert np.max(np.abs(np.array(instance.real(Y)) - (x0 + expected @ TOOL_OFFSET))) <= 1e-14 * 10
    assert np.max(np.abs(np.array(instance.real(Y_DOT)) - (v0 + expected @ np.cross(w0, TOOL_OFFSET)))) <= 1e-14 * 10


def test_default_outputs_follow_from_the_default_state(plant, new_instance):
    instance = new_instance(plant)
    instance.initialize()
    assert instance.real(R) == [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
    assert instance.real(Y) == [0.3, 0.0, -1.2]
    assert instance.real(Y_DOT) == [0.0, 0.0, 0.0]
    assert instance.get_boolean(["diverged"]) == (OK, [False])


# --------------------------------------------------------------------------------------
# FMU state, instances, step sizes


def _trace_bytes(trace) -> bytes:
    return np.array(trace, dtype=np.float64).tobytes()


def driven_state_after_50_steps(new_instance, plant):
    """A driven instance run 50 steps, its time then and its FMU state saved there."""
    instance = driven_instance(new_instance, plant)
    t, _ = instance.run(0.0, H, 50)
    status, saved = instance.get_state()
    assert status == OK
    return instance, t, saved


def test_get_and_set_fmu_state_reproduce_the_run_bit_for_bit(plant, new_instance):
    instance, t, saved = driven_state_after_50_steps(new_instance, plant)
    at_save = instance.real(REAL_OUTPUTS)
    end, first = instance.run(t, H, 200, REAL_OUTPUTS)
    assert instance.set_state(saved) == OK
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)
    assert _trace_bytes([instance.real(REAL_OUTPUTS)]) == _trace_bytes([at_save]), "outputs follow the restored state at once"
    again_end, again = instance.run(t, H, 200, REAL_OUTPUTS)
    assert again_end == end
    assert _trace_bytes(again) == _trace_bytes(first)
    # The motion really moved (otherwise bit-identical would be trivial).
    assert first[0] != first[-1]
    assert instance.free_state(saved) == OK and saved.value is None


def test_serialized_state_round_trips_bit_for_bit_also_into_a_new_instance(plant, new_instance):
    instance, t, saved = driven_state_after_50_steps(new_instance, plant)
    data = instance.serialize(saved)
    assert data.startswith(b"QTFMUST\0")
    _, reference = instance.run(t, H, 200, REAL_OUTPUTS)

    status, restored = instance.deserialize(data)
    assert status == OK
    assert instance.serialize(restored) == data, "serializing is deterministic and lossless"
    assert instance.set_state(restored) == OK
    _, same_instance = instance.run(t, H, 200, REAL_OUTPUTS)
    assert _trace_bytes(same_instance) == _trace_bytes(reference)

    fresh = new_instance(plant, "fresh")  # only instantiated: the state brings everything
    status, handle = fresh.deserialize(data)
    assert status == OK
    assert fresh.set_state(handle) == OK
    _, new = fresh.run(t, H, 200, REAL_OUTPUTS)
    assert _trace_bytes(new) == _trace_bytes(reference)


def test_two_instances_in_one_process_are_independent(plant, new_instance):
    def solo(start):
        instance = new_instance(plant, "solo")
        instance.initialize(start)
        _, trace = instance.run(0.0, H, 300, REAL_OUTPUTS)
        instance.free()
        return trace

    start_a = {"lambda": 0.0}
    start_b = {**DRIVEN_START, **DRIVEN_INPUTS}
    a, b = new_instance(plant, "a"), new_instance(plant, "b")
    a.initialize(start_a)
    b.initialize(start_b)
    trace_a, trace_b = [], []
    t = 0.0
    for _ in range(300):
        assert a.do_step(t, H) == OK and b.do_step(t, H) == OK
        t += H
        trace_a.append(a.real(REAL_OUTPUTS))
        trace_b.append(b.real(REAL_OUTPUTS))
    assert _trace_bytes(trace_a) == _trace_bytes(solo(start_a))
    assert _trace_bytes(trace_b) == _trace_bytes(solo(start_b))
    assert trace_a[-1][2] == pytest.approx(-1.0 + 0.5 * G * 0.3**2, abs=1e-12)  # free fall
    # A saved state belongs to its instance.
    status, state_a = a.get_state()
    assert status == OK
    assert b.set_state(state_a) == ERROR
    b.log.expect("logStatusError", "fmi2SetFMUstate", "not made by this instance")


def test_instances_stepped_on_different_threads_do_not_interfere(plant, new_instance):
    starts = [{"lambda": 0.0}, {**DRIVEN_START, **DRIVEN_INPUTS}, {"tau[2]": 0.1, "lambda": 9.0}]

    def run(start):
        instance = Instance(plant, "threaded")
        try:
            instance.initialize(start)
            return instance.run(0.0, H, 300, REAL_OUTPUTS)[1]
        finally:
            instance.free()

    sequential = [run(start) for start in starts]
    results = [None] * len(starts)

    def worker(i):
        results[i] = run(starts[i])

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(len(starts))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for got, expected in zip(results, sequential):
        assert got is not None and _trace_bytes(got) == _trace_bytes(expected)


def _step_mix(total: float) -> list[float]:
    """A deterministic mix of communication steps, shorter and longer than the internal
    1 ms (so some are split into several RK4 steps), summing to `total`."""
    pattern = [2e-4, 1e-3, 3.7e-3, 5e-4, 2.5e-2, 1.5e-3, 7e-4, 1e-2, 3e-4, 4.2e-3]
    steps, t, i = [], 0.0, 0
    while t + pattern[i % len(pattern)] < total:
        steps.append(pattern[i % len(pattern)])
        t += steps[-1]
        i += 1
    steps.append(total - t)
    return steps


def test_variable_communication_steps_match_the_fixed_step_within_rk4_error(plant, new_instance):
    def run(steps, extra=None):
        instance = driven_instance(new_instance, plant, extra=extra)
        t = 0.0
        for h in steps:
            assert instance.do_step(t, h) == OK
            # Time advances to exactly currentCommunicationPoint + h.
            assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t + h)
            t += h
        return np.array(instance.real(STATE))

    fixed = run([H] * 1000)
    fine = run([H] * 1000, {"max_internal_step": 1e-4})
    mixed_steps = _step_mix(1.0)
    assert len(set(mixed_steps)) > 5 and max(mixed_steps) > 10 * H and min(mixed_steps) < H
    mixed = run(mixed_steps)
    # Every internal RK4 step is ≤ 1 ms, and RK4's global error is ~ C Σ hᵢ⁵ ≤ C (1 ms)⁴ T:
    # so the mixed run is no farther from the exact motion than the 1 ms run is. The run
    # with 0.1 ms internal steps is 10⁴ times closer to the exact motion, so |fixed − fine|
    # is the 1 ms run's error; two such errors (plus round-off) bound |mixed − fixed|.
    # The end times differ by round-off of the sums (~1e-15 s), negligible at ≈ 10 m/s.
    rk4_error = np.linalg.norm(fixed - fine)
    assert 0 < rk4_error < 1e-6, rk4_error
    assert np.linalg.norm(mixed - fixed) <= 2 * rk4_error + 1e-12


def test_time_advances_exactly_to_the_communication_point_plus_h(plant, new_instance):
    instance = new_instance(plant)
    instance.initialize(start=0.25)
    t = 0.25
    for h in (1e-3, 0.1, 1.0 / 3.0, 7e-5, 2.0):
        assert instance.do_step(t, h) == OK
        assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t + h)
        t = t + h
    assert instance.do_step(t, H) == OK  # the next step from exactly that time is accepted
    assert instance.boolean_status(TERMINATED) == (OK, False)


def test_a_huge_finite_input_ends_in_a_discard_not_in_nan(plant, new_instance):
    # τ1 = 1e308 N m is finite, so fmi2SetReal takes it; ẇ1 = τ1/J11 overflows to inf in the
    # first RK4 stage. The plant must stop before the non-finite state, not hand it out.
    instance = new_instance(plant)
    instance.initialize()
    t, _ = instance.run(0.0, H, 5)
    before = instance.real(REAL_OUTPUTS)
    assert instance.set_real(["tau[1]"], [1e308]) == OK
    assert instance.do_step(t, H) == DISCARD
    instance.log.expect("logStatusDiscard", "fmi2DoStep", "NaN or infinite")
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)
    assert instance.real(REAL_OUTPUTS) == before
    assert instance.get_boolean(["diverged"]) == (OK, [True])


def test_reset_after_an_escape_gives_a_fresh_instance(plant, new_instance):
    instance = new_instance(plant)
    instance.initialize({"tau[1]": ESCAPE_TORQUE})
    assert instance.do_step(0.0, 1.0) == DISCARD
    assert instance.reset() == OK
    instance.initialize()
    assert instance.boolean_status(TERMINATED) == (OK, False)
    assert instance.get_boolean(["diverged"]) == (OK, [False])
    assert instance.real(["tau[1]"] + W) == [0.0, 0.0, 0.0, 0.0]
    assert instance.do_step(0.0, 1.0) == OK


def test_a_step_that_would_take_too_many_sub_steps_is_refused_and_changes_nothing(plant, new_instance):
    # 1e5 s at max_internal_step = 1 ms is 1e8 RK4 sub-steps (~40 s of computing): refused
    # with fmi2Error before anything moves, and the instance steps on normally afterwards.
    instance = new_instance(plant)
    instance.initialize({"lambda": 9.81})
    before = instance.real(["x[3]"])
    assert instance.do_step(0.0, 1e5) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "RK4 sub-steps", "max_internal_step")
    assert instance.real(["x[3]"]) == before
    assert instance.do_step(0.0, 1e-3) == OK
