#!/usr/bin/env bash
# Runs the FMI-level tests of fmu-host (tests/*.rs: the misuse matrix with its FMI 3.0 CS
# and FMI 2.0 ME rows, the short fuzz runs of FMI 2.0 CS, FMI 3.0 CS, FMI 2.0 and 3.0 ME,
# 10^4 instantiate/free cycles per FMU, full simulations, threads, several binaries loaded
# together, rollback, determinism, regressions) under valgrind memcheck, with the FMUs'
# shared objects loaded into the test processes. Fails on any memcheck error and on any
# definitely lost byte (--error-exitcode, --errors-for-leak-kinds=definite).
#
# Under valgrind the tests set FMI2_HOST_UNDER_VALGRIND=1 and shorten what is long natively:
# 20,000 FMI 2.0 CS fuzz calls per FMU (instead of 3 x 60,000), 5,000 FMI 3.0 CS and
# Model Exchange calls (instead of 60,000), 2,000-step closed loops, 40 steps per
# instance in the 64-instance thread test, 50 steps in the cross-process determinism runs.
# The 10^4 instantiate/free cycles per FMU are the same as natively. About a minute on
# 2 cores. First it checks that memcheck catches a planted leak (an instance never freed),
# so that a green run means something (the planted-leak test is #[ignore]d otherwise).
#
# Needs the FMUs built (./build-scripts/build-fmus.sh) and valgrind (apt-get install valgrind).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v valgrind >/dev/null; then
    echo "valgrind.sh: valgrind is not installed (apt-get install -y valgrind)" >&2
    exit 2
fi
# The shipped binaries, where build-fmus.sh puts them (fmu_host::fmu::library_dir).
shipped=${CARGO_TARGET_DIR:-target}/x86_64-unknown-linux-gnu/release
# Every registered FMU (column 1 of fmu-src/fmus.txt).
for id in $(awk '{ sub(/#.*/, "") } NF { print $1 }' fmu-src/fmus.txt); do
    if [[ ! -f "$shipped/lib$id.so" ]]; then
        echo "valgrind.sh: $shipped/lib$id.so is missing: run ./build-scripts/build-fmus.sh first" >&2
        exit 2
    fi
done

# The test executables, built as `cargo test -p fmu-host --release` builds them.
mapfile -t tests < <(
    cargo test -p fmu-host --release --locked --no-run --message-format=json 2>/dev/null |
        python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["profile"]["test"]:
        print(m["target"]["name"] + " " + m["executable"])
'
)
if [[ ${#tests[@]} -lt 10 ]]; then
    echo "valgrind.sh: expected the fmu-host test executables, found: ${tests[*]:-none}" >&2
    exit 2
fi

memcheck=(valgrind --tool=memcheck --error-exitcode=99 --leak-check=full
    --show-leak-kinds=definite --errors-for-leak-kinds=definite --num-callers=30 -q)
export FMI2_HOST_UNDER_VALGRIND=1
log_dir=$(mktemp -d)
trap 'rm -rf "$log_dir"' EXIT

memory_test=""
for entry in "${tests[@]}"; do
    [[ ${entry%% *} == memory ]] && memory_test=${entry#* }
done
set +e
FMI2_HOST_PLANT_LEAK=1 "${memcheck[@]}" "$memory_test" --exact planted_leak_when_asked --ignored >"$log_dir/planted" 2>&1
planted=$?
set -e
# The planted block is the instance fmi2Instantiate allocated, reported definitely lost.
planted_record=$(awk '/lost in loss record/ { record = /definitely lost/ ? $0 : ""; next }
    /fmi2Instantiate/ && record != "" { print record; exit }' "$log_dir/planted")
if [[ $planted -ne 99 || -z $planted_record ]]; then
    echo "valgrind.sh: memcheck did not report the planted leak (exit $planted):" >&2
    cat "$log_dir/planted" >&2
    exit 1
fi
echo "valgrind.sh: memcheck catches a planted leak (exit 99: ${planted_record##*== })"

failed=0
start=$SECONDS
for entry in "${tests[@]}"; do
    name=${entry%% *}
    exe=${entry#* }
    t0=$SECONDS
    set +e
    "${memcheck[@]}" "$exe" --test-threads=2 >"$log_dir/$name" 2>&1
    rc=$?
    set -e
    summary=$(grep -E '^test result' "$log_dir/$name" | tail -1)
    if [[ $rc -eq 0 ]]; then
        echo "valgrind.sh: $name: no memcheck error, no definite leak; ${summary:-no test result} ($((SECONDS - t0)) s)"
    else
        failed=1
        echo "valgrind.sh: $name FAILED (exit $rc: 99 = memcheck error or definite leak):" >&2
        grep -E '==[0-9]+==|panicked|FAILED|test result' "$log_dir/$name" | head -80 >&2
    fi
done
echo "valgrind.sh: ${#tests[@]} test executables under memcheck in $((SECONDS - start)) s"
exit $failed
