#!/usr/bin/env bash
# Installs the Debian packages the project needs, if they are missing.
set -euo pipefail
needed=()
command -v cc >/dev/null || needed+=(gcc)
command -v nm >/dev/null || needed+=(binutils)
command -v unzip >/dev/null || needed+=(unzip)
python3 -c 'import venv, ensurepip' 2>/dev/null || needed+=(python3-venv)
# libclang: fmi-sys (fmu-src/fmi-crate-tests) runs bindgen on the FMI headers.
dpkg-query -W -f='${Status}' libclang-dev 2>/dev/null | grep -q 'ok installed' || needed+=(libclang-dev)
ldconfig -p | grep -q 'libtbb\.so\.12 ' || needed+=(libtbb12)  # Ecos (ecospy)
# The replay pages (build-scripts/replay.py): npm installs replay/'s pinned packages (three.js,
# esbuild, playwright-core; Debian's npm brings nodejs), and headless Chromium takes the
# index's thumbnails and runs the browser tests.
command -v npm >/dev/null || needed+=(npm)
[ -x /usr/bin/chromium ] || needed+=(chromium)
if [ ${#needed[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq "${needed[@]}"
fi
