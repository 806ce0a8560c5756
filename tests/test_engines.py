"""What FMPy's `simulate_ssp`, libcosim and Ecos do with our SSP systems, pinned down exactly.

A reference master of a few lines (FMPy's FMU2Slave, nothing else) runs the SSP's FMUs,
bindings and connections as a Jacobi scheme, with three switches:

- start: "zero" (every connection starts at 0, as FMPy does) or "propagated" (libcosim's
  N rounds of set-inputs/get-outputs in initialization mode, then exit and transfer);
- clock: "accumulated" (t += h, h constant: FMPy) or "nanoseconds" (t_n = n * 1e6 ns / 1e9,
  h_n = t_{n+1} - t_n: libcosim);
- record: "stepped" (outputs read after the step and the transfer) or "inputs set" (read
  after the transferred inputs are set too: Ecos).

FMPy equals reference(zero, accumulated), libcosim reference(propagated, nanoseconds) and
Ecos reference(propagated, accumulated, inputs set) bit for bit; the clock alone changes
results only at round-off level, and the record switch only what a direct-feedthrough
output shows, not what its reader gets. So the only semantic difference between the engines
is FMPy's start, and that difference is O(h): it halves when the step is halved.
"""

from __future__ import annotations

import dataclasses
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import definition, engines, ssp  # noqa: E402

DIST = ROOT / "dist"
HORIZON = 0.3  # s: 300 steps are plenty to see any difference in the exchange order
STEPS = int(round(HORIZON / 1e-3))


def write(ssp_dir: Path, scenario_id: str, step_size: float | None = None) -> Path:
    scenario = definition.scenario(scenario_id)
    if step_size is not None:
        scenario = dataclasses.replace(scenario, step_size=step_size, id=f"{scenario_id}_h{step_size:g}")
    return ssp.write_ssp(scenario, DIST, ssp_dir)


def reference_master(path: Path, n_steps: int, start: str, clock: str,
                     record: str = "stepped") -> dict[str, np.ndarray]:
    """The SSP's system as a Jacobi master: returns each output connector at steps 1..n,
    as read after the step and the transfer ("stepped": FMPy, libcosim) or after the
    transferred inputs are set too ("inputs set": Ecos; a direct-feedthrough output then
    holds its value for the new inputs)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    info = engines.read_system(path)
    unzipped = Path(tempfile.mkdtemp(prefix="reference-master-"))
    slaves, made = {}, []
    try:
        with zipfile.ZipFile(path) as z:
            z.extractall(unzipped)
            from lxml import etree
            root = etree.fromstring(z.read("SystemStructure.ssd"))
        sources = {c.get("name"): c.get("source") for c in root.iterfind("ssd:System/ssd:Elements/ssd:Component", ssp.NS)}
        connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                       for c in root.iterfind("ssd:System/ssd:Connections/ssd:Connection", ssp.NS)]
        for name in info.components:
            fmu = unzipped / sources[name]
            md = read_model_description(str(fmu))
            slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)),
                              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
            slave.instantiate()
            made.append(slave)
            slaves[name] = (slave, {v.name: v for v in md.modelVariables})

        def set_value(name, variable, value):
            slave, variables = slaves[name]
            v = variables[variable]
            if v.type == "Integer":
                slave.setInteger([v.valueReference], [int(value)])
            else:
                slave.setReal([v.valueReference], [float(value)])

        def get_value(name, variable):
            slave, variables = slaves[name]
            v = variables[variable]
            if v.type == "Boolean":
                return float(slave.getBoolean([v.valueReference])[0])
            return slave.getReal([v.valueReference])[0]

        def set_inputs(name, inputs):
            for (element, connector), value in inputs.items():
                if element == name:
                    set_value(element, connector, value)

        def transfer():
            return {(c[2], c[3]): get_value(c[0], c[1]) for c in connections}

        for name, (slave, _) in slaves.items():
            if start == "zero":  # FMPy: setup, then the parameter set
                slave.setupExperiment(startTime=0.0)
            for variable, _, value in info.bindings[name]:
                set_value(name, variable, value)
            if start == "propagated":  # libcosim: initial values, then setup
                slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
        inputs = {(c[2], c[3]): 0.0 for c in connections}
        if start == "propagated":
            for _ in slaves:
                for name in slaves:
                    set_inputs(name, inputs)
                inputs = transfer()
        for name, (slave, _) in slaves.items():
            if start == "propagated":
                set_inputs(name, inputs)
            slave.exitInitializationMode()
        if start == "propagated":
            inputs = transfer()

        recorded = {f"{c}.{v}": [] for c, v, _ in info.outputs}
        t = 0.0
        for n in range(n_steps):
            if clock == "nanoseconds":
                t = (n * 1_000_000) / 1e9
                h = ((n + 1) * 1_000_000) / 1e9 - t
            else:
                h = info.step_size
            for name, (slave, _) in slaves.items():
                set_inputs(name, inputs)
                slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            inputs = transfer()
            if record == "inputs set":
                for name in slaves:
                    set_inputs(name, inputs)
            for key in recorded:
                recorded[key].append(get_value(*key.split(".", 1)))
            if clock == "accumulated":
                t += h
        return {k: np.array(v) for k, v in recorded.items()}
    finally:
        for slave in made:
            slave.terminate()
            slave.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


def largest_difference(run: engines.Run, reference: dict[str, np.ndarray]) -> tuple[float, str]:
    """Max |run - reference| over every output, steps 1..n (the reference has no step 0)."""
    worst = (0.0, "")
    # libcosim's time-series observer samples Reals and Integers only: no plant.diverged.
    assert set(reference) - set(run.data) <= ({"plant.diverged"} if run.engine == "libcosim" else set())
    for name, ref in reference.items():
        if name not in run.data:
            continue
        values = run.data[name][run.steps >= 1][: len(ref)]
        assert len(values) == len(ref), name
        worst = max(worst, (float(np.max(np.abs(values - ref))), name))
    return worst


SYSTEMS = ["tracking", "screwdriver_w1", "jack_w1"]  # the two wirings; jack: the other axis


def difference_from_the_reference(ssp_dir, scenario_id, run_engine, start, clock, record="stepped"):
    """(largest difference, output) of the engine's run of the scenario against reference_master."""
    path = write(ssp_dir, scenario_id)
    return largest_difference(run_engine(path, HORIZON), reference_master(path, STEPS, start, clock, record))


@pytest.mark.parametrize("scenario_id", SYSTEMS)
def test_fmpy_is_a_jacobi_master_starting_from_zero(ssp_dir, scenario_id):
    difference, name = difference_from_the_reference(ssp_dir, scenario_id, engines.run_fmpy, "zero", "accumulated")
    # Bit for bit: any other order of get/set/step, or another start, differs at once.
    assert difference == 0.0, f"{name} differs by {difference}"


@pytest.mark.parametrize("scenario_id", SYSTEMS)
def test_libcosim_is_a_jacobi_master_starting_from_propagated_outputs(ssp_dir, scenario_id):
    difference, name = difference_from_the_reference(
        ssp_dir, scenario_id, engines.run_libcosim, "propagated", "nanoseconds")
    assert difference == 0.0, f"{name} differs by {difference}"


@pytest.mark.parametrize("scenario_id", SYSTEMS)
def test_ecos_is_a_jacobi_master_starting_from_propagated_outputs_on_an_accumulated_clock(ssp_dir, scenario_id):
    """Ecos propagates the initial outputs as libcosim does (N rounds of set/get/transfer in
    initialization mode, then exit, get, transfer) and steps the same Jacobi exchange, but its
    clock is FMPy's (t += h in double), and after each transfer it sets the new inputs and
    reads the outputs again: a controller's recorded command is its law at the inputs of t_n,
    which the plant gets in the next step, where libcosim records the one it got in this one."""
    difference, name = difference_from_the_reference(
        ssp_dir, scenario_id, engines.run_ecos, "propagated", "accumulated", record="inputs set")
    assert difference == 0.0, f"{name} differs by {difference}"


def test_the_clock_arithmetic_is_round_off(ssp_dir):
    """FMPy's accumulated t and libcosim's integer nanoseconds change only the last bits."""
    path = write(ssp_dir, "screwdriver_w1")  # time enters through theta_d(t)
    accumulated = reference_master(path, STEPS, "zero", "accumulated")
    nanoseconds = reference_master(path, STEPS, "zero", "nanoseconds")
    worst = max(float(np.max(np.abs(accumulated[k] - nanoseconds[k]) / (1.0 + np.abs(nanoseconds[k]))))
                for k in accumulated)
    # t differs by at most a few ulp of 0.3 s (~1e-16 s); through theta_d = theta_max sin(omega t)
    # and 300 RK4 steps that stays far below 1e-10 (relative), against differences of 1e-4..1e-1
    # that the start produces (next test).
    assert worst < 1e-10
    started = reference_master(path, STEPS, "propagated", "nanoseconds")
    kick = max(float(np.max(np.abs(started[k] - nanoseconds[k]))) for k in started if k.startswith("plant.v"))
    assert kick > 1e-3  # the start is what separates the engines


@pytest.mark.parametrize("scenario_id", ["tracking", "screwdriver_w1"])
def test_the_engines_differ_by_an_order_h_start_up_kick(ssp_dir, scenario_id):
    """libcosim against FMPy at h and h/2 over 2 s: the difference of the states halves."""
    differences = []
    for h in (1e-3, 5e-4):
        path = write(ssp_dir, scenario_id, h)
        a, b = engines.run_libcosim(path, 2.0), engines.run_fmpy(path, 2.0)
        common, ia, ib = np.intersect1d(a.steps, b.steps, return_indices=True)
        differences.append(max(float(np.max(np.abs(a.vector(n)[ia] - b.vector(n)[ib])))
                               for n in ("plant.x", "plant.v", "plant.w")))
    ratio = differences[0] / differences[1]
    # A first-order start-up error: FMPy's first two steps give the plant zero thrust (or a law
    # evaluated on zero inputs) for 2 h, a velocity kick of about 2 h lambda/m; the loop then
    # carries it. Halving h halves it: ratio 2 (measured 1.99-2.01), allow 1.7..2.3.
    assert 1.7 < ratio < 2.3, differences


def test_fmpy_loses_the_rows_on_fmi2discard(ssp_dir):
    """simulate_ssp raises on the plant's fmi2Discard (status > fmi2Warning) and returns
    nothing: why `engines.run_fmpy` runs again up to the last good time."""
    from fmpy.fmi1 import FMICallException
    from fmpy.ssp.simulation import simulate_ssp

    path = write(ssp_dir, "escape")
    with pytest.raises(FMICallException) as raised:
        simulate_ssp(str(path), stop_time=1.0, step_size=1e-3, parameter_set=engines.fmpy_parameter_set(path))
    assert (raised.value.function, raised.value.status) == ("fmi2DoStep", 2)


def test_fmpy_ignores_the_ssd_parameter_bindings(ssp_dir):
    """Without a parameter set, simulate_ssp runs the FMUs' own start values: the plant starts
    at the FMU default x = (0, 0, -1), not at the SSV's x = (-0.3, 0, -0.8)."""
    from fmpy.ssp.simulation import simulate_ssp

    path = write(ssp_dir, "tracking")
    plain = simulate_ssp(str(path), stop_time=0.002, step_size=1e-3)
    bound = simulate_ssp(str(path), stop_time=0.002, step_size=1e-3, parameter_set=engines.fmpy_parameter_set(path))
    assert abs(plain["plant.x[1]"][0]) < 1e-6
    assert abs(bound["plant.x[1]"][0] + 0.3) < 1e-6


def test_libcosim_applies_bound_parameters_and_drops_bound_outputs(ssp_dir):
    """libcosim's SSP loader applies bindings to parameters and inputs only: a value bound to
    the output x[1] (initial="exact") is dropped with a warning, which is why the plant's
    initial state is in the parameters x_start, v_start, w_start. Seen here without the
    runner, in a child process, on the tracking SSP with x[1] = 0.5 bound besides
    x_start[1] = -0.3."""
    base = definition.scenario("tracking")
    plant = base.component("plant")
    scenario = dataclasses.replace(
        base, id="tracking_bound_output",
        components=tuple(dataclasses.replace(c, values={**c.values, "x[1]": 0.5}) if c is plant else c
                         for c in base.components))
    path = ssp.write_ssp(scenario, DIST, ssp_dir)
    script = f"""
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
ex = CosimExecution.from_ssp_file({str(path)!r})
plant = ex.slave_index_from_instance_name("plant")
ref = {{v.name.decode(): v.reference for v in ex.slave_variables(plant)}}
observer = CosimObserver.create_last_value()
ex.add_observer(observer)
ex.step(1)
print("x1", observer.last_real_values(plant, [ref["x[1]"]])[0], "m", observer.last_real_values(plant, [ref["m"]])[0])
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    line = next(line for line in done.stdout.splitlines() if line.startswith("x1 "))
    values = dict(zip(*[iter(line.split())] * 2))
    assert float(values["x1"]) == pytest.approx(-0.3, abs=1e-6)  # x_start[1], not the dropped 0.5
    assert float(values["m"]) == 1.0
    assert "Non-input causality for variable plant:x[1]" in done.stdout + done.stderr
    # The scenario's own SSP binds parameters only: nothing dropped.
    plain = subprocess.run([sys.executable, "-c", script.replace(str(path), str(write(ssp_dir, "tracking")))],
                           capture_output=True, text=True, timeout=60)
    assert plain.returncode == 0, plain.stderr
    assert "Non-input causality" not in plain.stdout + plain.stderr


def test_libcosim_aborts_the_process_when_an_fmu_refuses_initialization(ssp_dir):
    """A failed initialization throws inside libcosim's thread pool: std::terminate (SIGABRT).
    The runner survives because libcosim runs in a child process."""
    run = engines.run_libcosim(write(ssp_dir, "singular"))
    assert run.status == "refused"
    assert any("process aborted (-6)" in line for line in run.log), run.log
    assert "Prop. 1" in run.message


ECOS_SCRIPT = """
import sys
from ecospy import EcosSimulation
ssp, name, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
simulation = EcosSimulation(ssp_path=ssp, step_size=1e-3)
print("init", simulation.init(parameter_set=name))
for n in range(steps):
    t = simulation.step(1)
print("time", t, "diverged", simulation.get_bool("plant::diverged"), "v3", simulation.get_real("plant::v[3]"))
"""


def ecos_directly(path: Path, steps: int) -> dict[str, str]:
    """Ecos driven as a user would (ecospy, no runner), in a child process: what it reports."""
    done = subprocess.run([sys.executable, "-c", ECOS_SCRIPT, str(path), path.stem, str(steps)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    words = " ".join(line for line in done.stdout.splitlines() if line.startswith(("init ", "time "))).split()
    return dict(zip(words[::2], words[1::2]))


def test_ecos_ignores_the_refusal_and_the_discard(ssp_dir):
    """Why `engines.run_ecos` reads the outcome itself: Ecos reports success for an
    initialization the tracker refused and steps on (the plant falls with lambda = 0), and
    steps on past the plant's fmi2Discard (time goes on; only `diverged` tells)."""
    refused = ecos_directly(write(ssp_dir, "singular"), 100)
    assert refused["init"] == "True"
    assert float(refused["time"]) == pytest.approx(0.1)
    # The refused tracker computes no command: the plant, hovering at t = 0, is falling (D is
    # down; free fall would give g t = 0.98 m/s).
    assert float(refused["v3"]) > 0.5 * 9.81 * 0.1
    escaped = ecos_directly(write(ssp_dir, "escape"), 600)  # the plant discards a step at 0.447 s
    assert float(escaped["time"]) == pytest.approx(0.6) and escaped["diverged"] == "True"
    run = engines.run_ecos(write(ssp_dir, "escape"), 0.6)
    assert run.status == "escape" and run.last_time < 0.45
    assert engines.run_ecos(write(ssp_dir, "singular"), 0.1).status == "refused"
