"""RotorMixer's allocation 2 (Interface v3, issue 20): bounded weighted least squares over
v = (lambda, tau1, tau2, tau3, F1, F2), solved by the FMU's active-set method, against an
independent solver of the same problem (scipy.optimize.lsq_linear, BVLS), with the
geometry of each layout computed here by hand from its definition, not read from the FMU.

Each command is set on dist/RotorMixer.fmu with motor_time_constant = 0, so the outputs are
the allocation of the current inputs (f_rotor, lambda, tau, body_force, unallocated).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from fmi2_harness import ERROR, OK

MIXER = "RotorMixer"
REGULARIZATION = 1e-15  # rotor_mixer::REGULARIZATION: eps of eps |f - f_0|^2
ARM, YAW_COEFFICIENT, F_MAX = 0.2, 0.016, 6.0
WEIGHTS = np.array([100.0, 1000.0, 1000.0, 1.0, 100.0, 100.0])  # the defaults
COMMANDS = 1000
# A custom layout: an octo whose axes tilt radially, outwards and inwards in turn, with
# rotor 8 off the plane (lateral force from the tilts; 8 rotors for 6 channels, redundant).
CUSTOM_POSITIONS = [(0.25 * math.cos(math.radians(22.5 + 45 * i)), 0.25 * math.sin(math.radians(22.5 + 45 * i)),
                     -0.05 if i == 7 else 0.0) for i in range(8)]
CUSTOM_AXES = [(0.15 * (-1) ** i * math.cos(math.radians(22.5 + 45 * i)),
                0.15 * (-1) ** i * math.sin(math.radians(22.5 + 45 * i)), -1.0) for i in range(8)]
CUSTOM_SPINS = [1, -1, 1, -1, 1, -1, 1, -1]


def ring(count: int, first: float, tilt: float):
    """Rotor i at psi_i = first + 360/count (i - 1) deg, spins +1, -1, ...; each axis -D
    turned about its arm by s_i tilt: a = (-sin psi sin alpha, cos psi sin alpha, -cos alpha)."""
    rotors = []
    for i in range(count):
        psi = math.radians(first + 360.0 / count * i)
        spin = 1.0 if i % 2 == 0 else -1.0
        alpha = spin * tilt
        position = np.array([ARM * math.cos(psi), ARM * math.sin(psi), 0.0])
        axis = np.array([-math.sin(psi) * math.sin(alpha), math.cos(psi) * math.sin(alpha), -math.cos(alpha)])
        rotors.append((position, axis, spin))
    return rotors


def effectiveness(rotors) -> np.ndarray:
    """B: column i = (-a3, p x a - s c a, a1, a2) of rotor i."""
    columns = []
    for position, axis, spin in rotors:
        torque = np.cross(position, axis) - spin * YAW_COEFFICIENT * axis
        columns.append([-axis[2], *torque, axis[0], axis[1]])
    return np.array(columns).T


LAYOUTS = {
    "quad_x": ({"layout": 1}, ring(4, 45.0, 0.0)),
    "hexa_x": ({"layout": 2}, ring(6, 30.0, 0.0)),
    "tilted_hexa_25": ({"layout": 3, "tilt": math.radians(25.0)}, ring(6, 30.0, math.radians(25.0))),
    "custom_octo": (
        {"layout": 4, "rotor_count": 8,
         **{f"rotor_position[{i + 1},{k + 1}]": p[k] for i, p in enumerate(CUSTOM_POSITIONS) for k in range(3)},
         **{f"rotor_axis[{i + 1},{k + 1}]": a[k] for i, a in enumerate(CUSTOM_AXES) for k in range(3)},
         **{f"rotor_spin[{i + 1}]": s for i, s in enumerate(CUSTOM_SPINS)}},
        [(np.array(p), np.array(a) / np.linalg.norm(a), float(s))
         for p, a, s in zip(CUSTOM_POSITIONS, CUSTOM_AXES, CUSTOM_SPINS)],
    ),
}


def mixer(fmu_cache, new_instance, values: dict):
    fmu = fmu_cache.get(MIXER)
    instance = new_instance(fmu)
    assert instance.setup_experiment() == OK
    assert instance.enter_initialization_mode() == OK
    values = {"allocation": 2, "motor_time_constant": 0.0, **values}
    for name, value in values.items():
        if fmu.variables[name].type == "Integer":
            assert instance.set_integer([name], [int(value)]) == OK, name
        else:
            assert instance.set_real([name], [float(value)]) == OK, name
    return fmu, instance


OUTPUTS = ([f"f_rotor[{i}]" for i in range(1, 9)] + ["lambda", "tau[1]", "tau[2]", "tau[3]"]
           + [f"body_force[{i}]" for i in range(1, 4)] + [f"unallocated[{i}]" for i in range(1, 5)])


def allocate(instance, thrust: float, torque) -> dict:
    assert instance.set_real(["lambda_d", "tau_d[1]", "tau_d[2]", "tau_d[3]"], [thrust, *torque]) == OK
    values = dict(zip(OUTPUTS, instance.real(OUTPUTS)))
    status, [saturated] = instance.get_boolean(["saturated"])
    assert status == OK
    values["saturated"] = saturated
    return values


def reference(b: np.ndarray, thrust: float, torque) -> np.ndarray:
    """scipy's minimiser of |W (B f - v_d)|^2 + eps |f - f_0|^2 over 0 <= f <= f_max."""
    n = b.shape[1]
    v_d = np.array([thrust, *torque, 0.0, 0.0])
    f0 = np.full(n, min(max(thrust / b[0].sum(), 0.0), F_MAX))
    a = np.vstack([WEIGHTS[:, None] * b, math.sqrt(REGULARIZATION) * np.eye(n)])
    rhs = np.concatenate([WEIGHTS * v_d, math.sqrt(REGULARIZATION) * f0])
    result = lsq_linear(a, rhs, bounds=(np.zeros(n), np.full(n, F_MAX)), method="bvls", tol=1e-15,
                        max_iter=1000)
    assert result.status > 0, result.message
    return result.x


def cost(b, f, thrust, torque):
    v_d = np.array([thrust, *torque, 0.0, 0.0])
    n = b.shape[1]
    f0 = np.full(n, min(max(thrust / b[0].sum(), 0.0), F_MAX))
    return float(np.sum((WEIGHTS * (b @ f - v_d)) ** 2) + REGULARIZATION * np.sum((f - f0) ** 2))


def commands(rng: np.random.Generator, b: np.ndarray):
    """Half near hover with small torques (mostly inside the limits), half anywhere (mostly
    saturated): thrust up to 1.3 times what the rotors give, torques to 3 N m and 0.6 N m."""
    n = b.shape[1]
    for k in range(COMMANDS):
        if k % 2 == 0:
            yield rng.uniform(0.3, 0.7) * n * F_MAX * b[0].mean(), rng.uniform(-1, 1, 3) * [0.3, 0.3, 0.03]
        else:
            yield rng.uniform(-2.0, 1.3 * n * F_MAX), rng.uniform(-1, 1, 3) * [3.0, 3.0, 0.6]


@pytest.mark.parametrize("name", list(LAYOUTS))
def test_optimum_matches_scipy_and_is_exact_inside_the_limits(fmu_cache, new_instance, name):
    values, rotors = LAYOUTS[name]
    b = effectiveness(rotors)
    n = b.shape[1]
    _, instance = mixer(fmu_cache, new_instance, values)
    assert instance.exit_initialization_mode() == OK
    rng = np.random.default_rng(20)
    # Where B has full column rank (quad X, tilted hexa) the minimiser is well conditioned and
    # f itself is compared. The hexa X (6 rotors, 4 channels) and the octo (8 rotors, 6
    # channels) have redundant directions fixed by eps alone (1e-15): there the cost and the
    # weighted wrench W B f, which are unique to round-off, are compared.
    full_rank = np.linalg.matrix_rank(b) == n
    worst = {"f": 0.0, "cost": 0.0, "wrench": 0.0, "exact": 0.0}
    counts = {"saturated": 0, "inside": 0}
    for thrust, torque in commands(rng, b):
        out = allocate(instance, thrust, torque)
        f = np.array([out[f"f_rotor[{i}]"] for i in range(1, 9)])
        assert np.all(f[n:] == 0.0)
        f = f[:n]
        assert np.all((f >= 0.0) & (f <= F_MAX))
        expected = reference(b, thrust, torque)
        scale = max(1.0, cost(b, expected, thrust, torque))
        worst["cost"] = max(worst["cost"], abs(cost(b, f, thrust, torque) - cost(b, expected, thrust, torque)) / scale)
        worst["wrench"] = max(worst["wrench"], float(np.max(np.abs(WEIGHTS * (b @ (f - expected))))) / math.sqrt(scale))
        if full_rank:
            worst["f"] = max(worst["f"], float(np.max(np.abs(f - expected))))
        # What the FMU reports is what these thrusts deliver by the hand-made B.
        delivered = b @ f
        reported = [out["lambda"], out["tau[1]"], out["tau[2]"], out["tau[3]"], out["body_force[1]"], out["body_force[2]"]]
        assert np.max(np.abs(delivered - reported)) <= 1e-12
        assert out["body_force[3]"] == 0.0
        unallocated = np.array([thrust, *torque]) - delivered[:4]
        assert np.max(np.abs(unallocated - [out[f"unallocated[{i}]"] for i in range(1, 5)])) <= 1e-12
        inside = np.all((f > 1e-9) & (f < F_MAX - 1e-9))
        if inside:
            counts["inside"] += 1
            # Every channel, the lateral force too (commanded 0).
            error = float(np.max(np.abs(delivered - np.array([thrust, *torque, 0.0, 0.0]))))
            worst["exact"] = max(worst["exact"], error)
            assert error <= 1e-12, (thrust, torque, error)
            assert not out["saturated"]
        elif out["saturated"]:
            counts["saturated"] += 1
    print(f"{name}: {counts['inside']} inside the limits, {counts['saturated']} saturated of {COMMANDS}; "
          f"worst |f - scipy| {worst['f']:.1e} N, relative cost {worst['cost']:.1e}, "
          f"weighted wrench {worst['wrench']:.1e}, |B f - v_d| inside {worst['exact']:.1e}")
    assert counts["inside"] >= 200 and counts["saturated"] >= 200, counts
    assert worst["cost"] <= 1e-9 and worst["wrench"] <= 1e-9
    assert worst["f"] <= 1e-9


def test_the_low_weight_channel_is_given_up_first(fmu_cache, new_instance):
    """Quad X at hover asked for a roll torque and a yaw torque that it can give one at a
    time but not together: with the default weights (roll/pitch 1000, thrust 100, yaw 1) the
    yaw is given up and roll, pitch and thrust are kept; with the yaw weighted above roll and
    pitch (1e4), the roll gives way and the yaw is kept."""
    thrust, torque = 9.81, [1.2, 0.0, 0.12]
    _, default = mixer(fmu_cache, new_instance, {"layout": 1})
    assert default.exit_initialization_mode() == OK
    out = allocate(default, thrust, torque)
    gave_up = np.abs([out[f"unallocated[{i}]"] for i in range(1, 5)])
    assert out["saturated"]
    assert gave_up[3] > 0.01, gave_up
    assert np.max(gave_up[:3]) < 1e-3 * gave_up[3], gave_up
    _, yaw_first = mixer(fmu_cache, new_instance, {"layout": 1, "weight_yaw": 1e4})
    assert yaw_first.exit_initialization_mode() == OK
    out = allocate(yaw_first, thrust, torque)
    swapped = np.abs([out[f"unallocated[{i}]"] for i in range(1, 5)])
    assert swapped[1] > 0.01 and swapped[3] < 0.1 * swapped[1], swapped
    print(f"given up (lambda, tau) at hover with tau_d = {torque}: default weights {gave_up}, "
          f"weight_yaw 1e4 {swapped}")


@pytest.mark.parametrize("tilt", [15.0, 25.0, 35.0])
def test_tilted_hexa_delivers_no_lateral_force_when_it_can(fmu_cache, new_instance, tilt):
    """Inside the limits the tilted hexa (6 rotors, 6 channels) delivers exactly the command
    with F1 = F2 = 0 -- including a yaw torque ten times what the quad X's drag gives."""
    _, instance = mixer(fmu_cache, new_instance, {"layout": 3, "tilt": math.radians(tilt)})
    assert instance.exit_initialization_mode() == OK
    rng = np.random.default_rng(int(tilt))
    delivered = 0
    for _ in range(200):
        torque = rng.uniform(-1, 1, 3) * [0.3, 0.3, 1.5]
        out = allocate(instance, 9.81 + rng.uniform(-2, 2), torque)
        f = np.array([out[f"f_rotor[{i}]"] for i in range(1, 7)])
        if np.all((f > 0.0) & (f < F_MAX)):
            delivered += 1
            assert abs(out["body_force[1]"]) <= 1e-12 and abs(out["body_force[2]"]) <= 1e-12, out
            assert max(abs(out[f"unallocated[{i}]"]) for i in range(1, 5)) <= 1e-12
    print(f"tilt {tilt} deg: {delivered} of 200 commands (yaw to 1.5 N m) inside the limits, no lateral force")
    assert delivered >= 50


@pytest.mark.parametrize(
    "values, parameter, phrase",
    [
        ({"layout": 4, "rotor_count": 9}, "rotor_count", "rotor_count"),
        ({"layout": 4, "rotor_axis[3,3]": 0.0}, "rotor_axis", "rotor 3"),
        ({"layout": 4, "rotor_count": 2}, "rotor_axis", "rank 2 of 3"),
        ({"layout": 4, **{f"rotor_position[{i},{k}]": 0.0 for i in range(1, 5) for k in (1, 2)}},
         "rotor_axis", "rank 1 of 3"),
        ({"layout": 2, "allocation": 1}, "allocation", "allocation = 2"),
        ({"layout": 3, "tilt": 1.6}, "tilt", "pi/2"),
    ],
)
def test_bad_geometry_is_refused_at_initialization(fmu_cache, new_instance, values, parameter, phrase):
    fmu = fmu_cache.get(MIXER)
    instance = new_instance(fmu)
    assert instance.setup_experiment() == OK
    assert instance.enter_initialization_mode() == OK
    values = {"allocation": 2, **values}
    for name, value in values.items():
        if fmu.variables[name].type == "Integer":
            status = instance.set_integer([name], [int(value)])
        else:
            status = instance.set_real([name], [float(value)])
        if status == ERROR:  # outside the declared range: refused where it is set
            instance.log.expect("logStatusError", name)
            return
    assert instance.exit_initialization_mode() == ERROR
    instance.log.expect("logStatusError", "fmi2ExitInitializationMode", f"parameter {parameter}", phrase)
