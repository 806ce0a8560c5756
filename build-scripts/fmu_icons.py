"""Draws each FMU's icon and writes its FMI 3.0 terminals, from the FMU's own
modelDescription (its inputs and outputs): `build-scripts/build-fmus.sh` runs it before
packaging, so the icons always show the current interface.

    fmu_icons.py <modelDescription/fmi3 dir> <out dir>

writes `<out>/<Id>/icon.png` (the FMI 2.0 `model.png` and the FMI 3.0
`terminalsAndIcons/icon.png`) and `<out>/<Id>/terminalsAndIcons.xml`.

Each icon is the block a GUI tool shows: inputs on the left, outputs on the right (the
signals that make up a terminal are drawn as one port), and in the middle a drawing of what
the model is: the vehicle with its tool for the plant, the tool tip on its desired path for
the tracker, the tool's rotation for the rotator, the saddle path for the trajectory, the
spring-damper wall for the worksite, the four rotors for the mixer.
"""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import patches  # noqa: E402
import numpy as np  # noqa: E402

# Terminals: signals a tool can connect at once. name -> (members, description). A terminal
# is declared for an FMU whose inputs (or outputs) hold every member. The member names are
# the plant's variable names, so terminals of the same name on two FMUs match member by
# member ("bus" matching rule); the mixer's commanded wrench maps them onto lambda_d, tau_d.
TERMINALS = {
    "rotational_state": (("R", "w"), "Attitude R (row-major) and body angular velocity w"),
    "tool_tip": (("y", "y_dot"), "Tool-tip position y and velocity y_dot, in {O}"),
    "wrench": (("lambda", "tau"), "Thrust lambda and torque tau, in {B}"),
    "contact": (("f_e", "tau_e"), "Worksite force f_e on the tool tip and torque tau_e, in {O}"),
    "desired_tool_tip": (("y_d", "y_d_dot", "y_d_ddot"),
                         "Desired tool-tip position, velocity and acceleration, in {O}"),
}
# Terminals whose members carry a suffix on one FMU: (FMU, terminal name, suffix).
RENAMED = {("RotorMixer", "wrench_command"): ("wrench", "_d")}

SYMBOL = {"lambda": r"\lambda", "tau": r"\tau", "tau_e": r"\tau_e", "lambda_d": r"\lambda_d",
          "tau_d": r"\tau_d", "y_dot": r"\dot y", "y_d_dot": r"\dot y_d", "y_d_ddot": r"\ddot y_d",
          "w_dot_d": r"\dot w_d", "theta": r"\theta", "theta_d": r"\theta_d", "f_rotor": r"f_i",
          "give_up": r"\mathrm{give\_up}", "saturated": r"\mathrm{sat}", "diverged": r"\mathrm{div}"}


def symbol(name: str) -> str:
    return "$" + SYMBOL.get(name, name.replace("_", r"\_") if len(name) > 3 else name) + "$"


def ports(md: Path):
    """The FMU's inputs and outputs (names, FMI 3.0 order)."""
    root = ET.parse(md).getroot()
    inputs, outputs = [], []
    for v in root.find("ModelVariables"):
        causality = v.get("causality")
        if causality == "input":
            inputs.append(v.get("name"))
        elif causality == "output":
            outputs.append(v.get("name"))
    return root.get("modelName"), inputs, outputs


def terminals(model: str, inputs, outputs):
    """(terminal name, causality, [(member, variable)], description) of the FMU."""
    found = []
    for side, names in (("input", inputs), ("output", outputs)):
        for name, (members, description) in TERMINALS.items():
            if all(m in names for m in members):
                found.append((name, side, [(m, m) for m in members], description))
        for (fmu, name), (base, suffix) in RENAMED.items():
            members, description = TERMINALS[base]
            if fmu == model and all(m + suffix in names for m in members):
                found.append((name, side, [(m, m + suffix) for m in members],
                              "Commanded " + description[0].lower() + description[1:]))
    return found


def grouped(names, found, side):
    """The port labels of one side: a terminal's members as one port, the rest alone."""
    labels, used = [], set()
    for name, s, members, _ in found:
        if s == side:
            labels.append(", ".join(symbol(v) for _, v in members))
            used.update(v for _, v in members)
    labels += [symbol(n) for n in names if n not in used]
    return labels


# -- the drawings in the middle of the block, in the box [-1, 1]^2 -----------------------

def draw_plant(ax):
    # The vehicle seen from the side: body, two arms with rotors, the tool rod to its tip.
    ax.add_patch(patches.FancyBboxPatch((-0.32, 0.05), 0.64, 0.22, boxstyle="round,pad=0.03",
                                        fc="#4a6fa5", ec="black", lw=1))
    for x in (-0.75, 0.75):
        ax.plot([0, x], [0.2, 0.35], color="black", lw=2)
        ax.add_patch(patches.Ellipse((x, 0.42), 0.55, 0.1, fc="#cfd8e3", ec="black", lw=1))
        ax.plot([x, x], [0.35, 0.42], color="black", lw=1.5)
    ax.plot([0.1, 0.75], [0.05, -0.6], color="#8b5a2b", lw=3.5, solid_capstyle="round")
    ax.plot([0.75], [-0.6], "o", color="#c0392b", ms=5)
    ax.text(0.8, -0.75, "$y$", fontsize=9, ha="left", va="top")
    ax.annotate("", xy=(0, -0.55), xytext=(0, 0.05),
                arrowprops=dict(arrowstyle="<-", color="#2e7d32", lw=1.2))
    ax.text(-0.07, -0.35, r"$\lambda$", fontsize=9, ha="right", color="#2e7d32")


def draw_tracker(ax):
    # The tool tip y following its desired path y_d; e = y - y_d.
    t = np.linspace(-0.75, 0.75, 100)
    ax.plot(t, 0.35 * np.sin(2.5 * t), color="#555555", lw=1.5, ls="--")
    ax.plot([0.3], [0.35 * np.sin(0.75)], "o", color="#555555", ms=4)
    ax.plot([0.42], [0.05], "o", color="#c0392b", ms=5)
    ax.annotate("", xy=(0.31, 0.21), xytext=(0.42, 0.05),
                arrowprops=dict(arrowstyle="->", color="#c0392b", lw=1.2))
    ax.text(0.5, -0.05, "$e$", fontsize=9, color="#c0392b", va="top")
    ax.text(0, -0.8, r"$y \to y_d$", fontsize=10, ha="center")


def draw_rotator(ax):
    # The tool rotating about a body axis: theta follows theta_d.
    ax.plot([-0.6, 0.6], [0, 0], color="#8b5a2b", lw=3.5, solid_capstyle="round")
    ax.add_patch(patches.Arc((0, 0), 0.9, 0.9, theta1=20, theta2=300, color="#2e7d32", lw=1.5))
    ax.annotate("", xy=(0.42, 0.16), xytext=(0.44, 0.05),
                arrowprops=dict(arrowstyle="->", color="#2e7d32", lw=1.5))
    ax.text(0, -0.75, r"$\theta \to \theta_d$", fontsize=10, ha="center")


def draw_trajectory(ax):
    # The saddle: a closed path on a saddle surface, seen obliquely.
    s = np.linspace(0, 2 * np.pi, 200)
    x, y = np.cos(s), np.sin(s)
    z = 0.35 * (x ** 2 - y ** 2)
    ax.plot(0.6 * x + 0.2 * y, 0.3 * y + 0.6 * z - 0.05, color="#4a6fa5", lw=1.8)
    ax.plot([0.6], [0.16], "o", color="#c0392b", ms=5)
    ax.text(0, -0.75, "$y_d(t)$", fontsize=10, ha="center")


def draw_worksite(ax):
    # The wall with the spring and damper acting on the tool tip.
    ax.add_patch(patches.Rectangle((0.55, -0.8), 0.12, 1.6, fc="#bbbbbb", ec="black", lw=1))
    for k in np.linspace(-0.75, 0.7, 7):
        ax.plot([0.67, 0.8], [k, k + 0.12], color="black", lw=0.8)
    zig = np.array([-0.35, -0.25, -0.15, -0.05, 0.05, 0.15, 0.25, 0.35])
    ax.plot(np.r_[-0.6, zig, 0.55], np.r_[0.3, 0.3 + 0.1 * (-1) ** np.arange(len(zig)), 0.3],
            color="black", lw=1)
    ax.plot([-0.6, -0.05], [-0.3, -0.3], color="black", lw=1)
    ax.add_patch(patches.Rectangle((-0.05, -0.42), 0.3, 0.24, fc="none", ec="black", lw=1))
    ax.plot([0.05, 0.55], [-0.3, -0.3], color="black", lw=1)
    ax.plot([-0.6, -0.6], [-0.4, 0.4], color="black", lw=1)
    ax.plot([-0.68], [0], "o", color="#c0392b", ms=5)
    ax.text(-0.1, 0.5, "$K$", fontsize=9, ha="center")
    ax.text(0.1, -0.55, "$B$", fontsize=9, ha="center", va="top")


def draw_mixer(ax):
    # Four rotors in the X layout seen from above (N up, E right): rotor i at psi_i from N.
    for i, angle in enumerate((45, 135, 225, 315)):
        east, north = 0.55 * np.sin(np.radians(angle)), 0.55 * np.cos(np.radians(angle))
        ax.plot([0, east], [0, north], color="black", lw=2)
        ax.add_patch(patches.Circle((east, north), 0.25, fc="#cfd8e3", ec="black", lw=1))
        ax.text(east, north, f"{i + 1}", fontsize=8, ha="center", va="center")
    ax.add_patch(patches.Circle((0, 0), 0.12, fc="#4a6fa5", ec="black", lw=1))
    ax.annotate("", xy=(0, 0.95), xytext=(0, 0.6), arrowprops=dict(arrowstyle="->", lw=1))
    ax.text(0.08, 0.9, "N", fontsize=7)


DRAWINGS = {"QuadrotorTool": draw_plant, "ToolTipTracker": draw_tracker, "ToolRotator": draw_rotator,
            "ToolTipTrajectory": draw_trajectory, "Worksite": draw_worksite, "RotorMixer": draw_mixer}


def draw_icon(model: str, inputs, outputs, found, path: Path) -> None:
    fig = plt.figure(figsize=(2.56, 2.56), dpi=100)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.axis("off")
    ax.add_patch(patches.FancyBboxPatch((-1.1, -1.1), 2.2, 2.2, boxstyle="round,pad=0.04",
                                        fc="white", ec="#333333", lw=1.5))
    ax.text(0, 0.98, model, fontsize=10, ha="center", va="center", weight="bold")
    inner = fig.add_axes((0.33, 0.28, 0.34, 0.38))
    inner.set_xlim(-1, 1)
    inner.set_ylim(-1, 1)
    inner.axis("off")
    DRAWINGS[model](inner)
    for side, names, x, align in (("input", inputs, -1.1, "left"), ("output", outputs, 1.1, "right")):
        labels = grouped(names, found, side)
        if not labels:
            continue
        ys = np.linspace(0.72, -0.95, len(labels)) if len(labels) > 1 else [-0.1]
        for label, y in zip(labels, ys):
            ax.plot([x], [y], marker=">", color="#2e7d32" if side == "input" else "#1565c0", ms=6)
            ax.text(x + (0.09 if side == "input" else -0.09), y, label, fontsize=8,
                    ha=align, va="center")
    fig.savefig(path, dpi=100, metadata={"Software": None})
    plt.close(fig)


def terminals_xml(found) -> str:
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<fmiTerminalsAndIcons fmiVersion="3.0">',
             "  <GraphicalRepresentation>",
             '    <CoordinateSystem x1="-100" y1="-100" x2="100" y2="100" suggestedScalingFactorTo_mm="0.1"/>',
             '    <Icon x1="-100" y1="-100" x2="100" y2="100"/>',
             "  </GraphicalRepresentation>"]
    if found:
        lines.append("  <Terminals>")
        for name, side, members, description in found:
            lines.append(f'    <Terminal name="{name}" matchingRule="bus" description="{description} ({side}s)">')
            for member, variable in members:
                lines.append(f'      <TerminalMemberVariable variableName="{variable}" memberName="{member}" '
                             'variableKind="signal"/>')
            lines.append("    </Terminal>")
        lines.append("  </Terminals>")
    lines.append("</fmiTerminalsAndIcons>")
    return "\n".join(lines) + "\n"


def main(argv) -> int:
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    source, out = Path(argv[0]), Path(argv[1])
    descriptions = sorted(source.glob("*.xml"))
    if not descriptions:
        print(f"fmu_icons.py: no modelDescription in {source}: run fmu-build first", file=sys.stderr)
        return 1
    for md in descriptions:
        model, inputs, outputs = ports(md)
        if model not in DRAWINGS:
            print(f"fmu_icons.py: no drawing for {model}: add one to DRAWINGS", file=sys.stderr)
            return 1
        found = terminals(model, inputs, outputs)
        target = out / model
        target.mkdir(parents=True, exist_ok=True)
        draw_icon(model, inputs, outputs, found, target / "icon.png")
        (target / "terminalsAndIcons.xml").write_text(terminals_xml(found), encoding="utf-8")
        print(f"icon and {len(found)} terminals: {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
