"""Packs a scenario's SSP into one FMU with fmu-manipulation-toolbox's `fmucontainer`.

`fmucontainer -container X.ssp:STEP` (2.0) reads the SSD's components and connections but
not its ParameterBindings, exposes none of the embedded FMUs' outputs and takes the
container's DefaultExperiment from the first FMU (the plant's 10 s). So `pack` lets it
write its own description of the system (`-dump-json`), adds to that JSON the start value
of every bound parameter and initial state (from the SSP's own SSVs) and every output
connector as a container output named `<component>.<variable>`, and builds the container
from the JSON. A run of the container must pass the scenario's stop time itself.

fmucontainer also names every linked port a local `<FMU file stem in lower case>.<port>`:
a component named like its FMU (the rotation systems' `worksite`, Worksite.fmu) would give
two variables of one name, so `pack` refuses such a system. The tracking system packs.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

from .engines import read_system


def tool(name: str) -> Path:
    """An executable of the venv this Python runs in (fmutool, fmucontainer)."""
    return Path(sys.executable).parent / name


def _fmucontainer(args: list[str], directory: Path) -> str:
    done = subprocess.run([str(tool("fmucontainer")), *args, "-fmu-directory", str(directory)],
                          capture_output=True, text=True, timeout=300)
    text = done.stdout + done.stderr
    if done.returncode != 0:
        raise RuntimeError(f"fmucontainer {' '.join(args)} failed ({done.returncode}):\n{text[-3000:]}")
    return text


def pack(ssp: Path, directory: Path) -> Path:
    """Builds `<directory>/<system>_container.fmu` from `ssp`; returns its path."""
    info = read_system(ssp)
    clashes = [c for c, source in info.sources.items() if c.lower() == Path(source).stem.lower()]
    if clashes:
        raise ValueError(f"{ssp.name}: fmucontainer would name {', '.join(clashes)}'s linked ports like "
                         "their container outputs (component named like its FMU)")
    directory.mkdir(parents=True, exist_ok=True)
    local = directory / ssp.name
    if local.resolve() != Path(ssp).resolve():
        shutil.copyfile(ssp, local)
    _fmucontainer(["-container", f"{local.name}:{info.step_size!r}", "-dump-json"], directory)
    system = json.loads((directory / f"{local.stem}-dump.json").read_text())
    # fmucontainer extracts the SSP's FMUs into <stem>.dir/ and names them by that path.
    embedded = {component: f"{local.stem}.dir/{Path(source).name}" for component, source in info.sources.items()}
    if sorted(embedded.values()) != sorted(system["fmu"]):
        raise RuntimeError(f"fmucontainer's FMUs {system['fmu']} are not the SSP's {embedded}")
    name = f"{local.stem}_container"
    system["name"] = f"{name}.fmu"
    system["start"] = [[embedded[component], variable, value]
                       for component, values in info.bindings.items() for variable, _, value in values]
    system["output"] = [[embedded[component], variable, f"{component}.{variable}"]
                        for component, variable, _ in info.outputs]
    description = directory / f"{name}.json"
    description.write_text(json.dumps(system, indent=1))
    _fmucontainer(["-container", description.name], directory)
    return directory / f"{name}.fmu"
