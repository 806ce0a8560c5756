#!/usr/bin/env bash
# Builds every FMU of the workspace into dist/<modelIdentifier>.fmu and refreshes
# modelDescription/ from the variable tables.
set -euo pipefail
cd "$(dirname "$0")/.."
fmus=(quadrotor-tool-fmu tool-tip-tracker-fmu tool-rotator-fmu tool-tip-trajectory-fmu worksite-fmu)
cargo build --release --locked $(printf -- '-p %s ' "${fmus[@]}")
cargo run --release --locked -q -p fmu-build -- package "${CARGO_TARGET_DIR:-target}/release" dist
