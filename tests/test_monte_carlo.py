"""The Monte Carlo (build-scripts/monte_carlo.py, issue 13): draws from (seed, i) alone, a sweep
that loses nothing (a killed worker, an FMU error), --only and --resume, the Wilson interval.

The sweeps here are short: 3 draws with every run cut to 1 s (the hidden --stop-time).
Needs the FMUs built (./build-scripts/build-fmus.sh).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "build-scripts"))

from montecarlo import draws, report, sweep, task  # noqa: E402
from quadtool_scenarios import cluster  # noqa: E402

DIST = ROOT / "dist"
RUNS, SEED, STOP = 3, 11, 1.0
FAULT = (1, "tracking_c4")
"""The run given an invalid plant mass: the plant refuses to initialize."""
CRASH = (2, "screwdriver_w1")
"""The run that kills its worker process every time (as an FMU crashing in-process would)."""


def test_the_wilson_interval():
    z = report.Z95
    # No successes: the interval is [0, z^2 / (n + z^2)]; all successes mirror it.
    assert report.wilson(0, 10) == (0.0, pytest.approx(z * z / (10 + z * z), rel=1e-14))
    low, high = report.wilson(10, 10)
    assert low == pytest.approx(10 / (10 + z * z), rel=1e-14) and high == pytest.approx(1.0, rel=1e-14)
    # 5 of 10: 0.2366 to 0.7634 (the textbook value), symmetric about 1/2.
    low, high = report.wilson(5, 10)
    assert low == pytest.approx(0.2366, abs=5e-5) and high == pytest.approx(0.7634, abs=5e-5)
    assert low + high == pytest.approx(1.0, rel=1e-14)


def test_a_draw_comes_from_seed_and_index_alone():
    assert draws.draw(SEED, 2) == draws.draw(SEED, 2)
    assert draws.draw(SEED, 2) != draws.draw(SEED, 3) and draws.draw(SEED, 2) != draws.draw(SEED + 1, 2)
    for i in range(50):
        d = draws.draw(SEED, i)
        assert abs(d.m_hat - 1.0) <= 0.03
        assert all(abs(j / j0 - 1.0) <= 0.03 for j, j0 in zip(d.J_hat, (0.02, 0.02, 0.04)))
        assert abs(d.d_hat[0] / 0.3 - 1.0) <= 0.03 and d.d_hat[1] == 0.0 and abs(d.d_hat[2] / -0.2 - 1.0) <= 0.03
        assert 0.95 <= d.force_sensor_gain <= 1.05


def test_the_plant_starts_where_the_draw_puts_the_tool_tip(tmp_path):
    d = draws.draw(SEED, 0)
    case = draws.BY_ID["tracking_c4"]
    scenario = draws.scenario(case, d, stop_time=0.002)
    run = task.ENGINES["libcosim"](scenario, cluster.fmu_directory(cluster.read_fmus(DIST, task.FMUS)))
    assert run.status == "complete"
    # The plant's own R(0) and y(0): the draw's attitude, and the nominal tip start (0, 0, -1) plus the offset.
    assert np.allclose(run.matrix("plant.R")[0], draws.rotation(d.roll_start, d.pitch_start), atol=1e-15)
    assert np.allclose(run.vector("plant.y")[0], np.array([0.0, 0.0, -1.0]) + d.tip_offset, atol=1e-15)
    tracker = scenario.component("tracker").values
    assert (tracker["m"], tracker["J[2,2]"], tracker["d[3]"], tracker["swing_damping"]) == (
        d.m_hat, d.J_hat[1], d.d_hat[2], 4.0)


def args(out: Path, *more: str) -> list[str]:
    return ["--runs", str(RUNS), "--seed", str(SEED), "--out", str(out), "--stop-time", str(STOP),
            "--workers", "2", "--no-progress", *more]


def lines(path: Path) -> list[str]:
    return path.read_text().splitlines()


def key(line: str) -> tuple[int, str]:
    draw, case = line.split(",")[:2]
    return int(draw), case


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """A sweep in which one worker kills itself at the start of a task (once), one run is given
    an FMU error and one run kills every worker that runs it. A task may see one worker die
    under it (allowed-failures 1, to keep the test short: Dask's default is 3)."""
    import dask
    import distributed  # noqa: F401 - its config defaults must be in before dask.config.set

    import monte_carlo

    out = tmp_path_factory.mktemp("montecarlo")
    marker = out / "kill-a-worker"
    marker.touch()
    testing = {"kill_marker": str(marker), "overrides": {FAULT: {"plant.m": -1.0}}, "crash": [CRASH]}
    with dask.config.set({"distributed.scheduler.allowed-failures": 1}):
        assert monte_carlo.main(args(out, "--testing", repr(testing))) == 0
    assert not marker.exists()  # a task found it: its worker process was killed
    return out, {"overrides": testing["overrides"]}


def test_a_killed_worker_and_a_failed_run_lose_nothing(swept):
    out, _ = swept
    body = lines(out / "monte_carlo.csv")
    assert body[0] == ",".join(task.COLUMNS)
    assert sorted(key(line) for line in body[1:]) == sorted(sweep.keys(RUNS))  # each row exactly once
    rows = {(r["draw"], r["case"]): r for r in sweep.read_csv(out / "monte_carlo.csv")}
    fault = rows[FAULT]
    assert fault["status"] == "refused" and "m (value reference 0) = -1 is below its minimum 0" in fault["message"]
    crash = rows[CRASH]
    assert crash["status"] == "failed" and crash["message"].startswith("KilledWorker")
    assert crash["m_hat"] == draws.draw(SEED, CRASH[0]).m_hat  # the row still says which draw it was
    for k, r in rows.items():
        if k not in (FAULT, CRASH):
            assert r["status"] in ("complete", "escape"), (k, r["message"])
            assert r["last_time"] == pytest.approx(STOP) or r["status"] == "escape"
    screwdriver = [r for k, r in rows.items() if r["case"] == "screwdriver_w1" and k != CRASH]
    assert all(math.isfinite(r["max_contact_force"]) and r["max_contact_force"] > 0 for r in screwdriver)
    table = (out / "monte_carlo.md").read_text()
    assert "| `tracking_c4` | 3 |" in table and "draw 1 `tracking_c4`: refused" in table
    assert (out / "monte_carlo.png").read_bytes().startswith(b"\x89PNG")


def test_only_reproduces_a_draw_bit_for_bit(swept):
    import monte_carlo

    out, testing = swept
    assert monte_carlo.main(args(out, "--only", "1", "--testing", repr(testing))) == 0
    alone = lines(out / "monte_carlo_draw_1.csv")
    assert alone[0] == ",".join(task.COLUMNS)
    in_sweep = {key(line): line for line in lines(out / "monte_carlo.csv")[1:] if key(line)[0] == 1}
    assert {key(line): line for line in alone[1:]} == in_sweep


def test_resume_runs_exactly_the_missing_rows(swept, tmp_path):
    import monte_carlo

    out, testing = swept
    full = lines(out / "monte_carlo.csv")
    # The crashed run first: it stays (its rerun would not crash, the hook is not passed on).
    header, *body = full
    body.sort(key=lambda line: key(line) != CRASH)
    removed = {key(body[2]), key(body[5])}
    kept = [header] + [line for line in body if key(line) not in removed]
    # The last row cut short, as a kill in mid-write would leave it: it is missing too.
    removed.add(key(kept[-1]))
    text = "\n".join(kept[:-1]) + "\n" + kept[-1][:20]
    (tmp_path / "monte_carlo.csv").write_text(text)
    assert monte_carlo.main(args(tmp_path, "--resume", "--testing", repr(testing))) == 0
    after = lines(tmp_path / "monte_carlo.csv")
    assert after[:len(kept) - 1] == kept[:-1]  # the rows that were there are untouched
    rerun = after[len(kept) - 1:]
    assert {key(line) for line in rerun} == removed and len(rerun) == len(removed)
    assert sorted(after[1:]) == sorted(full[1:])  # and they are the rows the sweep wrote


def test_the_table_replaces_its_own_section_of_the_summary(tmp_path):
    import monte_carlo

    path = tmp_path / "summary.md"
    path.write_text("# The paper's scenarios: summary\n\ntable\n")
    for n in (1, 2):
        monte_carlo.update_summary(path, f"{monte_carlo.SUMMARY_SECTION}\n\n{n} draws\n")
    assert path.read_text() == f"# The paper's scenarios: summary\n\ntable\n\n{monte_carlo.SUMMARY_SECTION}\n\n2 draws\n"
    path.write_text(f"# s\n\n{monte_carlo.SUMMARY_SECTION}\n\nold\n\n## after\n\nkept\n")
    monte_carlo.update_summary(path, f"{monte_carlo.SUMMARY_SECTION}\n\nnew\n")
    assert path.read_text() == f"# s\n\n## after\n\nkept\n\n{monte_carlo.SUMMARY_SECTION}\n\nnew\n"
