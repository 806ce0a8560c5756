"""Builds the scenario SSPs from dist/*.fmu, runs them in libcosim, FMPy and Ecos, writes out/.

    .venv/bin/python build-scripts/run_scenarios.py [--scenarios tracking escape ...] [--no-fmpy] [--no-ecos]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from quadtool_scenarios.main import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
