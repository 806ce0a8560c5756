"""Writes the release bundle dist/quadtool-fmu-<version>.zip from the built FMUs (dist/,
dist/fmi3/, build-scripts/build-fmus.sh): the FMUs, the scenarios' SSPs (written here into
dist/ssp/ from the FMUs and checked against the SSP 1.0 schema), the documentation pages,
the licences, CHANGELOG.md, a README for people who only have the bundle, a stand-alone
FMPy runner and SHA256SUMS. Everything sits under one top directory
`quadtool-fmu-<version>/`.

    .venv/bin/python build-scripts/release_bundle.py [--dist dist] [--out DIR]

The version is the workspace's (Cargo.toml, [workspace.package]), which CHANGELOG.md's
newest release heading repeats (fmu-build's tests check that they agree).
"""

import argparse
import hashlib
import re
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import definition, ssp  # noqa: E402

# A fixed timestamp keeps the bundle reproducible (zip's epoch is 1980).
TIMESTAMP = (1980, 1, 1, 0, 0, 0)


def workspace_version() -> str:
    text = (ROOT / "Cargo.toml").read_text(encoding="utf-8")
    section = text.split("[workspace.package]", 1)[1]
    return re.search(r'^version = "([^"]+)"', section, re.M).group(1)


def fmu_page(fmu: Path) -> bytes:
    with zipfile.ZipFile(fmu) as z:
        return z.read("documentation/index.html")


def members(dist: Path, version: str) -> dict[str, bytes]:
    """Bundle path -> bytes, every file but SHA256SUMS."""
    fmus = sorted(dist.glob("*.fmu"))
    fmus3 = sorted((dist / "fmi3").glob("*.fmu"))
    if not fmus or len(fmus3) != len(fmus):
        raise SystemExit(f"release_bundle.py: no FMUs in {dist} and {dist / 'fmi3'}: "
                         "run build-scripts/build-fmus.sh first")
    files: dict[str, bytes] = {}
    for fmu in fmus:
        files[f"fmi2/{fmu.name}"] = fmu.read_bytes()
        files[f"docs/fmus/{fmu.stem}.html"] = fmu_page(fmu)
    for fmu in fmus3:
        files[f"fmi3/{fmu.name}"] = fmu.read_bytes()
    ssp_dir = dist / "ssp"
    for scenario in definition.SCENARIOS:
        path = ssp.write_ssp(scenario, dist, ssp_dir)
        errors = ssp.validate_ssp(path)
        if errors:
            raise SystemExit(f"{path}: not valid SSP 1.0:\n  " + "\n  ".join(errors))
        files[f"ssp/{path.name}"] = path.read_bytes()
    for page in sorted((ROOT / "docs").glob("*.md")):
        files[f"docs/{page.name}"] = page.read_bytes()
    for name in ("LICENSE-MIT", "LICENSE-APACHE", "CHANGELOG.md"):
        files[name] = (ROOT / name).read_bytes()
    release = ROOT / "build-scripts" / "release"
    files["README.md"] = (release / "README.md").read_text(encoding="utf-8").replace(
        "{version}", version).encode("utf-8")
    files["run_scenario.py"] = (release / "run_scenario.py").read_bytes()
    return files


def sha256sums(files: dict[str, bytes]) -> bytes:
    """`sha256sum -c` input: one line per file, paths relative to the bundle's top directory."""
    return "".join(f"{hashlib.sha256(data).hexdigest()}  {name}\n"
                   for name, data in sorted(files.items())).encode("ascii")


def write_bundle(dist: Path, out: Path) -> Path:
    version = workspace_version()
    files = members(dist, version)
    files["SHA256SUMS"] = sha256sums(files)
    top = f"quadtool-fmu-{version}"
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{top}.zip"
    tmp = path.with_suffix(".zip.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in sorted(files.items()):
            info = zipfile.ZipInfo(f"{top}/{name}", TIMESTAMP)
            info.external_attr = 0o644 << 16
            # FMUs and SSPs are zip files already.
            info.compress_type = zipfile.ZIP_STORED if name.endswith((".fmu", ".ssp")) else zipfile.ZIP_DEFLATED
            z.writestr(info, data)
    tmp.replace(path)
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dist", type=Path, default=ROOT / "dist", help="the built FMUs (and where dist/ssp goes)")
    parser.add_argument("--out", type=Path, help="where the zip goes (default: the --dist directory)")
    args = parser.parse_args(argv)
    path = write_bundle(args.dist, args.out or args.dist)
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
    print(f"{path}: {len(names)} files, {path.stat().st_size / 1e6:.1f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
