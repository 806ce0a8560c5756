"""Scenario runs on Dask, shared by the sweeps (the stability map, the Monte Carlo).

A LocalCluster by default (one single-threaded worker process per core), or a user's cluster
given its scheduler address, to which the sweeps' Python code is uploaded with
`Client.upload_file`; the workers need the project's Python requirements (requirements.txt:
FMPy, libcosimpy, ecospy, numpy, lxml, dask[distributed]) installed. The FMU files travel as
bytes (`share`: sent to each worker once) and each worker process writes them into a directory
of its own, so no FMU file or instance is shared between processes.
"""

from __future__ import annotations

import hashlib
import logging
import os
import tempfile
import zipfile
from contextlib import contextmanager
from pathlib import Path

PACKAGES = ("quadtool_scenarios", "stability", "montecarlo")
"""Shipped to a user's workers (they live beside each other in build-scripts/)."""

_EXTRACTED: dict[str, Path] = {}
"""Per worker process: the directory holding the FMUs of each set of FMU bytes."""


def code_archive(directory: Path) -> Path:
    """A zip of `PACKAGES` (their .py files) and the FMU registry for `Client.upload_file`."""
    root = Path(__file__).resolve().parent.parent
    path = directory / "quadtool_sweep_code.zip"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for package in PACKAGES:
            for source in sorted((root / package).rglob("*.py")):
                z.write(source, source.relative_to(root).as_posix())
        # The FMU registry, read by quadtool_scenarios.registry.
        z.write(root.parent / "fmu-src" / "fmus.txt", "quadtool_scenarios/fmus.txt")
    return path


@contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None):
    """A Dask client: of a new LocalCluster (one single-threaded worker process per core, or
    `workers`), or of the cluster whose scheduler is at `scheduler` (e.g. tcp://host:8786), to
    which the sweeps' code is uploaded."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        with Client(scheduler) as client, tempfile.TemporaryDirectory() as tmp:
            client.upload_file(str(code_archive(Path(tmp))))
            yield client
        return
    n = workers or os.cpu_count() or 1
    # One task on a worker at a time (the default 1.1 queues a second one there): a worker that
    # dies then takes down only the run it was running, and only that run counts the death.
    with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}), \
            LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                         silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        yield client


def _the(data):
    return data


def share(client, data):
    """A future holding `data` for every task that needs it. Not a scattered one: a scattered
    value is gone once every worker holding it has died, and with it every task that needs it;
    this one is a task's result, which the scheduler computes again (from the data it keeps)."""
    return client.submit(_the, data, pure=False)


def read_fmus(fmu_dir: Path, names) -> dict[str, bytes]:
    """The FMU files `<fmu_dir>/<name>.fmu`, as the bytes every task receives."""
    missing = [name for name in names if not (fmu_dir / f"{name}.fmu").exists()]
    if missing:
        raise FileNotFoundError(f"{', '.join(missing)} not in {fmu_dir}: build them with ./build-scripts/build-fmus.sh")
    return {name: (fmu_dir / f"{name}.fmu").read_bytes() for name in names}


def fmu_directory(fmus: dict[str, bytes]) -> Path:
    """This process's copy of `fmus` (written on first use)."""
    digest = hashlib.sha256(b"".join(hashlib.sha256(fmus[n]).digest() for n in sorted(fmus))).hexdigest()[:16]
    directory = _EXTRACTED.get(digest)
    if directory is None or not directory.exists():
        directory = Path(tempfile.mkdtemp(prefix=f"quadtool-fmus-{digest}-{os.getpid()}-"))
        for name, blob in fmus.items():
            (directory / f"{name}.fmu").write_bytes(blob)
        _EXTRACTED[digest] = directory
    return directory
