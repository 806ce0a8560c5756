"""What a user gets beyond the interface: each FMU's licence, icon, terminals and version
(issue 24), and the release bundle (build-scripts/release_bundle.py), run from a fresh
directory with FMPy only."""

from __future__ import annotations

import csv
import hashlib
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu
from lxml import etree

from fmi2_harness import DIST
from fmi3_harness import DIST3
from quadtool_scenarios import definition, engines

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

import fmu_icons  # noqa: E402
import release_bundle  # noqa: E402

FMU_IDS = definition.FMU_IDS
LICENSES = "documentation/licenses/"


def fmu(fmi: int, name: str) -> Path:
    path = (DIST if fmi == 2 else DIST3) / f"{name}.fmu"
    if not path.exists():
        pytest.fail(f"{path} not built: run ./build-scripts/build-fmus.sh")
    return path


def newest_versions() -> dict[str, tuple[str, str]]:
    """Id -> (version, GUID) of each FMU's newest CHANGELOG.md entry."""
    found: dict[str, tuple[str, str]] = {}
    current = None
    for line in (ROOT / "CHANGELOG.md").read_text(encoding="utf-8").splitlines():
        if m := re.match(r"### (\S+) (\d+\.\d+\.\d+)$", line):
            current = m.group(1) if m.group(1) not in found else None
            if current:
                found[current] = (m.group(2), "")
        elif current and (m := re.match(r"- GUID `(\{[^}]+\})`", line)):
            found[current] = (found[current][0], m.group(1))
    return found


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("name", FMU_IDS)
def test_every_fmu_carries_its_licences_copyright_and_version(fmi, name):
    with zipfile.ZipFile(fmu(fmi, name)) as archive:
        names = set(archive.namelist())
        for member in ("license.txt", "LICENSE-MIT", "LICENSE-APACHE", "third-party-licenses.html"):
            assert LICENSES + member in names, f"{member} missing from {name} (FMI {fmi})"
        for text in ("LICENSE-MIT", "LICENSE-APACHE"):
            assert archive.read(LICENSES + text) == (ROOT / text).read_bytes()
        third_party = archive.read(LICENSES + "third-party-licenses.html").decode("utf-8")
        md = etree.fromstring(archive.read("modelDescription.xml"))
    # The crates the binary is made of (Cargo.toml: nalgebra, serde, postcard) and their texts.
    for crate in ("nalgebra", "serde", "postcard"):
        assert re.search(rf">{crate}</a></td><td>\d", third_party), f"{crate} not in {name}'s third-party licences"
    assert "Permission is hereby granted" in third_party and "Apache License" in third_party
    assert md.get("copyright") == "Copyright (c) the quadtool-fmu developers"
    assert md.get("license").startswith("MIT OR Apache-2.0")
    version, guid = newest_versions()[name]
    assert md.get("version") == version, "the version is the newest CHANGELOG.md entry's"
    if fmi == 2:
        assert md.get("guid") == guid, f"{name}'s GUID is not its newest CHANGELOG.md entry's"


@pytest.mark.parametrize("name", FMU_IDS)
def test_the_icons_are_drawn_from_the_current_interface(tmp_path, name):
    # build-fmus.sh draws them from modelDescription/fmi3; the same drawing again, byte for byte.
    assert fmu_icons.main([str(ROOT / "modelDescription" / "fmi3"), str(tmp_path)]) == 0
    drawn = (tmp_path / name / "icon.png").read_bytes()
    assert drawn.startswith(b"\x89PNG\r\n\x1a\n")
    with zipfile.ZipFile(fmu(2, name)) as fmi2, zipfile.ZipFile(fmu(3, name)) as fmi3:
        assert fmi2.read("model.png") == drawn
        assert fmi3.read("terminalsAndIcons/icon.png") == drawn
        assert fmi3.read("terminalsAndIcons/terminalsAndIcons.xml") == \
            (tmp_path / name / "terminalsAndIcons.xml").read_bytes()
    readme_icon = ROOT / "docs" / "icons" / f"{name}.png"
    if readme_icon.exists():
        assert readme_icon.read_bytes() == drawn, f"{readme_icon} is stale: copy it from the FMU's model.png"


def terminals_schema() -> etree.XMLSchema:
    import fmpy
    return etree.XMLSchema(file=str(Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"))


@pytest.mark.parametrize("name", FMU_IDS)
def test_fmi3_terminals_are_valid_and_name_real_signals(name):
    schema = terminals_schema()
    with zipfile.ZipFile(fmu(3, name)) as archive:
        terminals = etree.fromstring(archive.read("terminalsAndIcons/terminalsAndIcons.xml"))
        md = etree.fromstring(archive.read("modelDescription.xml"))
    assert schema.validate(terminals), "\n".join(str(e) for e in schema.error_log)
    causality = {v.get("name"): v.get("causality") for v in md.find("ModelVariables")}
    declared = terminals.findall("Terminals/Terminal")
    assert declared, f"{name} declares no terminal"
    for terminal in declared:
        members = terminal.findall("TerminalMemberVariable")
        kinds = {causality.get(m.get("variableName")) for m in members}
        assert len(members) >= 2 and len(kinds) == 1 and kinds <= {"input", "output"}, \
            f"{name}'s terminal {terminal.get('name')}: members {[m.get('variableName') for m in members]} {kinds}"
    # The signals the issue names are grouped wherever an FMU has all of them.
    groups = {"rotational_state": {"R", "w"}, "tool_tip": {"y", "y_dot"}, "wrench": {"lambda", "tau"},
              "contact": {"f_e", "tau_e"}}
    for group, members in groups.items():
        for side in ("input", "output"):
            if members <= {n for n, c in causality.items() if c == side}:
                assert any(t.get("name") == group and causality[t[0].get("variableName")] == side
                           for t in declared), f"{name}: no {side} terminal {group}"


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("name", FMU_IDS)
def test_fmpy_validate_accepts_the_packaged_fmu(fmi, name):
    assert validate_fmu(str(fmu(fmi, name))) == []


# --------------------------------------------------------------------------------------
# The release bundle


@pytest.fixture(scope="module")
def bundle(tmp_path_factory) -> Path:
    """The bundle, written from dist/ and unpacked into a fresh directory."""
    for name in FMU_IDS:
        fmu(2, name), fmu(3, name)
    written = release_bundle.write_bundle(DIST, tmp_path_factory.mktemp("zip"))
    unpacked = tmp_path_factory.mktemp("user")
    with zipfile.ZipFile(written) as z:
        z.extractall(unpacked)
    (top,) = unpacked.iterdir()
    assert top.name == f"quadtool-fmu-{release_bundle.workspace_version()}"
    assert written.name == f"{top.name}.zip"
    return top


def test_the_bundle_holds_every_fmu_ssp_and_page_with_checksums(bundle):
    files = {str(p.relative_to(bundle)) for p in bundle.rglob("*") if p.is_file()}
    for name in FMU_IDS:
        assert {f"fmi2/{name}.fmu", f"fmi3/{name}.fmu", f"docs/fmus/{name}.html"} <= files
    assert {f"ssp/{s.id}.ssp" for s in definition.SCENARIOS} <= files
    assert {"README.md", "CHANGELOG.md", "LICENSE-MIT", "LICENSE-APACHE", "run_scenario.py",
            "SHA256SUMS", "docs/scenarios.md"} <= files
    sums = {}
    for line in (bundle / "SHA256SUMS").read_text().splitlines():
        digest, name = line.split("  ", 1)
        sums[name] = digest
    assert set(sums) == files - {"SHA256SUMS"}
    for name, digest in sums.items():
        assert hashlib.sha256((bundle / name).read_bytes()).hexdigest() == digest, name
    for name in FMU_IDS:
        assert (bundle / "fmi2" / f"{name}.fmu").read_bytes() == fmu(2, name).read_bytes()


def test_a_scenario_runs_from_the_bundle_with_fmpy_alone(bundle):
    # `python -I`: no PYTHONPATH, no current directory on sys.path; only the interpreter's
    # site-packages (FMPy) and the bundle's files. Same run as the project's FMPy runner.
    stop = 0.2
    done = subprocess.run([sys.executable, "-I", "run_scenario.py", "ssp/tracking.ssp",
                           "--stop-time", str(stop), "--out", "tracking.csv"],
                          cwd=bundle, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    with open(bundle / "tracking.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    reference = engines.run_fmpy(bundle / "ssp" / "tracking.ssp", stop)
    assert reference.status == "complete", reference.message
    assert len(rows) >= len(reference.steps) == round(stop / 1e-3)
    for column in ("plant.y[1]", "plant.y[3]", "tracker.lambda"):
        values = np.array([float(r[column]) for r in rows[:len(reference.steps)]])
        assert np.all(np.isfinite(values))
        np.testing.assert_array_equal(values, reference.data[column], err_msg=column)


# --------------------------------------------------------------------------------------
# The changelog draft (build-scripts/changelog_draft.py)


def test_the_changelog_draft_names_the_interface_changes(tmp_path):
    # A copy of the repository's changelog and interfaces, committed; then an interface change
    # as another branch would make it: the plant loses `roll`, gains an input `probe_force`.
    (tmp_path / "build-scripts").mkdir()
    (tmp_path / "build-scripts" / "changelog_draft.py").write_bytes(
        (ROOT / "build-scripts" / "changelog_draft.py").read_bytes())
    (tmp_path / "CHANGELOG.md").write_bytes((ROOT / "CHANGELOG.md").read_bytes())
    for path in (ROOT / "modelDescription").rglob("*.xml"):
        target = tmp_path / path.relative_to(ROOT)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(path.read_bytes())
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@invalid"]
    for command in (["init", "-q"], ["add", "-A"], ["commit", "-qm", "interfaces"]):
        subprocess.run(git + command, cwd=tmp_path, check=True, capture_output=True)
    md3 = tmp_path / "modelDescription" / "fmi3" / "QuadrotorTool.xml"
    tree = etree.parse(str(md3))
    variables = tree.find("ModelVariables")
    variables.remove(variables.find("Float64[@name='roll']"))
    etree.SubElement(variables, "Float64", name="probe_force", valueReference="999", causality="input",
                     variability="continuous", unit="N", start="0")
    tree.getroot().set("instantiationToken", "{11111111-2222-3333-4444-555555555555}")
    tree.write(str(md3))
    md2 = tmp_path / "modelDescription" / "QuadrotorTool.xml"
    md2.write_text(re.sub(r'guid="\{[^}]+\}"', 'guid="{66666666-7777-8888-9999-000000000000}"',
                          md2.read_text(encoding="utf-8")), encoding="utf-8")
    done = subprocess.run([sys.executable, "build-scripts/changelog_draft.py", "--write"], cwd=tmp_path,
                          capture_output=True, text=True, check=True)
    assert "wrote 1 entries" in done.stdout
    text = (tmp_path / "CHANGELOG.md").read_text(encoding="utf-8")
    old_guid = newest_versions()["QuadrotorTool"][1]
    entry = text[text.index("### QuadrotorTool"):].split("\n\n", 1)[0].splitlines()
    # The unreleased release's entry is updated in place: its version and `was` stay.
    assert entry[0] == f"### QuadrotorTool {newest_versions()['QuadrotorTool'][0]}"
    assert entry[1].startswith("- GUID `{66666666-7777-8888-9999-000000000000}` (was `")
    assert old_guid not in entry[1]
    assert entry[2].startswith("- FMI 3.0 instantiationToken `{11111111-2222-3333-4444-555555555555}`")
    assert "- removed `roll` (output)" in entry and "- added `probe_force` (input, Float64, N)" in entry
    assert text.count("### QuadrotorTool") == 1
    # The other FMUs' entries are as they were.
    assert text.replace("\n".join(entry), "") == \
        (ROOT / "CHANGELOG.md").read_text(encoding="utf-8").replace(
            text_entry(ROOT / "CHANGELOG.md", "QuadrotorTool"), "")


def text_entry(path: Path, fmu: str) -> str:
    text = path.read_text(encoding="utf-8")
    return text[text.index(f"### {fmu}"):].split("\n\n", 1)[0]
