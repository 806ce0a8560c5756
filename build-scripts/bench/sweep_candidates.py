"""The candidates for the sweeps' engine (issue 13) on the tracking scenario (20 s, 1 ms),
each as the sweep calls it from Python, wall time per communication step:

- ``ssp-master``: the project's Rust master over the ``fmi`` crate (``engines.run``), in process;
- ``libcosim``, ``ecos``: the scenario runner's engines (each in a child process, as the runner
  must: libcosim aborts on a refused initialization, Ecos logs to stdout);
- ``fmucontainer in FMPy``: the tracking SSP packed into one container FMU
  (``quadtool_scenarios.container``), run by FMPy's ``simulate_fmu`` with an outer step of 1 ms
  (every sample the metrics need) and of 1 s (the container steps its FMUs at 1 ms inside).

Each figure is the median of repeated runs with the range. Writes JSON rows for ``report.py``.

    .venv/bin/python build-scripts/bench/sweep_candidates.py --out target/bench/candidates.json [--runs 3]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import container, definition, engines, ssp  # noqa: E402

STOP = 20.0
H = 1e-3
STEPS = int(round(STOP / H))
SECTION = "candidates"


def per_step(run, runs: int) -> dict:
    walls = []
    for _ in range(runs):
        started = time.perf_counter()
        run()
        walls.append((time.perf_counter() - started) * 1e6 / STEPS)
    return {"median": statistics.median(walls), "min": min(walls), "max": max(walls), "n": len(walls)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmus", type=Path, default=ROOT / "dist")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args(argv)
    from fmpy import read_model_description, simulate_fmu

    rows = []
    with tempfile.TemporaryDirectory(prefix="sweep-candidates-") as tmp:
        path = ssp.write_ssp(definition.scenario("tracking"), args.fmus, Path(tmp) / "ssp")

        def engine(name):
            def run():
                done = engines.run(name, path, STOP)
                assert done.status == "complete", (name, done.status, done.message)
            return run

        packed = container.pack(path, Path(tmp) / "packed")
        outputs = [v.name for v in read_model_description(str(packed)).modelVariables if v.causality == "output"]

        def in_fmpy(outer):
            return lambda: simulate_fmu(str(packed), stop_time=STOP, output_interval=outer, output=outputs)

        for what, run in [("ssp-master (in process)", engine("ssp-master")),
                          ("libcosim (child process)", engine("libcosim")),
                          ("Ecos (child process)", engine("ecos")),
                          ("fmucontainer in FMPy, outer step 1 ms", in_fmpy(H)),
                          ("fmucontainer in FMPy, outer step 1 s (samples every 1 s only)", in_fmpy(1.0))]:
            rows.append({"section": SECTION, "what": f"{what}: wall time per communication step", "unit": "us",
                         **per_step(run, args.runs)})
            print(f"{rows[-1]['what']}: {rows[-1]['median']:.2f} us", file=sys.stderr)
    args.out.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
