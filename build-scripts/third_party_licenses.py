"""Gathers the licences of the crates compiled into each FMU's binary into
<out-dir>/<Id>.html, the FMU's documentation/licenses/third-party-licenses.html.

    third_party_licenses.py <out-dir> <FMU package>...      (e.g. quadrotor-tool-fmu)

Which crates: `cargo tree -e normal,no-proc-macro` of the FMU package for the shipped
target, i.e. what is linked into the shared object (no build scripts, proc macros or dev
dependencies); the workspace's own crates (under LICENSE-MIT / LICENSE-APACHE) are left out.
Their licences: cargo-deny's listing (`cargo-deny list`, pinned in requirements.txt), which
reads each crate's licence expression and identifies its licence files; the texts are the
licence files each crate ships (LICENSE*, LICENCE*, COPYING*, NOTICE*), from the crate
sources cargo already downloaded.
"""

import html
import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET = "x86_64-unknown-linux-gnu"
LICENCE_FILES = ("LICENSE", "LICENCE", "COPYING", "NOTICE", "UNLICENSE")


def run(*command: str) -> str:
    return subprocess.run(command, cwd=ROOT, check=True, capture_output=True, text=True).stdout


def linked_crates(package: str) -> set[tuple[str, str]]:
    """(name, version) of every registry crate linked into the package's binary."""
    tree = run("cargo", "tree", "-p", package, "-e", "normal,no-proc-macro", "--target", TARGET,
               "--prefix", "none", "--format", "{p}", "--locked")
    crates = set()
    for line in tree.splitlines():
        words = line.split()
        if len(words) >= 2 and not (len(words) > 2 and words[2].startswith("(/")):
            crates.add((words[0], words[1].removeprefix("v")))
    return crates


def cargo_deny_licences(manifest: Path) -> dict[tuple[str, str], list[str]]:
    deny = shutil.which("cargo-deny", path=str(Path(sys.executable).parent)) or shutil.which("cargo-deny")
    if deny is None:
        raise SystemExit("third_party_licenses.py: cargo-deny not found: run build-scripts/python-env.sh "
                         "(requirements.txt pins it)")
    listing = json.loads(run(deny, "--log-level", "error", "--manifest-path", str(manifest),
                             "--locked", "--exclude-dev", "--target", TARGET, "list", "-f", "json", "-l", "crate"))
    return {(key.split()[0], key.split()[1]): value["licenses"] for key, value in listing.items()}


def crate_sources() -> dict[tuple[str, str], dict]:
    metadata = json.loads(run("cargo", "metadata", "--format-version", "1", "--locked",
                              "--filter-platform", TARGET))
    return {(p["name"], p["version"]): p for p in metadata["packages"]}


def page(crates, licences, sources) -> str:
    rows, texts = [], []
    for name, version in sorted(crates):
        package = sources[name, version]
        declared = package.get("license") or "(see its licence file)"
        found = ", ".join(licences.get((name, version), [])) or "?"
        rows.append(f"<tr><td><a href=\"#{name}-{version}\">{name}</a></td><td>{version}</td>"
                    f"<td>{html.escape(declared)}</td><td>{html.escape(found)}</td></tr>")
        directory = Path(package["manifest_path"]).parent
        files = sorted(p for p in directory.iterdir()
                       if p.is_file() and p.name.upper().startswith(LICENCE_FILES))
        texts.append(f"<h3 id=\"{name}-{version}\">{name} {version}</h3>")
        if not files:
            texts.append(f"<p>The crate ships no licence file; it declares {html.escape(declared)}, whose "
                         "standard texts are LICENSE-MIT and LICENSE-APACHE next to this file.</p>")
        for file in files:
            texts.append(f"<p><code>{html.escape(file.name)}</code></p>\n<pre>"
                         f"{html.escape(file.read_text(encoding='utf-8', errors='replace'))}</pre>")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<title>Third-party licences</title>\n<style>\nbody { font-family: sans-serif; max-width: 60em; "
            "margin: 2em auto; line-height: 1.4; }\ntable { border-collapse: collapse; } td, th { border: 1px "
            "solid #ccc; padding: 0.2em 0.5em; text-align: left; }\npre { white-space: pre-wrap; background: "
            "#f6f6f6; padding: 1em; }\n</style>\n</head>\n<body>\n<h1>Third-party licences</h1>\n"
            "<p>The binary of this FMU links the Rust crates below, written by others, each used under "
            "the licence it declares (for an OR, at the choice the expression gives). The list is what "
            "cargo links into the shared object; the licences are cargo-deny's listing, the texts the "
            "crates' own licence files.</p>\n<table>\n<tr><th>crate</th><th>version</th>"
            "<th>declared licence</th><th>licences found (cargo-deny)</th></tr>\n"
            + "\n".join(rows) + "\n</table>\n<h2>Licence texts</h2>\n" + "\n".join(texts)
            + "\n</body>\n</html>\n")


def main(argv) -> int:
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(argv[0])
    out.mkdir(parents=True, exist_ok=True)
    sources = crate_sources()
    for package in argv[1:]:
        manifest = next(Path(p["manifest_path"]) for p in sources.values() if p["name"] == package)
        lib = next(t["name"] for t in next(p for p in sources.values() if p["name"] == package)["targets"]
                   if "cdylib" in t["kind"])
        crates = linked_crates(package)
        missing = [c for c in crates if c not in sources]
        if missing:
            raise SystemExit(f"third_party_licenses.py: no metadata for {missing}")
        (out / f"{lib}.html").write_text(page(crates, cargo_deny_licences(manifest), sources), encoding="utf-8")
        print(f"{out / lib}.html: {len(crates)} crates")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
