#!/usr/bin/env bash
# The whole test suite: formatting, lints, the Rust tests, the FMUs built and packaged,
# then the FMPy/libcosim tests against them. Installs what it needs itself.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "Debian packages"
./build-scripts/apt-packages.sh

step "Python environment (.venv, pinned requirements.txt)"
./build-scripts/python-env.sh

step "cargo fmt --check"
cargo fmt --all --check

step "cargo clippy"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "build and package the FMUs"
./build-scripts/build-fmus.sh
git diff --exit-code -- modelDescription/ || {
  echo "modelDescription/ changed when the FMUs were built: commit the regenerated files" >&2
  exit 1
}

step "glibc 2.17 floor of every binary in dist/ and dist/fmi3/"
./build-scripts/check-glibc-floor.sh
./build-scripts/check-glibc-floor.sh dist/fmi3

step "cargo test (the C-ABI tests load the shared objects just built)"
cargo test --workspace --locked --release

step "robustness: a short fuzz run through the C ABI, valgrind memcheck"
./build-scripts/robustness-tests.sh

step "replay pages' toolchain (npm ci in replay/, the viewer bundle)"
./build-scripts/replay-env.sh

step "pytest (FMPy, libcosim; the replay pages in headless Chromium)"
.venv/bin/python -m pytest tests -q -p no:cacheprovider
