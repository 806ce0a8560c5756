"""QuadrotorTool as FMI 2.0 Model Exchange, through FMPy: the same dist/QuadrotorTool.fmu
carries <CoSimulation> and <ModelExchange>. ME integrated by FMPy's CVode against the CS
plant's RK4; the invariants of hover, free fall and torque-free tumbling; the exact
directional derivatives against central differences; the escape as a state event; and the
ME state machine's refusals."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model

from fmi2_harness import LogCapture, DISCARD, DRIVEN_INPUTS, DRIVEN_START, LAST_SUCCESSFUL_TIME, OK, VEC, Y_DOT, R, V, W, X, Y

G = 9.81
MASS = 1.0
Q = [f"q[{i}]" for i in (1, 2, 3, 4)]
STATES = X + V + Q + W
DERIVATIVES = [f"der({s})" for s in STATES]
INPUTS = ["lambda"] + [f"{n}[{i}]" for n in ("tau", "f_e", "tau_e", "body_force") for i in VEC]
REAL_OUTPUTS = X + V + W + R + Y + Y_DOT + ["roll", "pitch", "yaw"]

TOLERANCE = 1e-10  # CVode's relative tolerance in every ME run here

DRIVEN = {**DRIVEN_START, **DRIVEN_INPUTS}  # every term of (1), (2), (4), from the start


def me_run(plant, start_values, stop_time, output=None, relative_tolerance=TOLERANCE, **options):
    return simulate_fmu(plant.unzipdir, fmi_type="ModelExchange", solver="CVode",
                        relative_tolerance=relative_tolerance, start_values=start_values,
                        stop_time=stop_time, output_interval=1e-3, output=output, **options)


def cs_run(plant, start_values, stop_time, output=None):
    return simulate_fmu(plant.unzipdir, fmi_type="CoSimulation",
                        start_values={**start_values, "max_internal_step": 1e-4},
                        stop_time=stop_time, output_interval=1e-3, output=output)


def matrices(result, names=R):
    return np.stack([result[n] for n in names], axis=-1).reshape(-1, 3, 3)


def orthonormality(result) -> float:
    r = matrices(result)
    return float(np.max(np.linalg.norm(np.swapaxes(r, 1, 2) @ r - np.eye(3), axis=(1, 2))))


class MeInstance:
    """An FMPy FMU2Model of the plant, initialized and in ContinuousTimeMode (or left in
    InitializationMode), its log lines captured."""

    def __init__(self, plant, start_values=None, name="me", initialize=True):
        self.plant = plant
        self.model = FMU2Model(guid=plant.guid, unzipDirectory=plant.unzipdir,
                               modelIdentifier=plant.md.modelExchange.modelIdentifier,
                               instanceName=name)
        self.log = LogCapture()
        self.callbacks = self.log.callbacks()
        self.model.instantiate(callbacks=self.callbacks)
        self.model.setupExperiment(startTime=0.0)
        if start_values:
            self.set(start_values)
        self.model.enterInitializationMode()
        if initialize:
            self.initialize()

    def initialize(self):
        self.model.exitInitializationMode()
        info = self.model.newDiscreteStates()
        assert not info[1], "no escape at the start"
        self.model.enterContinuousTimeMode()

    def vrs(self, names):
        return [self.plant.vr(n) for n in names]

    def set(self, values: dict):
        self.model.setReal(self.vrs(values), list(values.values()))

    def get(self, names):
        return np.array(self.model.getReal(self.vrs(names)))

    def vector(self, function, n=13):
        out = (np.ctypeslib.ctypes.c_double * n)()
        getattr(self.model, function)(out, n)
        return np.array(out[:])

    def set_states(self, x):
        array = (np.ctypeslib.ctypes.c_double * len(x))(*x)
        self.model.setContinuousStates(array, len(x))

    def free(self):
        self.model.terminate()
        self.model.freeInstance()


@pytest.fixture
def me_instance(plant):
    made = []

    def make(start_values=None, name="me", initialize=True):
        made.append(MeInstance(plant, start_values, name, initialize))
        return made[-1]

    yield make
    for instance in made:
        instance.free()


# -- modelDescription ----------------------------------------------------------------------

def test_one_fmu_carries_both_interfaces_with_13_states_and_one_event_indicator(plant):
    md = plant.md
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "QuadrotorTool"
    assert md.modelExchange.providesDirectionalDerivative
    assert md.coSimulation.providesDirectionalDerivative
    assert md.numberOfContinuousStates == 13 and md.numberOfEventIndicators == 1
    # The state vector: x, v, q, w, each state's derivative named der(<state>).
    assert [d.variable.derivative.name for d in md.derivatives] == STATES
    assert [d.variable.name for d in md.derivatives] == DERIVATIVES


def test_derivative_dependencies_are_those_of_the_equations(plant):
    deps = {d.variable.name: {v.name for v in d.dependencies} for d in plant.md.derivatives}
    for i in VEC:
        assert deps[f"der(x[{i}])"] == {f"v[{i}]"}
        # (1) with the body force of tilted rotors (Interface v3): R body_force mixes its elements.
        assert deps[f"der(v[{i}])"] == set(Q) | {"lambda", f"f_e[{i}]"} | {f"body_force[{j}]" for j in VEC}
        assert deps[f"der(w[{i}])"] == set(Q + W + INPUTS) - {"lambda"} - {f"body_force[{j}]" for j in VEC}
    for k, name in enumerate(Q):
        # q̇ = ½ q ⊗ (0, w): element k does not involve q_k.
        assert deps[f"der({name})"] == (set(Q) - {name}) | set(W)


# -- ME against CS, and the invariants ---------------------------------------------------

def test_model_exchange_under_cvode_matches_co_simulation_over_2_s(plant):
    names = X + Y + W + R
    me = me_run(plant, DRIVEN, 2.0, output=names)
    cs = cs_run(plant, DRIVEN, 2.0, output=names)
    assert len(me) == len(cs) == 2001
    assert np.allclose(me["time"], cs["time"], rtol=0, atol=1e-12)
    position = max(np.max(np.abs(me[n] - cs[n])) for n in X + Y)
    rate = max(np.max(np.abs(me[n] - cs[n])) for n in W)
    print(f"ME (CVode, rtol 1e-10) vs CS (RK4, 0.1 ms) over 2 s: max |dx|, |dy| = {position:.2e} m, "
          f"max |dw| = {rate:.2e} rad/s; ME ||R^T R - I|| <= {orthonormality(me):.1e}")
    assert position <= 1e-6
    assert orthonormality(me) <= 1e-8


def test_hover_stays_put(plant):
    result = me_run(plant, {"lambda": MASS * G}, 2.0, output=X + V + W)
    for name, start in zip(X + V + W, (0, 0, -1) + (0,) * 6):
        # Level and at rest with λ = m g every derivative is 0 in floating point.
        assert np.max(np.abs(result[name] - start)) <= 1e-12, name


def test_free_fall_follows_the_parabola_to_the_solver_tolerance(plant):
    result = me_run(plant, {}, 2.0, output=X + ["v[3]"])
    t = result["time"]
    error = np.max(np.abs(result["x[3]"] - (-1.0 + 0.5 * G * t**2)))
    print(f"ME free fall over 2 s: max |x3 - exact| = {error:.2e} m")
    # x3 reaches 18.6 m: 1e-8 m is 50 times CVode's relative tolerance of it.
    assert error <= 1e-8
    assert np.all(result["x[1]"] == 0.0) and np.all(result["x[2]"] == 0.0)


def _tumbling_drift(plant, start, inertia, tolerance):
    """Energy, |Jw| and R J w drifts (relative) of 10 s of torque-free tumbling."""
    result = me_run(plant, start, 10.0, output=W + R, relative_tolerance=tolerance)
    w = np.stack([result[n] for n in W], axis=-1)
    jw = w @ inertia.T
    energy = 0.5 * np.einsum("ij,ij->i", w, jw)
    momentum = np.linalg.norm(jw, axis=1)
    inertial = np.einsum("nij,nj->ni", matrices(result), jw)
    return (np.max(np.abs(energy / energy[0] - 1)), np.max(np.abs(momentum / momentum[0] - 1)),
            np.max(np.linalg.norm(inertial - inertial[0], axis=1)) / momentum[0], orthonormality(result))


def test_torque_free_tumbling_keeps_energy_momentum_and_so3(plant):
    inertia = np.array([[0.02, 0.001, -0.002], [0.001, 0.03, 0.0015], [-0.002, 0.0015, 0.05]])
    start = {f"J[{i + 1},{j + 1}]": inertia[i, j] for i in range(3) for j in range(3)}
    start |= {"w[1]": 1.0, "w[2]": 2.0, "w[3]": 3.0,
              "roll_start": 0.1, "pitch_start": 0.2, "yaw_start": 0.3}
    energy_drift, momentum_drift, inertial_drift, so3 = _tumbling_drift(plant, start, inertia, TOLERANCE)
    finer = _tumbling_drift(plant, start, inertia, TOLERANCE / 100)
    print(f"ME tumbling 10 s: relative drift of energy {energy_drift:.2e}, |Jw| {momentum_drift:.2e}, "
          f"R J w {inertial_drift:.2e}; ||R^T R - I|| <= {so3:.1e}; at rtol {TOLERANCE / 100:.0e}: "
          f"{finer[0]:.2e}, {finer[1]:.2e}, {finer[2]:.2e}")
    # At the solver's tolerance: CVode bounds the local error per step by the relative
    # tolerance; over 10 s of tumbling (several hundred steps) the global drift is 4e-8 and
    # 1e-8 at rtol 1e-10, within 1000 times the tolerance.
    assert energy_drift <= 1e3 * TOLERANCE and momentum_drift <= 1e3 * TOLERANCE
    assert inertial_drift <= 1e-7
    assert so3 <= 1e-8
    # And it is the solver's: a hundred times tighter, every drift is at least ten times
    # smaller (measured: 50 times), where an error of the model's equations would stay.
    assert all(fine <= coarse / 10 for fine, coarse in zip(finer[:3], (energy_drift, momentum_drift, inertial_drift)))


# -- directional derivatives --------------------------------------------------------------

def random_point(rng) -> tuple[np.ndarray, np.ndarray]:
    """A random state x, v, q, w (q off the unit sphere, as a solver leaves it) and the inputs
    lambda, tau, f_e, tau_e, body_force as one vector."""
    q = rng.normal(size=4)
    q *= rng.uniform(0.8, 1.25) / np.linalg.norm(q)
    x = np.concatenate([rng.uniform(-1, 1, 6), q, rng.uniform(-3, 3, 3)])
    return x, np.concatenate([[rng.uniform(5, 15)], rng.uniform(-1, 1, 12)])


def check_against_central_differences(exact, shifted, value, known) -> float:
    """Asserts that `exact` (one directional derivative) matches the central difference of
    `shifted` (the unknowns with the known moved by its argument) to 1e-6 relative, with
    h = 1e-6 max(1, |value|); returns the relative error."""
    h = 1e-6 * max(1.0, abs(value))
    central = (shifted(h) - shifted(-h)) / (2 * h)
    error = np.max(np.abs(exact - central))
    scale = np.max(np.abs(central))
    assert error <= 1e-6 * scale + 1e-9, f"d/d{known}: {error:.2e} vs scale {scale:.2e}"
    return error / max(scale, 1e-300)


def test_directional_derivatives_match_central_differences_at_random_states(plant, me_instance):
    rng = np.random.default_rng(2026)
    instance = me_instance({"J[1,2]": 0.001, "J[2,1]": 0.001, "J[3,3]": 0.05, "d[2]": 0.05})
    unknowns = DERIVATIVES + REAL_OUTPUTS
    worst = 0.0
    for _ in range(5):
        x, inputs = random_point(rng)
        u = dict(zip(INPUTS, inputs))

        def evaluate(x, u):
            instance.set_states(x)
            instance.set(u)
            return np.concatenate([instance.vector("getDerivatives"), instance.get(REAL_OUTPUTS)])

        for k, known in enumerate(STATES + INPUTS):
            evaluate(x, u)
            exact = np.array(instance.model.getDirectionalDerivative(
                instance.vrs(unknowns), instance.vrs([known]), [1.0]))

            def shifted(delta):
                xs, us = x.copy(), dict(u)
                if k < 13:
                    xs[k] += delta
                else:
                    us[known] += delta
                return evaluate(xs, us)

            value = x[k] if k < 13 else u[known]
            worst = max(worst, check_against_central_differences(exact, shifted, value, known))
    print(f"directional derivatives vs central differences, 5 random states x 26 knowns: "
          f"worst relative error {worst:.2e}")


def test_co_simulation_provides_the_same_directional_derivatives(plant, me_instance, new_instance):
    cs = new_instance(plant, "cs")
    cs.initialize(DRIVEN)
    me = me_instance(DRIVEN)
    unknowns = [plant.vr(n) for n in DERIVATIVES[:6] + Y + ["roll"]]
    for known in ("w[2]", "q[3]", "lambda", "f_e[1]"):
        from_me = me.model.getDirectionalDerivative(unknowns, [plant.vr(known)], [1.0])
        from_cs = cs.slave.getDirectionalDerivative(unknowns, [plant.vr(known)], [1.0])
        assert from_cs == from_me, known


# -- the escape as a state event ----------------------------------------------------------

ESCAPE = {"lambda": MASS * G, "tau[1]": 1.4}  # ẇ1 = 70 rad/s²: |w| = 50 rad/s at 0.714 s


def test_the_escape_stops_the_me_run_within_1_ms_of_the_cs_escape(plant, new_instance):
    cs = new_instance(plant, "cs-escape")
    cs.initialize({**ESCAPE, "max_internal_step": 1e-4})
    t = 0.0
    while (status := cs.do_step(t, 1e-3)) == OK:
        t += 1e-3
    assert status == DISCARD
    _, cs_time = cs.real_status(LAST_SUCCESSFUL_TIME)
    me = me_run(plant, ESCAPE, 2.0, output=W, record_events=True)
    me_time = me["time"][-1]
    print(f"escape: CS last good time {cs_time:.6f} s, ME event at {me_time:.6f} s "
          f"(exact 50/70 = {50 / 70:.6f} s)")
    assert abs(me_time - cs_time) <= 1e-3
    assert np.linalg.norm([me[n][-1] for n in W]) == pytest.approx(50.0, rel=1e-6)


def test_new_discrete_states_terminates_at_the_escape_and_keeps_the_state(me_instance, plant):
    instance = me_instance()
    x = np.concatenate([[0, 0, -1, 0, 0, 0], [1, 0, 0, 0], [30.0, 40.0, 1e-3]])
    instance.set_states(x)
    assert instance.vector("getEventIndicators", 1)[0] < 0
    instance.model.enterEventMode()
    info = instance.model.newDiscreteStates()
    assert info[1], "terminateSimulation"
    assert instance.model.getBoolean([plant.vr("diverged")]) == [True]
    assert np.array_equal(instance.vector("getContinuousStates"), x)
    with pytest.raises(FMICallException):
        instance.model.enterContinuousTimeMode()


# -- the ME state machine -----------------------------------------------------------------

def test_model_exchange_calls_are_refused_where_the_state_machine_forbids_them(me_instance, new_instance, plant):
    instance = me_instance()
    x = instance.vector("getContinuousStates")
    with pytest.raises(FMICallException):  # wrong length
        instance.vector("getDerivatives", 12)
    with pytest.raises(FMICallException):  # non-finite state
        instance.set_states(np.concatenate([x[:12], [np.nan]]))
    instance.model.enterEventMode()
    with pytest.raises(FMICallException):  # SetContinuousStates only in ContinuousTimeMode
        instance.set_states(x)
    ctypes = np.ctypeslib.ctypes
    do_step = instance.model.dll.fmi2DoStep  # Co-Simulation's: refused in EventMode
    do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    assert do_step(instance.model.component, 0.0, 1e-3, 1) != OK
    cs = new_instance(plant, "cs")
    cs.initialize()
    nx = 13
    out = (ctypes.c_double * nx)()
    get_derivatives = cs.slave.dll.fmi2GetDerivatives
    get_derivatives.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.c_size_t]
    assert get_derivatives(cs.component, out, nx) != OK
    assert cs.log.matching("logStatusError", "fmi2GetDerivatives", "fmi2CoSimulation")


def test_derivatives_that_are_not_numbers_are_refused_not_handed_out(me_instance):
    # m = 0 is refused by fmi2ExitInitializationMode, but fmi2GetDerivatives may be called
    # in InitializationMode, before that check: a = F/m is then not a number.
    instance = me_instance({"m": 0.0}, initialize=False)
    with pytest.raises(FMICallException):
        instance.vector("getDerivatives")
    line = instance.log.expect("logStatusError", "fmi2GetDerivatives", "der(v[1]) evaluated to NaN")
    assert "check them" in line.message, line
    instance.set({"m": 1.0})
    instance.initialize()
    assert np.all(np.isfinite(instance.vector("getDerivatives")))


def test_a_zero_quaternion_is_refused_and_the_states_are_kept(me_instance):
    instance = me_instance()
    x = instance.vector("getContinuousStates")
    zero_q = x.copy()
    zero_q[6:10] = 0.0
    with pytest.raises(FMICallException):
        instance.set_states(zero_q)
    instance.log.expect("logStatusError", "fmi2SetContinuousStates", "q = (0.0, 0.0, 0.0, 0.0) has norm 0")
    assert np.array_equal(instance.vector("getContinuousStates"), x)
    assert np.all(np.isfinite(instance.vector("getDerivatives")))


# -- the closed loop with the ME plant ----------------------------------------------------

CLOSED_LOOP_HORIZON = 20.0  # s: the tracking scenario's full length (both loops about 15 s)
# CVode restarts at every communication point (the inputs jump), so it integrates each 1 ms
# with low-order steps; at 1e-10 the loop's y drifts to 9.2e-7 m over 20 s (1e-11: 1.0e-7),
# too near the 1e-6 m bound. At 1e-12 it is 8.6e-9 m, for 20 % more run time.
CLOSED_LOOP_TOLERANCE = 1e-12


class _HeldInputs:
    """FMPy's solver re-applies its input object on every right-hand side; the master sets
    the plant's inputs itself, held between communication points."""

    def apply(self, *args, **kwargs):
        pass


def _closed_loop(plant_interface: str, stop_time: float, tmp_path) -> tuple[np.ndarray, np.ndarray]:
    """The tracking scenario in a scripted Jacobi master with 1 ms communication steps: the
    trajectory and tracker as CS, the plant as CS (RK4, 0.1 ms) or as ME integrated by
    FMPy's CVode between the communication points. Returns (time, y)."""
    import sys
    import zipfile

    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.sundials import CVodeSolver
    from lxml import etree

    from fmi2_harness import DIST, REPO

    sys.path.insert(0, str(REPO / "build-scripts"))
    from quadtool_scenarios import definition, engines, ssp

    path = ssp.write_ssp(definition.scenario("tracking"), DIST, tmp_path)
    info = engines.read_system(path)
    h = info.step_size
    with zipfile.ZipFile(path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    sources = {c.get("name"): c.get("source").removeprefix("resources/")
               for c in root.iterfind("ssd:System/ssd:Elements/ssd:Component", ssp.NS)}
    connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                   for c in root.iterfind("ssd:System/ssd:Connections/ssd:Connection", ssp.NS)]
    units, made = {}, []
    for name in info.components:
        fmu = str(DIST / sources[name])
        md = read_model_description(fmu)
        model_exchange = name == "plant" and plant_interface == "ModelExchange"
        kind = FMU2Model if model_exchange else FMU2Slave
        unit = kind(guid=md.guid, unzipDirectory=extract(fmu),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        unit.instantiate()
        made.append(unit)
        units[name] = (unit, {v.name: v for v in md.modelVariables})
    try:
        def vr(name, variable):
            return units[name][1][variable].valueReference

        for name, (unit, variables) in units.items():
            unit.setupExperiment(startTime=0.0)
            for variable, type_, value in info.bindings[name]:
                if type_ == "Integer":
                    unit.setInteger([vr(name, variable)], [int(value)])
                else:
                    unit.setReal([vr(name, variable)], [float(value)])
            if name == "plant":
                unit.setReal([vr(name, "max_internal_step")], [1e-4])
            unit.enterInitializationMode()
            unit.exitInitializationMode()
        plant = units["plant"][0]
        solver = None
        if plant_interface == "ModelExchange":
            assert not plant.newDiscreteStates()[1]
            plant.enterContinuousTimeMode()
            solver = CVodeSolver(nx=13, nz=1, get_x=plant.getContinuousStates, set_x=plant.setContinuousStates,
                                 get_dx=plant.getDerivatives, get_z=plant.getEventIndicators,
                                 get_nominals=plant.getNominalsOfContinuousStates, set_time=plant.setTime,
                                 input=_HeldInputs(), startTime=0.0, maxStep=h,
                                 relativeTolerance=CLOSED_LOOP_TOLERANCE)
        y_vrs = [vr("plant", n) for n in Y]
        steps = int(round(stop_time / h))
        times, ys = [], []
        for k in range(steps):
            t = k * h
            values = {(c[2], c[3]): units[c[0]][0].getReal([vr(c[0], c[1])])[0] for c in connections}
            for (name, variable), value in values.items():
                units[name][0].setReal([vr(name, variable)], [value])
            times.append(t)
            ys.append(plant.getReal(y_vrs))
            for name, (unit, _) in units.items():
                if name == "plant" and solver is not None:
                    solver.reset(t)  # the inputs jumped: restart the multistep method
                    state_event, _, reached = solver.step(t, t + h)
                    assert not state_event and reached == pytest.approx(t + h, abs=1e-12)
                    plant.setTime(t + h)
                else:
                    unit.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        return np.array(times), np.array(ys)
    finally:
        del solver
        for unit in made:
            unit.terminate()
            unit.freeInstance()


def test_the_tracking_loop_with_the_me_plant_matches_the_cs_loop(plant, tmp_path):
    t_cs, y_cs = _closed_loop("CoSimulation", CLOSED_LOOP_HORIZON, tmp_path / "cs")
    t_me, y_me = _closed_loop("ModelExchange", CLOSED_LOOP_HORIZON, tmp_path / "me")
    assert np.array_equal(t_cs, t_me)
    error = float(np.max(np.linalg.norm(y_me - y_cs, axis=1)))
    travel = float(np.max(np.linalg.norm(y_cs - y_cs[0], axis=1)))
    print(f"tracking loop over {CLOSED_LOOP_HORIZON} s, 1 ms steps: ME plant (CVode) vs CS plant "
          f"(RK4 0.1 ms): max |y_me - y_cs| = {error:.2e} m (the tool tip moves {travel:.2f} m)")
    assert travel > 0.01, "the loop must actually move the tool tip"
    assert error <= 1e-6


def test_a_saved_me_state_restores_and_fits_no_co_simulation_instance(plant, me_instance, new_instance):
    instance = me_instance(DRIVEN)
    x = instance.vector("getContinuousStates")
    saved = instance.model.getFMUstate()
    data = instance.model.serializeFMUstate(saved)
    instance.set_states(x * 1.01)
    instance.model.setFMUstate(saved)
    assert np.array_equal(instance.vector("getContinuousStates"), x)
    instance.model.freeFMUstate(saved)
    cs = new_instance(plant, "cs")
    cs.initialize()
    status, _ = cs.deserialize(bytes(data))
    assert status != OK
    cs.log.expect("logStatusError", "fmi2DeSerializeFMUstate", "ContinuousTimeMode", "other interface")
