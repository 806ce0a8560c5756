"""The FMUs in an importer this project did not write: fmu-manipulation-toolbox 2.0.

- `fmutool -input X.fmu -check`: the modelDescription against the FMI 2.0 XSD and the
  standard's rules the XSD cannot express (causality/variability/initial combinations, start
  values, ModelStructure references), on every FMU in dist/;
- `fmucontainer`: the tracking system packed into one FMU (quadtool_scenarios.container),
  run in FMPy, against libcosim on the same SSP.

Ecos, the third importer, is an engine of the scenario runner (test_scenarios.py,
test_engines.py). See docs/importers.md.
"""

from __future__ import annotations

import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import container, definition, engines, ssp  # noqa: E402

DIST = ROOT / "dist"


def fmutool_check(fmu: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(container.tool("fmutool")), "-input", str(fmu), "-check"],
                          capture_output=True, text=True, timeout=120)


def test_fmutool_check_is_clean(fmu_name):
    fmu = DIST / f"{fmu_name}.fmu"
    if not fmu.exists():
        pytest.fail(f"{fmu} not built: run ./build-scripts/build-fmus.sh")
    done = fmutool_check(fmu)
    text = done.stdout + done.stderr
    assert done.returncode == 0, text
    assert "This FMU seems to be compliant with FMI-2.0." in text  # the XSD
    assert "No semantic error against the FMI-2 standard." in text  # the rules
    assert not re.search(r"^(ERROR|WARNING|CRITICAL)", text, re.MULTILINE), text


def test_fmutool_check_of_the_fmi3_plant_is_clean():
    """The FMI 3.0 plant, whose units and display units are declared through <Float64Type>s
    and which has every kind of variable the FMI 3.0 writer emits (Model Exchange included).
    One FMU: a check takes about 10 s; the XSD and `fmpy validate` check all six
    (test_fmi3.py)."""
    fmu = DIST / "fmi3" / "QuadrotorTool.fmu"
    if not fmu.exists():
        pytest.fail(f"{fmu} not built: run ./build-scripts/build-fmus.sh")
    done = fmutool_check(fmu)
    text = done.stdout + done.stderr
    assert done.returncode == 0, text
    assert "This FMU seems to be compliant with FMI-3.0." in text
    assert "No semantic error against the FMI-3 standard." in text
    assert not re.search(r"^(ERROR|WARNING|CRITICAL)", text, re.MULTILINE), text


def test_fmutool_check_finds_a_broken_model_description(tmp_path):
    """The check is not vacuous: a parameter declared continuous (not allowed in FMI 2.0's
    causality/variability table) fails it."""
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(DIST / "QuadrotorTool.fmu") as source, zipfile.ZipFile(broken, "w") as target:
        for item in source.infolist():
            data = source.read(item.filename)
            if item.filename == "modelDescription.xml":
                data, n = re.subn(rb'(name="m"[^>]*?)variability="fixed"', rb'\1variability="continuous"', data, count=1)
                assert n == 1
            target.writestr(item, data)
    done = fmutool_check(broken)
    assert done.returncode != 0
    assert "ERROR" in done.stdout + done.stderr


HORIZON = 2.0
"""s: through the start transient; over the full 20 s the difference stays ~1e-12 m
(docs/importers.md)."""


@pytest.fixture(scope="module")
def packed(scenario_fmus, tmp_path_factory):
    directory = tmp_path_factory.mktemp("container")
    path = ssp.write_ssp(definition.scenario("tracking"), DIST, directory / "ssp")
    return path, container.pack(path, directory / "packed")


def test_the_container_fmu_passes_fmutool_check(packed):
    _, fmu = packed
    done = fmutool_check(fmu)
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_tracking_system_in_one_container_fmu_runs_in_fmpy_as_in_libcosim(packed):
    """The container steps its FMUs as libcosim does (each with the others' outputs of the
    previous communication point, the initial outputs propagated) and gets every start value
    from its JSON: the tool tip follows libcosim's to round-off."""
    from fmpy import read_model_description, simulate_fmu

    path, fmu = packed
    md = read_model_description(str(fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    info = engines.read_system(path)
    assert sorted(outputs) == sorted(f"{c}.{v}" for c, v, _ in info.outputs)
    # No `logger=` here: FMPy keeps the last one given in a single global of its logging proxy,
    # and once that callback is freed the next message of any FMU in the process crashes.
    result = simulate_fmu(str(fmu), stop_time=HORIZON, output_interval=info.step_size, output=outputs)
    reference = engines.run_libcosim(path, HORIZON)
    assert len(result) == len(reference.steps) == round(HORIZON / info.step_size) + 1
    assert np.allclose(result["time"], reference.time, rtol=0, atol=1e-12)
    # the start values came through the JSON: x(0) = (-0.3, 0, -0.8), not the FMU's default
    assert result["plant.x[1]"][0] == -0.3 and result["plant.x[3]"][0] == -0.8
    for name in ("plant.y", "plant.x", "trajectory.y_d"):
        packed_vector = np.column_stack([result[f"{name}[{i}]"] for i in (1, 2, 3)])
        difference = float(np.max(np.linalg.norm(packed_vector - reference.vector(name), axis=1)))
        assert difference <= 1e-9, (name, difference)
    # the command too: the container records it after the step, as libcosim does
    assert np.max(np.abs(result["tracker.lambda"] - reference["tracker.lambda"])) <= 1e-9
