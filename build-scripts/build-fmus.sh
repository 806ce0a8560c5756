#!/usr/bin/env bash
# Builds every FMU of the workspace into dist/<modelIdentifier>.fmu (FMI 2.0) and
# dist/fmi3/<modelIdentifier>.fmu (FMI 3.0, the same binary) and refreshes
# modelDescription/ from the variable tables (each FMU's version from CHANGELOG.md).
#
# The shared objects are linked against the glibc 2.17 symbol floor (manylinux2014: RHEL/
# CentOS 7, Ubuntu 14.04 and later) with cargo-zigbuild, zig as the linker; both are pinned
# in requirements.txt and come from the project venv (./build-scripts/python-env.sh). They
# land in target/x86_64-unknown-linux-gnu/release/, where fmu-host's tests load them.
# ./build-scripts/check-glibc-floor.sh checks the result.
set -euo pipefail
cd "$(dirname "$0")/.."
./build-scripts/python-env.sh
export PATH="$PWD/.venv/bin:$PATH"
shipped_target=x86_64-unknown-linux-gnu
# The cargo packages of the registered FMUs (column 2 of the registry fmu-src/fmus.txt).
mapfile -t fmus < <(awk '{ sub(/#.*/, "") } NF { print $2 }' fmu-src/fmus.txt)
[[ ${#fmus[@]} -gt 0 ]] || { echo "build-fmus.sh: no FMU in fmu-src/fmus.txt" >&2; exit 1; }
# The Panicking test fixture (fmu-src/test-fixtures) is built the same way, for the unload
# tests, and never packaged.
cargo zigbuild --release --locked --target "$shipped_target.2.17" $(printf -- '-p %s ' "${fmus[@]}" panicking-fmu)
# What the archives carry beyond the binary (build-scripts/../target/fmu-assets): the
# licences of the crates compiled into each binary (cargo tree, cargo-deny) and the icons and FMI 3.0
# terminals drawn from each FMU's own modelDescription.
assets="${CARGO_TARGET_DIR:-target}/fmu-assets"
cargo run --release --locked -q -p fmu-build -- descriptions
python build-scripts/third_party_licenses.py "$assets/third-party-licenses" "${fmus[@]}"
python build-scripts/fmu_icons.py modelDescription/fmi3 "$assets/icons"
cargo run --release --locked -q -p fmu-build -- package "${CARGO_TARGET_DIR:-target}/$shipped_target/release" dist "$assets"
