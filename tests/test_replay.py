"""The replay pages (build-scripts/replay.py, out/replay/) in a real browser.

Every scenario of the definition runs once in ssp-master (libcosim's results bit for bit,
docs/scenarios.md) into a temporary out/, the main job's page writer turns the CSVs into
pages, thumbnails and the index, and one headless Chromium (Debian's, software WebGL through
SwiftShader, driven by replay/tools/browse.mjs with playwright-core) opens every page from
file://. What it looks at is what a person sees: screenshots of the 3D view, kept in
out/test-artifacts/replay/ (with a diff image when a reference check fails).

Reference screenshots (tests/data/replay/<scenario>.png, 320 x 200): the main job's thumbnails.
refresh them after an intended change of the drawing with
`QUADTOOL_UPDATE_REPLAY_REFERENCES=1 .venv/bin/python -m pytest tests/test_replay.py`, and look at them.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib import image as mpimg

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import definition, engines, replay, ssp  # noqa: E402

ARTEFACTS = ROOT / "out" / "test-artifacts" / "replay"
REFERENCES = ROOT / "tests" / "data" / "replay"
IDS = [s.id for s in definition.SCENARIOS]
VIEWPORT = (640, 400)
UPDATE = os.environ.get("QUADTOOL_UPDATE_REPLAY_REFERENCES") == "1"

# Reference tolerance. SwiftShader rasterizes on the CPU in a fixed order, so the same
# Chromium build on the same machine gives the same pixels: here two test runs, minutes apart
# on a machine under full load, gave thumbnails equal in every pixel. What may move pixels
# without the drawing being wrong is another Chromium/SwiftShader build: antialiasing and
# rounding at edges, a shade or two on edge pixels. So a check allows 0.5 % of the pixels
# (320 of 64,000) to differ by more than 24/255 in some channel, and a mean difference under
# 1/255. A wrong drawing changes whole strokes: the views a third of a run apart differ in
# 1.6 % (tracking) to 6.8 % (screwdriver_w1) of their pixels, and a missing rotor, arrow or
# trail is hundreds of pixels.
REFERENCE_PIXEL_THRESHOLD = 24 / 255
REFERENCE_MAX_FRACTION = 0.005
REFERENCE_MAX_MEAN = 1 / 255


def node_available() -> str | None:
    for tool, what in (("node", "nodejs"), ("npm", "npm")):
        if shutil.which(tool) is None:
            return f"{tool} is not installed (apt package {what}; ./build-scripts/apt-packages.sh installs it)"
    if not Path(os.environ.get("CHROMIUM", "/usr/bin/chromium")).exists():
        return "chromium is not installed (./build-scripts/apt-packages.sh installs it)"
    return None


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """The test's own reading of the CSV (the oracle for the page's numbers)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]], dtype=float).reshape(len(rows) - 1, len(rows[0]))


@pytest.fixture(scope="module")
def written(scenario_fmus, tmp_path_factory):
    """Every scenario's CSV and the main job's pages of them (write_all), in a temporary out/."""
    missing = node_available()
    if missing:
        pytest.fail(f"the browser tests cannot run: {missing}")
    out = tmp_path_factory.mktemp("out")
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    ssps = ssp.write_all(definition.SCENARIOS, scenario_fmus, out / "ssp")
    for scenario in definition.SCENARIOS:
        engines.run("ssp-master", ssps[scenario.id]).write_csv(out / f"{scenario.id}.csv")
    pages = replay.write_all(out)
    return out, pages


def frame_times(out: Path, scenario_id: str) -> np.ndarray:
    header, table = read_csv(out / f"{scenario_id}.csv")
    time = table[:, header.index("time")] if len(table) else np.zeros(0)
    return time[replay.frame_rows(time)]


def checked_times(times: np.ndarray) -> list[float]:
    """Three frame times: early, middle, last."""
    return [float(times[len(times) // 5]), float(times[len(times) // 2]), float(times[-1])]


def pair_times(times: np.ndarray) -> tuple[float, float]:
    return float(times[len(times) // 3]), float(times[(2 * len(times)) // 3])


@pytest.fixture(scope="module")
def browsed(written):
    """One Chromium session over every page: the steps below, for every scenario."""
    out, _ = written
    pages = []
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    for scenario_id in IDS:
        url = (out / "replay" / f"{scenario_id}.html").resolve().as_uri() + "#paused"
        times = frame_times(out, scenario_id)
        steps = [{"duration": True}, {"eval": "window.replay.times"}, {"eval": "document.body.innerText"}]
        if len(times):
            for t in checked_times(times):
                steps += [{"seek": t}, {"state": True}]
            a, b = pair_times(times)
        else:
            a = b = 0.0
            steps += [{"seek": 0.0}, {"state": True}] * 3
        for label, t in (("a", a), ("b", b)):
            shot = ARTEFACTS / f"{scenario_id}-{label}.png"
            steps += [{"overlays": False}, {"seek": t}, {"box": True}, {"shot": str(shot)},
                      {"vehicle": False}, {"shot": str(shot.with_name(shot.stem + "-without-vehicle.png"))},
                      {"vehicle": True}, {"overlays": True}]
        # What a person sees at a desktop size, readout and legend included (an artefact to look at).
        steps += [{"viewport": [960, 600]}, {"shot": str(ARTEFACTS / f"{scenario_id}-b-as-seen.png")}]
        pages.append({"url": url, "viewport": list(VIEWPORT), "steps": steps})
    index = (out / "replay" / "index.html").resolve().as_uri()
    pages.append({"url": index, "viewport": [1100, 900],
                  "steps": [{"eval": "[...document.images].map(i => [i.getAttribute('src'), i.complete && i.naturalWidth])"},
                            {"pageShot": str(ARTEFACTS / "index.png")}]})
    result = replay.browse({"pages": pages}, ARTEFACTS / ".browse")
    timing = {p["url"].rsplit("/", 1)[-1]: round(p["loadMilliseconds"]) for p in result["pages"][:-1]}
    (ARTEFACTS / "load-times.json").write_text(json.dumps(timing, indent=1))
    by_id = {scenario_id: result["pages"][k] for k, scenario_id in enumerate(IDS)}
    return by_id, result["pages"][-1], result["chromium"]


# -- the command ----------------------------------------------------------------------------

def test_a_csv_without_the_plants_columns_gets_an_error_naming_them(tmp_path):
    path = tmp_path / "run.csv"
    path.write_text("time,plant.x[1],plant.x[2],plant.x[3],plant.y[1],plant.y[2],plant.y[3]\r\n0,0,0,-1,0.3,0,-1.2\r\n")
    done = subprocess.run([sys.executable, str(ROOT / "build-scripts" / "replay.py"), str(path), "-o", str(tmp_path / "run.html")],
                          capture_output=True, text=True)
    assert done.returncode == 1
    assert "lacks the plant's columns" in done.stderr
    for i in (1, 2, 3):
        for j in (1, 2, 3):
            assert f"plant.R[{i},{j}]" in done.stderr
    assert "plant.x[1]" not in done.stderr.split("columns:")[1].split("(")[0]  # only what is missing
    assert not (tmp_path / "run.html").exists()


def test_a_csv_with_bare_names_from_another_engine_is_read(tmp_path):
    """No instance prefix (a user's own co-simulation): the columns are found by their names."""
    names = ["time"] + [n for s in ("x", "R", "y") for n in definition.expand(s)]
    row = [0.0, 0, 0, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.3, 0, -1.2]
    path = tmp_path / "mine.csv"
    with open(path, "w", newline="") as f:
        csv.writer(f).writerows([names, row, [0.5] + row[1:]])
    header, table = replay.read_csv(path)
    data, notes = replay.page_data(header, table, replay.PageMeta("mine"))
    assert data["frames"]["t"] == [0.0, 0.5] and data["frames"]["x"][1] == [0.0, 0.0, -1.0] and not notes
    assert data["tool_offset"] == pytest.approx([0.3, 0.0, -0.2], abs=1e-15)  # d = R^T (y - x)


def test_frames_are_at_most_50_hz_and_keep_the_last_row():
    time = np.arange(20001) * 1e-3
    rows = replay.frame_rows(time)
    assert np.all(np.diff(time[rows]) >= 0.02 - 1e-12) and rows[-1] == 20000 and len(rows) == 1001
    short = np.arange(437) * 1e-3  # an escape: every row of a run this short
    assert len(replay.frame_rows(short)) == 437


def test_the_main_job_writes_a_page_and_a_thumbnail_per_scenario(written):
    out, pages = written
    for scenario_id in IDS:
        page = out / "replay" / f"{scenario_id}.html"
        assert page in pages and (out / "replay" / "thumbnails" / f"{scenario_id}.png").stat().st_size > 2000
        text = page.read_text()
        assert "<script src" not in text and "http://" not in text.split('id="replay-data"')[0]
    assert (out / "replay" / "index.html") in pages


# -- in the browser ---------------------------------------------------------------------------

def pixels(path: str | Path) -> np.ndarray:
    return mpimg.imread(path)[:, :, :3].astype(float)


@pytest.mark.parametrize("scenario_id", IDS)
def test_the_page_loads_from_disk_with_no_console_error_and_no_network(browsed, scenario_id):
    seen = browsed[0][scenario_id]
    assert seen["pageErrors"] == []
    assert [m for m in seen["console"] if m["type"] in ("error", "warning")] == []
    assert seen["requests"] == [seen["url"].split("#")[0]], "the page requested more than itself"
    assert seen["failedRequests"] == []


@pytest.mark.parametrize("scenario_id", IDS)
def test_seek_shows_the_csvs_numbers_at_frame_times(browsed, written, scenario_id):
    out, _ = written
    seen = browsed[0][scenario_id]
    header, table = read_csv(out / f"{scenario_id}.csv")
    duration, times, text = seen["results"][:3]
    assert times == [float(t) for t in frame_times(out, scenario_id)]
    if not len(table):
        assert duration == 0 and times == [] and all(s is None for s in seen["results"][4:9:2])
        assert "Refused at initialization" in text
        return
    assert duration == pytest.approx(table[-1, 0] - table[0, 0], abs=1e-12)
    column = {n: i for i, n in enumerate(header)}
    mixer = definition.has_rotors(definition.scenario(scenario_id))
    checked = checked_times(frame_times(out, scenario_id))
    for k, t in enumerate(checked):
        shown, state = seen["results"][3 + 2 * k], seen["results"][4 + 2 * k]
        assert shown == t and state["t"] == t
        row = table[int(np.flatnonzero(table[:, 0] == t)[0])]

        def csv_value(name):
            return row[column[name]]

        expected = {
            "x": [csv_value(f"plant.x[{i}]") for i in (1, 2, 3)],
            "R": [[csv_value(f"plant.R[{i},{j}]") for j in (1, 2, 3)] for i in (1, 2, 3)],
            "y": [csv_value(f"plant.y[{i}]") for i in (1, 2, 3)],
        }
        if "worksite.f_e[1]" in column:
            expected["f_e"] = [csv_value(f"worksite.f_e[{i}]") for i in (1, 2, 3)]
        else:
            assert state["f_e"] is None
        if mixer:
            expected["f_rotor"] = [csv_value(f"mixer.f_rotor[{i}]") for i in (1, 2, 3, 4)]
            expected["lambda"] = csv_value("mixer.lambda")
        else:
            assert state["f_rotor"] is None
            expected["lambda"] = csv_value(f"{definition.controller_of(definition.scenario(scenario_id))}.lambda")
        for name, value in expected.items():
            assert np.max(np.abs(np.array(state[name]) - np.array(value))) <= 1e-9, (name, t)


@pytest.mark.parametrize("scenario_id", IDS)
def test_the_vehicle_is_on_screen_and_moves(browsed, scenario_id):
    seen = browsed[0][scenario_id]
    boxes = [r for r in seen["results"] if isinstance(r, dict) and "left" in r]
    assert len(boxes) == 2
    images = {}
    for label, box in zip("ab", boxes):
        shot = ARTEFACTS / f"{scenario_id}-{label}.png"
        with_vehicle, without = pixels(shot), pixels(shot.with_name(shot.stem + "-without-vehicle.png"))
        height, width = with_vehicle.shape[:2]
        # On screen: most of the projected box inside the view (a vehicle that climbs may leave
        # a corner of its box above the frame, as jack_w1_least_force_rotors does), and the part
        # inside showing the vehicle.
        full = (box["right"] - box["left"]) * (box["bottom"] - box["top"])
        top, bottom = max(0, int(box["top"])), min(height, int(np.ceil(box["bottom"])))
        left, right = max(0, int(box["left"])), min(width, int(np.ceil(box["right"])))
        area = max(0, bottom - top) * max(0, right - left)
        assert full > 0 and area >= 0.5 * full, \
            f"the vehicle's box {box} is mostly outside the {width} x {height} view"
        inside = np.abs(with_vehicle - without)[top:bottom, left:right].max(axis=2) > 0.1
        # The body covers a fair part of its own box (hub, arms, rotor discs; the box is axis-aligned,
        # so a vehicle seen tilted and edge-on fills less of it: 9.5 % in screwdriver_w1_tilted_hexa_35).
        assert inside.sum() >= max(30, 0.05 * area), f"{label}: only {inside.sum()} of {area} pixels show the vehicle"
        images[label] = with_vehicle
    if seen["results"][0] == 0:
        return  # refused: one pose only
    moved = np.abs(images["a"] - images["b"]).max(axis=2) > 0.1
    assert moved.sum() > 200, f"the views at two times differ in only {moved.sum()} pixels"


@pytest.mark.parametrize("scenario_id", IDS)
def test_the_thumbnail_matches_its_reference(written, scenario_id):
    """The main job's thumbnail (320 x 200, the largest tilt's frame, taken in Chromium) against
    tests/data/replay/<scenario>.png, with the tolerance argued at the top."""
    out, _ = written
    shot = ARTEFACTS / f"{scenario_id}-thumbnail.png"
    shutil.copyfile(out / "replay" / "thumbnails" / f"{scenario_id}.png", shot)
    reference = REFERENCES / f"{scenario_id}.png"
    if UPDATE:
        REFERENCES.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(shot, reference)
    if not reference.exists():
        pytest.fail(f"no reference screenshot {reference.relative_to(ROOT)}: look at {shot} and, if it is "
                    f"right, make it the reference with QUADTOOL_UPDATE_REPLAY_REFERENCES=1")
    now, then = pixels(shot), pixels(reference)
    assert now.shape == then.shape
    difference = np.abs(now - then).max(axis=2)
    fraction = float(np.mean(difference > REFERENCE_PIXEL_THRESHOLD))
    mean = float(np.mean(np.abs(now - then)))
    if fraction > REFERENCE_MAX_FRACTION or mean > REFERENCE_MAX_MEAN:
        mpimg.imsave(shot.with_name(f"{scenario_id}-reference-diff.png"), np.clip(difference * 4, 0, 1), cmap="magma")
    assert fraction <= REFERENCE_MAX_FRACTION and mean <= REFERENCE_MAX_MEAN, (
        f"{shot} differs from {reference.relative_to(ROOT)}: {100 * fraction:.2f} % of the pixels by more "
        f"than {REFERENCE_PIXEL_THRESHOLD * 255:.0f}/255, mean {mean * 255:.2f}/255 (diff image beside it)")


def test_the_index_shows_every_thumbnail(browsed):
    index = browsed[1]
    assert index["pageErrors"] == [] and index["failedRequests"] == []
    assert all(u.startswith("file://") for u in index["requests"])
    images = index["results"][0]
    assert [src for src, _ in images] == [f"thumbnails/{i}.png" for i in IDS]
    assert all(width == replay.THUMBNAIL_SIZE[0] for _, width in images)
