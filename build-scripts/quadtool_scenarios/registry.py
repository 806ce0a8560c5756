"""The FMU registry, `fmu-src/fmus.txt`: the project's FMUs, one a line (model identifier,
cargo package, Rust model type), the one list that the build, the tests and the scenario
code read. On a remote Dask worker (the code shipped as a zip by `cluster.code_archive`) the
table travels inside the package as `quadtool_scenarios/fmus.txt`."""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

TABLE = Path(__file__).resolve().parents[2] / "fmu-src" / "fmus.txt"
"""The registry as committed."""


@dataclass(frozen=True)
class RegisteredFmu:
    model_identifier: str
    """dist/<id>.fmu, modelDescription/<id>.xml."""
    package: str
    """The cargo package of its crate in fmu-src/fmus/."""
    model: str
    """The Rust type it exports."""


def parse(text: str) -> tuple[RegisteredFmu, ...]:
    """The rows of the registry `text` (`#` starts a comment); the error names the line."""
    rows = []
    for number, line in enumerate(text.splitlines(), start=1):
        columns = line.split("#", 1)[0].split()
        if not columns:
            continue
        if len(columns) != 3:
            raise ValueError(f"fmu-src/fmus.txt line {number}: {len(columns)} columns, expected 3 "
                             f"(model identifier, package, model): {line!r}")
        rows.append(RegisteredFmu(*columns))
    return tuple(rows)


def table_text() -> str:
    """The registry's text: the repository's file, else the copy shipped in the package."""
    if TABLE.exists():
        return TABLE.read_text(encoding="utf-8")
    return resources.files(__package__).joinpath("fmus.txt").read_text(encoding="utf-8")


FMUS = parse(table_text())
"""Every registered FMU, in the order of the registry."""

MODEL_IDENTIFIERS = tuple(f.model_identifier for f in FMUS)
