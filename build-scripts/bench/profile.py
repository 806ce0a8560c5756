"""Where the time of the tracking scenario goes: `perf record -e cpu-clock` (a software clock:
it works in VMs without hardware counters) of the native loop and of the leanest FMPy loop,
samples grouped into model equations, the FMI export layer, the importer, the rest. Writes
JSON rows for report.py; skipped (one note row) where perf is missing or not permitted.

    .venv/bin/python build-scripts/bench/profile.py --out target/bench/profile.json
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
LINE = re.compile(r"^\s*([\d.]+)%\s+(\S+)\s+\[(.)\]\s+(.*)$")
OUR_FMUS = ("QuadrotorTool", "ToolTipTracker", "ToolTipTrajectory")


def samples(command: list[str]) -> list[tuple[float, str, str]]:
    """(percent, dso, symbol) of a perf record of `command`."""
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "perf.data"
        subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", "10000", "-o", str(data), "--", *command],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        report = subprocess.run(["perf", "report", "-i", str(data), "--stdio", "--sort", "dso,sym"],
                                cwd=ROOT, check=True, capture_output=True, text=True).stdout
    rows = []
    for line in report.splitlines():
        m = LINE.match(line)
        if m:
            rows.append((float(m.group(1)), m.group(2), m.group(4).strip()))
    return rows


def ours(dso: str) -> bool:
    return any(dso in (f"lib{i}.so", f"{i}.so") for i in OUR_FMUS)


def native_category(dso: str, symbol: str) -> str:
    if dso.startswith("libm"):
        return "model equations: libm (atan2/asin of the plant's Euler outputs, sin/cos of the saddle)"
    if ours(dso):
        if "quadtool_core::plant" in symbol or (dso.endswith("QuadrotorTool.so") and symbol == "fmi2DoStep"):
            return "model equations: plant RK4 (Dynamics::rate, and fmi2DoStep with advance inlined)"
        if "quadtool_core" in symbol or "quadtool_fmus" in symbol:
            return "model equations: tracking law, trajectory, outputs (calculate_values)"
        return "FMI export layer: argument and state checks, value copies through the accessors"
    if dso.startswith("ld-linux"):
        return "FMI export layer: thread-local panic guard (__tls_get_addr)"
    if dso == "quadtool-bench":
        return "the driver's loop"
    return "kernel and other"


def fmpy_category(dso: str, symbol: str) -> str:
    if ours(dso) or dso.startswith("libm"):
        return "our FMUs (model equations and export layer, libm included)"
    if dso.startswith(("libpython", "python")) or "_ctypes" in dso or dso.startswith("libffi") or dso.startswith("libc."):
        return "Python, ctypes and libffi (FMPy's master and its C calls)"
    return "start-up and other (imports, unzip, kernel)"


def grouped(rows, categorize) -> dict[str, float]:
    shares: dict[str, float] = {}
    for percent, dso, symbol in rows:
        key = categorize(dso, symbol)
        shares[key] = shares.get(key, 0.0) + percent
    return dict(sorted(shares.items(), key=lambda kv: -kv[1]))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "target" / "bench" / "profile.json")
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--driver", type=Path, default=ROOT / "target" / "release" / "quadtool-bench")
    args = parser.parse_args(argv)
    out = []
    if shutil.which("perf") is None:
        out.append({"section": "profile", "what": "profile", "text": "perf is not installed: no profile"})
    else:
        try:
            native = samples([str(args.driver), "profile", "scenario", str(args.seconds)])
            fmpy = samples([sys.executable, "build-scripts/bench/fmpy_bench.py", "--profile-loop", "15"])
        except subprocess.CalledProcessError as e:
            out.append({"section": "profile", "what": "profile", "text": f"perf failed: {e}"})
        else:
            for label, rows, categorize in (("native loop", native, native_category),
                                            ("FMPy ctypes loop", fmpy, fmpy_category)):
                for key, share in grouped(rows, categorize).items():
                    out.append({"section": "profile", "what": f"tracking, {label}: {key}", "unit": "%",
                                "median": share})
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
