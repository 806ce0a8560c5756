"""A thin, status-exact FMI 2.0 Co-Simulation driver on top of FMPy, for the tests.

FMPy's high-level wrappers raise `FMICallException` for any status above fmi2Warning and
hide the status itself; the tests need the exact status and the log line that explains it.
So `Instance` calls the raw ctypes functions that FMPy loaded (`slave.dll.fmi2Xxx`, whose
argtypes FMPy has set) and captures the FMU's log through its own `fmi2CallbackLogger`.

The logger is variadic (printf-style). The FMUs of this project always call it with the
format "%s" and the message as the one variadic argument; on x86-64 System V a variadic
call passes that argument in the same register as a sixth fixed argument, so a ctypes
callback with six fixed parameters reads the message unformatted. The format is recorded
too, and the tests check that it is always "%s" (otherwise the reading would be wrong and
an importer that formats would mangle messages containing '%').

FMPy's `FMU2Slave.freeInstance()` also unloads the library, so every instance gets its own
`FMU2Slave` object; FMPy's `addLoggerProxy` keeps one process-wide pointer to the last
logger, so it is never used here.
"""

from __future__ import annotations

import ctypes
import os
import zipfile
from ctypes import byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar, Iterable, Sequence

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy import calloc, free

REPO = Path(__file__).resolve().parents[1]
# QUADTOOL_FMU_DIR lets a run point at another set of built FMUs (and lets one check that a
# missing FMU fails loudly); the default is the build script's output.
DIST = Path(os.environ.get("QUADTOOL_FMU_DIR", REPO / "dist"))
BUILD_HINT = "run ./build-scripts/build-fmus.sh to build it"

PLANT = "QuadrotorTool"
# The plant's vector variables, by name.
VEC = (1, 2, 3)
X = [f"x[{i}]" for i in VEC]
V = [f"v[{i}]" for i in VEC]
W = [f"w[{i}]" for i in VEC]
Y = [f"y[{i}]" for i in VEC]
Y_DOT = [f"y_dot[{i}]" for i in VEC]
R = [f"R[{i},{j}]" for i in VEC for j in VEC]
# A motion of the plant that exercises every term of (1), (2), (4): thrust off gravity, body
# torque, contact force and torque, a tumbling start and an inertia with products of inertia.
DRIVEN_START = {
    "J[1,2]": 0.001, "J[2,1]": 0.001, "J[1,3]": -0.002, "J[3,1]": -0.002,
    "J[2,2]": 0.03, "J[3,3]": 0.05,
    "roll_start": 0.2, "pitch_start": -0.1, "yaw_start": 0.5,
    "v[1]": 0.3, "v[2]": 0.1, "v[3]": -0.2,
    "w[1]": 1.0, "w[2]": -0.5, "w[3]": 0.8,
}
DRIVEN_INPUTS = {
    "lambda": 12.0,
    "tau[1]": 0.05, "tau[2]": -0.03, "tau[3]": 0.02,
    "f_e[1]": 1.0, "f_e[2]": -2.0, "f_e[3]": 0.5,
    "tau_e[1]": 0.02, "tau_e[2]": 0.01, "tau_e[3]": -0.03,
}

# fmi2Status
OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
STATUS_NAMES = ["fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"]
# fmi2StatusKind
DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED = range(4)
CO_SIMULATION, MODEL_EXCHANGE = 1, 0

# The 34 functions of the FMI 2.0 Co-Simulation API (fmi2Functions.h, common + CS part).
FMI2_CS_FUNCTIONS = frozenset(
    """
    fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
    fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
    fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
    fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate
    fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
    fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
    fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
    fmi2GetBooleanStatus fmi2GetStringStatus
    """.split()
)
assert len(FMI2_CS_FUNCTIONS) == 34
# The 10 Model Exchange functions (fmi2Functions.h, ME part): one C API per binary, so every
# FMU exports them; only a model that declares <ModelExchange> accepts their calls.
FMI2_ME_FUNCTIONS = frozenset(
    """
    fmi2EnterEventMode fmi2NewDiscreteStates fmi2EnterContinuousTimeMode
    fmi2CompletedIntegratorStep fmi2SetTime fmi2SetContinuousStates fmi2GetEventIndicators
    fmi2GetContinuousStates fmi2GetDerivatives fmi2GetNominalsOfContinuousStates
    """.split()
)
assert len(FMI2_ME_FUNCTIONS) == 10
FMI2_FUNCTIONS = FMI2_CS_FUNCTIONS | FMI2_ME_FUNCTIONS

# The log categories the export layer declares (logging.rs).
LOG_CATEGORIES = (
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
)


def fmu_path(name: str) -> Path:
    """The built FMU `name`; fails the test (never skips) when it has not been built."""
    path = DIST / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: {BUILD_HINT}", pytrace=False)
    return path


def built_fmu_names() -> list[str]:
    """The FMUs to run the generic tests on: every .fmu in dist/, and always the plant (so a
    missing plant fails instead of silently shrinking the test set)."""
    names = {p.stem for p in DIST.glob("*.fmu")} if DIST.is_dir() else set()
    names.add(PLANT)
    return sorted(names)


# --------------------------------------------------------------------------------------
# Logging


_LoggerType = ctypes.CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)

# Every callback thunk and callback struct ever handed to an FMU stays referenced for the
# life of the process: an FMU may call its logger until (and during) fmi2FreeInstance, and a
# collected thunk is a crash, not a test failure.
_KEEP_ALIVE: list[object] = []


def _text(raw: bytes | None) -> str | None:
    return None if raw is None else raw.decode("utf-8", errors="replace")


@dataclass(frozen=True)
class LogRecord:
    instance_name: str | None
    status: int
    category: str | None
    format: str | None
    message: str | None

    def __str__(self) -> str:
        status = STATUS_NAMES[self.status] if 0 <= self.status < 6 else str(self.status)
        return f"[{self.category} {status}] {self.instance_name}: {self.message}"


class LogCapture:
    """A `fmi2CallbackLogger` that records what the FMU logs."""

    def __init__(self) -> None:
        self.records: list[LogRecord] = []

        def logger(env, instance_name, status, category, fmt, message):
            self.records.append(
                LogRecord(_text(instance_name), status, _text(category), _text(fmt), _text(message))
            )

        self.thunk = _LoggerType(logger)
        _KEEP_ALIVE.append(self.thunk)

    def callbacks(self, memory: bool = False, logger: bool = True) -> fmi2CallbackFunctions:
        """An `fmi2CallbackFunctions` with this logger (or NULL) and, if asked, FMPy's
        calloc/free (else NULL: the FMUs declare canNotUseMemoryManagementFunctions)."""
        functions = fmi2CallbackFunctions()
        if logger:
            functions.logger = ctypes.cast(self.thunk, fmi2CallbackLoggerTYPE)
        if memory:
            functions.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            functions.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        _KEEP_ALIVE.append(functions)
        return functions

    def clear(self) -> None:
        self.records.clear()

    def dump(self) -> str:
        return "\n".join(str(r) for r in self.records) or "(nothing logged)"

    def matching(self, category: str | None = None, *phrases: str) -> list[LogRecord]:
        return [
            r
            for r in self.records
            if (category is None or r.category == category)
            and all(p in (r.message or "") for p in phrases)
        ]

    def expect(self, category: str, *phrases: str) -> LogRecord:
        """The first record of `category` whose message contains every phrase."""
        found = self.matching(category, *phrases)
        assert found, (
            f"expected a {category} log line containing {phrases!r}; the FMU logged:\n{self.dump()}"
        )
        return found[0]


# --------------------------------------------------------------------------------------
# FMUs and instances


class MissingFmu:
    """Stands in for an FMU that has not been built: the first use inside a test fails it
    (a failure of the test itself, not an error of its fixture) with the command to run."""

    def __init__(self, name: str, path: Path) -> None:
        self.name = name
        self.path = path

    def __getattr__(self, attribute):
        pytest.fail(f"{self.path} is missing: {BUILD_HINT}", pytrace=False)


@dataclass
class ExtractedArchive:
    """A built FMU extracted into a directory, with its model description read (FMI 2.0 and 3.0
    alike); `variables` maps each variable's name to it. A subclass names the directory the FMUs
    are built into and what a missing one gives."""

    DIRECTORY: ClassVar[Path]

    name: str
    path: Path
    unzipdir: str
    md: object
    variables: dict = field(default_factory=dict)

    @classmethod
    def load(cls, name: str, into: Path):
        path = cls.DIRECTORY / f"{name}.fmu"
        if not path.is_file():
            return cls.missing(name, path)
        unzipdir = extract(str(path), unzipdir=str(into))
        md = read_model_description(unzipdir)
        return cls(name, path, str(unzipdir), md, {v.name: v for v in md.modelVariables})

    @classmethod
    def missing(cls, name: str, path: Path):
        raise NotImplementedError

    def zip_names(self) -> list[str]:
        with zipfile.ZipFile(self.path) as archive:
            return archive.namelist()


@dataclass
class ExtractedFmu(ExtractedArchive):
    """A built FMU, extracted once per test session; a missing one fails the test that uses it."""

    DIRECTORY: ClassVar[Path] = DIST

    @classmethod
    def missing(cls, name: str, path: Path) -> MissingFmu:
        return MissingFmu(name, path)

    @property
    def guid(self) -> str:
        return self.md.guid

    @property
    def library(self) -> Path:
        return Path(self.unzipdir, "binaries", "linux64", self.md.coSimulation.modelIdentifier + ".so")

    def vr(self, name_or_vr) -> int:
        if isinstance(name_or_vr, int):
            return name_or_vr
        return self.variables[name_or_vr].valueReference

    def select(self, **attributes) -> list:
        """Model variables whose attributes equal the given ones (e.g. causality="input")."""
        return [
            v
            for v in self.md.modelVariables
            if all(getattr(v, key) == value for key, value in attributes.items())
        ]

    def slave(self, instance_name: str = "inst") -> FMU2Slave:
        return FMU2Slave(
            guid=self.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )


class Instance:
    """One FMU instance driven through the raw C functions; every call returns the status."""

    def __init__(
        self,
        fmu: ExtractedFmu,
        instance_name: str = "inst",
        logging_on: bool = False,
        memory_callbacks: bool = False,
    ) -> None:
        self.fmu = fmu
        self.name = instance_name
        self.log = LogCapture()
        self.slave = fmu.slave(instance_name)
        self.callbacks = self.log.callbacks(memory=memory_callbacks)
        component = self.slave.dll.fmi2Instantiate(
            instance_name.encode(),
            CO_SIMULATION,
            fmu.guid.encode(),
            Path(fmu.unzipdir, "resources").as_uri().encode(),
            byref(self.callbacks),
            0,
            1 if logging_on else 0,
        )
        if not component:
            self.slave.freeLibrary()
            raise AssertionError(f"fmi2Instantiate of {fmu.name} returned NULL:\n{self.log.dump()}")
        self.slave.component = component
        self.component = component
        self.freed = False

    # -- raw access -------------------------------------------------------------------

    def call(self, function: str, *args) -> int:
        """Calls fmi2<function>(component, *args) and returns its status unchanged."""
        return getattr(self.slave.dll, function)(self.component, *args)

    def vr_array(self, names: Iterable) -> ctypes.Array:
        vrs = [self.fmu.vr(n) for n in names]
        return (c_uint * len(vrs))(*vrs)

    # -- life cycle -------------------------------------------------------------------

    def setup_experiment(self, start: float = 0.0, stop: float | None = None, tolerance: float | None = None) -> int:
        return self.call(
            "fmi2SetupExperiment",
            int(tolerance is not None),
            tolerance or 0.0,
            start,
            int(stop is not None),
            stop if stop is not None else 0.0,
        )

    def enter_initialization_mode(self) -> int:
        return self.call("fmi2EnterInitializationMode")

    def exit_initialization_mode(self) -> int:
        return self.call("fmi2ExitInitializationMode")

    def initialize(self, start_values: dict | None = None, start: float = 0.0, stop: float | None = None) -> None:
        """SetupExperiment, the start values (in Instantiated), Enter/ExitInitializationMode;
        asserts each step succeeds."""
        assert self.setup_experiment(start, stop) == OK, self.log.dump()
        if start_values:
            assert self.set_real(list(start_values), list(start_values.values())) == OK, self.log.dump()
        assert self.enter_initialization_mode() == OK, self.log.dump()
        status = self.exit_initialization_mode()
        assert status in (OK, WARNING), self.log.dump()

    def terminate(self) -> int:
        return self.call("fmi2Terminate")

    def reset(self) -> int:
        return self.call("fmi2Reset")

    def free(self) -> None:
        if not self.freed:
            self.freed = True
            self.slave.freeInstance()  # fmi2FreeInstance, then unloads this object's library handle

    # -- values -----------------------------------------------------------------------

    def get_values(self, kind: str, ctype, names: Sequence) -> tuple[int, list]:
        """fmi2Get<kind> (Real, Integer, Boolean) of `names` into a `ctype` array."""
        values = (ctype * len(names))()
        status = self.call(f"fmi2Get{kind}", self.vr_array(names), len(names), values)
        return status, list(values)

    def set_values(self, kind: str, ctype, names: Sequence, values: Sequence) -> int:
        """fmi2Set<kind> of `names` from a `ctype` array."""
        array = (ctype * len(values))(*values)
        return self.call(f"fmi2Set{kind}", self.vr_array(names), len(names), array)

    def get_real(self, names: Sequence) -> tuple[int, list[float]]:
        return self.get_values("Real", c_double, names)

    def real(self, names: Sequence) -> list[float]:
        """The values, asserting fmi2OK."""
        status, values = self.get_real(names)
        assert status == OK, f"fmi2GetReal({list(names)}) returned {status}:\n{self.log.dump()}"
        return values

    def set_real(self, names: Sequence, values: Sequence[float]) -> int:
        return self.set_values("Real", c_double, names, values)

    def get_integer(self, names: Sequence) -> tuple[int, list[int]]:
        return self.get_values("Integer", c_int, names)

    def set_integer(self, names: Sequence, values: Sequence[int]) -> int:
        return self.set_values("Integer", c_int, names, values)

    def get_boolean(self, names: Sequence) -> tuple[int, list[bool]]:
        status, values = self.get_values("Boolean", c_int, names)
        return status, [bool(v) for v in values]

    def set_boolean(self, names: Sequence, values: Sequence[int]) -> int:
        return self.set_values("Boolean", c_int, names, values)

    # -- stepping and status ----------------------------------------------------------

    def do_step(self, t: float, h: float, no_set_prior: bool = True) -> int:
        return self.call("fmi2DoStep", t, h, int(no_set_prior))

    def real_status(self, kind: int) -> tuple[int, float]:
        value = c_double(-1.0)
        status = self.call("fmi2GetRealStatus", kind, byref(value))
        return status, value.value

    def boolean_status(self, kind: int) -> tuple[int, bool | None]:
        value = c_int(-1)
        status = self.call("fmi2GetBooleanStatus", kind, byref(value))
        return status, None if value.value == -1 else bool(value.value)

    # -- FMU state --------------------------------------------------------------------

    def get_state(self, existing: c_void_p | None = None) -> tuple[int, c_void_p]:
        handle = c_void_p(existing.value if existing is not None else None)
        status = self.call("fmi2GetFMUstate", byref(handle))
        return status, handle

    def set_state(self, handle: c_void_p | None) -> int:
        return self.call("fmi2SetFMUstate", handle)

    def free_state(self, handle: c_void_p) -> int:
        return self.call("fmi2FreeFMUstate", byref(handle))

    def serialize(self, handle: c_void_p) -> bytes:
        size = c_size_t(0)
        assert self.call("fmi2SerializedFMUstateSize", handle, byref(size)) == OK, self.log.dump()
        buffer = ctypes.create_string_buffer(size.value)
        assert self.call("fmi2SerializeFMUstate", handle, buffer, size) == OK, self.log.dump()
        return buffer.raw

    def deserialize(self, data: bytes) -> tuple[int, c_void_p]:
        buffer = ctypes.create_string_buffer(data, len(data))
        handle = c_void_p()
        status = self.call("fmi2DeSerializeFMUstate", buffer if data else None, len(data), byref(handle))
        return status, handle

    # -- convenience ------------------------------------------------------------------

    def run(self, t: float, h: float, steps: int, names: Sequence | None = None) -> tuple[float, list[list[float]]]:
        """`steps` steps of `h` from `t` (each asserted fmi2OK); returns the end time and,
        after each step, the values of `names`."""
        trace = []
        for _ in range(steps):
            status = self.do_step(t, h)
            assert status == OK, f"fmi2DoStep({t}, {h}) returned {status}:\n{self.log.dump()}"
            t += h
            if names:
                trace.append(self.real(names))
        return t, trace
