"""The FMI 3.0 Co-Simulation FMUs (dist/fmi3/*.fmu): archive, modelDescription (fmpy validate,
which checks it against FMPy's copy of the FMI 3.0 XSD), the exported functions, the same
results as the FMI 2.0 FMUs bit for bit under the same master, FMU state, and misuse."""

from __future__ import annotations

import ctypes
import math
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "build-scripts"))

from fmi2_harness import DISCARD, ERROR, FMI2_FUNCTIONS, OK, WARNING, ExtractedFmu, Instance  # noqa: E402
from fmi3_harness import FMI3_FUNCTIONS, ExtractedFmu3, Instance3  # noqa: E402
from quadtool_scenarios.definition import FMU_IDS, STEP_SIZE, scenario  # noqa: E402

PLANT_OUTPUTS = ("x", "v", "w", "R", "y")


@pytest.fixture(scope="session")
def fmus(tmp_path_factory):
    """Both versions of every FMU, extracted once: `fmus[name] = (fmi2, fmi3)`."""
    loaded = {}
    for name in FMU_IDS:
        fmi2 = ExtractedFmu.load(name, tmp_path_factory.mktemp(f"{name}-fmi2"))
        fmi3 = ExtractedFmu3.load(name, tmp_path_factory.mktemp(f"{name}-fmi3"))
        loaded[name] = (fmi2, fmi3)
    return loaded


@pytest.fixture
def instances():
    """A factory of FMI 3.0 instances, all freed at teardown."""
    made: list[Instance3] = []

    def make(fmu: ExtractedFmu3, **kwargs) -> Instance3:
        instance = Instance3(fmu, **kwargs)
        made.append(instance)
        return instance

    yield make
    for instance in made:
        instance.free()


def base_name(scalar: str) -> str:
    """The FMI 3.0 name of an FMI 2.0 element: `R[2,3]` -> `R`, `der(x[1])` -> `der(x)`."""
    if scalar.startswith("der(") and scalar.endswith(")"):
        return f"der({base_name(scalar[4:-1])})"
    return scalar.split("[", 1)[0]


# --------------------------------------------------------------------------------------
# The archive and the modelDescription


@pytest.mark.parametrize("name", FMU_IDS)
def test_fmi3_archive_holds_the_binary_the_fmi2_archive_holds(fmus, name):
    fmi2, fmi3 = fmus[name]
    names = fmi3.zip_names()
    for required in ("modelDescription.xml", f"binaries/x86_64-linux/{name}.so", "documentation/index.html"):
        assert required in names, f"{required} missing from {fmi3.path}: {names}"
    assert fmi3.md.fmiVersion == "3.0"
    assert fmi3.md.coSimulation.modelIdentifier == name
    # Model Exchange in FMI 3.0 exactly where FMI 2.0 offers it (the plant).
    assert (fmi3.md.modelExchange is None) == (fmi2.md.modelExchange is None)
    assert fmi3.library.read_bytes() == fmi2.library.read_bytes(), "one binary serves both FMI versions"
    with zipfile.ZipFile(fmi3.path) as archive:
        page = archive.read("documentation/index.html").decode("utf-8")
    interfaces = "Co-Simulation and Model Exchange" if fmi2.md.modelExchange else "Co-Simulation"
    assert f"FMI 3.0 {interfaces}" in page and f"FMI 2.0 {interfaces}" in page, page[:500]
    assert fmi3.md.guid in page, "the page names the instantiation token"


@pytest.mark.parametrize("name", FMU_IDS)
def test_fmpy_validate_is_clean(fmus, name):
    problems = validate_fmu(str(fmus[name][1].path))
    assert problems == [], "\n".join(problems)


@pytest.mark.parametrize("name", FMU_IDS)
def test_the_model_description_is_valid_against_the_fmi3_xsd(fmus, name):
    # The FMI 3.0 schema files FMPy ships (fmpy/schema/fmi3), checked directly with lxml.
    import fmpy
    from lxml import etree

    schema_path = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3ModelDescription.xsd"
    schema = etree.XMLSchema(etree.parse(str(schema_path)))
    document = etree.parse(str(Path(fmus[name][1].unzipdir) / "modelDescription.xml"))
    assert schema.validate(document), schema.error_log


@pytest.mark.parametrize("name", FMU_IDS)
def test_every_fmi2_declaration_is_one_fmi3_variable_with_the_same_attributes(fmus, name):
    fmi2, fmi3 = fmus[name]
    independents = [v for v in fmi3.md.modelVariables if v.causality == "independent"]
    assert [(v.name, v.valueReference, v.type) for v in independents] == [("time", 0, "Float64")]
    declared: dict[str, list] = {}
    for v in sorted(fmi2.md.modelVariables, key=lambda v: v.valueReference):
        declared.setdefault(base_name(v.name), []).append(v)
    assert set(declared) == set(fmi3.variables) - {"time"}
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
    for base, elements in declared.items():
        v3 = fmi3.variables[base]
        assert fmi3.size(base) == len(elements), base
        shape = [int(d.start) for d in v3.dimensions]
        if len(elements) == 9:
            assert shape == [3, 3], f"{base} is 3x3"
        first = elements[0]
        assert v3.type == types[first.type], base
        for attribute in ("causality", "variability", "initial"):
            assert getattr(v3, attribute) == getattr(first, attribute), (base, attribute)
        # FMI 3.0 declares units through a <Float64Type> (the fmi crate's reader refuses them
        # on a variable): a variable's unit and display unit are its declared type's.
        for attribute in ("unit", "displayUnit"):
            declared = getattr(v3.declaredType, attribute) if v3.declaredType is not None else None
            assert (getattr(v3, attribute) or declared) == getattr(first, attribute), (base, attribute)
        # The same description, in FMI 3.0's words (fmi2Discard is fmi3Discard there).
        assert v3.description == first.description.replace("fmi2", "fmi3"), base
        if first.type != "Boolean":
            assert (v3.min, v3.max) == (first.min, first.max), base
    outputs2 = {base_name(u.variable.name) for u in fmi2.md.outputs}
    assert {u.variable.name for u in fmi3.md.outputs} == outputs2


@pytest.mark.parametrize("name", FMU_IDS)
def test_fmi3_dependencies_are_the_union_of_the_fmi2_element_dependencies(fmus, name):
    fmi2, fmi3 = fmus[name]
    # Outputs, and the plant's state derivatives: their knowns are the inputs and, for Model
    # Exchange, the continuous states (x, v, q, w), in FMI 3.0 as in FMI 2.0.
    for fmi2_unknowns, fmi3_unknowns in ((fmi2.md.outputs, fmi3.md.outputs),
                                         (fmi2.md.derivatives, fmi3.md.derivatives)):
        expected: dict[str, set[str]] = {}
        for unknown in fmi2_unknowns:
            deps = expected.setdefault(base_name(unknown.variable.name), set())
            deps.update(base_name(d.name) for d in unknown.dependencies or [])
        actual = {u.variable.name: {d.name for d in u.dependencies or []} for u in fmi3_unknowns}
        assert actual == expected


def test_the_shared_objects_export_exactly_the_fmi2_and_fmi3_functions(fmus):
    nm = shutil.which("nm")
    assert nm, "nm (binutils) is needed to list the exported symbols"
    for name in FMU_IDS:
        library = fmus[name][1].library
        listing = subprocess.run([nm, "-D", "--defined-only", str(library)], check=True,
                                 capture_output=True, text=True).stdout
        symbols = {line.split()[-1]: line.split()[-2] for line in listing.splitlines() if len(line.split()) >= 2}
        expected = FMI2_FUNCTIONS | FMI3_FUNCTIONS
        assert set(symbols) == expected, (
            f"{name}: extra {sorted(set(symbols) - expected)}, missing {sorted(expected - set(symbols))}"
        )
        assert set(symbols.values()) == {"T"}, symbols


# --------------------------------------------------------------------------------------
# The same master over FMI 2.0 and FMI 3.0


class Fmi2Side:
    def __init__(self, fmu: ExtractedFmu, name: str):
        self.fmu = fmu
        self.instance = Instance(fmu, name)
        self.log = self.instance.log

    def set(self, names, values):
        return self.instance.set_real(names, values)

    def get(self, names):
        return self.instance.real(names)

    def set_start(self, values: dict):
        reals = {k: v for k, v in values.items() if self.fmu.variables[k].type == "Real"}
        integers = {k: int(v) for k, v in values.items() if self.fmu.variables[k].type == "Integer"}
        assert self.instance.setup_experiment(0.0) == OK
        if reals:
            assert self.instance.set_real(list(reals), list(reals.values())) == OK, self.log.dump()
        if integers:
            assert self.instance.set_integer(list(integers), list(integers.values())) == OK, self.log.dump()
        assert self.instance.enter_initialization_mode() == OK
        return self.instance.exit_initialization_mode()

    def step(self, t, h):
        status = self.instance.do_step(t, h)
        if status == DISCARD:
            _, last = self.instance.real_status(2)  # fmi2LastSuccessfulTime
            return status, True, last
        return status, False, t + h

    def free(self):
        self.instance.free()


class Fmi3Side:
    def __init__(self, fmu: ExtractedFmu3, fmi2: ExtractedFmu, name: str):
        self.fmu = fmu
        self.fmi2 = fmi2
        self.instance = Instance3(fmu, name)
        assert not self.instance.freed, self.instance.dump()
        # The FMI 2.0 names of each array's elements, in FMI 2.0 value-reference order (row-major).
        self.elements: dict[str, list[str]] = {}
        for v in sorted(fmi2.md.modelVariables, key=lambda v: v.valueReference):
            self.elements.setdefault(base_name(v.name), []).append(v.name)

    def arrays(self, scalars):
        bases = list(dict.fromkeys(base_name(s) for s in scalars))
        assert [s for b in bases for s in self.elements[b]] == list(scalars), "whole arrays, in order"
        return bases

    def set(self, names, values):
        return self.instance.set_float64(self.arrays(names), values)

    def get(self, names):
        return self.instance.float64(self.arrays(names))

    def set_start(self, values: dict):
        for base in dict.fromkeys(base_name(k) for k in values):
            scalars = self.elements[base]
            array = [values.get(s, self.fmi2.variables[s].start) for s in scalars]
            if self.fmu.variables[base].type == "Int32":
                assert self.instance.set_int32([base], [int(a) for a in array]) == OK, self.instance.dump()
            else:
                assert self.instance.set_float64([base], [float(a) for a in array]) == OK, self.instance.dump()
        assert self.instance.enter_initialization_mode(0.0) == OK, self.instance.dump()
        return self.instance.exit_initialization_mode()

    def step(self, t, h):
        return self.instance.do_step(t, h)

    def free(self):
        self.instance.free()


def run_master(scenario_id: str, side, fmus, stop_time: float | None = None):
    """A Gauss-Seidel master in the scenario's connection order: at each communication point
    every connection is copied (source read after its own inputs were set), then every
    component steps. Returns the plant's outputs after each step and how the run ended."""
    s = scenario(scenario_id)
    components = {}
    try:
        for c in s.components:
            fmi2, fmi3 = fmus[c.fmu]
            components[c.name] = Fmi2Side(fmi2, c.name) if side == 2 else Fmi3Side(fmi3, fmi2, c.name)
        init = {name: comp.set_start(s.component(name).values) for name, comp in components.items()}
        groups: dict[tuple[str, str], list[str]] = {}
        for connection in s.connections:
            groups.setdefault((connection.start_element, connection.end_element), []).append(connection.start_connector)
        fmi2_plant = fmus["QuadrotorTool"][0]
        ordered = sorted(fmi2_plant.md.modelVariables, key=lambda v: v.valueReference)
        plant_outputs = [v.name for b in PLANT_OUTPUTS for v in ordered if base_name(v.name) == b]
        h = s.step_size
        steps = round((stop_time or s.stop_time) / h)
        trace = []
        ending = ("complete", None)
        for k in range(steps):
            t = k * h
            for (start, end), names in groups.items():
                assert components[end].set(names, components[start].get(names)) == OK
            statuses = {name: comp.step(t, h) for name, comp in components.items()}
            trace.append(components["plant"].get(plant_outputs))
            status, terminated, last = statuses["plant"]
            if terminated:
                ending = ("escape", (status, last))
                break
            assert all(st[0] == OK for st in statuses.values()), statuses
        return init, np.array(trace), ending
    finally:
        for comp in components.values():
            comp.free()


@pytest.mark.parametrize("scenario_id, stop_time", [("tracking", None), ("escape", None), ("screwdriver_w1", None)])
def test_fmi3_gives_the_fmi2_results_bit_for_bit(fmus, scenario_id, stop_time):
    init2, trace2, ending2 = run_master(scenario_id, 2, fmus, stop_time)
    init3, trace3, ending3 = run_master(scenario_id, 3, fmus, stop_time)
    assert init2 == init3, "the same initialization statuses (Prop. 2's warning included)"
    assert trace2.shape == trace3.shape and trace2.size > 0
    assert np.array_equal(trace2.view(np.uint64), trace3.view(np.uint64)), (
        f"largest difference {np.max(np.abs(trace2 - trace3))}"
    )
    assert ending2 == ending3
    if scenario_id == "escape":
        status, last = ending3[1]
        assert ending3[0] == "escape" and status == DISCARD and 0 < last < 1.0, ending3
        assert init3["tracker"] == WARNING, "Prop. 2: d3 > 0 is accepted with a warning"
    else:
        assert ending3 == ("complete", None)
    print(f"{scenario_id}: {trace3.shape[0]} steps x {trace3.shape[1]} plant outputs identical; ending {ending3}")


# --------------------------------------------------------------------------------------
# FMU state, Props. 1 and 2, misuse


def started_plant(make, fmus) -> Instance3:
    plant = make(fmus["QuadrotorTool"][1])
    assert plant.set_float64(["lambda"], [9.0]) == OK
    assert plant.enter_initialization_mode() == OK and plant.exit_initialization_mode() == OK, plant.dump()
    return plant


def steps(plant: Instance3, t: float, n: int) -> tuple[float, list[list[float]]]:
    out = []
    for _ in range(n):
        status, terminated, _ = plant.do_step(t, STEP_SIZE)
        assert status == OK and not terminated, plant.dump()
        t += STEP_SIZE
        out.append(plant.float64(list(PLANT_OUTPUTS)))
    return t, out


def test_fmu_state_restores_and_serializes_exactly(instances, fmus):
    plant = started_plant(instances, fmus)
    t, _ = steps(plant, 0.0, 50)
    status, handle = plant.get_state()
    assert status == OK
    _, first = steps(plant, t, 50)
    assert plant.set_state(handle) == OK
    _, again = steps(plant, t, 50)
    assert again == first
    data = plant.serialize(handle)
    other = started_plant(instances, fmus)
    status, restored = other.deserialize(data)
    assert status == OK, other.dump()
    assert other.set_state(restored) == OK
    _, third = steps(other, t, 50)
    assert third == first
    # Foreign bytes: the FMI 2.0 front end's state of the same model, and a flipped bit.
    fmi2 = Instance(fmus["QuadrotorTool"][0], "fmi2")
    try:
        fmi2.initialize()
        status2, handle2 = fmi2.get_state()
        fmi2_bytes = fmi2.serialize(handle2)
    finally:
        fmi2.free()
    status, _ = other.deserialize(fmi2_bytes)
    assert status == ERROR
    other.expect("fmi3DeserializeFMUState", "instantiationToken")
    corrupted = bytearray(data)
    corrupted[len(corrupted) // 2] ^= 0x10
    status, _ = other.deserialize(bytes(corrupted))
    assert status == ERROR
    other.expect("corrupted")


def test_prop_1_refused_and_prop_2_warned(instances, fmus):
    tracker3 = fmus["ToolTipTracker"][1]
    singular = instances(tracker3)
    assert singular.set_float64(["d"], [0.3, 0.0, 0.0]) == OK
    assert singular.enter_initialization_mode() == OK
    assert singular.exit_initialization_mode() == ERROR
    record = singular.expect("fmi3ExitInitializationMode")
    assert "d" in record.message and "fmi2" not in record.message, record
    escaping = instances(tracker3)
    assert escaping.set_float64(["d"], [0.3, 0.0, 0.2]) == OK
    assert escaping.enter_initialization_mode() == OK
    assert escaping.exit_initialization_mode() == WARNING, escaping.dump()


def test_misuse_is_refused_with_a_log_line(instances, fmus):
    fmi2_plant, plant3 = fmus["QuadrotorTool"]
    plant = instances(plant3)
    # Before initialization: no step, no reading.
    assert plant.do_step(0.0, 0.001)[0] == ERROR
    plant.expect("fmi3DoStep", "not allowed in state Instantiated")
    assert plant.get_float64(["x"])[0] == ERROR
    # nValues must be the arrays' element count.
    assert plant.set_float64(["x"], [1.0, 2.0], n_values=2) == ERROR
    plant.expect("nValues = 2", "3 values")
    assert plant.set_float64(["x", "lambda"], [0.0, 0.0, -1.0], n_values=3) == ERROR
    # NaN, unknown value references, writing time, the wrong type, a C bool that is not 0/1.
    assert plant.set_float64(["lambda"], [math.nan]) == ERROR
    plant.expect("NaN")
    unknown = plant.call("fmi3SetFloat64", (ctypes.c_uint * 1)(9999), 1, (ctypes.c_double * 1)(0.0), 1)
    assert unknown == ERROR
    plant.expect("value reference 9999 is unknown")
    assert plant.set_float64(["time"], [1.0]) == ERROR
    plant.expect("time, the independent variable")
    assert plant.get_int32(["x"])[0] == ERROR
    assert plant.set_boolean_bytes(["diverged"], [2]) == ERROR
    # Unsupported capabilities.
    assert plant.call("fmi3EnterEventMode") == ERROR
    plant.expect("fmi3EnterEventMode", "hasEventMode")
    assert plant.enter_initialization_mode() == OK and plant.exit_initialization_mode() == OK
    status, values = plant.get_float64(["x"], n_values=4)
    assert status == ERROR
    # h <= 0 and a step from the wrong time.
    for h in (0.0, -1e-3, math.nan):
        assert plant.do_step(0.0, h)[0] == ERROR
    plant.expect("communicationStepSize")
    assert plant.do_step(0.5, 1e-3)[0] == ERROR
    # A fixed parameter after initialization.
    assert plant.set_float64(["m"], [2.0]) == ERROR
    plant.expect("fixed parameter")
    # Refusals name the FMI 3.0 value reference (and the element of an array), never the
    # FMI 2.0 one.
    fmi2_references = {v.name: v.valueReference for v in fmi2_plant.md.modelVariables}
    m, x = plant.fmu.variables["m"].valueReference, plant.fmu.variables["x"].valueReference
    assert (m, x) != (fmi2_references["m"], fmi2_references["x[1]"])
    plant.expect(f"fmi3SetFloat64: m (value reference {m}) is a fixed parameter")
    assert plant.set_float64(["x"], [math.nan, 0.0, 0.0]) == ERROR
    plant.expect(f"value[0]: x[1] (value reference {x}, element 1 of 3) = NaN")
    for fmi2_named in (f"m (value reference {fmi2_references['m']})",
                       f"x[1] (value reference {fmi2_references['x[1]']})"):
        assert all(fmi2_named not in r.message for r in plant.records), plant.dump()
    assert plant.float64(["time"]) == [0.0]
    assert all("fmi2" not in r.message for r in plant.records), plant.dump()
    # The FMI 2.0 GUID is not the FMI 3.0 token; no Event Mode.
    wrong = instances(plant3, name="wrong", token=fmi2_plant.guid)
    assert wrong.freed and any("instantiationToken" in r.message for r in wrong.records), wrong.dump()
    events = instances(plant3, name="events", event_mode_used=True)
    assert events.freed and any("eventModeUsed" in r.message for r in events.records)


# --------------------------------------------------------------------------------------
# FMPy's own master (simulate_fmu reads FMI 3.0 CS)


@pytest.mark.parametrize("name, start_values", [
    ("QuadrotorTool", {"lambda": 9.0, "tau": [0.001, -0.002, 0.0005], "pitch_start": 0.1}),
    ("ToolTipTrajectory", {"shape": 3, "duration": 1.5}),
    ("Worksite", {"y": [0.01, -0.02, 0.03], "w": [0.1, 0.2, 0.3], "B_rot": 0.5}),
])
def test_fmpy_simulate_fmu_gives_the_fmi2_results_bit_for_bit(fmus, name, start_values):
    from fmpy import simulate_fmu

    fmi2, fmi3 = fmus[name]
    start2 = {}
    for key, value in start_values.items():
        if isinstance(value, list):
            start2.update({f"{key}[{i + 1}]": v for i, v in enumerate(value)})
        else:
            start2[key] = value
    outputs3 = [u.variable.name for u in fmi3.md.outputs]
    result3 = simulate_fmu(str(fmi3.path), stop_time=2.0, output_interval=1e-3, start_values=start_values,
                           output=outputs3)
    outputs2 = [v.name for v in sorted(fmi2.md.modelVariables, key=lambda v: v.valueReference)
                if base_name(v.name) in outputs3 and v.causality == "output"]
    result2 = simulate_fmu(str(fmi2.path), stop_time=2.0, output_interval=1e-3, start_values=start2,
                           output=outputs2)
    assert len(result2) == len(result3) == 2001
    for base in outputs3:
        column3 = np.asarray(result3[base], dtype=np.float64).reshape(len(result3), -1)
        column2 = np.stack([np.asarray(result2[n], dtype=np.float64) for n in outputs2 if base_name(n) == base], axis=1)
        assert np.array_equal(column3.view(np.uint64), column2.view(np.uint64)), base
