#!/usr/bin/env python3
"""A 3D replay page (one self-contained HTML file, opens from disk) of a run's CSV.

    build-scripts/replay.py RUN.csv -o RUN.html [--title T] [--arm-length L] [--work-site N E D]
    build-scripts/replay.py --main-job [--out out]     # out/replay/<scenario>.html + index.html

RUN.csv: any CSV with a `time` column and the plant's x[1..3], R[1..3,1..3] and y[1..3]
(QuadrotorTool's names, with or without an instance prefix such as `plant.`), from any engine.
Drawn too when present: f_e[1..3] (contact force), f_rotor[1..4] (rotor thrusts) or lambda,
theta, saturated/give_up, y_d[1..3] (desired path).
"""
import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

try:
    import numpy  # noqa: F401
except ImportError:  # started with a Python without the project's packages: use the project's venv
    venv_python = ROOT / ".venv" / "bin" / "python"
    if not venv_python.exists() or Path(sys.prefix).resolve() == (ROOT / ".venv").resolve():
        sys.exit("replay: numpy is missing: run ./build-scripts/python-env.sh first (it makes .venv/)")
    os.execv(str(venv_python), [str(venv_python), *sys.argv])

from quadtool_scenarios import replay  # noqa: E402


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", nargs="?", type=Path, help="the run's CSV")
    parser.add_argument("-o", "--output", type=Path, help="the page to write (default: the CSV's name with .html)")
    parser.add_argument("--title", help="the page's title (default: the CSV's file name)")
    parser.add_argument("--arm-length", type=float, default=replay.DEFAULT_ARM_LENGTH,
                        help=f"rotor arm length l, m (default {replay.DEFAULT_ARM_LENGTH:g})")
    parser.add_argument("--work-site", type=float, nargs=3, metavar=("N", "E", "D"),
                        help="the work site y_s, m (drawn if given)")
    parser.add_argument("--main-job", action="store_true",
                        help="the pages of every scenario CSV in --out, a thumbnail each and an index")
    parser.add_argument("--out", type=Path, default=ROOT / "out", help="the main job's output directory")
    args = parser.parse_args(argv)
    try:
        if args.main_job:
            written = replay.write_all(args.out)
            print(f"== replay pages -> {args.out / 'replay'}")
            for path in written:
                print(f"   {path.name} ({path.stat().st_size / 1e6:.2f} MB)")
            return 0
        if args.csv is None:
            parser.error("give a CSV (or --main-job)")
        if args.arm_length <= 0:
            parser.error(f"--arm-length must be positive, got {args.arm_length:g}")
        output = args.output or args.csv.with_suffix(".html")
        meta = replay.PageMeta(args.title or args.csv.name, f"replay of {args.csv.name}",
                               arm_length=args.arm_length,
                               work_site=tuple(args.work_site) if args.work_site else None, source=args.csv.name)
        for note in replay.write_page(args.csv, output, meta):
            print(f"note: {note}", file=sys.stderr)
        print(f"{output} ({output.stat().st_size / 1e6:.2f} MB)")
        return 0
    except (ValueError, OSError) as e:
        print(f"replay: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
