#!/usr/bin/env bash
# The main job: build every FMU, then run the paper's scenarios, writing out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./build-scripts/apt-packages.sh
./build-scripts/python-env.sh
./build-scripts/build-fmus.sh
.venv/bin/python build-scripts/run_scenarios.py
./build-scripts/replay-env.sh
.venv/bin/python build-scripts/replay.py --main-job
# Which vehicle can do which paper task (docs/vehicles.md): out/vehicles.{md,csv,png}.
.venv/bin/python build-scripts/vehicles_study.py --engine ssp-master --out out
.venv/bin/python build-scripts/release_bundle.py
.venv/bin/python build-scripts/stability_map.py --small --no-progress
.venv/bin/python build-scripts/monte_carlo.py --runs 40 --no-progress --summary out/summary.md
