"""Writes one SSP 1.0 package per scenario: SystemStructure.ssd, one .ssv per component,
the FMUs under resources/. The FMUs' interfaces come from FMPy's modelDescription reader.

What each reader needs, and where this file puts it:

- every reader: components with `source="resources/<id>.fmu"`, every connection between two
  components (libcosim accepts no connection through a system connector), connectors typed
  with `ssc:Real`/`ssc:Integer`/`ssc:Boolean` (libcosim refuses an untyped connector and an
  `ssc:Enumeration`);
- parameter values: one `ParameterBinding source="resources/<scenario>.<component>.ssv"` per
  component holding every parameter of that FMU (the scenario's value, else the FMU's start
  value), the plant's initial state included (the parameters `x_start`, `v_start`,
  `w_start`: libcosim applies bindings to parameters and inputs only). Every SSV's
  ParameterSet is named after the scenario, so one name applies them all. libcosim and
  OMSimulator read every binding; Ecos applies the one set named in `init` (see
  `engines.run_ecos`); FMPy's `simulate_ssp` ignores them and takes a parameter set argument
  instead (see `engines.fmpy_parameter_set`);
- libcosim: the literal prefixes `ssd:`, `ssc:`, `ssv:`, `osp:` (its parser is not
  namespace-aware) and the `osp:FixedStepAlgorithm` annotation of the DefaultExperiment, which
  gives `CosimExecution.from_ssp_file` its step size;
- OMSimulator: the `org.openmodelica` annotation of the system with `oms:FixedStepMaster`;
- FMPy: SSP 1.0 (it validates the SSD and every SSV against the SSP 1.0 XSD, which are
  in `fmpy/ssp/schema` and which `validate_ssp` below also applies); every *input* connector
  that is declared must be connected (its connection lookup fails on an unconnected input),
  so only connected inputs are declared; outputs and parameters may stay unconnected.
"""

from __future__ import annotations

import shutil
import zipfile
from dataclasses import dataclass
from pathlib import Path

from fmpy import read_model_description
from fmpy.model_description import ScalarVariable
from lxml import etree

from .definition import Scenario

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
GENERATION_TOOL = "quadtool_scenarios (build-scripts/quadtool_scenarios)"


def q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


@dataclass(frozen=True)
class FmuInterface:
    """An FMU's modelDescription, as FMPy reads it (`fmpy.read_model_description`)."""

    id: str
    path: Path
    guid: str
    variables: dict[str, ScalarVariable]
    units: dict[str, dict[str, str]]
    """Unit name -> the BaseUnit attributes that differ from their defaults, as XML text."""

    def of(self, causality: str) -> list[ScalarVariable]:
        return [v for v in self.variables.values() if v.causality == causality]


def unit(var: ScalarVariable) -> str | None:
    """A Real's unit: its own, else its declared type's."""
    if var.type != "Real":
        return None
    return var.unit or (var.declaredType.unit if var.declaredType is not None else None)


_BASE_UNIT_DEFAULTS = {"kg": 0, "m": 0, "s": 0, "A": 0, "K": 0, "mol": 0, "cd": 0, "rad": 0,
                       "factor": 1.0, "offset": 0.0}


def read_interface(fmu: Path) -> FmuInterface:
    """The variables and units of an FMU, from its modelDescription.xml."""
    md = read_model_description(str(fmu))
    units = {}
    for u in md.unitDefinitions:
        base = u.baseUnit
        units[u.name] = {} if base is None else {
            name: (str(value) if isinstance(value, int) else repr(value))
            for name, default in _BASE_UNIT_DEFAULTS.items()
            if (value := getattr(base, name)) != default}
    return FmuInterface(md.modelName, fmu, md.guid, {v.name: v for v in md.modelVariables}, units)


def parameter_set_name(scenario: Scenario) -> str:
    """The one name of every parameter set of `scenario`'s SSP: its id. An engine that applies
    one named set (Ecos) applies them all under it; FMPy and libcosim apply every binding."""
    return scenario.id


def ssv_path(scenario: Scenario, component) -> str:
    """Where `component`'s values are in the SSP."""
    return f"resources/{scenario.id}.{component.name}.ssv"


def _number(value) -> str:
    if isinstance(value, bool):
        raise TypeError("no Boolean parameters in Interface v1")
    if isinstance(value, int):
        return str(value)
    return repr(float(value))  # shortest string that round-trips the double


def parameter_values(scenario: Scenario, component, fmu: FmuInterface) -> list[tuple[ScalarVariable, str]]:
    """Every value the SSP binds for `component`: each parameter of the FMU (the scenario's
    value or else the FMU's start value), then the scenario's initial state values."""
    unknown = [n for n in component.values if n not in fmu.variables]
    if unknown:
        raise ValueError(f"{scenario.id}: {component.name} ({fmu.id}) has no variable {', '.join(unknown)}")
    values = []
    for var in fmu.of("parameter"):
        value = component.values.get(var.name)
        if value is None:
            value = int(var.start) if var.type == "Integer" else float(var.start)
        elif var.type == "Integer":
            if value != int(value):
                raise ValueError(f"{scenario.id}: {component.name}.{var.name} is an Integer")
            value = int(value)
        values.append((var, _number(value)))
    for name, value in component.values.items():
        var = fmu.variables[name]
        if var.causality == "parameter":
            continue
        if var.initial != "exact" or var.variability == "constant":
            raise ValueError(f"{scenario.id}: {component.name}.{name} has no settable start value")
        values.append((var, _number(value)))
    return values


def _units(parent, names, definitions: dict[str, dict[str, str]], prefix: str) -> None:
    units = etree.SubElement(parent, q(prefix, "Units"))
    for name in sorted(names):
        u = etree.SubElement(units, q("ssc", "Unit"), name=name)
        etree.SubElement(u, q("ssc", "BaseUnit"), definitions.get(name, {}))


def _ssv(name: str, values: list[tuple[ScalarVariable, str]], definitions: dict[str, dict[str, str]]) -> bytes:
    root = etree.Element(q("ssv", "ParameterSet"), nsmap={"ssv": NS["ssv"], "ssc": NS["ssc"]},
                         version="1.0", name=name, generationTool=GENERATION_TOOL)
    parameters = etree.SubElement(root, q("ssv", "Parameters"))
    for var, text in values:
        p = etree.SubElement(parameters, q("ssv", "Parameter"), name=var.name)
        attrib = {"value": text}
        if unit(var):
            attrib["unit"] = unit(var)
        etree.SubElement(p, q("ssv", var.type), attrib)
    units = {unit(var) for var, _ in values if unit(var)}
    if units:
        _units(root, units, definitions, "ssv")
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _connector(parent, var: ScalarVariable, kind: str) -> None:
    c = etree.SubElement(parent, q("ssd", "Connector"), name=var.name, kind=kind)
    attrib = {"unit": unit(var)} if unit(var) else {}
    etree.SubElement(c, q("ssc", var.type), attrib)


def _annotation(parent, type_: str):
    annotations = etree.SubElement(parent, q("ssd", "Annotations"))
    return etree.SubElement(annotations, q("ssc", "Annotation"), type=type_)


def system_structure(scenario: Scenario, fmus: dict[str, FmuInterface]) -> tuple[bytes, dict[str, bytes]]:
    """The SSD of `scenario` and its SSV files (by path inside the SSP)."""
    connected_inputs = {(c.end_element, c.end_connector) for c in scenario.connections}
    names = {c.name for c in scenario.components}
    for c in scenario.connections:
        for element, connector, causality in ((c.start_element, c.start_connector, "output"),
                                              (c.end_element, c.end_connector, "input")):
            if element not in names:
                raise ValueError(f"{scenario.id}: connection to unknown component {element}")
            var = fmus[scenario.component(element).fmu].variables.get(connector)
            if var is None or var.causality != causality:
                raise ValueError(f"{scenario.id}: {element}.{connector} is not an {causality}")
    if len(connected_inputs) != len(scenario.connections):
        raise ValueError(f"{scenario.id}: an input is connected twice")

    root = etree.Element(q("ssd", "SystemStructureDescription"), nsmap=NS, version="1.0",
                         name=scenario.id, description=f"{scenario.figure}: {scenario.title}",
                         generationTool=GENERATION_TOOL)
    system = etree.SubElement(root, q("ssd", "System"), name="root",
                              description=scenario.description or scenario.title)
    elements = etree.SubElement(system, q("ssd", "Elements"))
    ssvs: dict[str, bytes] = {}
    units: set[str] = set()
    for component in scenario.components:
        fmu = fmus[component.fmu]
        e = etree.SubElement(elements, q("ssd", "Component"), name=component.name,
                             type="application/x-fmu-sharedlibrary",
                             source=f"resources/{fmu.id}.fmu", implementation="CoSimulation")
        connectors = etree.SubElement(e, q("ssd", "Connectors"))
        for var in fmu.variables.values():
            if var.causality == "input" and (component.name, var.name) in connected_inputs:
                _connector(connectors, var, "input")
            elif var.causality == "output":
                _connector(connectors, var, "output")
            elif var.causality == "parameter":
                _connector(connectors, var, "parameter")
            else:
                continue
            if unit(var):
                units.add(unit(var))
        values = parameter_values(scenario, component, fmu)
        path = ssv_path(scenario, component)
        ssvs[path] = _ssv(parameter_set_name(scenario), values, fmu.units)
        bindings = etree.SubElement(e, q("ssd", "ParameterBindings"))
        etree.SubElement(bindings, q("ssd", "ParameterBinding"), source=path)

    connections = etree.SubElement(system, q("ssd", "Connections"))
    for c in scenario.connections:
        etree.SubElement(connections, q("ssd", "Connection"), startElement=c.start_element,
                         startConnector=c.start_connector, endElement=c.end_element,
                         endConnector=c.end_connector)

    # OMSimulator: a weakly coupled system with its fixed-step master.
    oms = etree.SubElement(_annotation(system, "org.openmodelica"), q("oms", "Annotations"))
    info = etree.SubElement(oms, q("oms", "SimulationInformation"))
    etree.SubElement(info, q("oms", "FixedStepMaster"), description="oms-ma",
                     stepSize=repr(scenario.step_size), absoluteTolerance="0.0001",
                     relativeTolerance="0.0001")

    definitions = {}
    for fmu in fmus.values():
        definitions.update(fmu.units)
    _units(root, units, definitions, "ssd")

    experiment = etree.SubElement(root, q("ssd", "DefaultExperiment"), startTime="0",
                                  stopTime=repr(scenario.stop_time))
    algorithm = etree.SubElement(_annotation(experiment, "com.opensimulationplatform"), q("osp", "Algorithm"))
    etree.SubElement(algorithm, q("osp", "FixedStepAlgorithm"), baseStepSize=repr(scenario.step_size))

    ssd = etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)
    return ssd, ssvs


def write_ssp(scenario: Scenario, fmu_dir: Path, out_dir: Path) -> Path:
    """Writes `<out_dir>/<scenario.id>.ssp` from the FMUs in `fmu_dir`; returns its path."""
    fmus = {c.fmu: read_interface(fmu_dir / f"{c.fmu}.fmu") for c in scenario.components}
    ssd, ssvs = system_structure(scenario, fmus)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{scenario.id}.ssp"
    tmp = path.with_suffix(".ssp.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        for name, data in ssvs.items():
            z.writestr(name, data)
        for fmu in fmus.values():
            z.write(fmu.path, f"resources/{fmu.id}.fmu", compress_type=zipfile.ZIP_STORED)
    shutil.move(tmp, path)
    return path


def write_all(scenarios, fmu_dir: Path, out_dir: Path) -> dict[str, Path]:
    return {s.id: write_ssp(s, fmu_dir, out_dir) for s in scenarios}


def schema_dir() -> Path:
    import fmpy.ssp
    return Path(fmpy.ssp.__file__).parent / "schema"


def validate_ssp(path: Path) -> list[str]:
    """Errors of the SSD and of every SSV in `path` against the SSP 1.0 XSD (FMPy's copy)."""
    errors = []
    schemas = {
        "ssd": etree.XMLSchema(file=str(schema_dir() / "SystemStructureDescription.xsd")),
        "ssv": etree.XMLSchema(file=str(schema_dir() / "SystemStructureParameterValues.xsd")),
    }
    with zipfile.ZipFile(path) as z:
        for name in z.namelist():
            kind = {"ssd": "ssd", "ssv": "ssv"}.get(name.rsplit(".", 1)[-1])
            if kind is None:
                continue
            schema = schemas[kind]
            if not schema.validate(etree.fromstring(z.read(name))):
                errors += [f"{name}:{e.line}: {e.message}" for e in schema.error_log]
    return errors
