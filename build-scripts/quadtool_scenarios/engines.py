"""Runs an `.ssp` unchanged in a co-simulation engine: FMPy, libcosim, Ecos, or the project's
fast master `ssp-master` (fmu-src/ssp-master: libcosim's semantics, the fmi crate's importer).

The runners read only the SSP file (plus the stop time) and return a `Run`: the recorded
outputs (every output connector the SSD declares, named `<component>.<variable>`) at the
communication points, and how the run ended: "complete", "escape" (a component returned
fmi2Discard from fmi2DoStep: the plant's finite-time escape), "refused" (a component
refused initialization, e.g. the tracker's Prop. 1 check) or "failed" (anything else).

What each engine does, and how we read it (details and evidence in docs/scenarios.md):

FMPy 0.3.32, `fmpy.ssp.simulation.simulate_ssp`
  - ignores the SSD's ParameterBindings; it applies only the `parameter_set` argument (names
    `<component>.<variable>`) after fmi2SetupExperiment. `fmpy_parameter_set` builds that set
    from the SSD's own bindings, each SSV read with FMPy's `read_ssv`, so the values come from the
    SSP file and nowhere else;
  - starts every connector at 0.0 and does not propagate initial outputs: in the first step
    every FMU sees zero inputs;
  - per step, for each component in SSD order: set its inputs, fmi2DoStep, get its outputs;
    then copy outputs to inputs (a Jacobi master, outputs exchanged after every component
    has stepped). It records a row labelled with the step's *start* time holding the values
    at its *end*; here the time axis is shifted by one step so values carry their own time;
  - raises `FMICallException` for any status above fmi2Warning and discards the rows. On the
    plant's fmi2Discard the runner takes the last good time from the plant's own log line
    and runs the system again up to that time, so the result stops at the last good point.

libcosim (libcosimpy 0.0.6), `CosimExecution.from_ssp_file`
  - reads the component ParameterBindings and applies values to variables of causality
    parameter or input only (a bound output would be dropped with a warning, "Non-input
    causality"), before fmi2SetupExperiment. Our SSPs bind only parameters (the plant's
    initial state through x_start, v_start, w_start), so the runner adds nothing to what
    the loader does;
  - propagates initial values: in initialization mode it runs N rounds of "set inputs, get
    outputs, transfer" (N = number of FMUs), then exits initialization and transfers again,
    so the first step sees the consistent initial outputs;
  - per step: each FMU sets its inputs, steps and gets its outputs (in a thread pool), then
    all outputs are transferred: the same Jacobi exchange as FMPy's from the second step on;
  - times are integer nanoseconds: t_n = n * 1e6 ns, passed to the FMU as t_n / 1e9, and
    the step size is t_{n+1} - t_n computed in double;
  - on fmi2Discard the step fails ("Step not complete"), time and observers stay at the last
    good communication point; a failed initialization throws inside libcosim's thread pool
    and aborts the process (std::terminate). Each libcosim run therefore runs in a child
    Python process; the parent reads its results, its log (FMU messages on stderr) and, on
    an abort, the exception text libcosim prints.

Ecos (ecospy 0.7.2), `EcosSimulation(ssp_path=...)`, `init(parameter_set=NAME)`
  - applies only the ParameterSet named in `init` (the SSVs' `name`; ours are all named
    after the scenario), after fmi2EnterInitializationMode, to parameters and outputs alike;
  - propagates initial values as libcosim does (N rounds of set/get/transfer in
    initialization mode, exit, get, transfer) and steps the same Jacobi exchange; its clock
    is accumulated (t += h) as FMPy's; after each transfer it sets the new inputs and reads
    every output again, so a direct-feedthrough output is recorded for the next inputs;
  - ignores every FMI status: it reports a refused initialization as done and steps on past
    an fmi2Discard. It logs each FMU message at debug level on stdout. The runner (a child
    process, like libcosim's) stops after initialization when the log holds an fmi2Error of
    fmi2ExitInitializationMode ("refused"), and stops stepping when the plant's `diverged`
    output turns true ("escape", at the last good point).

ssp-master (fmu-src/ssp-master, the Python module `ssp_master`), the sweeps' default
  - a Jacobi master in Rust over the rust-fmi project's `fmi` crate (the importer), reading
    the SSP itself (SSD, SSVs, FMUs from the zip) with libcosim's semantics as the tests pin
    them: every bound value (parameters and initial outputs) set before
    fmi2SetupExperiment, initial outputs propagated (N rounds, exit, read), integer
    nanosecond clock; the same samples as libcosim, Booleans included (as 0/1);
  - in-process: a run is one call, about 2 us per communication step of the tracking system
    against libcosim's 35-95 us; fmi2Discard ends it as "escape" at the last good point, an
    error in initialization as "refused" (no abort: the FMU's message is returned).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time as clock
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from lxml import etree

from .ssp import NS

ENGINES = ("ssp-master", "libcosim", "fmpy", "ecos")


@dataclass
class Run:
    scenario: str
    engine: str
    status: str
    """"complete", "escape", "refused" or "failed"."""
    message: str
    """Why the run ended early: the FMU's log line (or the engine's error), else ""."""
    steps: np.ndarray
    """Communication-point index n of each sample (t_n = n h)."""
    time: np.ndarray
    data: dict[str, np.ndarray]
    step_size: float
    last_time: float
    """Last good communication point, s."""
    log: list[str] = field(default_factory=list)
    """Non-OK messages of the FMUs (warnings, discards, errors) and engine errors."""
    wall_time: float = 0.0

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]

    def vector(self, name: str) -> np.ndarray:
        """`plant.y` -> (n, 3) array of plant.y[1..3]."""
        return np.column_stack([self.data[f"{name}[{i}]"] for i in (1, 2, 3)])

    def matrix(self, name: str) -> np.ndarray:
        """`plant.R` -> (n, 3, 3) array."""
        return np.stack([np.column_stack([self.data[f"{name}[{i},{j}]"] for j in (1, 2, 3)])
                         for i in (1, 2, 3)], axis=1)

    def write_csv(self, path: Path) -> None:
        """RFC 4180 CSV: a header `time` and every output by its FMI name (`plant.R[1,1]` is
        quoted), then one row per communication point, each value the shortest decimal that
        reads back to the same double."""
        names = list(self.data)
        columns = [self.time] + [self.data[n].astype(float) for n in names]
        with open(path, "w", newline="") as f:
            writer = csv.writer(f, lineterminator="\r\n")
            writer.writerow(["time"] + names)
            writer.writerows([repr(float(v)) for v in row] for row in zip(*columns))


# -- the SSP as the runners read it -----------------------------------------------------

@dataclass
class SystemInfo:
    name: str
    stop_time: float
    step_size: float
    components: list[str]
    outputs: list[tuple[str, str, str]]  # (component, variable, type)
    bindings: dict[str, list[tuple[str, str, str]]]  # component -> [(name, type, value)]
    parameter_sets: list[str]
    """The names of the bound SSVs' ParameterSets, each once, in SSD order."""
    sources: dict[str, str]
    """Component -> its FMU inside the SSP (`resources/<id>.fmu`)."""


def read_system(ssp: Path) -> SystemInfo:
    """What the runners need from an SSP: outputs to record, bindings, experiment."""
    with zipfile.ZipFile(ssp) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
        components, outputs, bindings, parameter_sets, sources = [], [], {}, [], {}
        for c in root.iterfind("ssd:System/ssd:Elements/ssd:Component", NS):
            name = c.get("name")
            components.append(name)
            sources[name] = c.get("source")
            for connector in c.iterfind("ssd:Connectors/ssd:Connector", NS):
                if connector.get("kind") == "output":
                    typed = etree.QName(connector[0]).localname
                    outputs.append((name, connector.get("name"), typed))
            values = []
            for b in c.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
                ssv = etree.fromstring(z.read(b.get("source")))
                if ssv.get("name") not in parameter_sets:
                    parameter_sets.append(ssv.get("name"))
                for p in ssv.iterfind("ssv:Parameters/ssv:Parameter", NS):
                    typed = p[0]
                    values.append((p.get("name"), etree.QName(typed).localname, typed.get("value")))
            bindings[name] = values
        experiment = root.find("ssd:DefaultExperiment", NS)
        algorithm = experiment.find(".//osp:FixedStepAlgorithm", NS)
        return SystemInfo(root.get("name"), float(experiment.get("stopTime")),
                          float(algorithm.get("baseStepSize")), components, outputs, bindings,
                          parameter_sets, sources)


# -- FMPy --------------------------------------------------------------------------------

def fmpy_parameter_set(ssp: Path):
    """Every value the SSP's component ParameterBindings bind, as the one parameter set that
    FMPy's `simulate_ssp(path, ..., parameter_set=...)` applies (it ignores the bindings
    themselves): names `<component>.<variable>`, each SSV read with FMPy's own `read_ssv`
    (which validates it against the SSP 1.0 XSD). For users: README.md, docs/importers.md."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssv

    with zipfile.ZipFile(ssp) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    parameter_set = ParameterSet(name="bindings")
    for component in root.iterfind("ssd:System/ssd:Elements/ssd:Component", NS):
        for binding in component.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            for p in read_ssv(str(ssp), resource=binding.get("source")).parameters:
                parameter_set.parameters.append(
                    Parameter(name=f"{component.get('name')}.{p.name}", type=p.type, value=p.value, unit=p.unit))
    return parameter_set


_FMPY_LOG = re.compile(r"^\[(WARNING|DISCARD|ERROR|FATAL)\] (.*)$")
_STOPPED_AT = re.compile(r"stopped at t = ([0-9.eE+-]+)")


def run_fmpy(ssp: Path, stop_time: float | None = None, progress=None) -> Run:
    from fmpy.fmi1 import FMICallException
    from fmpy.ssp.simulation import simulate_ssp

    info = read_system(ssp)
    stop_time = info.stop_time if stop_time is None else stop_time
    h = info.step_size
    parameter_set = fmpy_parameter_set(ssp)
    started = clock.perf_counter()

    def simulate(until):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):  # FMPy's default logger prints FMU messages
            try:
                return simulate_ssp(str(ssp), stop_time=until, step_size=h,
                                    parameter_set=parameter_set), None, out.getvalue()
            except FMICallException as e:
                return None, e, out.getvalue()

    result, error, text = simulate(stop_time)
    log = [f"{m.group(1)}: {m.group(2)}" for line in text.splitlines() if (m := _FMPY_LOG.match(line))]
    status, message, last_time = "complete", "", None
    if error is not None:
        reason = next((line.split(": ", 1)[1] for line in log if not line.startswith("WARNING")), str(error))
        if error.function == "fmi2DoStep" and error.status == 2:
            status, message = "escape", reason
            stopped = _STOPPED_AT.search(reason)
            last_time = float(stopped.group(1)) if stopped else None
            if last_time is not None and last_time >= h:
                # The rows of the failed run are lost: run again up to the last good point.
                result, again, _ = simulate(last_time - 0.5 * h)
                if again is not None:
                    raise RuntimeError(f"FMPy re-run of {info.name} up to {last_time} s failed: {again}")
        elif error.function in ("fmi2ExitInitializationMode", "fmi2EnterInitializationMode",
                                "fmi2Instantiate", "fmi2SetupExperiment", "fmi2SetReal", "fmi2SetInteger"):
            status, message = "refused", reason
        else:
            status, message = "failed", reason
        log.append(f"engine: {error}")
    if result is not None and len(result):
        # simulate_ssp labels each row with the start of its step; the values are its end's.
        # It loops `while time < stop_time` on an accumulated time, so it can take one step
        # more than stop_time / h (10 000 x 0.001 sums to 9.999999999999897): keep the steps
        # up to stop_time.
        keep = min(len(result), int(round(stop_time / h)))
        steps = np.arange(1, keep + 1)
        names = [f"{c}.{v}" for c, v, _ in info.outputs]
        data = {n: np.asarray(result[n][:keep]) for n in names}
    else:
        steps = np.zeros(0, dtype=int)
        data = {f"{c}.{v}": np.zeros(0) for c, v, _ in info.outputs}
    if last_time is None:
        last_time = float(steps[-1] * h) if len(steps) else 0.0
    return Run(info.name, "fmpy", status, message, steps, steps * h, data, h, last_time, log,
               clock.perf_counter() - started)


# -- libcosim ----------------------------------------------------------------------------

_LIBCOSIM_FMI_LOG = re.compile(r"\[FMI status=(warning|discard|error|fatal), category=[^\]]*\] (.*)$")
_TERMINATE = re.compile(r"what\(\):\s*(.*)$")


def _libcosim_child(ssp: Path, stop_time: float, out: Path, chunk: int) -> None:
    """Runs in a child process (see `run_libcosim`): writes `out` (.npz) and reports
    progress on stdout as `@progress <t>` lines."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import get_last_error_message

    # DEBUG: libcosim logs the FMUs' fmi2Discard messages at debug level (TRACE would also
    # switch on the FMUs' logAll category).
    log_output_level(CosimLogLevel.DEBUG)
    info = read_system(ssp)
    execution = CosimExecution.from_ssp_file(str(ssp))
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    variables = {name: {v.name.decode(): v for v in execution.slave_variables(i)} for name, i in index.items()}

    n_steps = int(round(stop_time / info.step_size))
    observer = CosimObserver.create_time_series(buffer_size=n_steps + 2)
    execution.add_observer(observer)
    recorded = []
    for component, name, typed in info.outputs:
        kind = {"Real": CosimVariableType.REAL, "Integer": CosimVariableType.INTEGER}.get(typed)
        if kind is None:
            continue  # the time-series observer samples Real and Integer only
        observer.start_time_series(index[component], variables[component][name].reference, kind)
        recorded.append((component, name, kind))

    done, ok = 0, True
    while done < n_steps and ok:
        k = min(chunk, n_steps - done)
        ok = execution.step(k)
        status = execution.status()
        done = int(round(status.current_time * 1e-9 / info.step_size))
        print(f"@progress {status.current_time * 1e-9!r}", flush=True)
    error = "" if ok else get_last_error_message()
    current = execution.status().current_time
    n_done = int(round(current * 1e-9 / info.step_size))

    arrays = {}
    steps = times = None
    for component, name, kind in recorded:
        ref = variables[component][name].reference
        read = observer.time_series_real_samples if kind == CosimVariableType.REAL else observer.time_series_integer_samples
        # libcosimpy trims its sample arrays by counting entries whose step number is 0, so a
        # read that starts at step 0 loses its last sample: read step 0 alone, then 1..n.
        t0, s0, v0 = read(index[component], ref, 0, 2)
        t, s, v = read(index[component], ref, 1, n_done) if n_done else ([], [], [])
        step_numbers = np.array(list(s0[:1]) + list(s), dtype=np.int64)
        if steps is None:
            steps = step_numbers
            times = np.array(list(t0[:1]) + list(t), dtype=np.int64)
        elif not np.array_equal(steps, step_numbers):
            raise RuntimeError(f"libcosim samples of {component}.{name} are not aligned")
        arrays[f"{component}.{name}"] = np.array(list(v0[:1]) + list(v), dtype=float)
    np.savez(out, __steps=steps, __time_ns=times, **arrays)
    print("@done " + json.dumps({"ok": bool(ok), "error": error, "current_time_ns": int(current)}), flush=True)


@dataclass
class _ChildResult:
    """What a child run (`python -m quadtool_scenarios.engines <kind>-child ...`) left."""

    done: dict | None
    """Its `@done` report; None if the process died before writing it."""
    stepped: bool
    """Whether any step was reported (a death before that is one in initialization)."""
    console: list[str]
    """Its stdout, less the `@` lines: where libcosim and Ecos write their logs."""
    stderr: str
    returncode: int
    arrays: dict[str, np.ndarray]
    """The `.npz` it wrote (empty if it died)."""


def _run_child(kind: str, ssp: Path, stop_time: float, chunk: int, progress, go_on=None) -> _ChildResult:
    """Runs `_<kind>_child` in a child Python process: an engine that aborts or crashes takes
    only the child down, and the child's stdout (the engine's log) is the parent's to read.
    A child that reports `@initialized` waits for `go` or `stop` on its stdin: `go_on(console)`
    decides from the log so far (default: go)."""
    with tempfile.TemporaryDirectory(prefix=f"{kind}-run-") as tmp:
        out = Path(tmp) / "result.npz"
        stderr_path = Path(tmp) / "stderr.txt"
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).resolve().parent.parent)]
                                            + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
        with open(stderr_path, "w") as err:
            child = subprocess.Popen(
                [sys.executable, "-m", "quadtool_scenarios.engines", f"{kind}-child", str(ssp),
                 repr(float(stop_time)), str(out), str(chunk)],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err, text=True, env=env, cwd=tmp)
            done, console, stepped = None, [], False
            for line in child.stdout:
                if not line.startswith("@"):
                    console.append(line.rstrip("\n"))
                if line.startswith("@progress "):
                    stepped = True  # libcosim initializes on the first step: that one passed
                    if progress is not None:
                        progress(float(line.split()[1]), stop_time)
                elif line.startswith("@initialized"):
                    child.stdin.write("go\n" if go_on is None or go_on(console) else "stop\n")
                    child.stdin.flush()
                elif line.startswith("@done "):
                    done = json.loads(line[len("@done "):])
            child.stdin.close()
            returncode = child.wait()
        stderr = stderr_path.read_text(errors="replace")
        arrays = {}
        if done is not None and returncode == 0:
            with np.load(out) as result:
                arrays = {k: result[k] for k in result.files}
    return _ChildResult(done, stepped, console, stderr, returncode, arrays)


def run_libcosim(ssp: Path, stop_time: float | None = None, progress=None, chunk: int = 500) -> Run:
    """Runs `ssp` in libcosim in a child process (libcosim aborts the whole process when an
    FMU fails during initialization)."""
    ssp = Path(ssp).resolve()
    info = read_system(ssp)
    stop_time = info.stop_time if stop_time is None else stop_time
    h = info.step_size
    started = clock.perf_counter()
    child = _run_child("libcosim", ssp, stop_time, chunk, progress)
    log = [f"{m.group(1).upper()}: {m.group(2)}" for line in child.console + child.stderr.splitlines()
           if (m := _LIBCOSIM_FMI_LOG.search(line))]
    if child.done is None:
        # The child died: libcosim aborts on an exception in its initialization.
        what = [m.group(1) for line in child.stderr.splitlines() if (m := _TERMINATE.search(line))]
        tail = "\n".join(child.stderr.strip().splitlines()[-5:])
        reason = what[-1] if what else f"libcosim child exited with {child.returncode}: {tail}"
        reason = re.sub(r"^Model error: ", "", reason)
        errors = [line for line in log if line.startswith("ERROR")]
        message = errors[-1][len("ERROR: "):] if errors else reason
        log.append(f"engine: process aborted ({child.returncode}): {reason}")
        # Died before its first step completed: in initialization, i.e. an FMU refused it.
        status = "refused" if not child.stepped else "failed"
        return _empty_run(info, "libcosim", status, message, log, started)
    if child.returncode != 0:
        raise RuntimeError(f"libcosim child exited with {child.returncode}:\n{child.stderr[-2000:]}")
    done = child.done
    steps = child.arrays["__steps"]
    data = {k: v for k, v in child.arrays.items() if not k.startswith("__")}
    time_axis = child.arrays["__time_ns"] * 1e-9
    status, message = "complete", ""
    if not done["ok"]:
        discards = [line for line in log if line.startswith("DISCARD")]
        if discards:
            status, message = "escape", discards[-1][len("DISCARD: "):]
        else:
            status, message = "failed", done["error"]
        log.append(f"engine: {done['error'].strip()}")
    return Run(info.name, "libcosim", status, message, steps, time_axis, data, h,
               done["current_time_ns"] * 1e-9, log, clock.perf_counter() - started)


def _empty_run(info: SystemInfo, engine: str, status: str, message: str, log: list[str], started: float) -> Run:
    """A run that ended before its first communication point."""
    empty = {f"{c}.{v}": np.zeros(0) for c, v, typed in info.outputs if typed in ("Real", "Integer")}
    return Run(info.name, engine, status, message, np.zeros(0, dtype=int), np.zeros(0), empty,
               info.step_size, 0.0, log, clock.perf_counter() - started)


# -- Ecos --------------------------------------------------------------------------------

# Ecos logs each FMU message at debug level as `[<FMU path>] fmi2<Status> <message>`.
_ECOS_FMI_LOG = re.compile(r"\[ecos\] \[debug\] \[([^\]]*)\] fmi2(Warning|Discard|Error|Fatal) (.*)$")


def _ecos_component(fmu_path: str, info: SystemInfo) -> str:
    """The component whose FMU Ecos names in a log line (it logs the extracted FMU's path,
    not the instance name)."""
    for component, source in info.sources.items():
        if fmu_path.endswith("/" + source):
            return component
    return fmu_path


def _ecos_child(ssp: Path, stop_time: float, out: Path, chunk: int) -> None:
    """Runs in a child process (see `run_ecos`): writes `out` (.npz), reports progress on
    stdout; Ecos writes its log to the same stdout."""
    from ecospy import EcosLib, EcosSimulation

    info = read_system(ssp)
    if len(info.parameter_sets) != 1:
        raise RuntimeError(f"{ssp}: Ecos applies one named ParameterSet, the SSP has {info.parameter_sets}")
    EcosLib.set_log_level("debug")  # the FMUs' messages (Ecos logs them at debug level)
    simulation = EcosSimulation(ssp_path=str(ssp), step_size=info.step_size)
    getters = {"Real": simulation.get_real, "Integer": simulation.get_integer, "Boolean": simulation.get_bool}
    recorded = [(f"{c}.{v}", f"{c}::{v}", getters[typed]) for c, v, typed in info.outputs]
    sys.stdout.flush()
    simulation.init(parameter_set=info.parameter_sets[0])
    print("@initialized", flush=True)
    # The parent reads the log so far: after a refusal Ecos would go on stepping.
    n_steps = int(round(stop_time / info.step_size)) if sys.stdin.readline().strip() == "go" else 0
    rows = [[get(identifier) for _, identifier, get in recorded]]  # t_0
    times = [simulation.get_time()]
    diverged = "plant::diverged" if ("plant", "diverged", "Boolean") in info.outputs else None
    ended = "complete" if n_steps else "stopped"
    for n in range(1, n_steps + 1):
        times.append(simulation.step(1))
        sys.stdout.flush()
        if diverged is not None and simulation.get_bool(diverged):
            # The plant discarded this step (Ecos ignores the status): it kept the last good
            # state, which the previous row holds.
            times.pop()
            ended = "diverged"
            break
        rows.append([get(identifier) for _, identifier, get in recorded])
        if n % chunk == 0:
            print(f"@progress {times[-1]!r}", flush=True)
    simulation.terminate()
    sys.stdout.flush()
    columns = np.array(rows, dtype=float).T
    np.savez(out, __steps=np.arange(len(rows)), __time=np.array(times),
             **{name: columns[i] for i, (name, _, _) in enumerate(recorded)})
    print("@done " + json.dumps({"ended": ended, "parameter_set": info.parameter_sets[0]}), flush=True)


def run_ecos(ssp: Path, stop_time: float | None = None, progress=None, chunk: int = 500) -> Run:
    """Runs `ssp` unchanged in Ecos (ecospy), with its one ParameterSet name, in a child
    process. Ecos ignores the FMI status of every call, so the runner reads the outcome itself:
    an FMU's fmi2Error from fmi2ExitInitializationMode in Ecos's log is a refusal (the run
    stops there, with no rows), and the plant's `diverged` output turning true is its
    fmi2Discard (the run stops at the last good point)."""
    ssp = Path(ssp).resolve()
    info = read_system(ssp)
    stop_time = info.stop_time if stop_time is None else stop_time
    started = clock.perf_counter()

    def fmu_messages(console):
        return [(_ecos_component(m.group(1), info), m.group(2).upper(), m.group(3))
                for line in console if (m := _ECOS_FMI_LOG.search(line))]

    def refusals(messages):
        return [text for _, status, text in messages
                if status in ("ERROR", "FATAL") and text.startswith("fmi2ExitInitializationMode")]

    child = _run_child("ecos", ssp, stop_time, chunk, progress,
                       go_on=lambda console: not refusals(fmu_messages(console)))
    messages = fmu_messages(child.console)
    log = [f"{status}: {component}: {text}" for component, status, text in messages]
    if child.done is None or child.returncode != 0:
        raise RuntimeError(f"Ecos child exited with {child.returncode}:\n{child.stderr[-2000:]}")
    if refusals(messages):
        log.append("engine: Ecos would go on stepping after the refusal (it ignores the status); "
                   "the runner stopped it after initialization")
        return _empty_run(info, "ecos", "refused", refusals(messages)[0], log, started)
    steps = child.arrays["__steps"]
    data = {k: v for k, v in child.arrays.items() if not k.startswith("__")}
    status, message = "complete", ""
    if child.done["ended"] == "diverged":
        discards = [text for _, status_, text in messages if status_ == "DISCARD"]
        status = "escape"
        message = discards[-1] if discards else "plant.diverged turned true"
    elif any(s in ("ERROR", "FATAL") for _, s, _ in messages):
        status, message = "failed", next(t for _, s, t in messages if s in ("ERROR", "FATAL"))
    # Ecos's clock is accumulated (t += h): the step index gives each sample its time t_n = n h.
    return Run(info.name, "ecos", status, message, steps, steps * info.step_size, data, info.step_size,
               float(steps[-1] * info.step_size), log, clock.perf_counter() - started)


# -- ssp-master ---------------------------------------------------------------------------

def run_ssp_master(ssp: Path, stop_time: float | None = None, progress=None, time_base: str = "nanoseconds") -> Run:
    """Runs `ssp` in the project's Rust master (the `ssp_master` module, built by
    ./build-scripts/python-env.sh) in this process, with `time_base` libcosim's clock
    ("nanoseconds") or FMPy's and Ecos's ("accumulated", t += h: what a difference to Ecos owes
    to the clock)."""
    try:
        import ssp_master
    except ImportError as e:
        raise RuntimeError("the ssp_master module is not installed in this Python: run "
                           "./build-scripts/python-env.sh (it builds fmu-src/ssp-master with maturin)") from e
    info = read_system(ssp)
    stop_time = info.stop_time if stop_time is None else stop_time
    started = clock.perf_counter()
    out = ssp_master.run(str(ssp), float(stop_time), time_base)
    rows, names = out["rows"], out["names"]
    values = np.frombuffer(out["values"], dtype="<f8").reshape(rows, len(names))
    data = {name: values[:, i].copy() for i, name in enumerate(names)}
    steps = np.arange(rows, dtype=np.int64)
    if progress is not None:
        progress(out["last_time_ns"] * 1e-9, stop_time)
    # libcosim's time axis: the integer nanoseconds of each point, times 1e-9.
    return Run(info.name, "ssp-master", out["status"], out["message"], steps,
               (steps * out["step_size_ns"]) * 1e-9, data, info.step_size, out["last_time_ns"] * 1e-9,
               list(out["log"]), clock.perf_counter() - started)


def run(engine: str, ssp: Path, stop_time: float | None = None, progress=None) -> Run:
    if engine == "ssp-master":
        return run_ssp_master(Path(ssp), stop_time, progress)
    if engine == "libcosim":
        return run_libcosim(Path(ssp), stop_time, progress)
    if engine == "fmpy":
        return run_fmpy(Path(ssp), stop_time, progress)
    if engine == "ecos":
        return run_ecos(Path(ssp), stop_time, progress)
    raise ValueError(f"unknown engine {engine!r}; known: {', '.join(ENGINES)}")


def compare(a: Run, b: Run, names=None) -> dict[str, float]:
    """Largest absolute difference of each common output over the common steps."""
    common, ia, ib = np.intersect1d(a.steps, b.steps, return_indices=True)
    names = names or [n for n in a.data if n in b.data]
    return {n: float(np.max(np.abs(a.data[n][ia].astype(float) - b.data[n][ib].astype(float))))
            if len(common) else math.nan for n in names}


if __name__ == "__main__":
    children = {"libcosim-child": _libcosim_child, "ecos-child": _ecos_child}
    if len(sys.argv) == 6 and sys.argv[1] in children:
        children[sys.argv[1]](Path(sys.argv[2]), float(sys.argv[3]), Path(sys.argv[4]), int(sys.argv[5]))
    else:
        sys.exit("usage: python -m quadtool_scenarios.engines {libcosim,ecos}-child SSP STOP_TIME OUT.npz CHUNK")
