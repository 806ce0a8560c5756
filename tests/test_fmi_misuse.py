"""The misuse matrix of the FMI 2.0 export layer, run on every FMU in dist/.

Each row makes one mistake an importer can make and checks both the returned status and
that the FMU said why, through its logger: the category, and the key phrases of the
message (which names the FMI function, the state, the value reference and the variable).
Variables are picked from each FMU's modelDescription by their role, so the same rows apply
to every FMU built with the layer; a row whose kind of variable an FMU does not have is
skipped for that FMU with the reason.
"""

from __future__ import annotations

import ctypes
import math
import struct
import zlib
from ctypes import byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from pathlib import Path

import pytest

from fmi2_harness import (
    CO_SIMULATION,
    DISCARD,
    DO_STEP_STATUS,
    ERROR,
    LAST_SUCCESSFUL_TIME,
    LOG_CATEGORIES,
    MODEL_EXCHANGE,
    OK,
    PENDING_STATUS,
    TERMINATED,
    Instance,
    LogCapture,
    built_fmu_names,
)

H = 1e-3


# --------------------------------------------------------------------------------------
# Variables by role


def _first(fmu, what, predicate):
    for v in fmu.md.modelVariables:
        if predicate(v):
            return v
    pytest.skip(f"{fmu.name} has no {what}")


def any_real(fmu):
    return _first(fmu, "Real variable", lambda v: v.type == "Real")


def real_input(fmu):
    return _first(fmu, "Real input", lambda v: v.type == "Real" and v.causality == "input")


def calculated_output(fmu):
    return _first(fmu, "calculated Real output",
                  lambda v: v.type == "Real" and v.causality == "output" and v.initial == "calculated")


def fixed_parameter(fmu):
    return _first(fmu, "fixed Real parameter",
                  lambda v: v.type == "Real" and v.causality == "parameter" and v.variability == "fixed")


def exact_output(fmu):
    return _first(fmu, "Real output with initial=\"exact\"",
                  lambda v: v.type == "Real" and v.causality == "output" and v.initial == "exact")


def settable_real(fmu):
    """A Real that may be set after initialization (an input), else before it (a parameter)."""
    for v in fmu.md.modelVariables:
        if v.type == "Real" and v.causality == "input":
            return v, True
    return fixed_parameter(fmu), False


def unknown_vr(fmu) -> int:
    return max(v.valueReference for v in fmu.md.modelVariables) + 1


def phrase_for(v) -> tuple[str, str]:
    """How the messages name a variable: its name and its value reference."""
    return v.name, f"value reference {v.valueReference}"


# --------------------------------------------------------------------------------------
# States


PHASES = ("Instantiated", "InitializationMode", "StepComplete", "Terminated")


def bring_to(instance: Instance, phase: str) -> None:
    if phase == "Instantiated":
        return
    assert instance.setup_experiment() == OK
    assert instance.enter_initialization_mode() == OK
    if phase == "InitializationMode":
        return
    assert instance.exit_initialization_mode() in (OK, 1), instance.log.dump()
    if phase == "StepComplete":
        return
    assert instance.terminate() == OK
    assert phase == "Terminated"


def still_usable(instance: Instance, phase: str) -> None:
    """A call that is valid in `phase` still succeeds: the refused call changed nothing."""
    if phase == "Instantiated":
        assert instance.setup_experiment() == OK
        assert instance.enter_initialization_mode() == OK
    elif phase == "InitializationMode":
        assert instance.exit_initialization_mode() in (OK, 1)
    elif phase == "StepComplete":
        assert instance.do_step(0.0, H) == OK
        assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, H)
    elif phase == "Terminated":
        assert instance.boolean_status(TERMINATED)[0] == OK
        assert instance.reset() == OK
    else:
        raise AssertionError(phase)


def _args(instance: Instance, function: str):
    vr = instance.vr_array([any_real(instance.fmu).valueReference])
    reals = (c_double * 1)(0.0)
    ints = (c_int * 1)(0)
    order = (c_int * 1)(1)
    return {
        "fmi2DoStep": (0.0, H, 1),
        "fmi2SetupExperiment": (0, 0.0, 0.0, 0, 0.0),
        "fmi2EnterInitializationMode": (),
        "fmi2ExitInitializationMode": (),
        "fmi2Terminate": (),
        "fmi2CancelStep": (),
        "fmi2GetReal": (vr, 1, reals),
        "fmi2SetReal": (vr, 1, reals),
        "fmi2GetBoolean": (vr, 1, ints),
        "fmi2SetBoolean": (vr, 1, ints),
        "fmi2GetRealStatus": (LAST_SUCCESSFUL_TIME, byref(c_double())),
        "fmi2GetBooleanStatus": (TERMINATED, byref(c_int())),
        "fmi2GetRealOutputDerivatives": (vr, 1, order, reals),
        "fmi2SetRealInputDerivatives": (vr, 1, order, reals),
        "fmi2GetDirectionalDerivative": (vr, 1, vr, 1, reals, (c_double * 1)()),
    }[function]


WRONG_STATE = [
    ("Instantiated", "fmi2DoStep"),
    ("Instantiated", "fmi2ExitInitializationMode"),
    ("Instantiated", "fmi2GetReal"),
    ("Instantiated", "fmi2GetBoolean"),
    ("Instantiated", "fmi2Terminate"),
    ("Instantiated", "fmi2GetRealStatus"),
    ("Instantiated", "fmi2GetRealOutputDerivatives"),
    ("Instantiated", "fmi2GetDirectionalDerivative"),
    ("Instantiated", "fmi2CancelStep"),
    ("InitializationMode", "fmi2DoStep"),
    ("InitializationMode", "fmi2SetupExperiment"),
    ("InitializationMode", "fmi2EnterInitializationMode"),
    ("InitializationMode", "fmi2Terminate"),
    ("InitializationMode", "fmi2GetBooleanStatus"),
    ("InitializationMode", "fmi2CancelStep"),
    ("StepComplete", "fmi2SetupExperiment"),
    ("StepComplete", "fmi2EnterInitializationMode"),
    ("StepComplete", "fmi2ExitInitializationMode"),
    ("StepComplete", "fmi2CancelStep"),
    ("Terminated", "fmi2DoStep"),
    ("Terminated", "fmi2SetReal"),
    ("Terminated", "fmi2SetBoolean"),
    ("Terminated", "fmi2Terminate"),
    ("Terminated", "fmi2SetupExperiment"),
    ("Terminated", "fmi2ExitInitializationMode"),
    ("Terminated", "fmi2SetRealInputDerivatives"),
    ("Terminated", "fmi2CancelStep"),
]


@pytest.mark.parametrize("phase, function", WRONG_STATE, ids=[f"{f}-in-{p}" for p, f in WRONG_STATE])
def test_a_call_in_the_wrong_state_is_refused(fmu, new_instance, phase, function):
    instance = new_instance(fmu)
    bring_to(instance, phase)
    instance.log.clear()
    assert instance.call(function, *_args(instance, function)) == ERROR
    record = instance.log.expect("logStatusError", f"{function}: not allowed in state {phase}")
    assert record.status == ERROR and record.instance_name == instance.name
    still_usable(instance, phase)


def test_cancel_step_says_that_the_fmu_steps_synchronously(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    assert instance.call("fmi2CancelStep") == ERROR
    instance.log.expect("logStatusError", "fmi2CancelStep", "not allowed in state StepComplete", "synchronous")


def test_free_instance_is_allowed_in_every_state(fmu, new_instance):
    for phase in PHASES:
        instance = new_instance(fmu, f"free-in-{phase}")
        bring_to(instance, phase)
        instance.log.clear()
        instance.free()
        assert not instance.log.matching("logStatusError"), instance.log.dump()


def test_a_component_that_is_not_an_instance_is_refused(fmu):
    # NULL, and readable memory that is not an instance of this layer: refused, not used.
    slave = fmu.slave()
    try:
        garbage = ctypes.create_string_buffer(256)
        for component in (None, ctypes.addressof(garbage)):
            assert slave.dll.fmi2DoStep(component, 0.0, H, 1) == ERROR
            assert slave.dll.fmi2EnterInitializationMode(component) == ERROR
            assert slave.dll.fmi2GetReal(component, (c_uint * 1)(0), 1, (c_double * 1)()) == ERROR
            assert slave.dll.fmi2SetDebugLogging(component, 1, 0, None) == ERROR
            slave.dll.fmi2FreeInstance(component)  # a no-op, not a crash
        assert garbage.raw == bytes(256), "nothing was written into the foreign memory"
    finally:
        slave.freeLibrary()


# --------------------------------------------------------------------------------------
# fmi2Instantiate


def _instantiate(fmu, name=b"inst", fmu_type=CO_SIMULATION, guid=None, callbacks="default", logging_on=0):
    """Calls fmi2Instantiate directly; returns (component or None, log capture)."""
    log = LogCapture()
    slave = fmu.slave()
    if callbacks == "default":
        callbacks = log.callbacks()
    pointer = byref(callbacks) if callbacks is not None else None
    component = slave.dll.fmi2Instantiate(
        name,
        fmu_type,
        fmu.guid.encode() if guid is None else guid,
        Path(fmu.unzipdir, "resources").as_uri().encode(),
        pointer,
        0,
        logging_on,
    )
    if component:
        slave.dll.fmi2FreeInstance(component)
    slave.freeLibrary()
    return component, log


def test_instantiate_as_model_exchange_only_where_declared(fmu):
    component, log = _instantiate(fmu, fmu_type=MODEL_EXCHANGE)
    if fmu.md.modelExchange is not None:
        # The plant declares <ModelExchange>: an instance, and nothing logged as an error.
        assert component is not None, log.dump()
        assert not log.matching("logStatusError"), log.dump()
        return
    assert component is None
    record = log.expect("logStatusError", "fmi2Instantiate", "Co-Simulation", "Model Exchange")
    assert record.status == ERROR and record.instance_name == "inst"


def test_instantiate_with_an_unknown_fmu_type_is_refused(fmu):
    component, log = _instantiate(fmu, fmu_type=7)
    assert component is None
    log.expect("logStatusError", "fmi2Instantiate", "fmuType 7")


@pytest.mark.parametrize("guid", [b"{00000000-0000-0000-0000-000000000000}", b"", None], ids=["other", "empty", "NULL"])
def test_instantiate_with_a_wrong_guid_is_refused(fmu, guid):
    component, log = _instantiate(fmu, guid=guid if guid is not None else c_char_p(None))
    assert component is None
    log.expect("logStatusError", "fmi2Instantiate", "does not match", fmu.guid)


@pytest.mark.parametrize("name", [b"", None, b"\xff\xfe"], ids=["empty", "NULL", "not-UTF-8"])
def test_instantiate_without_an_instance_name_is_refused(fmu, name):
    component, log = _instantiate(fmu, name=name)
    assert component is None
    log.expect("logStatusError", "fmi2Instantiate", "instanceName")


def test_instantiate_with_null_callbacks_returns_null(fmu):
    component, _ = _instantiate(fmu, callbacks=None)
    assert component is None


def test_instantiate_with_a_null_logger_returns_null(fmu):
    log = LogCapture()
    component, _ = _instantiate(fmu, callbacks=log.callbacks(memory=True, logger=False))
    assert component is None


@pytest.mark.parametrize("memory", [False, True], ids=["no-memory-callbacks", "fmpy-calloc-free"])
def test_instantiate_works_with_or_without_memory_callbacks(fmu, new_instance, memory):
    instance = new_instance(fmu, memory_callbacks=memory)
    instance.initialize()
    t, _ = instance.run(0.0, H, 10)
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)


# --------------------------------------------------------------------------------------
# Value references, types and variability


@pytest.mark.parametrize("phase", ["InitializationMode", "StepComplete"])
def test_an_unknown_value_reference_is_refused(fmu, new_instance, phase):
    instance = new_instance(fmu)
    bring_to(instance, phase)
    bad = unknown_vr(fmu)
    for function, array in (("fmi2GetReal", c_double), ("fmi2SetReal", c_double),
                            ("fmi2GetInteger", c_int), ("fmi2GetBoolean", c_int)):
        instance.log.clear()
        assert instance.call(function, (c_uint * 1)(bad), 1, (array * 1)()) == ERROR, function
        instance.log.expect("logStatusError", function, f"value reference {bad} is unknown")
    instance.log.clear()
    assert instance.call("fmi2GetReal", (c_uint * 1)(0xFFFFFFFF), 1, (c_double * 1)()) == ERROR
    instance.log.expect("logStatusError", "fmi2GetReal", f"value reference {0xFFFFFFFF} is unknown")


def test_a_value_reference_of_another_type_is_refused(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    real = any_real(fmu)
    name, vr = phrase_for(real)
    rows = [
        ("fmi2GetInteger", c_int, "not Integer"),
        ("fmi2GetBoolean", c_int, "not Boolean"),
        ("fmi2SetInteger", c_int, "not Integer"),
        ("fmi2GetString", c_char_p, "not String"),
        ("fmi2SetString", c_char_p, "not String"),
    ]
    for function, array, phrase in rows:
        instance.log.clear()
        assert instance.call(function, (c_uint * 1)(real.valueReference), 1, (array * 1)()) == ERROR, function
        instance.log.expect("logStatusError", function, vr, name, "of type Real", phrase)
    booleans = fmu.select(type="Boolean")
    if booleans:
        instance.log.clear()
        assert instance.call("fmi2GetReal", instance.vr_array([booleans[0].valueReference]), 1, (c_double * 1)()) == ERROR
        instance.log.expect("logStatusError", "fmi2GetReal", booleans[0].name, "of type Boolean", "not Real")


@pytest.mark.parametrize("phase", ["InitializationMode", "StepComplete"])
def test_setting_a_calculated_output_is_refused(fmu, new_instance, phase):
    output = calculated_output(fmu)
    instance = new_instance(fmu)
    bring_to(instance, phase)
    before = instance.real([output.name])
    assert instance.set_real([output.name], [0.5]) == ERROR
    instance.log.expect("logStatusError", "fmi2SetReal", *phrase_for(output), "cannot be set")
    assert instance.real([output.name]) == before


def test_setting_a_fixed_parameter_after_initialization_is_refused(fmu, new_instance):
    parameter = fixed_parameter(fmu)
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    before = instance.real([parameter.name])
    # A value inside the declared range, so that the only reason to refuse is the phase.
    other = before[0] * 1.5 + 1.0 if parameter.max is None else (before[0] + float(parameter.max)) / 2
    assert instance.set_real([parameter.name], [other]) == ERROR
    instance.log.expect("logStatusError", "fmi2SetReal", *phrase_for(parameter), "fixed parameter", "StepComplete")
    assert instance.real([parameter.name]) == before


def test_a_fixed_parameter_can_be_set_before_initialization(fmu, new_instance):
    parameter = fixed_parameter(fmu)
    instance = new_instance(fmu)
    default = float(parameter.start)
    assert instance.set_real([parameter.name], [default]) == OK  # in Instantiated
    bring_to(instance, "InitializationMode")
    assert instance.set_real([parameter.name], [default]) == OK
    assert instance.real([parameter.name]) == [default]


def test_an_exact_start_output_can_be_set_before_but_not_after_initialization(fmu, new_instance):
    state = exact_output(fmu)
    instance = new_instance(fmu)
    value = float(state.start) + 0.75
    assert instance.set_real([state.name], [value]) == OK  # Instantiated
    bring_to(instance, "InitializationMode")
    assert instance.real([state.name]) == [value]
    assert instance.exit_initialization_mode() in (OK, 1)
    assert instance.real([state.name]) == [value]
    instance.log.clear()
    assert instance.set_real([state.name], [value + 1.0]) == ERROR
    instance.log.expect("logStatusError", "fmi2SetReal", *phrase_for(state), "is an output", "StepComplete")
    assert instance.real([state.name]) == [value]


@pytest.mark.parametrize("bad, shown", [(math.nan, "NaN"), (math.inf, "inf"), (-math.inf, "-inf")],
                         ids=["NaN", "+Inf", "-Inf"])
def test_a_non_finite_real_is_refused_and_the_previous_value_kept(fmu, new_instance, bad, shown):
    variable, after_initialization = settable_real(fmu)
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete" if after_initialization else "InitializationMode")
    good = float(variable.start) + 0.25
    assert instance.set_real([variable.name], [good]) == OK
    instance.log.clear()
    assert instance.set_real([variable.name], [bad]) == ERROR
    instance.log.expect("logStatusError", "fmi2SetReal", *phrase_for(variable), f"= {shown}", "finite")
    assert instance.real([variable.name]) == [good]


def test_a_refused_set_writes_nothing(fmu, new_instance):
    # All or nothing: a good value before a bad one in the same call is not written either.
    variable, after_initialization = settable_real(fmu)
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete" if after_initialization else "InitializationMode")
    before = instance.real([variable.name])
    assert instance.set_real([variable.name, variable.name], [before[0] + 1.0, math.nan]) == ERROR
    assert instance.real([variable.name]) == before
    assert instance.set_real([variable.name, unknown_vr(fmu)], [before[0] + 1.0, 0.0]) == ERROR
    assert instance.real([variable.name]) == before


def test_a_boolean_that_is_neither_true_nor_false_is_refused(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    booleans = fmu.select(type="Boolean")
    vr = (booleans or fmu.md.modelVariables)[0].valueReference
    assert instance.call("fmi2SetBoolean", (c_uint * 1)(vr), 1, (c_int * 1)(2)) == ERROR
    if booleans:
        instance.log.expect("logStatusError", "fmi2SetBoolean", "value[0]", "= 2 is neither fmi2True")
    else:  # no Boolean variable at all: the type is refused first
        instance.log.expect("logStatusError", "fmi2SetBoolean", f"value reference {vr}", "not Boolean")


# --------------------------------------------------------------------------------------
# NULL arrays

ARRAY_FUNCTIONS = [
    ("fmi2GetReal", c_double), ("fmi2SetReal", c_double),
    ("fmi2GetInteger", c_int), ("fmi2SetInteger", c_int),
    ("fmi2GetBoolean", c_int), ("fmi2SetBoolean", c_int),
    ("fmi2GetString", c_char_p), ("fmi2SetString", c_char_p),
]


@pytest.mark.parametrize("function, element", ARRAY_FUNCTIONS, ids=[f for f, _ in ARRAY_FUNCTIONS])
def test_null_arrays_with_a_length_are_refused_and_empty_calls_succeed(fmu, new_instance, function, element):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    vr = any_real(fmu).valueReference
    assert instance.call(function, None, 2, (element * 2)()) == ERROR
    instance.log.expect("logStatusError", function, "vr is NULL but its length is 2")
    instance.log.clear()
    assert instance.call(function, (c_uint * 2)(vr, vr), 2, None) == ERROR
    instance.log.expect("logStatusError", function, "value is NULL but its length is 2")
    instance.log.clear()
    assert instance.call(function, None, 0, None) == OK
    assert not instance.log.matching("logStatusError"), instance.log.dump()


# --------------------------------------------------------------------------------------
# fmi2DoStep arguments


@pytest.mark.parametrize("h, shown", [(0.0, "= 0 "), (-H, "= -0.001"), (math.nan, "= NaN"), (math.inf, "= inf")],
                         ids=["zero", "negative", "NaN", "Inf"])
def test_a_step_size_that_is_not_positive_and_finite_is_refused(fmu, new_instance, h, shown):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    assert instance.do_step(0.0, h) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", f"communicationStepSize {shown}", "> 0")
    still_usable(instance, "StepComplete")


@pytest.mark.parametrize("point", [0.5, 1e-6, -H, math.nan], ids=["ahead", "slightly-ahead", "behind", "NaN"])
def test_a_communication_point_that_is_not_the_instance_time_is_refused(fmu, new_instance, point):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    assert instance.do_step(point, H) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "currentCommunicationPoint", "the instance is at t = 0")
    still_usable(instance, "StepComplete")


def test_a_communication_point_off_by_round_off_is_accepted(fmu, new_instance):
    # An importer that sums its steps differently is off by a few ulps; that is the same point.
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    t, _ = instance.run(0.0, 0.1, 3)  # 0.30000000000000004
    assert instance.do_step(0.3, 0.1) == OK


def test_a_step_past_the_stop_time_is_refused(fmu, new_instance):
    instance = new_instance(fmu)
    instance.initialize(stop=0.01)
    assert instance.do_step(0.0, 0.02) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "past stopTime = 0.01")
    # Up to the stop time (summed in steps of 1 ms, so off by round-off) is fine.
    t, _ = instance.run(0.0, H, 10)
    instance.log.clear()
    assert instance.do_step(t, H) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "past stopTime")


def test_setup_experiment_refuses_a_stop_time_before_the_start(fmu, new_instance):
    instance = new_instance(fmu)
    assert instance.setup_experiment(start=1.0, stop=0.5) == ERROR
    instance.log.expect("logStatusError", "fmi2SetupExperiment", "stopTime = 0.5", ">= startTime")
    assert instance.setup_experiment(start=math.nan) == ERROR
    instance.log.expect("logStatusError", "fmi2SetupExperiment", "startTime = NaN")
    assert instance.setup_experiment(start=1.0, stop=2.0) == OK


# --------------------------------------------------------------------------------------
# Logging


def test_every_log_line_uses_the_format_percent_s(fmu, new_instance):
    instance = new_instance(fmu, logging_on=True)
    instance.initialize()
    instance.run(0.0, H, 3)
    assert instance.do_step(0.0, 0.0) == ERROR
    assert len(instance.log.records) > 5
    assert {r.format for r in instance.log.records} == {"%s"}
    assert {r.category for r in instance.log.records} <= set(LOG_CATEGORIES)


def test_percent_signs_arrive_unchanged(fmu, new_instance):
    instance = new_instance(fmu, "plant%s%d")
    assert instance.do_step(0.0, H) == ERROR
    record = instance.log.expect("logStatusError", "fmi2DoStep", "not allowed in state Instantiated")
    assert record.instance_name == "plant%s%d"
    categories = (c_char_p * 1)(b"log%s%d%%")
    assert instance.call("fmi2SetDebugLogging", 1, 1, categories) == ERROR
    instance.log.expect("logStatusError", "fmi2SetDebugLogging", 'unknown log category "log%s%d%%"')


def test_set_debug_logging_refuses_an_unknown_category(fmu, new_instance):
    instance = new_instance(fmu)
    assert instance.call("fmi2SetDebugLogging", 1, 1, (c_char_p * 1)(b"logNothing")) == ERROR
    record = instance.log.expect("logStatusError", "fmi2SetDebugLogging", '"logNothing"')
    for category in LOG_CATEGORIES:
        assert category in record.message, "the message lists the categories"
    assert instance.call("fmi2SetDebugLogging", 1, 2, None) == ERROR
    instance.log.expect("logStatusError", "fmi2SetDebugLogging", "categories is NULL")
    assert instance.call("fmi2SetDebugLogging", 1, 1, (c_char_p * 1)(None)) == ERROR
    instance.log.expect("logStatusError", "fmi2SetDebugLogging", "categories[0]")


def test_errors_are_logged_even_with_their_category_switched_off(fmu, new_instance):
    instance = new_instance(fmu, logging_on=True)
    names = (c_char_p * 2)(b"logStatusError", b"logAll")
    assert instance.call("fmi2SetDebugLogging", 0, 2, names) == OK
    assert instance.do_step(0.0, H) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "not allowed in state Instantiated")


def test_fmpys_own_logger_prints_the_messages_unchanged(fmu, capsys):
    # FMPy's default callbacks format the message with vsnprintf(format, args) in a native
    # proxy: with the FMU's "%s" format a '%' in the message must survive that as well.
    slave = fmu.slave("fmpy%s%d")
    slave.instantiate()  # FMPy's defaultCallbacks
    try:
        categories = (c_char_p * 1)(b"log%s%d")
        assert slave.dll.fmi2SetDebugLogging(slave.component, 1, 1, categories) == ERROR
        assert slave.dll.fmi2DoStep(slave.component, 0.0, H, 1) == ERROR
    finally:
        slave.freeInstance()
    printed = capsys.readouterr().out.splitlines()
    assert any(line.startswith("[ERROR] fmi2SetDebugLogging") and '"log%s%d"' in line for line in printed), printed
    assert any("fmi2DoStep: not allowed in state Instantiated" in line for line in printed), printed


def test_values_stay_readable_after_terminate(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    t, _ = instance.run(0.0, H, 3)
    names = [v.name for v in fmu.select(type="Real")]
    before = instance.real(names)
    assert instance.terminate() == OK
    assert instance.real(names) == before
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)


def test_set_debug_logging_accepts_every_declared_category(fmu, new_instance):
    declared = [c.name for c in fmu.md.logCategories]
    assert declared == list(LOG_CATEGORIES)
    instance = new_instance(fmu)
    names = (c_char_p * len(declared))(*[n.encode() for n in declared])
    assert instance.call("fmi2SetDebugLogging", 1, len(declared), names) == OK


def test_logging_off_stops_the_trace_but_not_the_errors(fmu, new_instance):
    instance = new_instance(fmu, logging_on=True)
    instance.initialize()
    instance.run(0.0, H, 2)
    assert instance.log.matching("logAll", "fmi2DoStep(currentCommunicationPoint=0")
    assert instance.call("fmi2SetDebugLogging", 0, 0, None) == OK
    instance.log.clear()
    t, _ = instance.run(2 * H, H, 2)
    assert not instance.log.matching("logAll"), instance.log.dump()
    assert instance.do_step(t, -1.0) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "communicationStepSize = -1")


def test_enabling_only_log_all_gives_the_trace(fmu, new_instance):
    instance = new_instance(fmu, logging_on=False)
    assert instance.setup_experiment() == OK
    assert not instance.log.matching("logAll")
    assert instance.call("fmi2SetDebugLogging", 1, 1, (c_char_p * 1)(b"logAll")) == OK
    assert instance.enter_initialization_mode() == OK
    assert instance.exit_initialization_mode() in (OK, 1)
    assert instance.do_step(0.0, H) == OK
    instance.log.expect("logAll", "fmi2EnterInitializationMode")
    instance.log.expect("logAll", "fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.001)")
    # logEvents stays off: categories are switched one by one.
    assert not instance.log.matching("logEvents"), instance.log.dump()


# --------------------------------------------------------------------------------------
# FMU state

# Layout (state.rs): magic "QTFMUST\0" | u16 version | u16 len + modelIdentifier |
# u16 len + GUID | u32 payload length | payload | CRC-32 of everything before it.


def _layout(data: bytes):
    version_at = 8
    identifier_length = struct.unpack_from("<H", data, 10)[0]
    identifier_at = 12
    guid_length_at = identifier_at + identifier_length
    guid_length = struct.unpack_from("<H", data, guid_length_at)[0]
    guid_at = guid_length_at + 2
    payload_length_at = guid_at + guid_length
    payload_length = struct.unpack_from("<I", data, payload_length_at)[0]
    payload_at = payload_length_at + 4
    return {
        "version": version_at,
        "identifier": (identifier_at, identifier_length),
        "guid": (guid_at, guid_length),
        "payload": (payload_at, payload_length),
        "crc": payload_at + payload_length,
    }


def _with_crc(body: bytes) -> bytes:
    return body + struct.pack("<I", zlib.crc32(body))


def _serialized(instance: Instance) -> bytes:
    status, handle = instance.get_state()
    assert status == OK
    return instance.serialize(handle)


def _corruptions(data: bytes, fmu):
    layout = _layout(data)
    assert layout["crc"] + 4 == len(data)
    assert data[layout["identifier"][0]:][: layout["identifier"][1]] == fmu.md.coSimulation.modelIdentifier.encode()
    body = data[:-4]
    at, n = layout["identifier"]
    foreign_identifier = body[:at] + bytes(b ^ 0x20 for b in body[at:at + 1]) + body[at + 1:]
    at_g, n_g = layout["guid"]
    foreign_guid = body[:at_g + 1] + (b"0" if body[at_g + 1:at_g + 2] != b"0" else b"1") + body[at_g + 2:]
    payload_at, payload_length = layout["payload"]
    flipped = bytearray(data)
    flipped[payload_at + payload_length // 2] ^= 0x04
    crc_flipped = bytearray(data)
    crc_flipped[-1] ^= 0x80
    return [
        ("truncated-by-one", data[:-1], "truncated"),
        ("truncated-to-half", data[: len(data) // 2], "truncated"),
        ("empty", b"", "truncated"),
        ("payload-bit-flipped", bytes(flipped), "corrupted: checksum"),
        ("checksum-bit-flipped", bytes(crc_flipped), "corrupted: checksum"),
        ("wrong-magic", b"XTFMUST\0" + data[8:], "wrong magic number"),
        ("trailing-byte", data + b"\0", "after its checksum"),
        ("wrong-version", _with_crc(body[:8] + struct.pack("<H", 99) + body[10:]), "format version 99"),
        # A state "of another FMU": the identifier patched, the CRC left stale ...
        ("foreign-identifier", foreign_identifier + data[-4:], "belongs to the FMU"),
        # ... and with the CRC recomputed, so that only the identifier check can catch it.
        ("foreign-identifier-valid-crc", _with_crc(foreign_identifier), "belongs to the FMU"),
        ("foreign-guid-valid-crc", _with_crc(foreign_guid), "GUID"),
    ]


CORRUPTION_IDS = ["truncated-by-one", "truncated-to-half", "empty", "payload-bit-flipped",
                  "checksum-bit-flipped", "wrong-magic", "trailing-byte", "wrong-version",
                  "foreign-identifier", "foreign-identifier-valid-crc", "foreign-guid-valid-crc"]


@pytest.mark.parametrize("case", CORRUPTION_IDS)
def test_corrupt_or_foreign_serialized_state_is_refused(fmu, new_instance, case):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    t, _ = instance.run(0.0, H, 5)
    data = _serialized(instance)
    name, bad, phrase = next(row for row in _corruptions(data, fmu) if row[0] == case)
    instance.log.clear()
    status, handle = instance.deserialize(bad)
    assert status == ERROR
    assert handle.value is None, "no state handle for refused bytes"
    instance.log.expect("logStatusError", "fmi2DeSerializeFMUstate", phrase)
    # Nothing lost: the instance steps on from where it was, and the good bytes still load.
    assert instance.do_step(t, H) == OK
    status, good = instance.deserialize(data)
    assert status == OK and instance.set_state(good) == OK
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)


OTHER_FMUS = [(a, b) for a in built_fmu_names() for b in built_fmu_names() if a != b]


@pytest.mark.skipif(not OTHER_FMUS, reason="needs a second FMU in dist/ (until then see foreign-identifier)")
@pytest.mark.parametrize("mine, theirs", OTHER_FMUS or [("", "")])
def test_serialized_state_of_another_fmu_is_refused(fmu_cache, new_instance, mine, theirs):
    theirs_instance = new_instance(fmu_cache.get(theirs), "theirs")
    bring_to(theirs_instance, "StepComplete")
    data = _serialized(theirs_instance)
    instance = new_instance(fmu_cache.get(mine), "mine")
    bring_to(instance, "StepComplete")
    status, handle = instance.deserialize(data)
    assert status == ERROR and handle.value is None
    instance.log.expect("logStatusError", "fmi2DeSerializeFMUstate", "belongs to the FMU", theirs)
    # A component of the other FMU handed to this FMU's functions is refused, not used.
    assert instance.slave.dll.fmi2DoStep(theirs_instance.component, 0.0, H, 1) == ERROR
    theirs_instance.log.expect("logStatusError", "fmi2DoStep", "instantiated from another FMU")


def test_a_freed_state_handle_is_refused(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    status, handle = instance.get_state()
    assert status == OK
    dangling = c_void_p(handle.value)
    assert instance.free_state(handle) == OK
    assert handle.value is None, "fmi2FreeFMUstate sets the handle to NULL"
    for function, args in (("fmi2SetFMUstate", (dangling,)),
                           ("fmi2FreeFMUstate", (byref(c_void_p(dangling.value)),)),
                           ("fmi2SerializedFMUstateSize", (dangling, byref(c_size_t())))):
        instance.log.clear()
        assert instance.call(function, *args) == ERROR, function
        instance.log.expect("logStatusError", function, "already freed")


def test_a_null_state_is_refused_by_set_fmu_state(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    assert instance.set_state(None) == ERROR
    instance.log.expect("logStatusError", "fmi2SetFMUstate", "NULL")
    assert instance.call("fmi2GetFMUstate", None) == ERROR
    instance.log.expect("logStatusError", "fmi2GetFMUstate", "NULL")
    # Freeing NULL is a no-op, as free(NULL).
    assert instance.call("fmi2FreeFMUstate", byref(c_void_p())) == OK


def test_a_state_handle_can_be_reused_for_a_later_state(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    status, handle = instance.get_state()
    assert status == OK
    t, _ = instance.run(0.0, H, 4)
    status, same = instance.get_state(existing=handle)
    assert status == OK and same.value == handle.value
    instance.run(t, H, 3)
    assert instance.set_state(same) == OK
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)
    # fmi2DeSerializeFMUstate into an existing handle overwrites that state in place.
    data = _serialized(instance)  # a new state at t (4 ms)
    t6, _ = instance.run(t, H, 2)
    reused = c_void_p(handle.value)
    status, later = instance.get_state(existing=reused)  # the handle now holds 6 ms
    assert status == OK and later.value == handle.value
    assert instance.set_state(later) == OK
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t6)
    buffer = ctypes.create_string_buffer(data, len(data))
    assert instance.call("fmi2DeSerializeFMUstate", buffer, len(data), byref(reused)) == OK
    assert reused.value == handle.value
    assert instance.set_state(reused) == OK
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)


def test_freeing_one_state_leaves_the_others_valid(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    handles, t = [], 0.0
    for _ in range(4):
        status, handle = instance.get_state()
        assert status == OK
        handles.append((t, handle))
        t, _ = instance.run(t, H, 1)
    assert instance.free_state(handles[0][1]) == OK
    assert instance.free_state(handles[2][1]) == OK
    for at, handle in (handles[3], handles[1]):
        assert instance.set_state(handle) == OK
        assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, at)


def test_serialize_refuses_a_buffer_that_is_too_small(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    status, handle = instance.get_state()
    size = c_size_t()
    assert instance.call("fmi2SerializedFMUstateSize", handle, byref(size)) == OK and size.value > 0
    small = ctypes.create_string_buffer(size.value - 1)
    assert instance.call("fmi2SerializeFMUstate", handle, small, size.value - 1) == ERROR
    instance.log.expect("logStatusError", "fmi2SerializeFMUstate", f"needs {size.value}")


# --------------------------------------------------------------------------------------
# Status queries and unsupported capabilities


def test_status_queries(fmu, new_instance):
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    t, _ = instance.run(0.0, 0.0125, 2)
    assert instance.real_status(LAST_SUCCESSFUL_TIME) == (OK, t)
    assert instance.boolean_status(TERMINATED) == (OK, False)

    for kind in (DO_STEP_STATUS, PENDING_STATUS):
        instance.log.clear()
        value = c_int(-7)
        assert instance.call("fmi2GetStatus", kind, byref(value)) == DISCARD
        record = instance.log.expect("logStatusDiscard", "fmi2GetStatus", "fmi2Pending")
        assert record.status == DISCARD

    # A kind asked of the function of the wrong type: discarded with a pointer to the right one.
    instance.log.clear()
    assert instance.call("fmi2GetRealStatus", TERMINATED, byref(c_double())) == DISCARD
    instance.log.expect("logStatusDiscard", "fmi2GetRealStatus", "fmi2GetBooleanStatus")
    assert instance.call("fmi2GetIntegerStatus", LAST_SUCCESSFUL_TIME, byref(c_int())) == DISCARD
    assert instance.call("fmi2GetStringStatus", LAST_SUCCESSFUL_TIME, byref(c_char_p())) == DISCARD

    for function, value in (("fmi2GetStatus", c_int()), ("fmi2GetRealStatus", c_double()),
                            ("fmi2GetBooleanStatus", c_int())):
        instance.log.clear()
        assert instance.call(function, 99, byref(value)) == ERROR, function
        instance.log.expect("logStatusError", function, "status kind 99")
    assert instance.call("fmi2GetRealStatus", LAST_SUCCESSFUL_TIME, None) == ERROR
    instance.log.expect("logStatusError", "fmi2GetRealStatus", "value is NULL")


@pytest.mark.parametrize("function", ["fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
                                      "fmi2GetDirectionalDerivative"])
def test_unsupported_capabilities_are_refused(fmu, new_instance, function):
    capability = {
        "fmi2SetRealInputDerivatives": fmu.md.coSimulation.canInterpolateInputs,
        "fmi2GetRealOutputDerivatives": (fmu.md.coSimulation.maxOutputDerivativeOrder or 0) > 0,
        "fmi2GetDirectionalDerivative": fmu.md.coSimulation.providesDirectionalDerivative,
    }[function]
    instance = new_instance(fmu)
    bring_to(instance, "StepComplete")
    if capability:
        # Only the plant's directional derivatives (tests/test_model_exchange.py checks their
        # values): a parameter is no known of them, and is refused with the reason.
        assert function == "fmi2GetDirectionalDerivative" and fmu.name == "QuadrotorTool"
        assert instance.call(function, *_args(instance, function)) == ERROR
        instance.log.expect("logStatusError", function, "the knowns are the continuous states")
        unknown, known = instance.vr_array(["y[1]"]), instance.vr_array(["x[1]"])
        sensitivity = (c_double * 1)()
        assert instance.call(function, unknown, 1, known, 1, (c_double * 1)(1.0), sensitivity) == OK
        assert sensitivity[0] == 1.0  # y = x + R d
        return
    assert instance.call(function, *_args(instance, function)) == ERROR
    instance.log.expect("logStatusError", function, "not supported")


# --------------------------------------------------------------------------------------
# fmi2Reset


@pytest.mark.parametrize("from_phase", ["InitializationMode", "StepComplete", "Terminated"])
def test_reset_returns_to_instantiated_with_the_default_start_values(fmu, new_instance, from_phase):
    with_start = [v for v in fmu.md.modelVariables if v.type == "Real" and v.start is not None]
    changeable = [v for v in with_start if v.causality in ("parameter", "input") or v.initial == "exact"]
    instance = new_instance(fmu)
    assert instance.setup_experiment(start=2.0, stop=3.0) == OK
    # Valid new values: scaled, so that positive parameters stay positive.
    assert instance.set_real([v.name for v in changeable],
                             [float(v.start) * 1.01 + (0.0 if float(v.start) else 0.001) for v in changeable]) == OK
    assert instance.enter_initialization_mode() == OK
    if from_phase != "InitializationMode":
        assert instance.exit_initialization_mode() in (OK, 1), instance.log.dump()
        assert instance.do_step(2.0, 0.01) == OK
    if from_phase == "Terminated":
        assert instance.terminate() == OK

    assert instance.reset() == OK
    instance.log.clear()
    assert instance.do_step(2.01, H) == ERROR
    instance.log.expect("logStatusError", "fmi2DoStep", "not allowed in state Instantiated")
    assert instance.setup_experiment() == OK  # only allowed in Instantiated
    assert instance.enter_initialization_mode() == OK
    values = instance.real([v.name for v in with_start])
    assert values == [float(v.start) for v in with_start]
    assert instance.exit_initialization_mode() in (OK, 1)
    assert instance.do_step(0.0, H) == OK, "time and stopTime are reset too"
