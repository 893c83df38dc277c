#!/usr/bin/env python3
"""The whole loop in Python (Baleia, Santana and Barata, Fig. 3 and section II.G): one agent drives a simulated robot
through a series of encounters. The antenna driver, the base and the camera are Python classes (here over the bound
simulator; on a robot, over its servos, wheels and depth camera); the agent and the mission runner are the C++ ones.
Each mission assesses the object ahead, probes when memory is not trusted, drives up to it, traverses it behind the
gist gate, verifies by touch when the gate opens, and relabels the object when the base gets stuck.

    python3 simulated_robot.py [--out DIR] [--seed N]   # draws the missions into DIR when matplotlib is installed

The default seed gives the missions the Python tests compare with the C++ loop (golden "missions").
"""
import argparse
import itertools
import os

import feeler
from feeler import sim

# The encounters in order: (object, backdrop). The later ones meet a memory the earlier ones filled.
ENCOUNTERS = [
    (sim.ObjectKind.ShrubPatch, sim.Backdrop.Open),
    (sim.ObjectKind.Rock, sim.Backdrop.Open),
    (sim.ObjectKind.ShrubPatch, sim.Backdrop.Wall),
    (sim.ObjectKind.FlimsyCanes, sim.Backdrop.Open),
    (sim.ObjectKind.ShrubPatch, sim.Backdrop.Open),
]
DEFAULT_SEEDS = [1, 3, 3, 2, 2]  # per encounter, as the golden program runs them
RHO = 0.03  # the gist gate opens beyond it (paper III.D; feeler.GistGate's default)


class Antenna:
    """The antenna driver: move_to(JointTarget) -> feeler.MoveResult, synchronous. This one forwards to the
    simulated antenna and counts the moves; a real one commands the servos and reads the contact switch."""

    def __init__(self, simulated):
        self.simulated, self.moves = simulated, 0

    def move_to(self, target):
        self.moves += 1
        return self.simulated.move_to(target)


class Base:
    """The base: drive(distance_m) -> (commanded_m, measured_m) or feeler.BaseMotion, and stop(). The measured
    progress must come from something other than the wheels (they keep turning in a bush)."""

    def __init__(self, simulated):
        self.simulated = simulated

    def drive(self, distance_m):
        return self.simulated.drive(distance_m)

    def stop(self):
        self.simulated.stop()


class Camera:
    """The frame source: capture() -> float32 (N, 3) depth points in the camera frame (x right, y down)."""

    def __init__(self, simulated):
        self.simulated = simulated

    def capture(self):
        return self.simulated.capture()


def step_clock():
    """Seconds for the runner: one per reading, so a run repeats exactly (the agent's exploration draw uses it)."""
    t = itertools.count(1)
    return lambda: float(next(t))


def run(seeds):
    camera = sim.DepthCamera(width_px=320, height_px=240, fx_px=262.5, fy_px=262.5, cx_px=159.5, cy_px=119.5)
    agent = feeler.Agent(sim.agent_settings(), planner=sim.haptic_planner())
    runner = feeler.MissionRunner(feeler.MissionSettings(goal_m=2.0), clock=step_clock())
    missions = []
    for (kind, backdrop), seed in zip(ENCOUNTERS, seeds):
        scene = sim.make_scene(kind, seed, backdrop)
        rig = sim.MissionRig(scene, camera, seed)
        report = runner.run(agent, Base(rig.base), Camera(rig.camera), Antenna(rig.antenna))
        name = sim.kind_name(kind) + (" before a wall" if backdrop == sim.Backdrop.Wall else "")
        print(
            "%-26s %-11s %2d steps, %d assessments, %2d antenna moves, %.2f m: %s"
            % (
                name,
                feeler.outcome_name(report.outcome),
                report.steps,
                report.assessments,
                report.probe_moves,
                report.measured_m,
                report.reason,
            )
        )
        for e in report.trace:
            if e.kind in (feeler.MissionEventKind.Assess, feeler.MissionEventKind.Reassess):
                print("    at %.2f m: %s" % (e.measured_m, e.reason))
        missions.append((name, report))
    print("the memory holds %d records" % agent.memory_size)
    return missions


def draw(out_dir, missions):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: nothing drawn (apt-get install python3-matplotlib to see the missions)")
        return
    os.makedirs(out_dir, exist_ok=True)
    fig, axes = plt.subplots(len(missions), 1, figsize=(8, 2.2 * len(missions)), sharex=True)
    colours = {feeler.Label.Traversable: "tab:green", feeler.Label.NotTraversable: "tab:red"}
    for ax, (name, report) in zip(axes, missions):
        steps = [e for e in report.trace if e.kind == feeler.MissionEventKind.Step]
        ax.plot([e.measured_m for e in steps], [e.traverse.difference for e in steps], color="tab:blue", lw=1)
        ax.axhline(RHO, color="black", ls="--", lw=0.8)
        for e in report.trace:
            if e.kind in (feeler.MissionEventKind.Assess, feeler.MissionEventKind.Reassess):
                marker = "o" if e.action == feeler.Action.Probed else "s"
                ax.scatter([e.measured_m], [0], color=colours.get(e.label, "grey"), marker=marker, zorder=3)
            elif e.kind == feeler.MissionEventKind.Stuck:
                ax.scatter([e.measured_m], [0], color="black", marker="x", s=60, zorder=3)
        ax.set_title("%s: %s" % (name, feeler.outcome_name(report.outcome)), fontsize=9)
        ax.set_ylabel("|gist - ref|")
    axes[-1].set_xlabel("measured progress (m); dots: probed, squares: from memory (green traversable, red not); "
                        "x: stuck", fontsize=8)
    fig.tight_layout()
    path = os.path.join(out_dir, "missions.png")
    fig.savefig(path, dpi=100)
    print("drew " + path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="simulated_robot_out", help="where the figure goes")
    parser.add_argument("--seed", type=int, default=None, help="one seed for every encounter (default: the golden's)")
    args = parser.parse_args()
    seeds = DEFAULT_SEEDS if args.seed is None else [args.seed] * len(ENCOUNTERS)
    draw(args.out, run(seeds))


if __name__ == "__main__":
    main()
