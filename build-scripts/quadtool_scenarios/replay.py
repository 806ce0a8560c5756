"""Replay pages: one self-contained HTML page per run (a 3D view in three.js), from a CSV.

A page holds the run's frames as the CSV's numbers (JSON numbers read back to the same
doubles: the CSV holds each value as its shortest round-trip decimal) and the viewer bundle
(`replay/src/viewer.js`, three.js bundled by esbuild into one IIFE: ES modules do not run
from file://). It needs no network and recomputes nothing: a frame is a CSV row.

Frames: rows at least `frame_interval` apart (20 ms, i.e. <= 50 Hz; a run shorter than 20 s
keeps up to ~1000 frames, never finer than its rows) and always the last row.
"""

from __future__ import annotations

import csv
import html
import json
import math
import os
import re
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import definition

ROOT = Path(__file__).resolve().parents[2]
REPLAY_DIR = ROOT / "replay"
BUNDLE = REPLAY_DIR / "build" / "viewer.js"
TEMPLATE = REPLAY_DIR / "src" / "page.html"
BUILD_SCRIPT = ROOT / "build-scripts" / "replay-env.sh"

FRAME_INTERVAL = 0.02
"""Seconds between frames for runs of 20 s and more (50 Hz)."""
MAX_FRAMES = 1000
"""Shorter runs get a finer interval, down to their rows', for at most about this many frames."""
DEFAULT_ARM_LENGTH = definition.ROTORS["arm_length"]
"""Arm length drawn when the run has no mixer (the paper's vehicle has no stated arms)."""

PLANT_SIGNALS = ("x", "R", "y")
"""What the page cannot draw without: the plant's position, attitude and tool tip."""
OPTIONAL_SIGNALS = ("f_e", "f_rotor", "lambda", "theta", "theta_d", "saturated", "give_up", "y_d", "diverged")


class MissingColumns(ValueError):
    """The CSV lacks the plant's columns."""


@dataclass
class PageMeta:
    """What the page says and draws beside the frames."""

    title: str
    subtitle: str = ""
    outcome: str = ""
    tool_offset: tuple[float, float, float] | None = None
    """d, m (body frame); None: from the first row, d = R^T (y - x)."""
    arm_length: float = DEFAULT_ARM_LENGTH
    work_site: tuple[float, float, float] | None = None
    start_pose: dict | None = None
    """x, R, y to draw when the CSV has no rows (a run refused at initialization)."""
    source: str = ""
    """The CSV's name, for the browser tab's title."""


# -- reading the CSV -----------------------------------------------------------------------

def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """Header and rows of an RFC 4180 CSV of numbers (`plant.R[1,1]` quoted)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise ValueError(f"{path}: empty file, no header row") from None
        rows = []
        for number, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                raise ValueError(f"{path}, line {number}: {len(row)} fields, the header has {len(header)}")
            try:
                rows.append([float(v) for v in row])
            except ValueError as e:
                raise ValueError(f"{path}, line {number}: not a number ({e})") from None
    table = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return header, table


def _names(signal: str, prefix: str) -> list[str]:
    return [prefix + n for n in definition.expand(signal)]


def plant_prefix(header: list[str], source: str = "the CSV") -> str:
    """The instance prefix (`plant.`, or `` for bare names) whose x, R and y are all in the
    header; otherwise MissingColumns naming the missing columns."""
    columns = set(header)
    required = [n for s in PLANT_SIGNALS for n in definition.expand(s)]
    prefixes = {name[: -len("x[1]")] for name in header if name.endswith("x[1]") and
                (name == "x[1]" or name.endswith(".x[1]"))} | {"plant."}
    best, best_missing = None, None
    for prefix in sorted(prefixes):
        missing = [prefix + n for n in required if prefix + n not in columns]
        if not missing:
            return prefix
        if best_missing is None or len(missing) < len(best_missing):
            best, best_missing = prefix, missing
    raise MissingColumns(
        f"{source} lacks the plant's columns: {', '.join(best_missing)} (a replay needs the plant's "
        f"position x[1..3], attitude R[1..3,1..3] and tool tip y[1..3], named as the QuadrotorTool "
        f"FMU names them, with or without an instance prefix such as '{best or 'plant.'}')")


def find_signal(header: list[str], signal: str, prefer: str | None = None) -> list[str] | None:
    """The columns of `signal` under one instance prefix (the `prefer`red one if it has them)."""
    columns = set(header)
    first = definition.expand(signal)[0]
    prefixes = [name[: -len(first)] for name in header
                if name.endswith(first) and (name == first or name.endswith("." + first))]
    if prefer is not None and prefer in prefixes:
        prefixes.remove(prefer)
        prefixes.insert(0, prefer)
    for prefix in prefixes:
        names = _names(signal, prefix)
        if all(n in columns for n in names):
            return names
    return None


# -- frames -------------------------------------------------------------------------------

def frame_rows(time: np.ndarray) -> np.ndarray:
    """Indices of the rows that become frames (see the module docstring)."""
    if len(time) == 0:
        return np.zeros(0, dtype=int)
    span = float(time[-1] - time[0])
    interval = min(FRAME_INTERVAL, span / MAX_FRAMES) if span > 0 else FRAME_INTERVAL
    keep, last = [0], time[0]
    for i in range(1, len(time)):
        if time[i] - last >= interval * (1 - 1e-9):
            keep.append(i)
            last = time[i]
    if keep[-1] != len(time) - 1:
        keep.append(len(time) - 1)
    return np.array(keep, dtype=int)


def _nice(value: float) -> float:
    """The 1-2-5 number at or above `value`."""
    if not value > 0:
        return 1.0
    exponent = math.floor(math.log10(value))
    for m in (1, 2, 5, 10):
        if m * 10 ** exponent >= value * (1 - 1e-12):
            return m * 10 ** exponent
    return 10 ** (exponent + 1)


def _scale(values: np.ndarray | None, longest: float) -> tuple[float, float]:
    """(m per N, N per 0.1 m): the largest |value| is drawn at most `longest` m."""
    peak = float(np.max(np.abs(values))) if values is not None and values.size else 0.0
    per_decimetre = _nice(peak * 0.1 / longest) if peak > 0 else 1.0
    return 0.1 / per_decimetre, per_decimetre


def page_data(header: list[str], table: np.ndarray, meta: PageMeta, source: str = "the CSV") -> tuple[dict, list[str]]:
    """The JSON the page embeds, and notes for the user (e.g. rows cut at a non-finite value)."""
    prefix = plant_prefix(header, source)
    index = {n: i for i, n in enumerate(header)}
    if "time" not in index:
        raise MissingColumns(f"{source} lacks the column 'time' (the communication time, s)")
    notes = []
    used = {"x": _names("x", prefix), "R": _names("R", prefix), "y": _names("y", prefix)}
    mixer = find_signal(header, "f_rotor")
    mixer_prefix = mixer[0][: -len("f_rotor[1]")] if mixer else None
    for signal in OPTIONAL_SIGNALS:
        names = find_signal(header, signal, prefer=mixer_prefix if signal in ("lambda", "saturated", "give_up")
                            else prefix if signal == "diverged" else None)
        if names:
            used[signal] = names
    columns = {s: table[:, [index[n] for n in names]] for s, names in used.items()}
    time = table[:, index["time"]]
    finite = np.all(np.isfinite(table[:, [index["time"]] + [index[n] for ns in used.values() for n in ns]]), axis=1)
    if not np.all(finite):
        first = int(np.argmin(finite))
        notes.append(f"{source}: row {first + 2} (t = {time[first]!r}) holds a non-finite value: "
                     f"the replay ends at the row before it")
        time = time[:first]
        columns = {s: c[:first] for s, c in columns.items()}
    rows = frame_rows(time)

    def values(signal):
        c = columns[signal][rows]
        if signal == "R":
            return [[[float(v) for v in r[3 * i:3 * i + 3]] for i in range(3)] for r in c]
        if signal in ("saturated", "give_up", "diverged"):
            return [int(round(v)) for v in c[:, 0]]
        if c.shape[1] == 1:
            return [float(v) for v in c[:, 0]]
        return [[float(v) for v in r] for r in c]

    frames = {"t": [float(t) for t in time[rows]]}
    for signal in ("x", "R", "y", *OPTIONAL_SIGNALS):
        if signal in columns and signal != "y_d":
            frames[signal] = values(signal)
    data: dict = {"frames": frames, "columns": used, "notes": notes}
    if "y_d" in columns and len(rows):
        data["desired_path"] = values("y_d")

    if meta.tool_offset is not None:
        d = list(meta.tool_offset)
    elif len(rows):
        r0 = columns["R"][0].reshape(3, 3)
        d = list(r0.T @ (columns["y"][0] - columns["x"][0]))
    else:
        d = None
    data["tool_offset"] = d
    data["arm_length"] = float(meta.arm_length)
    data["work_site"] = list(meta.work_site) if meta.work_site is not None else None
    data["start_pose"] = meta.start_pose

    points = [p for s in ("x", "y") for p in columns[s][rows]] if len(rows) else \
        [np.array(meta.start_pose["x"]), np.array(meta.start_pose["y"])] if meta.start_pose else [np.zeros(3)]
    points += [np.array(p) for p in data.get("desired_path", [])]
    if meta.work_site is not None:
        points.append(np.array(meta.work_site))
    cloud = np.array(points, dtype=float)
    reach = meta.arm_length * 1.5
    low, high = cloud.min(axis=0) - reach, cloud.max(axis=0) + reach
    data["extent"] = {"min": [float(v) for v in low], "max": [float(v) for v in high]}
    data["ground"] = max(0.0, math.ceil((float(high[2]) + 0.05) * 10) / 10)
    data["follow"] = bool(np.linalg.norm(high - low) > 6.0)

    force_scale, force_unit = _scale(columns["f_e"][rows] if "f_e" in columns else None, 0.4)
    rotor_scale, rotor_unit = _scale(columns["f_rotor"][rows] if "f_rotor" in columns else None, 0.3)
    lambda_scale, lambda_unit = _scale(columns["lambda"][rows] if "lambda" in columns else None, 0.4)
    data["scales"] = {"force": force_scale, "rotor": rotor_scale, "lambda": lambda_scale}
    data["scale_units"] = {"force": force_unit, "rotor": rotor_unit, "lambda": lambda_unit}
    return data, notes


# -- the page -------------------------------------------------------------------------------

def ensure_bundle() -> str:
    """The viewer bundle's text; builds it (npm ci, esbuild) when it is missing or older than its sources."""
    sources = [REPLAY_DIR / "src" / "viewer.js", REPLAY_DIR / "package-lock.json"]
    if not BUNDLE.exists() or any(s.stat().st_mtime > BUNDLE.stat().st_mtime for s in sources):
        subprocess.run([str(BUILD_SCRIPT)], check=True, stdout=subprocess.DEVNULL)
    return BUNDLE.read_text()


def _fmt_vector(v) -> str:
    return "(" + ", ".join(f"{x:.3g}" for x in v) + ")"


def legend(data: dict) -> str:
    units = data["scale_units"]
    frames = data["frames"]
    parts = ['<span style="background:#d0661c"></span>tool and tip trail']
    if "desired_path" in data:
        parts.append('<span style="background:#2f8f3a"></span>desired path y<sub>d</sub>')
    if data["work_site"] is not None:
        parts.append(f'<span style="background:#8a93a0"></span>work site {_fmt_vector(data["work_site"])}')
    if "f_e" in frames:
        parts.append(f'<span style="background:#9b2fae"></span>f<sub>e</sub> (0.1 m = {units["force"]:g} N)')
    if "f_rotor" in frames:
        parts.append(f'<span style="background:#1f6fb2"></span>rotor thrusts (0.1 m = {units["rotor"]:g} N)')
    elif "lambda" in frames:
        parts.append(f'<span style="background:#1f6fb2"></span>λ along −b<sub>3</sub> (0.1 m = {units["lambda"]:g} N)')
    sizes = f"arm l = {data['arm_length']:g} m"
    if data["tool_offset"] is not None:
        sizes = f"d = {_fmt_vector(data['tool_offset'])} m, " + sizes
    return " · ".join(parts) + f"<br>N-E-D, D down (ground arrows: N red, E grey) · {sizes}"


def render_page(data: dict, meta: PageMeta, bundle: str) -> str:
    outcome = " ".join([meta.outcome] + data["notes"]).strip()
    rotor_row = '<tr><td>f<sub>rotor</sub></td><td id="r-rotors">–</td></tr>' if "f_rotor" in data["frames"] else ""
    text = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    values = {
        "title": html.escape(meta.title), "source": html.escape(meta.source or "a CSV"), "subtitle": html.escape(meta.subtitle),
        "outcome": html.escape(outcome), "legend": legend(data), "rotor_row": rotor_row,
        "data": text, "bundle": bundle.replace("</script", "<\\/script"),
    }
    return re.sub(r"\{\{(\w+)\}\}", lambda m: values[m.group(1)], TEMPLATE.read_text())


def write_page(csv_path: Path, out: Path, meta: PageMeta, bundle: str | None = None, table=None) -> list[str]:
    """Writes the replay page of `csv_path` (or of its already read `(header, table)`) to `out`;
    returns the notes (also shown on the page)."""
    header, table = table if table is not None else read_csv(csv_path)
    data, notes = page_data(header, table, meta, source=str(csv_path))
    if not data["frames"]["t"] and meta.start_pose is None:
        raise ValueError(f"{csv_path} has no rows: nothing to replay")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(render_page(data, meta, bundle if bundle is not None else ensure_bundle()))
    return notes


# -- the main job's pages -------------------------------------------------------------------

def scenario_meta(scenario: definition.Scenario, csv_path: Path, table=None) -> PageMeta:
    plant = scenario.component("plant").values
    d = tuple(float(plant[f"d[{i}]"]) for i in (1, 2, 3))
    arm = float(scenario.component("mixer").values["arm_length"]) if definition.has_rotors(scenario) else DEFAULT_ARM_LENGTH
    names = {c.name for c in scenario.components}
    site = None
    if "worksite" in names:
        w = scenario.component("worksite").values
        site = tuple(float(w[f"y_s[{i}]"]) for i in (1, 2, 3))
    header, table = table if table is not None else read_csv(csv_path)
    outcome = ""
    if scenario.expected == "escape" and len(table):
        outcome = (f"Escape: the plant returned fmi2Discard after t = {table[-1, 0]:.3f} s; "
                   f"the replay ends at its last good state.")
    start_pose = None
    if len(table) == 0:
        # The initial position: the parameter x_start, or a start value bound to x itself.
        x0 = [float(plant.get(f"x_start[{i}]", plant.get(f"x[{i}]", 0.0))) for i in (1, 2, 3)]
        start_pose = {"x": x0, "R": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                      "y": [x0[i] + d[i] for i in range(3)]}
        outcome = ("Refused at initialization: the controller rejected this set-up, so nothing ran; "
                   "the vehicle is drawn at its start.") if scenario.expected == "refused" else \
            "The CSV has no rows: nothing ran; the vehicle is drawn at its start."
    subtitle = f"{scenario.figure} · {scenario.id} · {scenario.description}"
    return PageMeta(scenario.title, subtitle, outcome, d, arm, site, start_pose, source=csv_path.name)


def poster_time(csv_path: Path, table=None) -> float:
    """The thumbnail's time: the frame of the largest tilt (angle of b3 from D), the telling one."""
    header, table = table if table is not None else read_csv(csv_path)
    if len(table) == 0:
        return 0.0
    prefix = plant_prefix(header, str(csv_path))
    time = table[:, header.index("time")]
    rows = frame_rows(time)
    r33 = table[rows, header.index(prefix + "R[3,3]")]
    return float(time[rows][int(np.argmin(r33))])


def write_index(pages: list[tuple[definition.Scenario, str, str]], out_dir: Path) -> Path:
    """out_dir/index.html: a card per scenario (thumbnail, title, outcome) linking its page."""
    cards = []
    for scenario, page, thumb in pages:
        cards.append(
            f'<a class="card" href="{html.escape(page)}"><img src="{html.escape(thumb)}" alt="{html.escape(scenario.id)}" '
            f'width="320" height="200"><b>{html.escape(scenario.id)}</b><span>{html.escape(scenario.figure)} · '
            f'{html.escape(scenario.title)}</span></a>')
    text = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>quadtool-fmu replays</title>
<style>
body {{ font: 14px/1.4 system-ui, sans-serif; margin: 18px; background: #f4f6f8; color: #1d2630; }}
.grid {{ display: grid; grid-template-columns: repeat(auto-fill, minmax(330px, 1fr)); gap: 14px; }}
.card {{ display: flex; flex-direction: column; background: #fff; border-radius: 8px; padding: 6px; text-decoration: none;
        color: inherit; box-shadow: 0 1px 3px rgba(0,0,0,.15); }}
.card img {{ width: 100%; height: auto; border-radius: 5px; background: #e9eef3; }}
.card b {{ margin: 6px 2px 0; }} .card span {{ margin: 0 2px 4px; color: #4a5662; font-size: 12.5px; }}
</style></head><body>
<h1>Replays of the main job's scenarios</h1>
<p>Each page replays one run of <code>out/&lt;scenario&gt;.csv</code> (libcosim) in 3D; it opens from disk with no network.</p>
<div class="grid">
{chr(10).join(cards)}
</div></body></html>
"""
    path = out_dir / "index.html"
    path.write_text(text)
    return path


def browse(job: dict, work: Path) -> dict:
    """Runs replay/tools/browse.mjs (playwright-core driving Debian's chromium) on `job`."""
    work.mkdir(parents=True, exist_ok=True)
    job_path, result_path = work / "job.json", work / "result.json"
    job_path.write_text(json.dumps(job))
    env = dict(os.environ)
    subprocess.run(["node", str(REPLAY_DIR / "tools" / "browse.mjs"), str(job_path), str(result_path)],
                   check=True, env=env, cwd=REPLAY_DIR)
    return json.loads(result_path.read_text())


THUMBNAIL_SIZE = (320, 200)


def write_all(out: Path, scenarios=None) -> list[Path]:
    """The main job's pages: out/replay/<id>.html for every scenario whose out/<id>.csv exists,
    a thumbnail of each (out/replay/thumbnails/<id>.png, taken in Chromium) and out/replay/index.html."""
    scenarios = definition.SCENARIOS if scenarios is None else scenarios
    replay_dir = out / "replay"
    thumbs = replay_dir / "thumbnails"
    thumbs.mkdir(parents=True, exist_ok=True)
    bundle = ensure_bundle()
    pages, written, shots = [], [], []
    for scenario in scenarios:
        csv_path = out / f"{scenario.id}.csv"
        if not csv_path.exists():
            continue
        page = replay_dir / f"{scenario.id}.html"
        table = read_csv(csv_path)
        write_page(csv_path, page, scenario_meta(scenario, csv_path, table), bundle, table)
        thumb = thumbs / f"{scenario.id}.png"
        shots.append({"url": page.resolve().as_uri() + "#paused", "viewport": list(THUMBNAIL_SIZE),
                      "steps": [{"overlays": False}, {"seek": poster_time(csv_path, table)}, {"shot": str(thumb.resolve())}]})
        pages.append((scenario, page.name, f"thumbnails/{thumb.name}"))
        written.append(page)
    if shots:
        with tempfile.TemporaryDirectory(prefix="replay-thumbnails-") as work:
            browse({"pages": shots}, Path(work))
    written.append(write_index(pages, replay_dir))
    return written
