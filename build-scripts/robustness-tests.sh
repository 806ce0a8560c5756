#!/usr/bin/env bash
# The robustness checks of issue 5 that `cargo test` does not run: a fuzz run of the real
# C ABI of every FMU beyond the short one in `cargo test -p fmu-host` (300,000 random calls
# per FMU and interface from a fixed seed, other than the test's: FMI 2.0 CS, FMI 3.0 CS, and
# FMI 2.0 and 3.0 ME, which only the plant accepts where it declares them), and the FMI-level tests under valgrind memcheck
# (build-scripts/valgrind.sh). About two minutes on 2 cores once built.
#
# Needs the FMUs built (./build-scripts/build-fmus.sh). The long run (>= 10^6 calls per
# FMU) is: cargo run --release -p fmu-host --bin fuzz -- --calls 1000000
set -euo pipefail
cd "$(dirname "$0")/.."

calls=${FUZZ_CALLS:-300000}
seed=${FUZZ_SEED:-7}
echo "robustness-tests.sh: fuzzing each FMU with $calls calls per interface (seed $seed)"
cargo run --release --locked -q -p fmu-host --bin fuzz -- --calls "$calls" --seed "$seed"
echo "robustness-tests.sh: the FMI-level tests under valgrind memcheck"
./build-scripts/valgrind.sh
