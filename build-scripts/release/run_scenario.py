"""Runs one scenario of this bundle (ssp/<scenario>.ssp) in FMPy and writes its outputs as
CSV. Needs only Python 3.9+ and FMPy (`pip install fmpy==0.3.32`), on x86-64 Linux.

    python run_scenario.py ssp/tracking.ssp [--stop-time 2.0] [--out tracking.csv]

FMPy's `simulate_ssp` does not apply an SSP's parameter bindings by itself; this script
reads them from the SSP (its .ssv files) and passes them as FMPy's parameter set, so the run
uses the values the SSP holds and nothing else. The step size and stop time are the SSP's
(its DefaultExperiment and the fixed-step algorithm it names), unless --stop-time is given.
A run that stops early (the plant's finite-time escape, or a controller refusing its
parameters) raises FMPy's FMICallException with the FMU's message.
"""

import argparse
import sys
import zipfile
import xml.etree.ElementTree as ET

from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd
from fmpy.util import write_csv

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"


def experiment(ssp: str) -> tuple[float, float]:
    """(stop time, step size) of the SSP: its DefaultExperiment and fixed step."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    default = root.find(f"{SSD}DefaultExperiment")
    step = next(e.get("baseStepSize") for e in default.iter() if e.get("baseStepSize"))
    return float(default.get("stopTime")), float(step)


def bindings(ssp: str) -> ParameterSet:
    """The SSP's parameter bindings, named <component>.<variable>, as FMPy's parameter set."""
    parameters = ParameterSet(name="bindings")
    for component in read_ssd(ssp).system.elements:
        for binding in component.parameterBindings:
            for values in binding.parameterValues:
                for p in values.parameters:
                    parameters.parameters.append(Parameter(name=f"{component.name}.{p.name}",
                                                           type=p.type, value=p.value, unit=p.unit))
    return parameters


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("ssp", help="the scenario, e.g. ssp/tracking.ssp")
    parser.add_argument("--stop-time", type=float, help="end earlier than the SSP's stop time")
    parser.add_argument("--out", help="CSV file (default: <scenario>.csv)")
    args = parser.parse_args(argv)
    stop_time, step_size = experiment(args.ssp)
    stop_time = args.stop_time or stop_time
    result = simulate_ssp(args.ssp, stop_time=stop_time, step_size=step_size, parameter_set=bindings(args.ssp))
    out = args.out or args.ssp.rsplit("/", 1)[-1].removesuffix(".ssp") + ".csv"
    write_csv(out, result)
    print(f"{args.ssp}: {len(result)} steps of {step_size} s to t = {stop_time} s -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
