"""out/summary.md: the scenarios' figures of merit and the engine comparison."""

from __future__ import annotations

import math

import numpy as np

from .analysis import ROTATION_TRANSIENT, TRACKING_TRANSIENT, Metrics
from .definition import ROTATION_IDS, Scenario, base_id
from .engines import Run


def _range(r: tuple[float, float]) -> str:
    return f"[{r[0]:.2f}, {r[1]:.2f}]"


def _outcome(run: Run) -> str:
    if run.status == "complete":
        return f"complete, {run.last_time:g} s"
    if run.status == "escape":
        return f"**escape** at t = {run.last_time:.3f} s"
    if run.status == "refused":
        return "**refused** (Prop. 1)"
    return f"**{run.status}**"


def _short(message: str) -> str:
    """An FMU log line without the FMI function prefix."""
    for prefix in ("fmi2ExitInitializationMode: ", "fmi2GetReal: cannot compute the outputs: ", "fmi2DoStep: "):
        if message.startswith(prefix):
            return message[len(prefix):]
    return message


def scenario_table(rows: list[tuple[Scenario, Run, Metrics, Run | None]]) -> list[str]:
    lines = [
        "| scenario | paper | outcome (libcosim / FMPy) | tip error after transient, RMS / max [m] "
        "| contact force max / steady (RMS) [N] | λ range [N] | τ₁ / τ₂ / τ₃ range [N m] "
        "| x-circle radius [m] (expected) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for scenario, run, m, other in rows:
        fig = m.figures
        error = force = lam = tau = radius = "–"
        if "rms_error" in fig:
            error = f"{fig['rms_error']:.4f} / {fig['max_error']:.4f}"
        if "steady_force" in fig:
            force = (f"{fig['max_force']:.2f} (t = {fig['max_force_time']:.3f} s) / "
                     f"{fig['steady_force']:.3f}")
            radius = (f"{fig['circle_radius']:.4f} ± {fig['radius_deviation']:.4f} "
                      f"({fig['expected_radius']:.4f})")
        if "lambda" in m.ranges:
            lam = _range(m.ranges["lambda"])
            tau = " / ".join(_range(m.ranges[f"tau[{i}]"]) for i in (1, 2, 3))
        if "escape_time" in fig:
            error = f"escape; last good \\|w\\| = {fig['last_angular_rate']:.1f} rad/s"
        outcome = _outcome(run) + (f" / {_outcome(other)}" if other is not None else "")
        lines.append(f"| `{scenario.id}` | {scenario.figure} | {outcome} | {error} | {force} | {lam} | {tau} "
                     f"| {radius} |")
    return lines


def engine_table(pairs: list[tuple[Scenario, Run, Run]], other: str = "FMPy", command: bool = True) -> list[str]:
    """libcosim against `other`, per scenario: the plant's largest differences and, with
    `command`, the controller's command difference from step 3 on."""
    head = ("| scenario | steps compared | max \\|Δy\\| [m] | max \\|Δx\\| [m] | max \\|Δw\\| [rad/s] "
            + ("| max \\|Δλ\\| after step 2 [N] " if command else "") + f"| end (libcosim / {other}) |")
    lines = [head, "|---|---|---|---|---|" + ("---|" if command else "") + "---|"]
    for scenario, lc, fp in pairs:
        common, ia, ib = np.intersect1d(lc.steps, fp.steps, return_indices=True)
        if not len(common):
            lines.append(f"| `{scenario.id}` | 0 | – | – | – | " + ("– | " if command else "")
                         + f"{lc.status} / {fp.status} |")
            continue

        def worst(name):
            return float(np.max(np.linalg.norm(lc.vector(name)[ia] - fp.vector(name)[ib], axis=1)))

        cells = [f"`{scenario.id}`", str(len(common)), f"{worst('plant.y'):.2e}", f"{worst('plant.x'):.2e}",
                 f"{worst('plant.w'):.2e}"]
        if command:
            lam_name = "tracker.lambda" if "tracker.lambda" in lc.data else "rotator.lambda"
            late = common > 2
            dl = float(np.max(np.abs(lc[lam_name][ia][late] - fp[lam_name][ib][late]))) if late.any() else math.nan
            cells.append(f"{dl:.2e}")
        cells.append(f"{lc.last_time:g} s / {fp.last_time:g} s")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def rotor_table(rows) -> list[str]:
    """Each rotor scenario against its plain one (when both ran): what four real rotors cost."""
    plain = {s.id: m for s, r, m, o in rows}
    lines = ["| scenario | saturated (all / after the transient) | given up: yaw / roll-pitch / thrust "
             "| rotor thrust range [N] | last saturated [s] "
             "| tip error RMS [m] (plain) | contact force max after the transient [N] (plain) |",
             "|---|---|---|---|---|---|---|"]
    for scenario, run, m, other in rows:
        f = m.figures
        if "saturated_fraction" not in f:
            continue
        base = plain.get(base_id(scenario.id))
        reference = base.figures if base is not None else {}
        error = force = "–"
        if "rms_error" in f:
            error = f"{f['rms_error']:.4f} ({reference.get('rms_error', math.nan):.4f})"
        if "max_force_after" in f:
            force = f"{f['max_force_after']:.3f} ({reference.get('max_force_after', math.nan):.3f})"
        last = "–" if math.isnan(f["last_saturated"]) else f"{f['last_saturated']:.3f}"
        lines.append(f"| `{scenario.id}` | {100 * f['saturated_fraction']:.1f} % / "
                     f"{100 * f['saturated_fraction_after']:.1f} % | {100 * f['yaw_fraction']:.1f} / "
                     f"{100 * f['roll_pitch_fraction']:.1f} / {100 * f['thrust_fraction']:.1f} % "
                     f"| {f['min_rotor_thrust']:.2f} to "
                     f"{f['max_rotor_thrust']:.2f} | {last} | {error} | {force} |")
    return lines


def motion_table(rows) -> list[str]:
    """Each motion-command scenario (issue 21) against the paper's (18) in the same set-up:
    peak and after-transient |f_e|, least commanded lambda, tip error, swept angle per cycle."""
    by_id = {s.id: (s, r, m) for s, r, m, o in rows}
    lines = ["| scenario | command | actuators | outcome | peak \\|f_e\\| [N] (t) (vs (18)) "
             "| max \\|f_e\\| after the transient [N] (vs (18)) | min λ [N] | tip error after the transient [mm] "
             "| swept per cycle [°] (commanded) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for base in ROTATION_IDS:
        for suffix, command in (("", "(18)"), ("_smooth", "smooth start"), ("_least_force", "least force")):
            for rotors in ("", "_rotors"):
                entry = by_id.get(base + suffix + rotors)
                reference = by_id.get(base + rotors)
                if entry is None or reference is None:
                    continue
                scenario, run, m = entry
                f, f18 = m.figures, reference[2].figures
                if "max_force" not in f:
                    lines.append(f"| `{scenario.id}` | {command} | {'quad X' if rotors else 'ideal'} | {_outcome(run)} "
                                 "| – | – | – | – | – |")
                    continue
                ratio = "" if not suffix else f" ({f['max_force'] / f18['max_force']:.2f}×)"
                ratio_after = "" if not suffix else f" ({f['max_force_after'] / f18['max_force_after']:.2f}×)"
                lines.append(
                    f"| `{scenario.id}` | {command} | {'quad X' if rotors else 'ideal'} | {_outcome(run)} "
                    f"| {f['max_force']:.2f} ({f['max_force_time']:.3f} s){ratio} | {f['max_force_after']:.3f}{ratio_after} "
                    f"| {f['min_lambda']:.2f} | {f['max_tip_displacement_after'] * 1e3:.1f} "
                    f"| {np.degrees(f['swept_per_cycle']):.1f} ({np.degrees(f['commanded_sweep']):.0f}) |")
    return lines


def render(rows, pairs, step_size: float, ecos_pairs=()) -> str:
    out = [
        "# The paper's scenarios: summary",
        "",
        "Written by `build-scripts/run_scenarios.py` (the main job). Every scenario is an SSP 1.0 file "
        "(`dist/ssp/<scenario>.ssp`) run unchanged in libcosim (figures, CSVs, the figures of merit "
        "below) and in FMPy's `simulate_ssp` (cross-check); communication step "
        f"{step_size * 1e3:g} ms. After the transient: t ≥ {TRACKING_TRANSIENT:g} s for tracking, "
        f"t ≥ {ROTATION_TRANSIENT:g} s for the rotations. Tip error: \\|y − y_d\\|. Steady contact force: "
        "RMS of \\|f_e\\| after the transient. x-circle radius: mean distance of x from the work site in the "
        "rotation plane after the transient ± its largest deviation from the expected radius (\\|d3\\| about N, "
        "√(d1² + d3²) about E).",
        "",
    ]
    out += scenario_table(rows)
    out.append("")
    for scenario, run, m, other in rows:
        if run.status == "escape":
            out.append(f"- **{scenario.id}** ({scenario.figure}): the plant returned fmi2Discard; libcosim stopped "
                       f"at the last good point t = {run.last_time:.3f} s"
                       + (f" (FMPy: {other.last_time:.3f} s)" if other is not None else "")
                       + f". Cause, as the plant logs it: “{_short(run.message)}”")
        elif run.status == "refused":
            message = other.message if other is not None and other.status == "refused" else run.message
            out.append(f"- **{scenario.id}** ({scenario.figure}): the tracker refused to initialize "
                       f"(fmi2Error). Its log line: “{_short(message)}”")
        elif run.status != "complete":
            out.append(f"- **{scenario.id}**: {run.status}: {run.message}")
    tracking = next((m for s, r, m, o in rows if "rms_error" in m.figures), None)
    if tracking is not None:
        f = tracking.figures
        out.append(f"- **tracking**: from an initial error of {f['initial_error']:.3f} m the tip settles within "
                   f"{f['max_error']:.3f} m of the saddle; the residual is mostly vertical (mean e₃ = "
                   f"{f['mean_vertical_error']:.4f} m, the 3 % mass error predicts −(m̂ − m) g / k = "
                   f"{f['predicted_vertical_offset']:.4f} m), horizontal error ≤ {f['max_horizontal_error']:.4f} m.")
    for scenario, run, m, other in rows:
        f = m.figures
        if "lambda_roughness" in f:
            out.append(f"- **{scenario.id}**: max \\|f_e\\| after the transient {f['max_force_after']:.3f} N, tip within "
                       f"{f['max_tip_displacement_after'] * 1e3:.2f} mm of the work site, λ roughness "
                       f"(RMS dλ/dt) {f['lambda_roughness']:.1f} N/s, min λ {f['min_lambda']:.2f} N, arc "
                       f"θ swing {np.degrees(f['arc_angle']):.1f}° (commanded {np.degrees(f['commanded_arc']):.0f}°), x swings "
                       f"{np.degrees(f['x_arc_angle']):.1f}° about the work site.")
    if any("saturated_fraction" in m.figures for s, r, m, o in rows):
        out += [
            "",
            "## Through four rotors",
            "",
            "The `_rotors` scenarios put the RotorMixer (X layout, l = 0.2 m, c_τ = 0.016 m, 0 ≤ f_i ≤ 6 N, "
            "T_m = 20 ms) between the controller and the plant. Saturated: the fraction of communication "
            "points at which the allocation gave part of the command up (yaw, then roll/pitch, then thrust). "
            "In brackets: the plain scenario (docs/rotors.md). The vehicle scenarios (`_hexa_x`, "
            "`_tilted_hexa_35`) put the rotors of RotorS's Firefly hexarotor, untilted or tilted, in their place, "
            "with bounded weighted least-squares allocation (docs/vehicles.md).",
            "",
        ]
        out += rotor_table(rows)
    if any(s.id.endswith(("_smooth", "_least_force")) for s, r, m, o in rows):
        out += [
            "",
            "## Motion commands against (18)",
            "",
            "The ToolRotator's `reference` modes (docs/motion.md) in the four rotation scenarios, each with the "
            "governor on (λ ≥ 0.5 N) and a 1 s start envelope, against the paper's (18) in the same set-up "
            "(ideal actuators, or the quad X RotorMixer). In brackets: the ratio to (18)'s figure. Swept per "
            "cycle: the measured angle's total variation per period after the transient (4 θmax for the full "
            "swing; more when the vehicle tumbles).",
            "",
        ]
        out += motion_table(rows)
    if pairs:
        out += [
            "",
            "## libcosim against FMPy",
            "",
            "Both engines run the same Jacobi exchange (each FMU steps with the others' outputs of the previous "
            "communication point). They differ in the start: libcosim propagates the initial outputs before the "
            "first step; FMPy starts every connection at 0, so in its first step every FMU sees zero inputs (the "
            "plant λ = 0, τ = 0) and in its second the controllers' commands are still the ones computed from "
            "those zeros (the tracker's λ = 0, τ = 0; the rotator's law at R = 0). That O(h) start-up kick is "
            "the whole difference (docs/scenarios.md; the tests pin each engine to a reference master bit for "
            "bit and show the difference halves with h). Δλ: largest command difference from step 3 on.",
            "",
        ]
        out += engine_table(pairs)
    if ecos_pairs:
        out += [
            "",
            "## libcosim against Ecos",
            "",
            "Ecos runs the same SSP files with their one ParameterSet name. It propagates the initial outputs "
            "and steps the same Jacobi exchange as libcosim; only its clock differs (t += h in double where "
            "libcosim counts integer nanoseconds), a round-off difference. Ecos ignores every FMI status: the "
            "runner reads the plant's `diverged` output (the escape) and Ecos's log (the refusal) itself "
            "(docs/importers.md). It records a controller's command after setting the next inputs, so "
            "commands are not compared here.",
            "",
        ]
        out += engine_table(list(ecos_pairs), "Ecos", command=False)
    out.append("")
    return "\n".join(out)
