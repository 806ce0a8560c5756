#!/usr/bin/env bash
# The main job: build every FMU, then run the paper's scenarios, writing out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./build-scripts/apt-packages.sh
./build-scripts/python-env.sh
./build-scripts/build-fmus.sh
.venv/bin/python build-scripts/run_scenarios.py
.venv/bin/python build-scripts/release_bundle.py
.venv/bin/python build-scripts/stability_map.py --small --no-progress
.venv/bin/python build-scripts/monte_carlo.py --runs 40 --no-progress --summary out/summary.md
