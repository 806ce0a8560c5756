"""Fixtures of the FMPy-driven tests: the built FMUs (extracted once per session) and
instances that are always freed."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "build-scripts"))

from fmi2_harness import PLANT, ExtractedFmu, Instance, built_fmu_names  # noqa: E402
from quadtool_scenarios import definition  # noqa: E402

SCENARIO_DIST = ROOT / "dist"


class FmuCache:
    """Extracts each FMU on first use into the session's temporary directory."""

    def __init__(self, factory: pytest.TempPathFactory) -> None:
        self._factory = factory
        self._fmus: dict[str, ExtractedFmu] = {}

    def get(self, name: str) -> ExtractedFmu:
        if name not in self._fmus:
            self._fmus[name] = ExtractedFmu.load(name, self._factory.mktemp(name))
        return self._fmus[name]


@pytest.fixture(scope="session")
def fmu_cache(tmp_path_factory) -> FmuCache:
    return FmuCache(tmp_path_factory)


@pytest.fixture
def plant(fmu_cache) -> ExtractedFmu:
    """dist/QuadrotorTool.fmu; if it is not built, the test fails with the command to run."""
    return fmu_cache.get(PLANT)


def pytest_generate_tests(metafunc):
    # The generic tests (test_fmi_misuse.py) run on every FMU in dist/, always including
    # the plant, so that a missing build fails rather than shrinking the parametrization.
    if "fmu_name" in metafunc.fixturenames:
        metafunc.parametrize("fmu_name", built_fmu_names())


@pytest.fixture
def fmu(fmu_cache, fmu_name) -> ExtractedFmu:
    return fmu_cache.get(fmu_name)


@pytest.fixture
def new_instance():
    """A factory `new_instance(fmu, name=..., logging_on=...)`; every instance it made is
    freed at teardown (each has its own FMPy FMU2Slave, as freeInstance unloads it)."""
    made: list[Instance] = []

    def make(fmu: ExtractedFmu, name: str = "inst", logging_on: bool = False, memory_callbacks: bool = False) -> Instance:
        instance = Instance(fmu, name, logging_on=logging_on, memory_callbacks=memory_callbacks)
        made.append(instance)
        return instance

    yield make
    for instance in reversed(made):
        instance.free()


@pytest.fixture(scope="session")
def scenario_fmus() -> Path:
    """dist/, holding every FMU the scenarios use; if one is not built, the test fails with the
    command to run."""
    missing = [f for f in definition.FMU_IDS if not (SCENARIO_DIST / f"{f}.fmu").exists()]
    if missing:
        pytest.fail(f"FMUs not built ({', '.join(missing)}): run ./build-scripts/build-fmus.sh")
    return SCENARIO_DIST


@pytest.fixture(scope="module")
def ssp_dir(scenario_fmus, tmp_path_factory) -> Path:
    """A module's directory for the SSPs it writes over the built scenario FMUs."""
    return tmp_path_factory.mktemp("ssp")
