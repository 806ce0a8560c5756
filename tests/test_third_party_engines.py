"""Our SSPs in the SSP engines as their users call them, with nothing of the project's runners:

- libcosim: `CosimExecution.from_ssp_file` and `simulate_until`, an observer to read the
  results and nothing else. It must give the main job's run (whose engine is libcosim, and
  which the project's Rust master `ssp-master` reproduces bit for bit, test_scenarios.py)
  sample for sample: the escape at the same communication point, the singular system
  refused (libcosim aborts the process: the script runs in a child);
- FMPy: `simulate_ssp` with the `parameter_set` that `engines.fmpy_parameter_set` builds from
  the SSP's own SSVs (FMPy ignores the SSD's bindings), as README.md and docs/importers.md
  tell users to call it.

Ecos (`init(parameter_set=<scenario>)`) is in test_scenarios.py, against the same master on
Ecos's clock.
"""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import definition, engines, ssp  # noqa: E402

DIST = ROOT / "dist"
IDS = [s.id for s in definition.SCENARIOS]
HORIZON = 0.5
"""s: past the escape (0.446 s) and the rotor systems' former discard (12 ms); libcosim takes
about 40 s for a whole 20-s horizon on this loaded machine. Over the whole horizons every
scenario was also measured equal (docs/importers.md), and test_fast_engine.py pins the
master to the runner's libcosim runs."""

# What a libcosim user writes: load, observe the plant, simulate to the stop time. Prints the
# outcome and the observed samples as JSON.
LIBCOSIM_SCRIPT = """
import json, sys
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver

path, stop_time, names = sys.argv[1], float(sys.argv[2]), sys.argv[3].split(";")
execution = CosimExecution.from_ssp_file(path)
plant = execution.slave_index_from_instance_name("plant")
reference = {v.name.decode(): v.reference for v in execution.slave_variables(plant)}
observer = CosimObserver.create_time_series(buffer_size=int(stop_time / 1e-3) + 10)
execution.add_observer(observer)
for name in names:
    observer.start_time_series(plant, reference[name], CosimVariableType.REAL)
completed = execution.simulate_until(int(round(stop_time * 1e9)))
n = int(round(execution.status().current_time / 1e6))
samples = {}
for name in names:
    # libcosimpy drops the last sample of a read that starts at step 0: read step 0 alone.
    _, s0, v0 = observer.time_series_real_samples(plant, reference[name], 0, 2)
    _, s, v = observer.time_series_real_samples(plant, reference[name], 1, n) if n else ([], [], [])
    samples[name] = {"steps": list(s0[:1]) + list(s), "values": list(v0[:1]) + list(v)}
print("@result " + json.dumps({"completed": bool(completed), "steps": n, "samples": samples}))
"""

PLANT_OUTPUTS = [f"{s}[{i}]" for s in ("x", "v", "w", "y") for i in (1, 2, 3)] + [
    f"R[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]


@pytest.fixture(scope="module")
def ssps(scenario_fmus):
    return ssp.write_all(definition.SCENARIOS, DIST, DIST / "ssp")


def plain_libcosim(path: Path, stop_time: float) -> tuple[subprocess.CompletedProcess, dict | None]:
    done = subprocess.run([sys.executable, "-c", LIBCOSIM_SCRIPT, str(path), repr(stop_time), ";".join(PLANT_OUTPUTS)],
                          capture_output=True, text=True, timeout=300)
    results = [json.loads(line[len("@result "):]) for line in done.stdout.splitlines() if line.startswith("@result ")]
    return done, (results[0] if results else None)


@pytest.mark.parametrize("scenario_id", IDS)
def test_libcosims_own_ssp_loader_runs_the_main_jobs_scenario_sample_for_sample(ssps, scenario_id):
    scenario = definition.scenario(scenario_id)
    master = engines.run_ssp_master(ssps[scenario_id], HORIZON)
    done, result = plain_libcosim(ssps[scenario_id], HORIZON)
    if scenario.expected == "refused":
        # A refused initialization throws in libcosim's thread pool: std::terminate, SIGABRT.
        assert master.status == "refused"
        assert done.returncode == -6 and result is None, done.stdout[-2000:]
        assert "Prop. 1" in done.stdout + done.stderr
        return
    assert done.returncode == 0, done.stderr[-2000:]
    # No bound value is dropped: every one is a parameter.
    assert "Non-input causality" not in done.stdout + done.stderr
    assert result["completed"] == (scenario.expected == "complete")  # the escape is at 0.446 s
    assert result["steps"] == master.steps[-1], "the run ends at the same communication point"
    for name in PLANT_OUTPUTS:
        samples = result["samples"][name]
        assert samples["steps"] == list(range(result["steps"] + 1)), name
        assert np.array_equal(np.array(samples["values"]), master[f"plant.{name}"]), name
    if scenario.expected == "escape":
        assert master.status == "escape"


def test_the_plant_starts_where_the_ssv_says_in_libcosims_own_loader(ssps):
    """The rotation scenarios start with the tool tip in the work site, x(0) = -d: the FMU's
    default x = (0, 0, -1) would be 0.3 m off (what the loader gave while the SSVs bound the
    outputs x, v, w)."""
    done, result = plain_libcosim(ssps["screwdriver_w1"], 0.002)
    assert done.returncode == 0, done.stderr[-2000:]
    start = [result["samples"][f"x[{i}]"]["values"][0] for i in (1, 2, 3)]
    assert start == [-0.3, -0.0, 0.2]


def ssv_values(path: Path) -> dict[str, str]:
    """Every value of every SSV the SSD binds, `<component>.<parameter>` -> its text, read
    with lxml (not with FMPy's reader, which the helper under test uses)."""
    values = {}
    with zipfile.ZipFile(path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
        for component in root.iterfind("ssd:System/ssd:Elements/ssd:Component", ssp.NS):
            for binding in component.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", ssp.NS):
                ssv = etree.fromstring(z.read(binding.get("source")))
                for p in ssv.iterfind("ssv:Parameters/ssv:Parameter", ssp.NS):
                    values[f"{component.get('name')}.{p.get('name')}"] = p[0].get("value")
    return values


@pytest.mark.parametrize("scenario_id", ["tracking", "screwdriver_w1", "jack_w05_rotors"])
def test_fmpys_simulate_ssp_runs_the_scenario_with_the_parameter_set_of_the_ssvs(ssps, scenario_id):
    """The documented call: `simulate_ssp(path, ..., parameter_set=fmpy_parameter_set(path))`.
    The set holds exactly the SSVs' values, and the run is the main job's FMPy run."""
    from fmpy.ssp.simulation import simulate_ssp

    path = ssps[scenario_id]
    parameter_set = engines.fmpy_parameter_set(path)
    bound = ssv_values(path)
    assert {p.name: p.value for p in parameter_set.parameters} == bound
    assert {"plant.x_start[1]", "plant.v_start[1]", "plant.w_start[1]"} <= set(bound)
    stop_time = 0.2
    result = simulate_ssp(str(path), stop_time=stop_time, step_size=1e-3, parameter_set=parameter_set)
    runner = engines.run_fmpy(path, stop_time)
    assert len(runner.steps) == round(stop_time / 1e-3)
    for name in PLANT_OUTPUTS:
        assert np.array_equal(result[f"plant.{name}"][:len(runner.steps)], runner[f"plant.{name}"]), name
    x_start = [float(ssv_values(path)[f"plant.x_start[{i}]"]) for i in (1, 2, 3)]
    plain = simulate_ssp(str(path), stop_time=0.002, step_size=1e-3)
    # Without the set FMPy runs the FMUs' defaults: another system, which nothing reports.
    assert [plain[f"plant.x[{i}]"][0] for i in (1, 2, 3)] != [result[f"plant.x[{i}]"][0] for i in (1, 2, 3)]
    # With it the plant starts at the SSV's x_start (one step of falling from rest later).
    assert np.allclose([result[f"plant.x[{i}]"][0] for i in (1, 2, 3)], x_start, atol=1e-5)


def test_the_readmes_fmpy_call_runs_the_scenario(ssps, monkeypatch):
    """README.md's snippet, run as written (from the repository root; 0.2 s instead of 20 s)."""
    text = (ROOT / "README.md").read_text()
    snippet = next(block for block in text.split("```python\n")[1:] if "fmpy_parameter_set" in block)
    snippet = snippet.split("```", 1)[0]
    assert "stop_time=20.0" in snippet
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(snippet.replace("stop_time=20.0", "stop_time=0.2"), namespace)  # noqa: S102
    runner = engines.run_fmpy(ssps["tracking"], 0.2)
    for name in PLANT_OUTPUTS:
        assert np.array_equal(namespace["result"][f"plant.{name}"][:len(runner.steps)], runner[f"plant.{name}"]), name


# -- what the engines cannot run: FMI 3.0 --------------------------------------------------

def test_libcosim_cannot_load_an_fmi3_fmu():
    """libcosimpy 0.0.6 imports FMI 1.0 and 2.0 only (FMI 3.0 is libcosim's open issue #741):
    adding an FMI 3.0 FMU as a slave kills the process (SIGSEGV), so it is tried in a child."""
    script = f"""
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimSlave import CosimLocalSlave
execution = CosimExecution.from_step_size(step_size=1_000_000)
slave = CosimLocalSlave(fmu_path={str(DIST / "fmi3" / "Worksite.fmu")!r}, instance_name="worksite")
print("added", execution.add_local_slave(local_slave=slave), flush=True)
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert done.returncode != 0 and "added" not in done.stdout, (done.returncode, done.stdout[-500:])


def test_ecos_sees_no_element_of_an_fmi3_array():
    """Ecos 0.7.2 loads an FMI 3.0 FMU but knows each variable as one scalar under its base
    name: the Worksite's `f_e` (3 elements) has no `f_e[1]`, so its elements cannot be read
    or connected one by one (and our SSPs connect element by element)."""
    script = f"""
from ecospy import EcosSimulation, EcosSimulationStructure
structure = EcosSimulationStructure()
structure.add_model("worksite", {str(DIST / "fmi3" / "Worksite.fmu")!r})
simulation = EcosSimulation(structure=structure, step_size=1e-3)
simulation.init()
print("f_e", simulation.get_real("worksite::f_e"), flush=True)
try:
    simulation.get_real("worksite::f_e[1]")
    print("element found", flush=True)
except Exception as e:
    print("no element:", e, flush=True)
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "no element: No real property worksite::f_e[1] found!" in done.stdout, done.stdout[-2000:]
