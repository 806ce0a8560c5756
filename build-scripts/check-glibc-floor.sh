#!/usr/bin/env bash
# Checks that every shared object in dist/*.fmu needs no glibc symbol version above 2.17
# (the manylinux2014 floor: RHEL/CentOS 7, Ubuntu 14.04 and later). Prints the highest
# GLIBC_ version each binary needs; fails if one is above the floor or if dist/ holds no FMU.
#
#   ./build-scripts/check-glibc-floor.sh [DIST_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dist=${1:-dist}
floor=2.17

shopt -s nullglob
fmus=("$dist"/*.fmu)
if [[ ${#fmus[@]} -eq 0 ]]; then
    echo "check-glibc-floor.sh: no .fmu in $dist/: run ./build-scripts/build-fmus.sh first" >&2
    exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

failed=0
checked=0
for fmu in "${fmus[@]}"; do
    name=$(basename "$fmu" .fmu)
    unzip -q -o "$fmu" 'binaries/*.so' -d "$work/$name"
    for so in "$work/$name"/binaries/*/*.so; do
        checked=$((checked + 1))
        # Every version a symbol of the binary refers to, undefined (needed) ones included.
        versions=$(objdump -T "$so" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -uV)
        highest=$(tail -n 1 <<<"$versions")
        above=()
        for v in $versions; do
            if [[ $v != "$floor" && $(printf '%s\n' "$floor" "$v" | sort -V | tail -n 1) == "$v" ]]; then
                above+=("$v")
            fi
        done
        rel=${so#"$work/"}
        if [[ ${#above[@]} -gt 0 ]]; then
            failed=1
            echo "check-glibc-floor.sh: $rel needs GLIBC_$highest, above the $floor floor:" >&2
            for v in "${above[@]}"; do
                objdump -T "$so" | grep -F "(GLIBC_$v)" | awk '{ print "    " $NF " (GLIBC_'"$v"')" }' >&2
            done
        else
            echo "$rel: highest GLIBC_${highest:-none} (floor $floor)"
        fi
    done
done
if [[ $checked -eq 0 ]]; then
    echo "check-glibc-floor.sh: the FMUs in $dist/ hold no binaries/*/*.so" >&2
    exit 2
fi
exit $failed
