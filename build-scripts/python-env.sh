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
# The sweeps' engine (fmu-src/ssp-master) as the Python module ssp_master, built by maturin
# (requirements.txt) when its sources change.
target=${CARGO_TARGET_DIR:-target}
master_stamp=.venv/.ssp-master.sha256
master=$(cat Cargo.lock fmu-src/ssp-master/Cargo.toml fmu-src/ssp-master/pyproject.toml fmu-src/ssp-master/src/*.rs \
  | sha256sum | cut -d' ' -f1)
if [ "$(cat "$master_stamp" 2>/dev/null)" != "$master" ] || ! .venv/bin/python -c "import ssp_master" 2>/dev/null; then
  rm -f "$target"/wheels/ssp_master-*.whl
  .venv/bin/maturin build --quiet --release --locked -m fmu-src/ssp-master/Cargo.toml --out "$target/wheels" \
    -i .venv/bin/python >&2
  .venv/bin/python -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps \
    "$target"/wheels/ssp_master-*.whl
  echo "$master" > "$master_stamp"
fi
