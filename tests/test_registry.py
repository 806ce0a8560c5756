"""The FMU registry fmu-src/fmus.txt as the Python side reads it (quadtool_scenarios.registry):
the scenario code's FMUs are registered, and the shell scripts' list is the same table.
The Rust side checks the table against the crates, modelDescription/ and the bench fixtures
(fmu-src/fmu-registry/tests/registry_matches_the_workspace.rs)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import definition, registry  # noqa: E402


def test_every_fmu_of_a_scenario_is_registered():
    used = {c.fmu for s in definition.SCENARIOS for c in s.components}
    roles = {definition.PLANT_FMU, definition.TRACKER_FMU, definition.ROTATOR_FMU,
             definition.TRAJECTORY_FMU, definition.WORKSITE_FMU, definition.MIXER_FMU}
    assert used <= roles <= set(definition.FMU_IDS)
    assert definition.FMU_IDS == tuple(f.model_identifier for f in registry.FMUS)


def test_the_build_script_builds_the_registered_packages():
    # The command of build-fmus.sh that lists the packages it builds.
    listed = subprocess.run(["awk", '{ sub(/#.*/, "") } NF { print $2 }', str(registry.TABLE)],
                            check=True, capture_output=True, text=True).stdout.split()
    assert listed == [f.package for f in registry.FMUS]
    assert "awk '{ sub(/#.*/, \"\") } NF { print $2 }' fmu-src/fmus.txt" in \
        (ROOT / "build-scripts" / "build-fmus.sh").read_text()


def test_a_bad_line_is_refused_with_its_number():
    with pytest.raises(ValueError, match="line 2: 2 columns, expected 3"):
        registry.parse("A a-fmu m::A  # a comment\nB b-fmu\n")
    assert registry.parse("# header\n\nA a-fmu m::A\n") == (registry.RegisteredFmu("A", "a-fmu", "m::A"),)
