"""QuadrotorTool as FMI 3.0 Model Exchange (dist/fmi3/QuadrotorTool.fmu carries <CoSimulation>
and <ModelExchange>): the modelDescription's states, derivatives and event indicator; FMPy's
CVode on the FMI 3.0 ME plant against the CS plant and against the FMI 2.0 ME plant; the
invariants; fmi3GetDirectionalDerivative against central differences; the escape as a state
event; and the FMI 3.0 ME state machine's refusals."""

from __future__ import annotations

from ctypes import byref, c_bool, c_double, c_size_t
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from lxml import etree

from fmi2_harness import DRIVEN_INPUTS, DRIVEN_START, ERROR, OK
from fmi3_harness import ExtractedFmu3, Instance3
from test_model_exchange import ESCAPE, TOLERANCE, check_against_central_differences, me_run, random_point

STATES = ("x", "v", "q", "w")
DERIVATIVES = tuple(f"der({s})" for s in STATES)
INPUTS = ("lambda", "tau", "f_e", "tau_e")
REAL_OUTPUTS = ("x", "v", "w", "R", "y", "y_dot", "roll", "pitch", "yaw")
NX = 13


@pytest.fixture(scope="module")
def plant3(tmp_path_factory) -> ExtractedFmu3:
    return ExtractedFmu3.load("QuadrotorTool", tmp_path_factory.mktemp("plant-fmi3"))


@pytest.fixture
def instances():
    made: list[Instance3] = []

    def make(fmu: ExtractedFmu3, **kwargs) -> Instance3:
        made.append(Instance3(fmu, **kwargs))
        return made[-1]

    yield make
    for instance in made:
        instance.free()


def fmi3_start(fmu: ExtractedFmu3, fmi2_values: dict) -> dict:
    """FMI 2.0 element start values (`J[1,2]`, `tau[3]`) as FMI 3.0 arrays: the declared
    start of the array with the given elements replaced (row-major, 1-based)."""
    out: dict = {}
    for name, value in fmi2_values.items():
        base, _, index = name.partition("[")
        if not index:
            out[base] = value
            continue
        if base not in out:
            out[base] = [float(s) for s in fmu.variables[base].start.split()]
        indices = [int(i) - 1 for i in index.rstrip("]").split(",")]
        flat = indices[0] * 3 + indices[1] if len(indices) == 2 else indices[0]
        out[base][flat] = value
    return out


def columns(result, names):
    """The result's arrays `names` side by side, one row per time: (n, total elements)."""
    return np.hstack([np.asarray(result[n]).reshape(len(result), -1) for n in names])


def me3_run(plant3, start_values, stop_time, output, **options):
    return simulate_fmu(plant3.unzipdir, fmi_type="ModelExchange", solver="CVode",
                        relative_tolerance=TOLERANCE, start_values=start_values,
                        stop_time=stop_time, output_interval=1e-3, output=output, **options)


class MeInstance3:
    """An FMI 3.0 ME instance of the plant, initialized and in ContinuousTimeMode."""

    def __init__(self, instance: Instance3, start: dict | None = None):
        self.i = instance
        assert instance.instance, instance.dump()
        assert instance.enter_initialization_mode() == OK, instance.dump()
        for name, value in (start or {}).items():
            values = value if isinstance(value, list) else [value]
            assert instance.set_float64([name], values) == OK, instance.dump()
        assert instance.exit_initialization_mode() == OK, instance.dump()
        assert not self.update_discrete_states()[1], "no escape at the start"
        assert instance.call("fmi3EnterContinuousTimeMode") == OK, instance.dump()

    def update_discrete_states(self) -> tuple[int, bool]:
        flags = [c_bool() for _ in range(5)]
        next_time = c_double()
        status = self.i.call("fmi3UpdateDiscreteStates", *(byref(f) for f in flags), byref(next_time))
        return status, flags[1].value

    def vector(self, function: str, n: int = NX) -> tuple[int, np.ndarray]:
        out = (c_double * max(n, 1))()
        return self.i.call(function, out, n), np.array(out[:n])

    def set_states(self, x) -> int:
        return self.i.call("fmi3SetContinuousStates", (c_double * len(x))(*x), len(x))

    def directional_derivative(self, unknowns, knowns, seed, n_sensitivity=None) -> tuple[int, np.ndarray]:
        return directional_derivative(self.i, unknowns, knowns, seed, n_sensitivity)


def directional_derivative(instance: Instance3, unknowns, knowns, seed, n_sensitivity=None):
    """fmi3GetDirectionalDerivative on an ME or CS instance: the status and the sensitivity."""
    n = instance.count(unknowns) if n_sensitivity is None else n_sensitivity
    out = (c_double * max(n, 1))()
    status = instance.call("fmi3GetDirectionalDerivative", instance.vrs(unknowns), len(unknowns),
                           instance.vrs(knowns), len(knowns), (c_double * len(seed))(*seed), len(seed), out, n)
    return status, np.array(out[:n])


# -- modelDescription ----------------------------------------------------------------------

def test_the_fmi3_plant_declares_13_states_their_derivatives_and_the_escape_indicator(plant3):
    md = plant3.md
    assert md.modelExchange is not None and md.modelExchange.modelIdentifier == "QuadrotorTool"
    # Read from the XML: FMPy 0.3.32 looks for FMI 2.0's singular providesDirectionalDerivative.
    root = etree.parse(str(Path(plant3.unzipdir, "modelDescription.xml"))).getroot()
    for interface in ("ModelExchange", "CoSimulation"):
        element = root.find(interface)
        assert element.get("providesDirectionalDerivatives") == "true"
        assert element.get("providesAdjointDerivatives") == "false"
    assert [d.variable.name for d in md.derivatives] == list(DERIVATIVES)
    assert [d.variable.derivative.name for d in md.derivatives] == list(STATES)
    assert sum(plant3.size(s) for s in STATES) == NX
    deps = {d.variable.name: {v.name for v in d.dependencies} for d in md.derivatives}
    # (1), (2), (4) and q̇ = ½ q ⊗ (0, w), array by array (no per-element dependencies).
    assert deps == {"der(x)": {"v"}, "der(v)": {"q", "lambda", "f_e", "body_force"}, "der(q)": {"q", "w"},
                    "der(w)": {"q", "w", "tau", "f_e", "tau_e"}}
    assert [(e.variable.name, [v.name for v in e.dependencies]) for e in md.eventIndicators] == \
        [("escape_indicator", ["w"])]


# -- ME against CS and against FMI 2.0 ME; the invariants --------------------------------

def test_fmi3_me_under_cvode_matches_fmi3_cs_and_gives_the_fmi2_me_results(plant, plant3):
    names = ("x", "y", "w", "R")
    start = fmi3_start(plant3, {**DRIVEN_START, **DRIVEN_INPUTS})
    me = me3_run(plant3, start, 2.0, output=names)
    cs = simulate_fmu(plant3.unzipdir, fmi_type="CoSimulation", start_values={**start, "max_internal_step": 1e-4},
                      stop_time=2.0, output_interval=1e-3, output=names)
    assert len(me) == len(cs) == 2001
    position = float(np.max(np.abs(columns(me, ("x", "y")) - columns(cs, ("x", "y")))))
    r = columns(me, ("R",)).reshape(-1, 3, 3)
    so3 = float(np.max(np.linalg.norm(np.swapaxes(r, 1, 2) @ r - np.eye(3), axis=(1, 2))))
    fmi2_names = [f"{n}[{i}]" for n in ("x", "y", "w") for i in (1, 2, 3)] + \
        [f"R[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]
    me2 = me_run(plant, {**DRIVEN_START, **DRIVEN_INPUTS}, 2.0, output=fmi2_names)
    fmi2_columns = np.stack([me2[n] for n in fmi2_names], axis=-1)
    print(f"FMI 3.0 ME (CVode, rtol 1e-10) vs FMI 3.0 CS (RK4, 0.1 ms) over 2 s: max |dx|, |dy| = {position:.2e} m; "
          f"||R^T R - I|| <= {so3:.1e}; FMI 3.0 ME vs FMI 2.0 ME: max difference "
          f"{np.max(np.abs(columns(me, names) - fmi2_columns)):.1e}")
    assert position <= 1e-6
    assert so3 <= 1e-8
    # The same right-hand side, nominals and event indicator under the same solver: bit for bit.
    assert np.array_equal(me["time"], me2["time"])
    assert np.array_equal(columns(me, names), fmi2_columns)


# -- directional derivatives --------------------------------------------------------------

def test_fmi3_directional_derivatives_match_central_differences_at_random_states(plant3, instances):
    rng = np.random.default_rng(2027)
    start = fmi3_start(plant3, {"J[1,2]": 0.001, "J[2,1]": 0.001, "J[3,3]": 0.05, "d[2]": 0.05})
    me = MeInstance3(instances(plant3, model_exchange=True), start)
    cs = instances(plant3, name="cs")
    assert cs.enter_initialization_mode() == OK and cs.exit_initialization_mode() == OK, cs.dump()
    unknowns = DERIVATIVES + REAL_OUTPUTS
    worst = 0.0
    for _ in range(4):
        x, inputs = random_point(rng)
        u = {"lambda": [inputs[0]], "tau": list(inputs[1:4]), "f_e": list(inputs[4:7]),
             "tau_e": list(inputs[7:10])}

        def evaluate(x, u):
            assert me.set_states(x) == OK
            for name, values in u.items():
                assert me.i.set_float64([name], values) == OK
            status, dx = me.vector("fmi3GetContinuousStateDerivatives")
            assert status == OK, me.i.dump()
            return np.concatenate([dx, me.i.float64(REAL_OUTPUTS)])

        offsets = {"x": 0, "v": 3, "q": 6, "w": 10}
        for known in STATES + INPUTS:
            for element in range(plant3.size(known)):
                evaluate(x, u)
                seed = np.zeros(plant3.size(known))
                seed[element] = 1.0
                status, exact = me.directional_derivative(unknowns, [known], seed)
                assert status == OK, me.i.dump()
                value = x[offsets[known] + element] if known in offsets else u[known][element]

                def shifted(delta):
                    xs, us = x.copy(), {k: list(v) for k, v in u.items()}
                    if known in offsets:
                        xs[offsets[known] + element] += delta
                    else:
                        us[known][element] += delta
                    return evaluate(xs, us)

                label = f"{known}[{element}]"
                worst = max(worst, check_against_central_differences(exact, shifted, value, label))
    print(f"fmi3GetDirectionalDerivative vs central differences, 4 random states x 23 known elements: "
          f"worst relative error {worst:.2e}")
    # A Co-Simulation instance gives the same exact derivatives (of its own state and inputs).
    me_start = MeInstance3(instances(plant3, model_exchange=True, name="me-start"))
    seed = [0.3, -1.0, 2.0]
    status, from_me = me_start.directional_derivative(["der(v)", "der(w)", "y"], ["w"], seed)
    assert status == OK
    status, from_cs = directional_derivative(cs, ["der(v)", "der(w)", "y"], ["w"], seed)
    assert status == OK, cs.dump()
    assert np.array_equal(from_cs, from_me)


def test_fmi3_directional_derivative_checks_its_array_lengths_and_refuses_the_adjoint(plant3, instances):
    me = MeInstance3(instances(plant3, model_exchange=True, logging_on=True))
    status, _ = me.directional_derivative(["der(w)"], ["w"], [1.0, 0.0])  # w has 3 elements
    assert status == ERROR
    me.i.expect("fmi3GetDirectionalDerivative", "nSeed = 2", "3 values")
    status, _ = me.directional_derivative(["der(w)", "y"], ["w"], [1.0, 0.0, 0.0], n_sensitivity=3)
    assert status == ERROR
    me.i.expect("fmi3GetDirectionalDerivative", "nSensitivity = 3", "6 values")
    status, _ = me.directional_derivative(["der(w)"], ["m"], [1.0])
    assert status == ERROR
    me.i.expect("fmi3GetDirectionalDerivative", "the known m", "the knowns are the continuous states")
    out = (c_double * 3)()
    status = me.i.call("fmi3GetAdjointDerivative", me.i.vrs(["der(w)"]), 1, me.i.vrs(["w"]), 1,
                       (c_double * 3)(1, 0, 0), 3, out, 3)
    assert status == ERROR
    me.i.expect("fmi3GetAdjointDerivative", "providesAdjointDerivatives=\"false\"")


# -- the escape as a state event ----------------------------------------------------------

def test_the_fmi3_escape_stops_the_me_run_within_1_ms_of_the_cs_escape(plant3, instances):
    start = fmi3_start(plant3, ESCAPE)
    cs = instances(plant3, name="cs-escape")
    assert cs.enter_initialization_mode() == OK
    for name, value in {**start, "max_internal_step": 1e-4}.items():
        assert cs.set_float64([name], value if isinstance(value, list) else [value]) == OK
    assert cs.exit_initialization_mode() == OK
    t = 0.0
    while True:
        status, terminate, last = cs.do_step(t, 1e-3)
        if status != OK:
            break
        t += 1e-3
    assert terminate
    me = me3_run(plant3, start, 2.0, output=["w", "diverged"], record_events=True)
    me_time = float(me["time"][-1])
    print(f"FMI 3.0 escape: CS lastSuccessfulTime {last:.6f} s, ME event at {me_time:.6f} s "
          f"(exact 50/70 = {50 / 70:.6f} s)")
    assert abs(me_time - last) <= 1e-3
    assert np.linalg.norm(me["w"][-1]) == pytest.approx(50.0, rel=1e-6)


def test_update_discrete_states_terminates_at_the_escape_and_keeps_the_state(plant3, instances):
    me = MeInstance3(instances(plant3, model_exchange=True))
    x = np.concatenate([[0, 0, -1, 0, 0, 0], [1, 0, 0, 0], [30.0, 40.0, 1e-3]])
    assert me.set_states(x) == OK
    status, z = me.vector("fmi3GetEventIndicators", 1)
    assert status == OK and z[0] < 0
    assert me.i.call("fmi3EnterEventMode") == OK
    status, terminate = me.update_discrete_states()
    assert status == OK and terminate
    assert me.i.get_boolean(["diverged"]) == (OK, [True])
    assert np.array_equal(me.vector("fmi3GetContinuousStates")[1], x)
    assert me.i.call("fmi3EnterContinuousTimeMode") == ERROR


# -- the FMI 3.0 ME state machine ---------------------------------------------------------

def test_fmi3_model_exchange_calls_are_refused_where_the_state_machine_forbids_them(plant3, instances):
    fresh = instances(plant3, model_exchange=True, logging_on=True, name="fresh")
    n = c_size_t()
    assert fresh.call("fmi3GetNumberOfContinuousStates", byref(n)) == OK and n.value == NX
    assert fresh.call("fmi3GetNumberOfEventIndicators", byref(n)) == OK and n.value == 1
    assert fresh.call("fmi3EnterContinuousTimeMode") == ERROR  # Instantiated, not EventMode
    fresh.expect("fmi3EnterContinuousTimeMode", "not allowed in state Instantiated", "EventMode")
    assert fresh.call("fmi3SetTime", 0.5) == ERROR
    fresh.expect("fmi3SetTime", "Instantiated")

    me = MeInstance3(instances(plant3, model_exchange=True, logging_on=True))
    status, x = me.vector("fmi3GetContinuousStates")
    assert status == OK
    assert me.vector("fmi3GetContinuousStateDerivatives", 12)[0] == ERROR
    me.i.expect("fmi3GetContinuousStateDerivatives", "nContinuousStates = 12", "13")
    assert me.vector("fmi3GetEventIndicators", 2)[0] == ERROR
    me.i.expect("fmi3GetEventIndicators", "nEventIndicators = 2")
    assert me.set_states(np.concatenate([x[:12], [np.nan]])) == ERROR
    me.i.expect("fmi3SetContinuousStates", "continuousStates[12] = NaN")
    enter, terminate = c_bool(), c_bool()
    assert me.i.call("fmi3CompletedIntegratorStep", True, byref(enter), byref(terminate)) == OK
    assert not enter.value and not terminate.value
    assert me.i.call("fmi3EnterEventMode") == OK
    assert me.set_states(x) == ERROR  # only in ContinuousTimeMode
    me.i.expect("fmi3SetContinuousStates", "not allowed in state EventMode", "ContinuousTimeMode")
    last = c_double()
    flags = [c_bool() for _ in range(3)]
    assert me.i.call("fmi3DoStep", 0.0, 1e-3, True, *(byref(f) for f in flags), byref(last)) == ERROR
    me.i.expect("fmi3DoStep", "not allowed in state EventMode")
    nulls = [None] * 6
    assert me.i.call("fmi3UpdateDiscreteStates", *nulls) == ERROR
    me.i.expect("fmi3UpdateDiscreteStates", "is NULL")
    # A saved ME state restores (fmi3GetFMUState etc. work for Model Exchange instances).
    status, handle = me.i.get_state()
    assert status == OK
    data = me.i.serialize(handle)
    assert me.i.call("fmi3EnterContinuousTimeMode") == OK and me.set_states(x * 1.01) == OK
    assert me.i.set_state(handle) == OK
    assert me.i.call("fmi3EnterContinuousTimeMode") == OK, "restored in EventMode"
    assert np.array_equal(me.vector("fmi3GetContinuousStates")[1], x)
    status, restored = me.i.deserialize(data)
    assert status == OK and me.i.set_state(restored) == OK
    assert me.i.call("fmi3FreeFMUState", byref(handle)) == OK
    assert me.i.call("fmi3FreeFMUState", byref(restored)) == OK

    # Co-Simulation instances: no continuous states, no Event Mode.
    cs = instances(plant3, name="cs", logging_on=True)
    assert cs.enter_initialization_mode() == OK and cs.exit_initialization_mode() == OK
    out = (c_double * NX)()
    assert cs.call("fmi3GetContinuousStateDerivatives", out, NX) == ERROR
    cs.expect("fmi3GetContinuousStateDerivatives", "Model Exchange", "fmi3InstantiateCoSimulation")
    assert cs.call("fmi3EnterEventMode") == ERROR
    cs.expect("fmi3EnterEventMode", "hasEventMode")


def test_a_co_simulation_only_fmu_refuses_fmi3_model_exchange(instances):
    import tempfile

    tracker = ExtractedFmu3.load("ToolTipTracker", Path(tempfile.mkdtemp()))
    assert tracker.md.modelExchange is None
    refused = instances(tracker, model_exchange=True, logging_on=True, name="me")
    assert not refused.instance
    refused.expect("fmi3InstantiateModelExchange", "Co-Simulation FMU only", "fmi3InstantiateCoSimulation")
    cs = instances(tracker, logging_on=True)
    n = c_size_t()
    assert cs.call("fmi3GetNumberOfContinuousStates", byref(n)) == ERROR
    cs.expect("fmi3GetNumberOfContinuousStates", "no <ModelExchange> element")
