#!/usr/bin/env bash
# The replay pages' toolchain: the pinned npm packages of replay/ (three.js, esbuild,
# playwright-core; replay/package-lock.json) installed by `npm ci` when the lock file
# changes, then the viewer bundled into replay/build/viewer.js (one IIFE: a page opened from
# file:// cannot load ES modules).
set -euo pipefail
cd "$(dirname "$0")/../replay"
stamp=node_modules/.package-lock.sha256
wanted=$(sha256sum package-lock.json | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ]; then
  npm ci --no-audit --no-fund --loglevel=error >&2
  echo "$wanted" > "$stamp"
fi
npm run --silent build >&2
