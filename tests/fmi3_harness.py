"""A thin, status-exact FMI 3.0 Co-Simulation driver on top of FMPy, for the tests: the FMI 3.0
counterpart of `fmi2_harness.Instance`. It calls the raw ctypes functions FMPy loaded (their
argtypes set by FMPy's `FMU3Slave`), so every status comes back unchanged, and it records the
FMU's log through its own `fmi3LogMessageCallback` (not variadic in FMI 3.0).

FMI 3.0 value references name whole arrays: `x` is one Float64 of 3 values, `R` one of 9
(row-major); `time` is value reference 0.
"""

from __future__ import annotations

import ctypes
import os
from ctypes import byref, c_bool, c_double, c_int32, c_size_t, c_uint, c_uint8, c_void_p
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Sequence

import pytest
from fmpy.fmi3 import FMU3Slave, fmi3IntermediateUpdateCallback, fmi3LogMessageCallback

from fmi2_harness import BUILD_HINT, DIST, OK, STATUS_NAMES, ExtractedArchive

DIST3 = Path(os.environ.get("QUADTOOL_FMU3_DIR", DIST / "fmi3"))

# Every function of fmi3Functions.h: FMI 3.0 importers resolve them all.
FMI3_FUNCTIONS = frozenset(
    """
    fmi3GetVersion fmi3SetDebugLogging fmi3InstantiateModelExchange fmi3InstantiateCoSimulation
    fmi3InstantiateScheduledExecution fmi3FreeInstance fmi3EnterInitializationMode
    fmi3ExitInitializationMode fmi3EnterEventMode fmi3Terminate fmi3Reset
    fmi3GetFloat32 fmi3GetFloat64 fmi3GetInt8 fmi3GetUInt8 fmi3GetInt16 fmi3GetUInt16 fmi3GetInt32
    fmi3GetUInt32 fmi3GetInt64 fmi3GetUInt64 fmi3GetBoolean fmi3GetString fmi3GetBinary fmi3GetClock
    fmi3SetFloat32 fmi3SetFloat64 fmi3SetInt8 fmi3SetUInt8 fmi3SetInt16 fmi3SetUInt16 fmi3SetInt32
    fmi3SetUInt32 fmi3SetInt64 fmi3SetUInt64 fmi3SetBoolean fmi3SetString fmi3SetBinary fmi3SetClock
    fmi3GetNumberOfVariableDependencies fmi3GetVariableDependencies
    fmi3GetFMUState fmi3SetFMUState fmi3FreeFMUState fmi3SerializedFMUStateSize
    fmi3SerializeFMUState fmi3DeserializeFMUState
    fmi3GetDirectionalDerivative fmi3GetAdjointDerivative
    fmi3EnterConfigurationMode fmi3ExitConfigurationMode
    fmi3GetIntervalDecimal fmi3GetIntervalFraction fmi3GetShiftDecimal fmi3GetShiftFraction
    fmi3SetIntervalDecimal fmi3SetIntervalFraction fmi3SetShiftDecimal fmi3SetShiftFraction
    fmi3EvaluateDiscreteStates fmi3UpdateDiscreteStates
    fmi3EnterContinuousTimeMode fmi3CompletedIntegratorStep fmi3SetTime fmi3SetContinuousStates
    fmi3GetContinuousStateDerivatives fmi3GetEventIndicators fmi3GetContinuousStates
    fmi3GetNominalsOfContinuousStates fmi3GetNumberOfEventIndicators fmi3GetNumberOfContinuousStates
    fmi3EnterStepMode fmi3GetOutputDerivatives fmi3DoStep fmi3ActivateModelPartition
    """.split()
)
assert len(FMI3_FUNCTIONS) == 75

_KEEP_ALIVE: list[object] = []


@dataclass(frozen=True)
class LogRecord3:
    status: int
    category: str
    message: str

    def __str__(self) -> str:
        status = STATUS_NAMES[self.status] if 0 <= self.status < 5 else str(self.status)
        return f"[{self.category} {status.replace('fmi2', 'fmi3')}] {self.message}"


@dataclass
class ExtractedFmu3(ExtractedArchive):
    """A built FMI 3.0 FMU; a missing one fails the test at once."""

    DIRECTORY: ClassVar[Path] = DIST3

    @classmethod
    def missing(cls, name: str, path: Path):
        pytest.fail(f"{path} is missing: {BUILD_HINT}", pytrace=False)

    @property
    def library(self) -> Path:
        return Path(self.unzipdir, "binaries", "x86_64-linux", self.md.coSimulation.modelIdentifier + ".so")

    def size(self, name: str) -> int:
        """The number of values of variable `name` (the product of its dimensions)."""
        n = 1
        for dimension in self.variables[name].dimensions:
            n *= int(dimension.start)
        return n


class Instance3:
    """One FMI 3.0 CS (or, with `model_exchange`, ME) instance through the raw C functions;
    every call returns the status."""

    def __init__(self, fmu: ExtractedFmu3, name: str = "inst", logging_on: bool = False,
                 token: str | None = None, event_mode_used: bool = False,
                 model_exchange: bool = False) -> None:
        self.fmu = fmu
        self.records: list[LogRecord3] = []

        def log(env, status, category, message):
            self.records.append(LogRecord3(status, (category or b"").decode(), (message or b"").decode()))

        self.callback = fmi3LogMessageCallback(log)
        _KEEP_ALIVE.append(self.callback)
        self.slave = FMU3Slave(
            guid=fmu.md.guid,
            unzipDirectory=fmu.unzipdir,
            modelIdentifier=fmu.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        token_bytes = (token if token is not None else fmu.md.guid).encode()
        if model_exchange:  # the same C functions as FMU3Slave's, argtypes set by FMPy
            self.instance = self.slave.dll.fmi3InstantiateModelExchange(
                name.encode(), token_bytes, None, False, logging_on, None, self.callback)
        else:
            self.instance = self.slave.dll.fmi3InstantiateCoSimulation(
                name.encode(),
                token_bytes,
                None,
                False,
                logging_on,
                event_mode_used,
                False,
                None,
                0,
                None,
                self.callback,
                fmi3IntermediateUpdateCallback(),
            )
        self.freed = not self.instance
        if not self.instance:
            return
        self.slave.component = self.instance

    def dump(self) -> str:
        return "\n".join(str(r) for r in self.records) or "(nothing logged)"

    def expect(self, *phrases: str) -> LogRecord3:
        for record in self.records:
            if all(p in record.message for p in phrases):
                return record
        raise AssertionError(f"expected a log line containing {phrases!r}; the FMU logged:\n{self.dump()}")

    def call(self, function: str, *args) -> int:
        return getattr(self.slave.dll, function)(self.instance, *args)

    def free(self) -> None:
        if not self.freed:
            self.freed = True
            self.slave.freeInstance()
        else:
            self.slave.freeLibrary()

    # -- life cycle ---------------------------------------------------------------------

    def enter_initialization_mode(self, start: float = 0.0, stop: float | None = None) -> int:
        return self.call("fmi3EnterInitializationMode", False, 0.0, start, stop is not None,
                         stop if stop is not None else 0.0)

    def exit_initialization_mode(self) -> int:
        return self.call("fmi3ExitInitializationMode")

    # -- values -------------------------------------------------------------------------

    def vrs(self, names: Sequence[str]) -> ctypes.Array:
        values = [self.fmu.variables[n].valueReference for n in names]
        return (c_uint * len(values))(*values)

    def count(self, names: Sequence[str]) -> int:
        return sum(self.fmu.size(n) for n in names)

    def get_float64(self, names: Sequence[str], n_values: int | None = None) -> tuple[int, list[float]]:
        n = self.count(names) if n_values is None else n_values
        values = (c_double * max(n, 1))()
        status = self.call("fmi3GetFloat64", self.vrs(names), len(names), values, n)
        return status, list(values)[:n]

    def float64(self, names: Sequence[str]) -> list[float]:
        status, values = self.get_float64(names)
        assert status == OK, f"fmi3GetFloat64({list(names)}) returned {status}:\n{self.dump()}"
        return values

    def set_float64(self, names: Sequence[str], values: Sequence[float], n_values: int | None = None) -> int:
        array = (c_double * max(len(values), 1))(*values)
        n = len(values) if n_values is None else n_values
        return self.call("fmi3SetFloat64", self.vrs(names), len(names), array, n)

    def _get(self, function: str, ctype, names: Sequence[str]) -> tuple[int, list]:
        """fmi3Get<Type> of every value of `names` into a `ctype` array: the status and values."""
        n = self.count(names)
        values = (ctype * n)()
        return self.call(function, self.vrs(names), len(names), values, n), list(values)

    def _set(self, function: str, names: Sequence[str], array, n_values: int) -> int:
        return self.call(function, self.vrs(names), len(names), array, n_values)

    def get_int32(self, names: Sequence[str]) -> tuple[int, list[int]]:
        return self._get("fmi3GetInt32", c_int32, names)

    def set_int32(self, names: Sequence[str], values: Sequence[int]) -> int:
        return self._set("fmi3SetInt32", names, (c_int32 * len(values))(*values), len(values))

    def get_boolean(self, names: Sequence[str]) -> tuple[int, list[bool]]:
        return self._get("fmi3GetBoolean", c_bool, names)

    def set_boolean_bytes(self, names: Sequence[str], values: Sequence[int]) -> int:
        """fmi3SetBoolean with raw bytes (a C bool other than 0 or 1 must be refused)."""
        array = (c_uint8 * len(values))(*values)
        return self._set("fmi3SetBoolean", names, ctypes.cast(array, ctypes.POINTER(c_bool)), len(values))

    # -- stepping -------------------------------------------------------------------------

    def do_step(self, t: float, h: float) -> tuple[int, bool, float]:
        """fmi3DoStep: the status, terminateSimulation and lastSuccessfulTime."""
        event, terminate, early, last = c_bool(), c_bool(), c_bool(), c_double(-1.0)
        status = self.call("fmi3DoStep", t, h, True, byref(event), byref(terminate), byref(early), byref(last))
        assert not event.value and not early.value
        return status, terminate.value, last.value

    # -- FMU state ------------------------------------------------------------------------

    def get_state(self) -> tuple[int, c_void_p]:
        handle = c_void_p()
        return self.call("fmi3GetFMUState", byref(handle)), handle

    def set_state(self, handle: c_void_p) -> int:
        return self.call("fmi3SetFMUState", handle)

    def serialize(self, handle: c_void_p) -> bytes:
        size = c_size_t(0)
        assert self.call("fmi3SerializedFMUStateSize", handle, byref(size)) == OK, self.dump()
        buffer = (ctypes.c_uint8 * size.value)()
        assert self.call("fmi3SerializeFMUState", handle, buffer, size) == OK, self.dump()
        return bytes(buffer)

    def deserialize(self, data: bytes) -> tuple[int, c_void_p]:
        buffer = (ctypes.c_uint8 * len(data)).from_buffer_copy(data)
        handle = c_void_p()
        return self.call("fmi3DeserializeFMUState", buffer, len(data), byref(handle)), handle
