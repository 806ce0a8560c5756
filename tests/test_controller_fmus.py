"""The four controller-side FMUs alone: validation, a simulation each with inputs, the
structural refusals of Props. 1 and 2 and of out-of-range parameters, each with its log
line, and direct feedthrough. The laws' identities are tested exactly in quadtool-core;
these tests check that the FMUs expose them correctly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from fmi2_harness import ERROR, OK, WARNING, fmu_path
from quadtool_scenarios.definition import FMU_IDS, PLANT_FMU

CONTROLLERS = [f for f in FMU_IDS if f != PLANT_FMU]
"""Every registered FMU (fmu-src/fmus.txt) but the plant."""
G = 9.81
R_NAMES = [f"R[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]


def vec(name: str) -> list[str]:
    return [f"{name}[{i}]" for i in (1, 2, 3)]


@pytest.mark.parametrize("name", CONTROLLERS)
def test_fmpy_validate_finds_no_problem(name):
    assert validate_fmu(str(fmu_path(name))) == []


@pytest.mark.parametrize("name", CONTROLLERS)
def test_archive_holds_description_binary_and_documentation(fmu_cache, name):
    names = fmu_cache.get(name).zip_names()
    licenses = [f"documentation/licenses/{f}" for f in
                ("license.txt", "LICENSE-MIT", "LICENSE-APACHE", "third-party-licenses.html")]
    assert sorted(names) == sorted(
        ["modelDescription.xml", f"binaries/linux64/{name}.so", "documentation/index.html",
         "model.png", *licenses]
    )


def structured_input(times, **columns):
    dtype = [("time", np.float64)] + [(key, np.float64) for key in columns]
    rows = [tuple([t] + [columns[k](t) for k in columns]) for t in times]
    return np.array(rows, dtype=dtype)


def test_tracker_at_the_hover_equilibrium_commands_m_g_and_no_torque():
    # y = y_d, at rest, level: u = 0 and (8) gives lambda = m g exactly, tau = 0.
    signals = structured_input(
        [0.0, 1.0],
        **{"R[1,1]": lambda t: 1.0, "R[2,2]": lambda t: 1.0, "R[3,3]": lambda t: 1.0,
           "y[3]": lambda t: -1.0, "y_d[3]": lambda t: -1.0},
    )
    result = simulate_fmu(str(fmu_path("ToolTipTracker")), stop_time=1.0, input=signals,
                          output=["lambda", "tau[1]", "tau[2]", "tau[3]", "e[3]"])
    assert np.all(result["lambda"] == G)
    for k in (1, 2, 3):
        assert np.all(result[f"tau[{k}]"] == 0.0)
    assert np.all(result["e[3]"] == 0.0)


def test_tracker_pushes_the_tool_tip_towards_the_reference():
    # The tip is 0.1 m north of the reference: the desired force points south, u1 = -k e1.
    signals = structured_input(
        [0.0, 1.0],
        **{"R[1,1]": lambda t: 1.0, "R[2,2]": lambda t: 1.0, "R[3,3]": lambda t: 1.0,
           "y[1]": lambda t: 0.1},
    )
    result = simulate_fmu(str(fmu_path("ToolTipTracker")), stop_time=0.1, input=signals,
                          output=["u[1]", "e[1]", "w_dot_d[2]"])
    assert np.allclose(result["e[1]"], 0.1, rtol=0, atol=1e-15)
    assert np.allclose(result["u[1]"], -0.4, rtol=0, atol=1e-15)  # k = 4 N/m
    # Row 1 of (8): w_dot_d[2] = -v'1/(m d3) with v'1 = -u1 = 0.4: 0.4 / 0.2 = 2 rad/s^2.
    assert np.allclose(result["w_dot_d[2]"], 2.0, rtol=1e-14)


def initialized_with(fmu, instance, parameter, value) -> int:
    """SetupExperiment, `parameter = value` (asserted fmi2OK), Enter- and
    ExitInitializationMode: the status of fmi2ExitInitializationMode."""
    assert instance.setup_experiment() == OK
    assert set_parameter(fmu, instance, parameter, value) == OK
    assert instance.enter_initialization_mode() == OK
    return instance.exit_initialization_mode()


def set_parameter(fmu, instance, parameter, value):
    if fmu.variables[parameter].type == "Integer":
        return instance.set_integer([parameter], [int(value)])
    return instance.set_real([parameter], [float(value)])


def test_tracker_refuses_d3_zero_with_the_prop_1_reason(fmu_cache, new_instance):
    tracker = fmu_cache.get("ToolTipTracker")
    instance = new_instance(tracker)
    assert initialized_with(tracker, instance, "d[3]", 0.0) == ERROR
    line = instance.log.expect("logStatusError", "fmi2ExitInitializationMode", "d[3]", "Prop. 1")
    assert "d3 < 0" in line.message, "the message says what to change"
    # Nothing is lost: the parameter can be fixed and initialization retried.
    assert instance.set_real(["d[3]"], [-0.2]) == OK
    assert instance.exit_initialization_mode() == OK


def test_tracker_warns_that_d3_positive_may_escape(fmu_cache, new_instance):
    tracker = fmu_cache.get("ToolTipTracker")
    instance = new_instance(tracker)
    assert initialized_with(tracker, instance, "d[3]", 0.2) == WARNING
    instance.log.expect("logStatusWarning", "Prop. 2", "finite time")
    assert instance.do_step(0.0, 1e-3) == OK, "the FMU still runs (the escape scenario needs it)"


def test_tracker_has_direct_feedthrough(fmu_cache, new_instance):
    instance = new_instance(fmu_cache.get("ToolTipTracker"))
    instance.initialize()
    assert instance.do_step(0.0, 1e-3) == OK
    assert instance.set_real(["y[1]", "y_d[1]"], [0.3, 0.1]) == OK
    # Read at the same communication point, without a step: the outputs follow the inputs.
    assert instance.real(["e[1]"]) == [pytest.approx(0.2, abs=1e-16)]


def test_tracker_integrates_the_desired_rate_over_each_step(fmu_cache, new_instance):
    # (15): tau = w x Jw + J(w_dot_d - alpha(w - int w_dot_d)) - beta w. With a constant
    # w_dot_d and w = 0, after n steps of h the integral is n h w_dot_d exactly (Euler on a
    # constant), so tau2 = J22 (1 + alpha n h) w_dot_d2.
    instance = new_instance(fmu_cache.get("ToolTipTracker"))
    instance.initialize({"R[1,1]": 1.0, "R[2,2]": 1.0, "R[3,3]": 1.0, "y[1]": 0.1})
    w_dot_d2 = instance.real(["w_dot_d[2]"])[0]
    instance.run(0.0, 1e-3, 100)
    tau2 = instance.real(["tau[2]"])[0]
    assert tau2 == pytest.approx(0.02 * (1 + 10 * 0.1) * w_dot_d2, rel=1e-12)


def test_rotator_commands_m_g_at_rest_and_follows_theta_d():
    for axis in (1, 2):
        result = simulate_fmu(str(fmu_path("ToolRotator")), stop_time=2.0, output_interval=0.01,
                              start_values={"axis": axis},
                              output=["lambda", "theta_d", "omega_n", "theta"])
        assert result["lambda"][0] == pytest.approx(G, rel=1e-15), "lambda(0) = m g"
        omega_n = math.sqrt(G / 0.2)
        assert np.allclose(result["omega_n"], omega_n, rtol=1e-15)
        theta_max = math.pi / 6
        expected = theta_max * np.sin(omega_n * result["time"])
        assert np.allclose(result["theta_d"], expected, rtol=0, atol=1e-12)
        assert np.all(result["theta"] == 0.0), "R input stays I: theta = 0"


def test_rotator_smooth_start_is_the_enveloped_sine_and_starts_at_rest():
    ramp = 0.8
    result = simulate_fmu(str(fmu_path("ToolRotator")), stop_time=2.0, output_interval=0.01,
                          start_values={"reference": 2, "ramp_time": ramp}, output=["theta_d"])
    t = result["time"]
    tau = np.minimum(t / ramp, 1.0)
    envelope = tau ** 3 * (10 - 15 * tau + 6 * tau ** 2)
    expected = envelope * math.pi / 6 * np.sin(math.sqrt(G / 0.2) * t)
    assert result["theta_d"][0] == 0.0
    assert np.allclose(result["theta_d"], expected, rtol=0, atol=1e-12)


def test_rotator_refuses_a_bad_ramp_time_saying_what_to_set(fmu_cache, new_instance):
    fmu = fmu_cache.get("ToolRotator")
    instance = new_instance(fmu)
    assert initialized_with(fmu, instance, "ramp_time", 0.0) == ERROR
    instance.log.expect("logStatusError", "fmi2ExitInitializationMode", "must be positive and finite")
    instance.log.expect("logStatusError", "fmi2ExitInitializationMode", "e.g. 1 s")


# Inside the declared min/max, but refused by the model's own checks (strict bounds, J's
# symmetry, Prop. 1's d3 = 0).
@pytest.mark.parametrize(
    "name, parameter, value, phrase",
    [
        ("ToolRotator", "theta_max", 0.0, "theta_max"),
        ("ToolRotator", "theta_max", math.pi / 2, "theta_max"),
        ("ToolRotator", "d[3]", 0.0, "d[3]"),
        ("ToolRotator", "alpha", 0.0, "alpha"),
        ("ToolRotator", "omega_ratio", 0.0, "omega_ratio"),
        ("ToolRotator", "g", 0.0, "g"),
        ("ToolRotator", "ramp_time", 0.0, "ramp_time"),
        ("ToolRotator", "lambda_min", G, "lambda_min"),  # at m g: no thrust left to hold the tool
        ("ToolTipTracker", "m", 0.0, "m"),
        ("ToolTipTracker", "J[1,2]", 0.01, "J"),
        ("ToolTipTracker", "k", 0.0, "k"),
        ("RotorMixer", "arm_length", 0.0, "arm_length"),
        ("RotorMixer", "yaw_coefficient", 0.0, "yaw_coefficient"),
        ("RotorMixer", "f_max", 0.0, "f_max"),  # f_max <= f_min
        ("RotorMixer", "f_min", 6.0, "f_max"),  # f_max <= f_min
    ],
)
def test_out_of_range_parameters_are_refused_at_initialization(fmu_cache, new_instance, name, parameter, value, phrase):
    fmu = fmu_cache.get(name)
    instance = new_instance(fmu)
    assert initialized_with(fmu, instance, parameter, value) == ERROR
    instance.log.expect("logStatusError", "fmi2ExitInitializationMode", f"parameter {phrase}")


# Outside the declared min/max: the layer refuses the value where it is set, naming the
# variable and the bound, and keeps the start value.
@pytest.mark.parametrize(
    "name, parameter, value, bound",
    [
        ("ToolRotator", "axis", 3, "max"),
        ("ToolRotator", "axis", 0, "min"),
        ("ToolRotator", "theta_max", 1.6, "max"),
        ("ToolRotator", "beta", -1.0, "min"),
        ("ToolRotator", "reference", 4, "max"),
        ("ToolRotator", "governor", 2, "max"),
        ("ToolRotator", "ramp_time", -1.0, "min"),
        ("ToolTipTrajectory", "shape", 4, "max"),
        ("ToolTipTrajectory", "radius", -0.1, "min"),
        ("Worksite", "K", -1.0, "min"),
        ("Worksite", "B", -1.0, "min"),
        ("Worksite", "B_rot", -1.0, "min"),
        ("ToolTipTracker", "m", -1.0, "min"),
        ("ToolTipTracker", "k", -4.0, "min"),
        ("RotorMixer", "arm_length", -0.2, "min"),
        ("RotorMixer", "motor_time_constant", -0.02, "min"),
    ],
)
def test_values_outside_the_declared_range_are_refused_when_set(fmu_cache, new_instance, name, parameter, value, bound):
    fmu = fmu_cache.get(name)
    declared = getattr(fmu.variables[parameter], bound)
    assert declared is not None, f"{parameter} declares no {bound}"
    declared = float(declared)
    assert value > declared if bound == "max" else value < declared
    instance = new_instance(fmu)
    assert instance.setup_experiment() == OK
    function = "fmi2SetInteger" if fmu.variables[parameter].type == "Integer" else "fmi2SetReal"
    assert set_parameter(fmu, instance, parameter, value) == ERROR
    instance.log.expect("logStatusError", function, parameter)
    assert instance.enter_initialization_mode() == OK
    start = float(fmu.variables[parameter].start)
    if fmu.variables[parameter].type == "Integer":
        assert instance.get_integer([parameter]) == (OK, [int(start)])
    else:
        assert instance.get_real([parameter]) == (OK, [start])
    assert instance.exit_initialization_mode() in (OK, WARNING)


def test_trajectory_saddle_values_and_derivatives():
    result = simulate_fmu(str(fmu_path("ToolTipTrajectory")), stop_time=2.0, output_interval=0.5,
                          output=vec("y_d") + vec("y_d_dot") + vec("y_d_ddot"))
    t = result["time"]
    r, w, a = 0.5, 1.0, 0.2
    assert np.allclose(result["y_d[1]"], r * np.cos(w * t), atol=1e-15)
    assert np.allclose(result["y_d[2]"], r * np.sin(w * t), atol=1e-15)
    assert np.allclose(result["y_d[3]"], -1.0 - a * np.cos(2 * w * t), atol=1e-15)
    assert np.allclose(result["y_d_dot[1]"], -r * w * np.sin(w * t), atol=1e-15)
    assert np.allclose(result["y_d_ddot[3]"], 4 * a * w**2 * np.cos(2 * w * t), atol=1e-14)


def test_trajectory_approach_ends_at_rest_at_the_target():
    target = {"target[1]": 0.4, "target[2]": -0.2, "target[3]": -1.5}
    result = simulate_fmu(str(fmu_path("ToolTipTrajectory")), stop_time=3.0, output_interval=0.1,
                          start_values={"shape": 3, "duration": 2.0, **target},
                          output=vec("y_d") + vec("y_d_dot") + vec("y_d_ddot"))
    end = result[-1]
    for i, key in enumerate(target, start=1):
        assert end[f"y_d[{i}]"] == pytest.approx(target[key], abs=1e-15)
        assert end[f"y_d_dot[{i}]"] == 0.0 and end[f"y_d_ddot[{i}]"] == 0.0


def test_worksite_force_and_torque_follow_the_formula():
    # f_e = -B y_dot - K (y - y_s); tau_e = -B_rot R w, with R = I here.
    signals = structured_input(
        [0.0, 1.0],
        **{"y[1]": lambda t: 0.01, "y_dot[2]": lambda t: -0.5, "w[3]": lambda t: 2.0,
           "R[1,1]": lambda t: 1.0, "R[2,2]": lambda t: 1.0, "R[3,3]": lambda t: 1.0},
    )
    result = simulate_fmu(str(fmu_path("Worksite")), stop_time=0.5, input=signals,
                          start_values={"B_rot": 0.1, "y_s[3]": 0.02},
                          output=vec("f_e") + vec("tau_e"))
    assert np.allclose(result["f_e[1]"], -500 * 0.01, rtol=1e-15)
    assert np.allclose(result["f_e[2]"], -20 * -0.5, rtol=1e-15)
    assert np.allclose(result["f_e[3]"], -500 * (0.0 - 0.02), rtol=1e-15)
    assert np.allclose(result["tau_e[3]"], -0.1 * 2.0, rtol=1e-15)


@pytest.mark.parametrize("name", CONTROLLERS)
def test_misuse_is_refused_by_the_shared_layer(fmu_cache, new_instance, name):
    instance = new_instance(fmu_cache.get(name))
    assert instance.do_step(0.0, 1e-3) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "not allowed in state Instantiated")
    instance.initialize()
    unknown = len(fmu_cache.get(name).md.modelVariables) + 7
    assert instance.set_real([unknown], [1.0]) == ERROR
    instance.log.expect("logStatusError", "fmi2SetReal", f"value reference {unknown} is unknown")
