"""The RotorMixer between controller and plant (issue #12).

With rotors that can do anything (f_min = -1000 N, f_max = 1000 N, T_m = 0) the mixer passes
the command through exactly, and a rotor scenario differs from its plain one only by the
engines' exchange: in a Jacobi master (libcosim, FMPy and Ecos all are one; test_engines.py)
every connection carries a value computed in the previous step, so the command that reaches
the plant through the mixer has one more hop, one more communication step, of delay. That
is checked exactly (the mixer's output at t_{n+1} is the controller's output at t_n, bit for
bit) and its effect on the motion is bounded: a first-order error in h that halves when h
is halved, and is small against the motion.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from fmi2_harness import OK, WARNING  # noqa: E402
from quadtool_scenarios import definition, engines, ssp  # noqa: E402

DIST = ROOT / "dist"
HORIZON = 2.0  # s: past the start transient, where the commands move fastest
IDEAL = {"f_min": -1e3, "f_max": 1e3, "motor_time_constant": 0.0}


def run(ssp_dir: Path, scenario: definition.Scenario, h: float) -> engines.Run:
    scenario = dataclasses.replace(scenario, id=f"{scenario.id}_h{h:g}", step_size=h)
    result = engines.run_libcosim(ssp.write_ssp(scenario, DIST, ssp_dir), HORIZON)
    assert result.status == "complete", result.message
    return result


@pytest.mark.parametrize("scenario_id", ["tracking", "jack_w1"])
def test_ideal_rotors_equal_the_plain_scenario_up_to_one_step_of_delay(ssp_dir, scenario_id):
    """jack_w1: the paper's λ < 0, which only these idealised rotors deliver."""
    plain = definition.scenario(scenario_id)
    ideal = definition.with_rotors(plain, id=f"{scenario_id}_ideal_rotors", **IDEAL)
    controller = definition.controller_of(plain)
    differences = []
    for h in (1e-3, 5e-4):
        a, b = run(ssp_dir, plain, h), run(ssp_dir, ideal, h)
        assert np.array_equal(a.steps, b.steps)
        # The delay, exactly: what the mixer hands on at t_{n+1} is the command of t_n.
        for name in ("lambda", "tau[1]", "tau[2]", "tau[3]"):
            assert np.array_equal(b[f"mixer.{name}"][1:], b[f"{controller}.{name}"][:-1]), name
        assert not b["mixer.give_up"].any()
        differences.append(max(float(np.max(np.linalg.norm(a.vector(n) - b.vector(n), axis=1)))
                               for n in ("plant.x", "plant.y")))
        motion = float(np.max(np.ptp(a.vector("plant.x"), axis=0)))
    ratio = differences[0] / differences[1]
    print(f"{scenario_id}: ideal rotors against plain, max |Δx|, |Δy| over {HORIZON:g} s: "
          f"{differences[0]:.2e} m at h = 1 ms, {differences[1]:.2e} m at 0.5 ms (ratio {ratio:.2f}); "
          f"x moves {motion:.3f} m")
    # One step of delay is an O(h) error: halving h halves it (ratio 2; measured 2.00 for
    # tracking, 2.12 for the jack's stiff start transient; allow 1.7..2.3, as for FMPy's
    # start-up kick in test_engines.py) ...
    assert 1.7 < ratio < 2.3, differences
    # ... and at h = 1 ms it is small against the motion: measured 0.1 % (tracking) and 3 %
    # (jack_w1, whose start transient drives the contact hardest); allow 5 %.
    assert differences[0] < 0.05 * motion, (differences, motion)


def test_rotor_scenarios_change_no_other_fmu():
    for scenario in definition.ROTOR_SCENARIOS:
        plain = definition.scenario(scenario.id.removesuffix("_rotors"))
        assert scenario.components[:-1] == plain.components
        assert scenario.component("mixer").values == definition.ROTORS
        rewired = set(scenario.connections) - set(plain.connections)
        assert {(c.start_element, c.end_element) for c in rewired} == {
            (definition.controller_of(plain), "mixer"), ("mixer", "plant")}


# -- the FMU on its own -----------------------------------------------------------------

def test_hover_start_and_the_exact_lag(fmu_cache, new_instance):
    """The rotors start at the allocation of the inputs (hover: m g / 4 each) and follow a
    step of the command by f_c + (f - f_c) e^(-h/T_m) over any step."""
    fmu = fmu_cache.get("RotorMixer")
    rotors = [f"f_rotor[{i}]" for i in (1, 2, 3, 4)]
    instance = new_instance(fmu)
    instance.initialize({"lambda_d": 9.81})
    assert instance.real(rotors) == [9.81 / 4] * 4
    assert instance.real(["lambda", "tau[1]", "tau[2]", "tau[3]"]) == [9.81, 0.0, 0.0, 0.0]
    assert instance.set_real(["lambda_d"], [16.0]) == OK
    assert instance.real(rotors) == [9.81 / 4] * 4  # a state: no feedthrough with T_m > 0
    assert instance.get_boolean(["saturated"]) == (OK, [False])
    t = 0.0
    for h in (1e-3, 7e-3, 0.05):
        before = instance.real(rotors)
        assert instance.do_step(t, h) == OK
        t += h
        expected = [4.0 + (f - 4.0) * math.exp(-h / 0.02) for f in before]
        assert instance.real(rotors) == pytest.approx(expected, rel=1e-15, abs=0.0)
    assert instance.get_integer(["give_up"]) == (OK, [0])
    assert instance.set_real(["lambda_d"], [30.0]) == OK  # more than 4 f_max = 24 N
    assert instance.get_boolean(["saturated"]) == (OK, [True])
    assert instance.get_integer(["give_up"]) == (OK, [3])


def test_reversible_rotors_are_accepted_with_a_warning(fmu_cache, new_instance):
    fmu = fmu_cache.get("RotorMixer")
    instance = new_instance(fmu)
    assert instance.setup_experiment() == OK
    assert instance.set_real(["f_min"], [-1.0]) == OK
    assert instance.enter_initialization_mode() == OK
    assert instance.exit_initialization_mode() == WARNING
    instance.log.expect("logStatusWarning", "f_min = -1 < 0")
