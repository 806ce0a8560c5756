"""<ModelStructure> of the built FMUs, read by FMPy, against the binaries by perturbation
(the same check as quadtool-fmus/tests/model_structure.rs, here on the shipped XML and .so):
at a generic operating point, for the default and for non-default parameters that switch
terms on, each input is moved alone; every output that changes must be declared to depend
on it, and every declared dependency must show for some parameter set."""

from __future__ import annotations

import math

import pytest

from fmi2_harness import OK, WARNING

# FMU -> parameter sets (FMI names and values) under which the structure is measured.
PARAMETER_SETS = {
    "QuadrotorTool": [{}, {"d[2]": 0.05, "roll_start": 0.2, "yaw_start": -0.3}],
    "ToolTipTracker": [
        {},
        {"swing_damping": 0.8, "yaw_acceleration": 0.5, "force_sensor_gain": 0.9, "d[2]": 0.05,
         "J[1,3]": 0.003, "J[3,1]": 0.003},
        {"force_sensor_gain": 0.0, "swing_damping": -0.3},
    ],
    "ToolRotator": [
        {},
        {"axis": 2, "omega_ratio": 0.5, "d[2]": 0.05},
        {"J[2,2]": 0.03},
        {"force_sensor_gain": 0.0, "d[1]": 0.0},
    ],
    "ToolTipTrajectory": [{}, {"shape": 3}, {"shape": 2}],
    "Worksite": [{}, {"B_rot": 0.1, "y_s[3]": 0.02}, {"K": 0.0}],
    # At the operating point lambda_d = 0.77, tau_d = (0.81, 0.08, -0.72) the rotors would be at
    # (-12.32, 9.86, -9.77, 13.00) N without limits. With motor_time_constant 0 the outputs are
    # the allocation: inside, and a move of lambda_d, tau_d[1] or tau_d[2] saturates; saturated,
    # and a move of tau_d[3] does not; yaw given up; roll and pitch scaled.
    "RotorMixer": [
        {},
        {"motor_time_constant": 0.0, "f_min": -1e3, "f_max": 1e3},
        {"motor_time_constant": 0.0, "f_min": -12.33, "f_max": 13.01},
        {"motor_time_constant": 0.0, "f_min": -12.33, "f_max": 12.99},
        {"motor_time_constant": 0.0, "f_min": -2.0, "f_max": 2.0},
        {"motor_time_constant": 0.0, "f_min": -1.0, "f_max": 1.0},
        # Allocation 2 (Interface v3), saturated: every channel trades against every other;
        # on the tilted hexa the lateral force (body_force) too.
        {"motor_time_constant": 0.0, "allocation": 2},
        {"motor_time_constant": 0.0, "allocation": 2, "layout": 3, "tilt": 0.4},
        # An 8-rotor custom layout (f_rotor[5..8] move with the inputs): the quad X's rotors
        # and four more near the body axes (off them: each rotor then moves with every input), wide limits so that no rotor sits on one.
        {"motor_time_constant": 0.0, "allocation": 2, "layout": 4, "rotor_count": 8, "f_min": -1e3, "f_max": 1e3,
         "rotor_position[5,1]": 0.3, "rotor_position[6,2]": 0.3, "rotor_position[7,1]": -0.3, "rotor_position[7,2]": 0.1,
         "rotor_position[8,1]": 0.1, "rotor_position[8,2]": -0.3,
         **{f"rotor_axis[{i},3]": -1.0 for i in range(5, 9)},
         **{f"rotor_spin[{i}]": (-1.0) ** i for i in range(5, 9)}},
    ],
}

ROLL, PITCH, YAW = 0.3, -0.4, 0.8


def rotation() -> dict[str, float]:
    """R of ZYX Euler angles: a generic proper rotation."""
    cr, sr, cp, sp, cy, sy = (math.cos(ROLL), math.sin(ROLL), math.cos(PITCH), math.sin(PITCH),
                              math.cos(YAW), math.sin(YAW))
    rows = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]
    return {f"R[{i + 1},{j + 1}]": rows[i][j] for i in range(3) for j in range(3)}


def operating_point(inputs: list[str]) -> dict[str, float]:
    r = rotation()
    return {name: r[name] if name in r else 0.9 * math.sin(7.3 * (k + 1)) for k, name in enumerate(inputs)}


def declared(fmu) -> set[tuple[str, str]]:
    # The input dependencies: those this check perturbs. Under Model Exchange the plant's
    # outputs also list continuous states, checked by tests/test_model_exchange.py.
    return {(unknown.variable.name, dependency.name)
            for unknown in fmu.md.outputs for dependency in (unknown.dependencies or [])
            if dependency.causality == "input"}


def measured(fmu, new_instance, parameters: dict) -> set[tuple[str, str]]:
    inputs = [v.name for v in fmu.select(causality="input")]
    outputs = [v.name for v in fmu.select(causality="output") if v.type == "Real"]
    flags = [v.name for v in fmu.select(causality="output") if v.type in ("Boolean", "Integer")]
    instance = new_instance(fmu)
    assert instance.setup_experiment() == OK
    for name, value in parameters.items():
        if fmu.variables[name].type == "Integer":
            assert instance.set_integer([name], [value]) == OK
        else:
            assert instance.set_real([name], [value]) == OK
    assert instance.enter_initialization_mode() == OK
    assert instance.exit_initialization_mode() in (OK, WARNING), instance.log.dump()
    assert instance.do_step(0.0, 0.37) == OK  # a time at which sin(omega t) terms are generic
    point = operating_point(inputs)
    if inputs:
        assert instance.set_real(list(point), list(point.values())) == OK
    before = instance.real(outputs)
    assert all(math.isfinite(x) for x in before)
    flags_before = discrete(instance, flags)
    pairs = set()
    for name in inputs:
        assert instance.set_real([name], [point[name] + 0.1]) == OK
        after = instance.real(outputs)
        flags_after = discrete(instance, flags)
        assert instance.set_real([name], [point[name]]) == OK
        pairs |= {(output, name) for output, x, y in zip(outputs, before, after) if x != y}
        pairs |= {(flag, name) for flag, x, y in zip(flags, flags_before, flags_after) if x != y}
    return pairs


def discrete(instance, names: list[str]) -> list:
    """The Boolean and Integer outputs `names`, in order."""
    values = []
    for name in names:
        read = instance.get_integer if instance.fmu.variables[name].type == "Integer" else instance.get_boolean
        status, (value,) = read([name])
        assert status == OK, instance.log.dump()
        values.append(value)
    return values


@pytest.mark.parametrize("name", sorted(PARAMETER_SETS))
def test_model_structure_is_true_for_every_parameter_set(fmu_cache, new_instance, name):
    fmu = fmu_cache.get(name)
    declaration = declared(fmu)
    seen = set()
    for parameters in PARAMETER_SETS[name]:
        pairs = measured(fmu, new_instance, parameters)
        undeclared = pairs - declaration
        assert not undeclared, f"{name} {parameters}: outputs change with undeclared inputs {sorted(undeclared)}"
        seen |= pairs
    never_seen = declaration - seen
    assert not never_seen, f"{name}: declared dependencies never seen {sorted(never_seen)}"
