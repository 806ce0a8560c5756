"""Drafts the CHANGELOG.md entries of the FMUs whose interface changed: for each FMU whose
GUID (modelDescription/<Id>.xml) or FMI 3.0 instantiationToken is not the one of its newest
CHANGELOG.md entry, the variables added, removed, renamed or changed (causality,
variability, type, unit), its old and new GUID and token, and the next version by semantic
versioning of the interface:

- major: a variable removed or renamed, or its causality, variability or type changed
  (an SSP or a script that uses the FMU may break);
- minor: only variables added;
- patch: anything else that changes the fingerprint (descriptions, start values, ranges,
  units, ModelStructure).

    .venv/bin/python build-scripts/changelog_draft.py [--since REV] [--write]

The old interface is modelDescription/fmi3/<Id>.xml at REV (default: the last commit that
changed CHANGELOG.md, where changelog and interfaces last agreed); the new one is the working
tree's (build-scripts/build-fmus.sh, or `cargo run -p fmu-build -- descriptions`, writes it).
`--write` puts the drafted entries under the newest `## quadtool-fmu` heading. While that
release is marked "(unreleased)", an FMU's entry already there is updated in place instead:
it collects every change of the release (new GUID and token, the old `was` kept, the change
lines added, the version raised only if the new change needs more than it already has).
Read and edit the draft before committing.
"""

import argparse
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHANGELOG = ROOT / "CHANGELOG.md"


def git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, check=True, capture_output=True, text=True).stdout


def interface(xml_text: str) -> dict[str, tuple]:
    """name -> (valueReference, causality, variability, type, unit) of an FMI 3.0 modelDescription."""
    root = ET.fromstring(xml_text)
    return {v.get("name"): (v.get("valueReference"), v.get("causality", "local"),
                            v.get("variability", "continuous"), v.tag, v.get("unit"))
            for v in root.find("ModelVariables")}


def identity(xml_text: str, attribute: str) -> str:
    return ET.fromstring(xml_text).get(attribute)


def parse_changelog(text: str) -> dict[str, list[dict]]:
    """Id -> entries, newest first: release, version, guid, token, and the entry's lines."""
    fmus: dict[str, list[dict]] = {}
    release, entry = None, None
    for line in text.splitlines():
        if line.startswith("## "):
            m = re.match(r"## quadtool-fmu (\S+)", line)
            release, entry = (m.group(1) if m else None), None
        elif m := re.match(r"### (\S+) (\d+\.\d+\.\d+)\s*$", line):
            entry = {"release": release, "version": m.group(2), "guid": None, "token": None, "lines": [line]}
            fmus.setdefault(m.group(1), []).append(entry)
        elif entry is not None:
            entry["lines"].append(line)
            if m := re.match(r"- GUID `(\{[^}]+\})`", line):
                entry["guid"] = m.group(1)
            elif m := re.match(r"- FMI 3\.0 instantiationToken `(\{[^}]+\})`", line):
                entry["token"] = m.group(1)
    return fmus


def changes(old: dict, new: dict) -> tuple[list[str], str]:
    """The change lines and the semver part to bump."""
    removed = [n for n in old if n not in new]
    added = [n for n in new if n not in old]
    lines, bump = [], "patch"
    # A removed and an added variable of the same value reference, causality and type: a rename.
    for name in list(removed):
        twin = next((a for a in added if new[a][0] == old[name][0] and new[a][1:4] == old[name][1:4]), None)
        if twin:
            lines.append(f"- renamed `{name}` to `{twin}` ({old[name][1]})")
            removed.remove(name)
            added.remove(twin)
            bump = "major"
    for name in removed:
        lines.append(f"- removed `{name}` ({old[name][1]})")
        bump = "major"
    for name in added:
        lines.append(f"- added `{name}` ({new[name][1]}, {new[name][3]}{', ' + new[name][4] if new[name][4] else ''})")
        if bump == "patch":
            bump = "minor"
    for name in (n for n in new if n in old):
        for label, index in (("causality", 1), ("variability", 2), ("type", 3), ("unit", 4)):
            if old[name][index] != new[name][index]:
                lines.append(f"- `{name}`: {label} {old[name][index]} -> {new[name][index]}")
                if index < 4:
                    bump = "major"
                elif bump == "patch":
                    bump = "minor"
    if not lines:
        lines.append("- no variable added, removed or changed: (say what changed: descriptions, "
                     "start values, ranges, dependencies)")
    return lines, bump


def bumped(version: str, part: str) -> str:
    major, minor, patch = (int(p) for p in version.split("."))
    return {"major": f"{major + 1}.0.0", "minor": f"{major}.{minor + 1}.0", "patch": f"{major}.{minor}.{patch + 1}"}[part]


def semver(version: str) -> tuple[int, ...]:
    return tuple(int(p) for p in version.split("."))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--since", help="the commit of the old interfaces (default: the last change to CHANGELOG.md)")
    parser.add_argument("--write", action="store_true", help="put the entries into CHANGELOG.md")
    args = parser.parse_args(argv)
    text = CHANGELOG.read_text(encoding="utf-8")
    since = args.since or git("log", "-1", "--format=%H", "--", "CHANGELOG.md").strip() or "HEAD"
    top = re.search(r"^## quadtool-fmu (\S+)", text, re.M)
    if not top:
        print("CHANGELOG.md has no `## quadtool-fmu <version>` heading", file=sys.stderr)
        return 1
    unreleased = "unreleased" in text[top.start():text.index("\n", top.start())]
    entries = parse_changelog(text)
    drafts = {}
    for md in sorted((ROOT / "modelDescription" / "fmi3").glob("*.xml")):
        fmu = md.stem
        new3 = md.read_text(encoding="utf-8")
        new2 = (ROOT / "modelDescription" / f"{fmu}.xml").read_text(encoding="utf-8")
        guid, token = identity(new2, "guid"), identity(new3, "instantiationToken")
        history = entries.get(fmu, [])
        newest = history[0] if history else None
        if newest and newest["guid"] == guid and newest["token"] == token:
            continue
        try:
            old3 = git("show", f"{since}:modelDescription/fmi3/{fmu}.xml")
        except subprocess.CalledProcessError:
            old3 = None
        lines, bump = changes(interface(old3), interface(new3)) if old3 else (["- new FMU"], "major")
        if newest and newest["release"] == top.group(1) and unreleased:
            # An unreleased release collects every change of its FMUs in one entry: keep what
            # it was changed from (the entry below, or the entry's own `was`) and its lines.
            below = history[1] if len(history) > 1 else None
            version = newest["version"]
            if below:
                version = max(version, bumped(below["version"], bump), key=semver)
            kept = [line for line in newest["lines"][1:] if line.strip()
                    and not line.startswith(("- GUID", "- FMI 3.0 instantiationToken"))
                    and not line.startswith("- no variable added")]
            was = [line for line in newest["lines"] if line.startswith(("- GUID", "- FMI 3.0"))]
            was_guid = re.search(r" \(was .*\)$", was[0]).group(0) if was and " (was " in was[0] else ""
            was_token = re.search(r" \(was .*\)$", was[1]).group(0) if len(was) > 1 and " (was " in was[1] else ""
            lines = kept + [line for line in lines if line not in kept and not line.startswith("- no variable")] \
                or lines
        else:
            version = bumped(newest["version"], bump) if newest else "1.0.0"
            was_guid = f" (was `{newest['guid']}`, {newest['version']})" if newest else ""
            was_token = f" (was `{newest['token']}`)" if newest else ""
        drafts[fmu] = "\n".join([f"### {fmu} {version}", f"- GUID `{guid}`{was_guid}",
                                 f"- FMI 3.0 instantiationToken `{token}`{was_token}", *lines]) + "\n"
    if not drafts:
        print("every FMU's GUID and token are in CHANGELOG.md: nothing to draft")
        return 0
    if not args.write:
        print("\n".join(drafts.values()))
        return 0
    # Drop the top release's own entries of the drafted FMUs, then add the drafts below its heading.
    start = top.end()
    end_match = re.search(r"^## ", text[start:], re.M)
    end = start + end_match.start() if end_match else len(text)
    section = text[start:end]
    for fmu in drafts:
        section = re.sub(rf"^### {re.escape(fmu)} \d+\.\d+\.\d+\n(?:(?!###|## ).*\n)*", "", section, flags=re.M)
    heading_line, _, rest = section.partition("\n")
    section = heading_line + "\n\n" + rest.lstrip("\n")
    blurb, marker, tail = section.partition("\n### ")
    body = "\n".join(drafts.values())
    section = (blurb.rstrip("\n") + "\n\n" + body + ("\n### " + tail if marker else "\n"))
    after = text[end:].lstrip("\n")
    CHANGELOG.write_text(text[:start] + section.rstrip("\n") + ("\n\n" + after if after else "\n"),
                         encoding="utf-8")
    print(f"wrote {len(drafts)} entries under `## quadtool-fmu {top.group(1)}` in CHANGELOG.md: read and edit them")
    return 0


if __name__ == "__main__":
    sys.exit(main())
