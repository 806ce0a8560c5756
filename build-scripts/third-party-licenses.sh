#!/usr/bin/env bash
# Gathers the licences of the crates compiled into each FMU's binary into
# <out-dir>/<Id>.html, with cargo-about (pinned below; installed into target/tools/ on first
# use from crates.io). Only the normal dependencies of each FMU crate count: build and dev
# dependencies and the workspace's own unpublished crates (under LICENSE-MIT and
# LICENSE-APACHE) are left out (build-scripts/licenses/about.toml).
#
#   third-party-licenses.sh <out-dir> <FMU package>...   (e.g. quadrotor-tool-fmu)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo_about_version=0.9.3
tools="$PWD/${CARGO_TARGET_DIR:-target}/tools"
about="$tools/bin/cargo-about"
if [[ ! -x "$about" ]] || [[ "$("$about" --version)" != "cargo-about $cargo_about_version" ]]; then
  cargo install --locked --quiet "cargo-about@$cargo_about_version" --root "$tools"
fi
out="$1"; shift
mkdir -p "$out"
for package in "$@"; do
  manifest=$(grep -l "^name = \"$package\"$" fmu-src/fmus/*/Cargo.toml)
  # The model identifier is the library's name (lib<Id>.so).
  id=$(sed -n '/^\[lib\]/,/^\[/s/^name = "\(.*\)"$/\1/p' "$manifest")
  "$about" generate --locked --offline -m "$manifest" \
    -c build-scripts/licenses/about.toml build-scripts/licenses/about.hbs -o "$out/$id.html"
done
