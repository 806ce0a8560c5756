#!/usr/bin/env bash
# The benchmark command (not part of the tests): builds the FMUs and the no-work fixture FMUs,
# runs the criterion benches of the model core, the native C-ABI driver, the FMPy timing, a
# perf profile and the allocation check, prints one table and writes it to docs/benchmarks.md.
#
#   ./build-scripts/bench.sh            the full run (about 2 minutes on 2 cores once built)
#   ./build-scripts/bench.sh --quick    fewer and shorter runs (a smoke test of the command)
#
# The fixtures go to target/bench/fmus/ (under $CARGO_TARGET_DIR if set), never to dist/.
# Run it on an otherwise idle machine: the table records the load average.
set -euo pipefail
cd "$(dirname "$0")/.."

quick=""
case "${1:-}" in
  --quick) quick="--quick" ;;
  "") ;;
  *) echo "usage: $0 [--quick]" >&2; exit 2 ;;
esac

step() { printf '\n== %s\n' "$*" >&2; }
target=${CARGO_TARGET_DIR:-target}
out=$target/bench
mkdir -p "$out"
load_at_start=$(cut -d' ' -f1-3 /proc/loadavg)

step "Python environment (.venv)"
./build-scripts/python-env.sh

step "build the FMUs (dist/) and the no-work fixtures (target/bench/fmus/)"
./build-scripts/build-fmus.sh >&2
# One fixture per registered FMU (fmu-src/fmus.txt): the crate no-work-<package>.
mapfile -t fixtures < <(awk '{ sub(/#.*/, "") } NF { print "no-work-" $2 }' fmu-src/fmus.txt)
# The fixtures are linked as the shipped FMUs are (build-fmus.sh: cargo zigbuild, glibc 2.17),
# into the same directory, where the driver (fmu_host::fmu::library_dir) loads both from.
shipped=$target/x86_64-unknown-linux-gnu/release
cargo build --release --locked -p quadtool-bench >&2
PATH="$PWD/.venv/bin:$PATH" cargo zigbuild --release --locked --target x86_64-unknown-linux-gnu.2.17 \
  $(printf -- '-p %s ' "${fixtures[@]}") >&2
"$target/release/quadtool-bench" pack "$shipped" "$out/fmus" >&2

step "criterion benches of the model core"
if [ -n "$quick" ]; then
  criterion_args=(--warm-up-time 0.5 --measurement-time 1)
else
  criterion_args=(--warm-up-time 1 --measurement-time 3)
fi
rm -rf "$target/criterion"
cargo bench --locked -p quadtool-bench --bench model_core -- "${criterion_args[@]}" >&2

step "the tracking scenario's SSP for the sweep engine's figure ($out/ssp/)"
.venv/bin/python - "$out/ssp" <<'PY'
import sys
from pathlib import Path
sys.path.insert(0, "build-scripts")
from quadtool_scenarios import definition, ssp
ssp.write_ssp(definition.scenario("tracking"), Path("dist"), Path(sys.argv[1]))
PY

step "native driver (C ABI)"
"$target/release/quadtool-bench" native "$out/native.json" $quick

step "FMPy: the tracking scenario"
if [ -n "$quick" ]; then
  .venv/bin/python build-scripts/bench/fmpy_bench.py --fixtures "$out/fmus" --out "$out/fmpy.json" --runs 2 --ssp-runs 1
else
  .venv/bin/python build-scripts/bench/fmpy_bench.py --fixtures "$out/fmus" --out "$out/fmpy.json"
fi

step "the candidates for the sweeps' engine"
.venv/bin/python build-scripts/bench/sweep_candidates.py --out "$out/candidates.json" --runs "$([ -n "$quick" ] && echo 1 || echo 3)"

step "profile of the tracking scenario (perf)"
.venv/bin/python build-scripts/bench/profile.py --driver "$target/release/quadtool-bench" --out "$out/profile.json"

step "allocations per step in the built shared objects (valgrind)"
if ! command -v valgrind >/dev/null && command -v apt-get >/dev/null; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
  { $sudo apt-get update -qq && $sudo apt-get install -y -qq valgrind; } >&2 || true
fi
if command -v valgrind >/dev/null; then
  for steps in 1000 5000; do
    valgrind --tool=memcheck --leak-check=no "$target/release/quadtool-bench" alloc-check "$steps" \
      2>&1 | grep -E 'total heap usage' | sed "s/^/$steps /"
  done > "$out/valgrind.txt"
  cat "$out/valgrind.txt" >&2
else
  echo "valgrind not installed: skipped (apt-get install valgrind)" > "$out/valgrind.txt"
fi

step "report"
.venv/bin/python build-scripts/bench/report.py --dir "$out" --criterion "$target/criterion" \
  --load "$load_at_start" --out docs/benchmarks.md $quick
