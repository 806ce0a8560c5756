#!/usr/bin/env bash
# Creates .venv (project-local) and installs the pinned requirements into it, once.
set -euo pipefail
cd "$(dirname "$0")/.."
python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
stamp=.venv/.requirements.sha256
wanted=$(sha256sum requirements.txt | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ]; then
  .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
  echo "$wanted" > "$stamp"
fi
# ecospy ships its executables without the exec bit; Ecos starts proxyfmu for a model it runs
# out of process.
find .venv/lib -path '*/site-packages/ecospy/binaries/*' \( -name proxyfmu -o -name ecos \) -exec chmod +x {} +
