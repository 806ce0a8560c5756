"""The paper's scenarios as SSP systems: the files, the three engines, the paper's claims,
the main job's outputs.

Every scenario runs over its full horizon in libcosim, FMPy and Ecos (about 60 s of the
suite on a loaded machine); the claims are asserted on the libcosim runs (the main job's
figures) and, where the claim is about the physics rather than an engine, on the FMPy and
Ecos runs too. Each threshold says where it comes from.
"""

from __future__ import annotations

import math
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build-scripts"))

from quadtool_scenarios import analysis, definition, engines, figures, main, ssp  # noqa: E402

DIST = ROOT / "dist"
SSP_DIR = DIST / "ssp"
IDS = [s.id for s in definition.SCENARIOS]
RUNNING = [s.id for s in definition.SCENARIOS if s.expected != "refused"]


@pytest.fixture(scope="module")
def ssps(scenario_fmus):
    return ssp.write_all(definition.SCENARIOS, DIST, SSP_DIR)


class Runs:
    """Each (engine, scenario) run once per module, on first use."""

    def __init__(self, paths):
        self.paths, self.cache = paths, {}

    def __call__(self, engine: str, scenario_id: str) -> engines.Run:
        key = engine, scenario_id
        if key not in self.cache:
            self.cache[key] = engines.run(engine, self.paths[scenario_id])
        return self.cache[key]


@pytest.fixture(scope="module")
def runs(ssps):
    return Runs(ssps)


def metrics(runs, scenario_id, engine="libcosim") -> analysis.Metrics:
    return analysis.metrics(definition.scenario(scenario_id), runs(engine, scenario_id))


# -- the SSP files ----------------------------------------------------------------------

@pytest.mark.parametrize("scenario_id", IDS)
def test_ssp_is_valid_ssp_1_0_and_fmpy_reads_it(ssps, scenario_id):
    from fmpy.ssp.ssd import read_ssd, read_ssv

    path = ssps[scenario_id]
    assert ssp.validate_ssp(path) == []  # SSD and every SSV against FMPy's SSP 1.0 XSD
    parsed = read_ssd(str(path), validate=True)
    assert [c.name for c in parsed.system.elements] == [c.name for c in definition.scenario(scenario_id).components]
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        scenario = definition.scenario(scenario_id)
        for component in scenario.components:
            assert f"resources/{component.fmu}.fmu" in names
            assert ssp.ssv_path(scenario, component) in names
            parameter_set = read_ssv(str(path), resource=ssp.ssv_path(scenario, component), validate=True)
            # one name for every set of the scenario: Ecos applies one named ParameterSet
            assert parameter_set.name == scenario_id


def test_the_xsd_check_catches_a_broken_ssd(ssps, tmp_path):
    """validate_ssp is not vacuous: an SSD with a connector of an unknown kind fails."""
    broken = tmp_path / "broken.ssp"
    with zipfile.ZipFile(ssps["tracking"]) as source, zipfile.ZipFile(broken, "w") as target:
        for item in source.infolist():
            data = source.read(item.filename)
            if item.filename == "SystemStructure.ssd":
                data = data.replace(b'kind="input"', b'kind="sideways"', 1)
            target.writestr(item, data)
    assert any("sideways" in e for e in ssp.validate_ssp(broken))


@pytest.mark.parametrize("scenario_id", IDS)
def test_ssp_holds_every_parameter_and_every_connection(ssps, scenario_id):
    scenario = definition.scenario(scenario_id)
    with zipfile.ZipFile(ssps[scenario_id]) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
        for component in scenario.components:
            fmu = ssp.read_interface(DIST / f"{component.fmu}.fmu")
            bound = {}
            for p in etree.fromstring(z.read(ssp.ssv_path(scenario, component))).iterfind("ssv:Parameters/ssv:Parameter", ssp.NS):
                bound[p.get("name")] = p[0].get("value")
            # every parameter of the FMU has its value in the SSP ...
            assert {v.name for v in fmu.of("parameter")} <= set(bound)
            # ... and the scenario's values are the ones written
            for name, value in component.values.items():
                assert float(bound[name]) == float(value), (component.name, name)
            element = root.find(f"ssd:System/ssd:Elements/ssd:Component[@name='{component.name}']", ssp.NS)
            for connector in element.iterfind("ssd:Connectors/ssd:Connector", ssp.NS):
                # typed for libcosim; no Enumeration anywhere (libcosim cannot read it)
                assert etree.QName(connector[0]).localname in ("Real", "Integer", "Boolean")
        written = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                   for c in root.iterfind("ssd:System/ssd:Connections/ssd:Connection", ssp.NS)]
        assert written == [(c.start_element, c.start_connector, c.end_element, c.end_connector)
                           for c in scenario.connections]
        assert all(None not in c for c in written)  # component to component only (libcosim)
        master = root.find(".//oms:FixedStepMaster", ssp.NS)
        assert master is not None and float(master.get("stepSize")) == scenario.step_size  # OMSimulator
        algorithm = root.find("ssd:DefaultExperiment//osp:FixedStepAlgorithm", ssp.NS)
        assert float(algorithm.get("baseStepSize")) == scenario.step_size  # libcosim
        assert float(root.find("ssd:DefaultExperiment", ssp.NS).get("stopTime")) == scenario.stop_time


def test_the_ssps_come_from_the_definition(ssps, tmp_path):
    """Generated, not copied: the same definition writes the same bytes; a changed value in
    the definition is the changed value in the file."""
    import dataclasses

    scenario = definition.scenario("screwdriver_w1")
    again = ssp.write_ssp(scenario, DIST, tmp_path)
    with zipfile.ZipFile(ssps[scenario.id]) as a, zipfile.ZipFile(again) as b:
        for name in ["SystemStructure.ssd"] + [ssp.ssv_path(scenario, c) for c in scenario.components]:
            assert a.read(name) == b.read(name)
    stiffer = dataclasses.replace(scenario, components=tuple(
        dataclasses.replace(c, values={**c.values, "K": 750.0}) if c.name == "worksite" else c
        for c in scenario.components))
    with zipfile.ZipFile(ssp.write_ssp(stiffer, DIST, tmp_path / "stiffer")) as z:
        assert b'name="K">\n      <ssv:Real value="750.0"' in z.read(ssp.ssv_path(stiffer, stiffer.component("worksite")))


# -- every engine -----------------------------------------------------------------------

@pytest.mark.parametrize("engine", engines.ENGINES)
@pytest.mark.parametrize("scenario_id", IDS)
def test_each_scenario_ends_as_the_paper_says_in_every_engine(runs, engine, scenario_id):
    scenario = definition.scenario(scenario_id)
    run = runs(engine, scenario_id)
    assert run.status == scenario.expected, run.message
    for name, values in run.data.items():
        assert np.all(np.isfinite(values.astype(float))), name  # no NaN, not even at an escape
    if scenario.expected == "complete":
        assert run.last_time == pytest.approx(scenario.stop_time)
        assert run.steps[-1] == round(scenario.stop_time / scenario.step_size)


def kick_response_bound(scenario_id, lc, fp, common, ia, ib) -> float:
    """How far the engines may drift apart: FMPy's first two steps kick the tool-tip velocity
    by dv (measured at step 2); the closed loop turns that into a displacement that peaks at
    dv/(2e) for the tracking law (critically damped error dynamics, k = b = 4, m = 1:
    t e^-2t peaks at 1/(2e)) and at dv/w_d e^(-zeta w0 t_p) sin(w_d t_p) for the work-site
    contact (K = 500 N/m, B = 20 N s/m). The bound allows 50 % for the attitude part of the
    kick and the nonlinearity (measured: 1.08x the tracking estimate, 0.70-0.93x the contact one).
    Through the RotorMixer the kick lasts longer: FMPy's zero start leaves the mixer a zero
    command at initialization, so the rotors start at 0 N instead of hover and catch up with
    the motor lag; dv is taken when they have (one more exchange step and 5 T_m later)."""
    scenario = definition.scenario(scenario_id)
    kick_end = 2
    if definition.has_rotors(scenario):
        kick_end += 1 + round(5 * scenario.component("mixer").values["motor_time_constant"] / lc.step_size)
    k = int(np.searchsorted(common, kick_end))
    dv = float(np.linalg.norm(lc.vector("plant.y_dot")[ia][k] - fp.vector("plant.y_dot")[ib][k]))
    if definition.controller_of(definition.scenario(scenario_id)) == "tracker":
        peak = dv / (2 * math.e)
    else:
        stiffness, damping, mass = 500.0, 20.0, 1.0
        w0 = math.sqrt(stiffness / mass)
        zeta = damping / (2 * math.sqrt(stiffness * mass))
        wd = w0 * math.sqrt(1 - zeta ** 2)
        tp = math.atan(wd / (zeta * w0)) / wd
        peak = dv / wd * math.exp(-zeta * w0 * tp) * math.sin(wd * tp)
    return 1.5 * peak


# The rotor scenarios whose mixer saturates (all but tracking_rotors) turn FMPy's different
# start into a different sequence of give-ups: no linear response bounds that. Their coupling
# is checked against Ecos below (the same start as libcosim).
KICK_BOUNDED = [i for i in RUNNING if not definition.has_rotors(definition.scenario(i)) or i == "tracking_rotors"]


@pytest.mark.parametrize("scenario_id", KICK_BOUNDED)
def test_the_engines_agree_up_to_fmpys_start_up_kick(runs, scenario_id):
    """With the same coupling the engines agree bit for bit (test_engines.py); what is left is
    FMPy's zero start, bounded here by the closed loop's response to it."""
    lc, fp = runs("libcosim", scenario_id), runs("fmpy", scenario_id)
    common, ia, ib = np.intersect1d(lc.steps, fp.steps, return_indices=True)
    if scenario_id == "escape":
        # Near the escape the instability amplifies any difference; compare the first 0.4 s
        # and the escape times (the kick shifts the escape by about a step).
        keep = common <= 400
        common, ia, ib = common[keep], ia[keep], ib[keep]
        assert abs(lc.last_time - fp.last_time) <= 2 * lc.step_size
    assert len(common) >= 400
    difference = float(np.max(np.linalg.norm(lc.vector("plant.y")[ia] - fp.vector("plant.y")[ib], axis=1)))
    bound = kick_response_bound(scenario_id, lc, fp, common, ia, ib)
    print(f"{scenario_id}: libcosim against FMPy, max |Δy| {difference:.2e} m, bound {bound:.2e} m")
    assert difference <= bound, (difference, bound)
    # and the bound itself is small against the motion (0.5 m saddle, 0.2 m arm); with the
    # rotors starting at 0 N for T_m = 20 ms the vehicle drops about g (3 h + T_m)^2 / 2 first.
    assert bound < (1e-1 if definition.has_rotors(definition.scenario(scenario_id)) else 1e-2)


POSITIONS = ("plant.y", "plant.x", "trajectory.y_d")


@pytest.mark.parametrize("scenario_id", RUNNING)
def test_ecos_moves_the_plant_as_libcosim_does_up_to_its_clock(runs, scenario_id):
    """Ecos couples the FMUs as libcosim does (test_engines.py pins both); only its clock
    differs: t += h in double where libcosim counts integer nanoseconds. The project's master
    on Ecos's clock (`ssp_master.run(..., clock="accumulated")`) gives Ecos's plant bit for bit
    over the whole horizon, so the whole Ecos-libcosim difference is what the clock explains:
    it is bounded by, and equal to, the master's difference between its two clocks. That is
    round-off (1e-11 m) in the stable loops and grows only where a saturating mixer tumbles
    the vehicle (docs/rotors.md), which amplifies any round-off. The commands are not
    compared: Ecos records them after setting the next inputs."""
    lc, ec = runs("libcosim", scenario_id), runs("ecos", scenario_id)
    on_ecos_clock = engines.run_ssp_master(runs.paths[scenario_id], time_base="accumulated")
    assert (ec.status, ec.last_time) == (lc.status, lc.last_time) == (on_ecos_clock.status, on_ecos_clock.last_time)
    assert np.array_equal(ec.steps, lc.steps) and np.array_equal(ec.steps, on_ecos_clock.steps)
    for name in POSITIONS:
        if f"{name}[1]" in lc.data:
            assert np.array_equal(ec.vector(name), on_ecos_clock.vector(name)), name
            difference = float(np.max(np.linalg.norm(ec.vector(name) - lc.vector(name), axis=1)))
            clock_explains = float(np.max(np.linalg.norm(on_ecos_clock.vector(name) - lc.vector(name), axis=1)))
            print(f"{scenario_id}: Ecos against libcosim, max |Δ{name}| {difference:.3e} m "
                  f"(the clocks alone: {clock_explains:.3e} m)")
            assert difference <= clock_explains, (name, difference, clock_explains)
            if scenario_id in KICK_BOUNDED:  # no tumbling: round-off only
                assert difference <= 1e-9, (name, difference)
    if scenario_id == "escape":  # the plant discards the same step in both
        ec_stop, lc_stop = (float(engines._STOPPED_AT.search(r.message).group(1)) for r in (ec, lc))
        assert ec_stop == pytest.approx(lc_stop, abs=1e-9)


# -- the paper's claims -----------------------------------------------------------------

@pytest.mark.parametrize("engine", engines.ENGINES)
def test_the_tool_tip_converges_to_the_saddle_and_stays_near_it(runs, engine):
    m = metrics(runs, "tracking", engine).figures
    run = runs(engine, "tracking")
    # From y(0) = (0, 0, -1) the saddle starts at (0.5, 0, -1.2): |e(0)| = sqrt(0.29).
    assert m["initial_error"] == pytest.approx(math.sqrt(0.29), abs=2e-3)
    # After 10 s the error is the 3 % mass error's offset (m^ - m) g / k = 0.074 m along D plus
    # the ripple of the undamped internal mode (about 1 cm): within 0.1 m, a fifth of |e(0)|.
    assert m["max_error"] < 0.1
    assert abs(m["mean_vertical_error"] - m["predicted_vertical_offset"]) < 0.01
    assert m["max_horizontal_error"] < 0.02
    # ... and stays there: no growth from the third to the fourth quarter of the run.
    e = np.linalg.norm(run.vector("plant.y") - run.vector("trajectory.y_d"), axis=1)
    third, fourth = e[(run.time >= 10) & (run.time < 15)], e[run.time >= 15]
    assert fourth.max() <= 1.05 * third.max()


def test_with_d3_positive_the_escape_is_reported_well_before_1_s(runs):
    scenario = definition.scenario("escape")
    for engine in engines.ENGINES:
        run = runs(engine, "escape")
        assert run.status == "escape"
        assert run.last_time < 0.6  # Fig. 3: the escape comes within half a second
        assert "max_angular_rate" in run.message and "escape" in run.message
        # the result stops at the last good point: its last sample is that time, |w| near the limit
        assert run.time[-1] == pytest.approx(run.last_time, abs=1e-9)
        w = np.linalg.norm(run.vector("plant.w"), axis=1)
        limit = float(scenario.component("plant").values.get("max_angular_rate", 50.0))
        assert 0.6 * limit < w[-1] <= limit
    # The same system with d3 = -0.2 (the tracking run) does not escape in 20 s: Prop. 2.
    assert runs("libcosim", "tracking").status == "complete"


def test_with_d3_zero_the_tracker_refuses_with_the_prop_1_reason(runs):
    for engine in engines.ENGINES:
        run = runs(engine, "singular")
        assert run.status == "refused"
        assert "Prop. 1" in run.message and "d[3]" in run.message
        assert len(run.steps) == 0
    fmpy_run = runs("fmpy", "singular")
    assert any("fmi2ExitInitializationMode failed with status 3" in line for line in fmpy_run.log)


@pytest.mark.parametrize("scenario_id", ["screwdriver_w1", "screwdriver_w05"])
def test_in_the_screwdriver_run_x_moves_on_an_arc_of_radius_d3_around_the_tool_tip(runs, scenario_id):
    m = metrics(runs, scenario_id).figures
    assert m["expected_radius"] == pytest.approx(0.2)  # |d3|
    # x = y - R d with y held within a few mm (0.9 mm at w_n, 7.4 mm at w_n/2): the distance
    # of x from the work site in the (E, D) plane is |d3| to within the tip's excursion.
    assert abs(m["circle_radius"] - m["expected_radius"]) < 2e-3
    assert m["radius_deviation"] < m["max_tip_displacement_after"] + 1e-3
    # the arc is the commanded swing 2 theta_max = 60 deg (within 10 %), in the plane: x_N stays put
    assert m["x_arc_angle"] == pytest.approx(m["commanded_arc"], rel=0.1)
    assert m["out_of_plane_motion"] < 5e-3


@pytest.mark.parametrize("scenario_id", ["jack_w05", "jack_w1"])
def test_in_the_jack_run_x_moves_on_an_arc_of_radius_hypot_d1_d3(runs, scenario_id):
    m = metrics(runs, scenario_id).figures
    assert m["expected_radius"] == pytest.approx(math.hypot(0.3, 0.2))
    # the jack's tip moves more (11 mm at w_n/2, 22 mm at w_n): the radius holds to 1 cm on average
    assert abs(m["circle_radius"] - m["expected_radius"]) < 1e-2
    assert m["radius_deviation"] < m["max_tip_displacement_after"] + 1e-3
    assert m["x_arc_angle"] == pytest.approx(m["commanded_arc"], rel=0.1)  # 90 deg
    assert m["out_of_plane_motion"] < 1e-9  # a pure E-axis rotation: x_E is exactly 0


def test_in_the_screwdriver_run_the_contact_force_stays_small_after_the_transient(runs):
    m = metrics(runs, "screwdriver_w1").figures
    # The start transient peaks at about 10 N; after 1 s the force stays under 1 N (a tenth
    # of the vehicle's weight; measured 0.44 N) and the tip within 2 mm of the work site.
    assert m["max_force"] > 5.0
    assert m["max_force_after"] < 1.0
    assert m["max_tip_displacement_after"] < 2e-3


@pytest.mark.parametrize("engine", engines.ENGINES)
def test_halving_omega_enlarges_the_steady_contact_force_and_smooths_lambda(runs, engine):
    full = metrics(runs, "screwdriver_w1", engine).figures
    half = metrics(runs, "screwdriver_w05", engine).figures
    # Fig. 6: at w_n/2 theta_d no longer solves the second row of (17), so f_e grows
    # (measured 0.36 N -> 2.7 N RMS): at least twice. lambda's rate of change falls with the
    # frequency (measured 20 -> 5 N/s RMS): at most half.
    assert half["steady_force"] > 2 * full["steady_force"]
    assert half["lambda_roughness"] < 0.5 * full["lambda_roughness"]
    jack_full = metrics(runs, "jack_w1", engine).figures
    jack_half = metrics(runs, "jack_w05", engine).figures
    assert jack_half["lambda_roughness"] < 0.5 * jack_full["lambda_roughness"]  # 74 -> 14 N/s


@pytest.mark.parametrize("engine", engines.ENGINES)
def test_at_omega_n_the_jacks_commanded_lambda_dips_below_zero(runs, engine):
    # Sec. 4.2: at w = w_n the jack needs lambda < 0 at some points (measured -4.6 N), which
    # is why the paper runs it at w_n/2, where lambda stays positive (measured >= 4.1 N).
    assert metrics(runs, "jack_w1", engine).figures["min_lambda"] < -1.0
    assert metrics(runs, "jack_w05", engine).figures["min_lambda"] > 1.0


# -- the main job's outputs ---------------------------------------------------------------

def non_blank(png: Path) -> float:
    import matplotlib.image as mpimg

    image = mpimg.imread(png)[..., :3]
    return float(np.mean(np.any(image < 0.9, axis=-1)))  # share of pixels that are not white


def read_back(path: Path) -> tuple[list[str], np.ndarray]:
    """A CSV as the `csv` module reads it: the header and the values, every row checked to
    have the header's length."""
    import csv

    with path.open(newline="") as f:
        header, *rows = list(csv.reader(f))
    assert all(len(row) == len(header) for row in rows), path
    return header, np.array(rows, dtype=float).reshape(len(rows), len(header))


def test_the_main_job_writes_csvs_figures_and_the_summary(ssps, runs, tmp_path, capsys):
    """build-scripts/run_scenarios.py (libcosim only, to keep the suite short; the FMPy and
    Ecos cross-checks are the engine tests above)."""
    out = tmp_path / "out"
    assert main.main(["--out", str(out), "--ssp-dir", str(tmp_path / "ssp"), "--no-fmpy", "--no-ecos"]) == 0
    printed = capsys.readouterr().out
    assert "| `tracking` | Fig. 5 |" in printed  # it prints the table
    assert f"[ 1/{len(definition.SCENARIOS)}] libcosim" in printed  # and its progress
    for scenario in definition.SCENARIOS:
        path = out / f"{scenario.id}.csv"
        run = runs("libcosim", scenario.id)  # the same run: libcosim is deterministic
        names = ["time"] + list(run.data)
        # RFC 4180, as the csv module reads it: every FMI name whole (plant.R[1,1] is quoted)
        header, table = read_back(path)
        assert header == names and "plant.R[1,1]" in header and "plant.y[1]" in header
        assert table.shape == (len(run.steps), len(names))
        assert np.array_equal(table[:, 0], run.time)
        for i, name in enumerate(names[1:], start=1):
            assert np.array_equal(table[:, i], run.data[name].astype(float)), name  # every digit kept
        # numpy: loadtxt reads RFC 4180 quotes; genfromtxt does not (it splits "R[1,1]" at its
        # comma), so it is given the rows only.
        np_header = np.loadtxt(path, delimiter=",", quotechar='"', dtype=str, max_rows=1)
        assert list(np_header) == names
        if scenario.expected == "refused":
            assert len(path.read_text().splitlines()) == 1  # header only: nothing ran
            continue
        np_table = np.genfromtxt(path, delimiter=",", skip_header=1, ndmin=2)
        assert np_table.shape == table.shape and np.array_equal(np_table, table)
        assert np.array_equal(np.loadtxt(path, delimiter=",", quotechar='"', skiprows=1, ndmin=2), table)
        assert np.all(np.isfinite(table))
        if scenario.expected == "escape":
            assert table[-1, 0] < 0.6  # stops at the last good point
        else:
            assert table[-1, 0] == pytest.approx(scenario.stop_time)
    for name in ("fig3_escape.png", "fig5_tracking.png", "fig6_screwdriver.png", "fig7_jack.png", "rotors.png"):
        png = out / name
        assert png.stat().st_size > 30_000, name
        assert non_blank(png) > 0.03, name  # curves, axes and labels, not an empty canvas
    summary = (out / "summary.md").read_text()
    for scenario in definition.SCENARIOS:
        assert f"| `{scenario.id}` | {scenario.figure} |" in summary
    assert "**escape** at t = 0.4" in summary and "**refused** (Prop. 1)" in summary
    assert "Prop. 1, with d3 = 0" in summary  # the refusal's own words


def test_each_figure_shows_every_panel(runs, tmp_path):
    """The figure functions on their own: the panels the paper has (3, 6 and 6 axes + splits)."""
    import matplotlib.pyplot as plt

    made = [figures.fig5_tracking(runs("libcosim", "tracking"), tmp_path / "f5.png"),
            figures.fig3_escape(runs("libcosim", "escape"), tmp_path / "f3.png"),
            figures.fig_rotation([("w_n", runs("libcosim", "jack_w1")), ("w_n/2", runs("libcosim", "jack_w05"))],
                                 2, 7, "jack", tmp_path / "f7.png", math.hypot(0.3, 0.2))]
    for png in made:
        assert png.stat().st_size > 30_000
        assert non_blank(png) > 0.03
    assert plt.get_fignums() == []  # every figure closed


# -- motion commands (issue 21, docs/motion.md) ------------------------------------------

@pytest.mark.parametrize("engine", engines.ENGINES)
@pytest.mark.parametrize("scenario_id", [s.id for s in definition.MOTION_SCENARIOS + definition.MOTION_ROTOR_SCENARIOS])
def test_the_governor_keeps_lambda_at_or_above_lambda_min(runs, engine, scenario_id):
    # governor = 1, lambda_min = 0.5 N: the floor holds at every communication point, even
    # where the paper's law asks for -4.6 N (jack_w1) and through the rotors.
    assert runs(engine, scenario_id)["rotator.lambda"].min() >= definition.LAMBDA_MIN


@pytest.mark.parametrize("base", definition.ROTATION_IDS)
def test_the_smooth_start_removes_the_start_peak(runs, base):
    paper, smooth = metrics(runs, base).figures, metrics(runs, f"{base}_smooth").figures
    # (18)'s peak is its start (t < 0.1 s, theta_d' = theta_max w at rest); the envelope moves the
    # largest force out of it. Measured ratios 0.34 (screwdriver_w1), 0.66, 0.32, 0.43 (jack_w1,
    # whose governor costs a little force): under 0.7 each, 1/3 where docs/motion.md says reached.
    assert paper["max_force_time"] < 0.1
    assert smooth["max_force"] < 0.7 * paper["max_force"]
    if base in ("screwdriver_w1", "jack_w05"):
        assert smooth["max_force"] <= paper["max_force"] / 3 + 0.05
    # after the transient the swing is (18)'s: the same force, the same sweep
    assert smooth["swept_per_cycle"] == pytest.approx(smooth["commanded_sweep"], abs=math.radians(5))


def test_the_least_force_swing_lowers_jack_w1s_force_and_every_sweep_holds(runs):
    paper, least = metrics(runs, "jack_w1").figures, metrics(runs, "jack_w1_least_force").figures
    # With lambda >= 0.5 N the least-force swing stays near (18)'s after-transient force (measured
    # 15 N against 12 N: the bang-bang switch, docs/motion.md) and a third of its peak.
    assert least["max_force"] < 0.5 * paper["max_force"]
    for base in definition.ROTATION_IDS:
        f = metrics(runs, f"{base}_least_force").figures
        assert f["swept_per_cycle"] == pytest.approx(f["commanded_sweep"], abs=math.radians(5))


def test_through_the_rotors_the_motion_commands_stop_the_tumble(runs):
    # (18) through the quad X tumbles (sweeps > 300 deg per cycle, measured 308 and 1354); the smooth start
    # (screwdriver_w1) and the least-force swing with the governor (jack_w1) do not.
    for paper, command in (("screwdriver_w1_rotors", "screwdriver_w1_smooth_rotors"),
                           ("jack_w1_rotors", "jack_w1_least_force_rotors")):
        p, c = metrics(runs, paper).figures, metrics(runs, command).figures
        assert p["swept_per_cycle"] > math.radians(300)
        assert c["swept_per_cycle"] < 1.2 * c["commanded_sweep"]
        assert c["max_force_after"] < 0.5 * p["max_force_after"]


def test_the_summary_has_the_motion_table(runs, tmp_path):
    rows = [(s, runs("libcosim", s.id), metrics(runs, s.id), None) for s in definition.SCENARIOS
            if s.expected == "complete" and ("rotator" in {c.name for c in s.components})]
    from quadtool_scenarios import summary
    text = "\n".join(summary.motion_table(rows))
    for s in definition.MOTION_SCENARIOS + definition.MOTION_ROTOR_SCENARIOS:
        f = metrics(runs, s.id).figures
        assert f"| `{s.id}` |" in text
        assert f"{f['max_force_after']:.3f}" in text and f"{f['min_lambda']:.2f}" in text
