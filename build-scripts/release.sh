#!/usr/bin/env bash
# Writes the release bundle dist/quadtool-fmu-<version>.zip on a clean clone: builds the FMUs
# (build-fmus.sh: FMI 2.0 and 3.0, licences, icons), writes the scenarios' SSPs into
# dist/ssp/ and packs them with the documentation pages, a README for the bundle's users and
# SHA256SUMS (build-scripts/release_bundle.py). The FMUs' versions come from CHANGELOG.md;
# it refuses to release while an FMU's interface is not in CHANGELOG.md.
set -euo pipefail
cd "$(dirname "$0")/.."
./build-scripts/apt-packages.sh
./build-scripts/build-fmus.sh
cargo run --release --locked -q -p fmu-build -- check
.venv/bin/python build-scripts/release_bundle.py
