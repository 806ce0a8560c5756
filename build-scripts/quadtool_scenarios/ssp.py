"""Writes one SSP 1.0 package per scenario: SystemStructure.ssd, one .ssv per component,
the FMUs under resources/.

What each reader needs, and where this file puts it:

- every reader: components with `source="resources/<id>.fmu"`, every connection between two
  components (libcosim accepts no connection through a system connector), connectors typed
  with `ssc:Real`/`ssc:Integer`/`ssc:Boolean` (libcosim refuses an untyped connector and an
  `ssc:Enumeration`);
- parameter values: one `ParameterBinding source="resources/<component>.ssv"` per component
  holding every parameter of that FMU (the scenario's value, else the FMU's start value)
  and the plant's initial state `x`, `v`, `w` (outputs with `initial="exact"`). libcosim and
  OMSimulator read these bindings; FMPy's `simulate_ssp` ignores them and takes a parameter
  set argument instead (see `engines.fmpy_parameter_set`);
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
class Variable:
    name: str
    type: str  # Real, Integer, Boolean
    causality: str
    variability: str
    initial: str | None
    start: str | None
    unit: str | None
    description: str | None


@dataclass(frozen=True)
class FmuInterface:
    id: str
    path: Path
    guid: str
    variables: dict[str, Variable]
    units: dict[str, dict[str, str]]  # unit name -> BaseUnit attributes

    def of(self, causality: str) -> list[Variable]:
        return [v for v in self.variables.values() if v.causality == causality]


def read_interface(fmu: Path) -> FmuInterface:
    """The variables and units of an FMU, from its modelDescription.xml."""
    with zipfile.ZipFile(fmu) as z:
        root = etree.fromstring(z.read("modelDescription.xml"))
    units = {}
    for unit in root.iterfind("UnitDefinitions/Unit"):
        base = unit.find("BaseUnit")
        units[unit.get("name")] = dict(base.attrib) if base is not None else {}
    variables = {}
    for sv in root.iterfind("ModelVariables/ScalarVariable"):
        typed = next(e for e in sv if isinstance(e.tag, str) and e.tag in ("Real", "Integer", "Boolean", "String", "Enumeration"))
        variables[sv.get("name")] = Variable(
            sv.get("name"), typed.tag, sv.get("causality", "local"), sv.get("variability", "continuous"),
            sv.get("initial"), typed.get("start"), typed.get("unit"), sv.get("description"))
    return FmuInterface(root.get("modelName"), fmu, root.get("guid"), variables, units)


def _number(value) -> str:
    if isinstance(value, bool):
        raise TypeError("no Boolean parameters in Interface v1")
    if isinstance(value, int):
        return str(value)
    return repr(float(value))  # shortest string that round-trips the double


def parameter_values(scenario: Scenario, component, fmu: FmuInterface) -> list[tuple[Variable, str]]:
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


def _ssv(name: str, values: list[tuple[Variable, str]], definitions: dict[str, dict[str, str]]) -> bytes:
    root = etree.Element(q("ssv", "ParameterSet"), nsmap={"ssv": NS["ssv"], "ssc": NS["ssc"]},
                         version="1.0", name=name, generationTool=GENERATION_TOOL)
    parameters = etree.SubElement(root, q("ssv", "Parameters"))
    for var, text in values:
        p = etree.SubElement(parameters, q("ssv", "Parameter"), name=var.name)
        attrib = {"value": text}
        if var.type == "Real" and var.unit:
            attrib["unit"] = var.unit
        etree.SubElement(p, q("ssv", var.type), attrib)
    units = {var.unit for var, _ in values if var.type == "Real" and var.unit}
    if units:
        _units(root, units, definitions, "ssv")
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _connector(parent, var: Variable, kind: str) -> None:
    c = etree.SubElement(parent, q("ssd", "Connector"), name=var.name, kind=kind)
    attrib = {"unit": var.unit} if var.type == "Real" and var.unit else {}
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
            if var.type == "Real" and var.unit:
                units.add(var.unit)
        values = parameter_values(scenario, component, fmu)
        ssv_path = f"resources/{component.name}.ssv"
        ssvs[ssv_path] = _ssv(component.name, values, fmu.units)
        bindings = etree.SubElement(e, q("ssd", "ParameterBindings"))
        etree.SubElement(bindings, q("ssd", "ParameterBinding"), source=ssv_path)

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
