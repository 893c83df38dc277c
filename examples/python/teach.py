#!/usr/bin/env python3
"""The method end to end, in Python: a simulated encounter becomes a depth frame, the frame an object, the object a
descriptor the memory recalls; an unsure recall makes a haptic plan, the probe's outcome labels the object, and the
gist gate watches the scene while the robot drives on (Baleia, Santana and Barata, sections II.C-II.G).

    python3 teach.py [--out DIR]    # draws the descriptor grid and the plan into DIR when matplotlib is installed
"""
import argparse
import os
import sys

import numpy as np

import feeler
from feeler import sim

GROUND_Y_M = sim.CAMERA_HEIGHT_M  # the simulated camera is 0.3 m above flat ground (y down)


def step(title):
    print("\n== " + title)


def object_points(camera, voxels, reach, scene, seed, pose=None):
    """Frame -> finite points in the antenna's reach above the ground -> 1 cm voxel centroids (paper II.C)."""
    frame = camera.render(scene, seed, pose)
    kept = voxels.downsample(frame, reach)
    return frame, kept


def to_ground(points_C):
    """Descriptors take the levelled ground frame: camera axes, ground at y = 0."""
    out = points_C.copy()
    out[:, 1] -= np.float32(GROUND_Y_M)
    return out


def to_antenna(points_C):
    points_A, _ = feeler.transform(points_C, sim.T_antenna_camera().astype(np.float32))
    return points_A


def draw(out_dir, grid, descriptor, obj_A, plan):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: nothing drawn (apt-get install python3-matplotlib to see the figures)")
        return
    os.makedirs(out_dir, exist_ok=True)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    left.imshow(grid.bins, cmap="viridis")
    left.set_title("line histogram: points per bin (16 x 14)")
    left.set_xlabel("column (x)")
    left.set_ylabel("line (y, top first)")
    lines = grid.bins.shape[0]
    for m, name in enumerate(["N", "W", "P", "rho"]):
        right.plot(descriptor[m * lines : (m + 1) * lines], range(lines), marker="o", label=name)
    right.invert_yaxis()
    right.set_title("per-line metrics")
    right.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "descriptor_grid.png"), dpi=100)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 5))
    ax.scatter(obj_A[:, 0], -obj_A[:, 1], s=2, c="0.6", label="object (antenna frame)")
    if len(plan.targets):
        p = plan.positions_A
        ax.plot(p[:, 0], -p[:, 1], "-o", color="tab:red", label="probe targets, in order")
        for i, (x, y) in enumerate(zip(p[:, 0], -p[:, 1])):
            ax.annotate(str(i), (x, y), textcoords="offset points", xytext=(4, 4))
    ax.set_xlabel("x right (m)")
    ax.set_ylabel("height above the joint (m)")
    ax.set_title("haptic plan at confidence %.2f" % plan.confidence)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "probe_plan.png"), dpi=100)
    plt.close(fig)
    print("figures written to " + out_dir + ": descriptor_grid.png, probe_plan.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="teach_figures", help="directory for the PNG figures")
    args = parser.parse_args()

    camera = sim.DepthCamera()
    voxels = feeler.VoxelGrid(0.01)  # paper II.C: 1 cm
    # What the antenna can touch: 1 m around its joint (5 cm right of, 10 cm below the camera), above the ground.
    reach = feeler.ReachAboveGround(feeler.Sphere((0.05, 0.1, 0.0), 1.0), feeler.GroundPlane.level(GROUND_Y_M), 0.02)
    descriptor = feeler.RecommendedDescriptor()
    planner = sim.haptic_planner()

    step("1. A simulated encounter and its depth frame (paper III)")
    scene = sim.make_scene(sim.ObjectKind.Shrub, 7)
    frame, kept = object_points(camera, voxels, reach, scene, 7)
    finite = np.isfinite(frame).all(axis=1).sum()
    print("a %s ahead; the %d x %d frame has %d valid pixels of %d" % (
        sim.kind_name(scene.object.kind), camera.width_px, camera.height_px, finite, len(frame)))

    step("2. Crop to the antenna's reach and voxelise at 1 cm (II.C)")
    c = kept.counts
    print("kept %d points (%d outside the reach, %d invalid) -> %d voxels" % (
        c.kept, c.outside, c.non_finite, len(kept.centroids)))

    step("3. Describe the object (II.C)")
    obj_ground = to_ground(kept.centroids)
    grid = feeler.LineHistogram().compute(obj_ground)
    values = descriptor.describe(obj_ground)
    print("the paper's line histogram: %d values from a %d x %d grid of %d points" % (
        len(grid.descriptor), grid.bins.shape[1], grid.bins.shape[0], grid.counts.used))
    print("the recommended descriptor (%s): %d values, e.g. the first eight %s" % (
        descriptor.layout.name, len(values), np.array2string(values[:8], precision=2)))

    step("4. Learn by probing: a few encounters, each labelled by the antenna (II.D-F)")
    memory = feeler.Memory(descriptor.layout)
    for kind in [sim.ObjectKind.Shrub, sim.ObjectKind.Rock, sim.ObjectKind.SmallShrub, sim.ObjectKind.Wall,
                 sim.ObjectKind.BigPlant, sim.ObjectKind.HorizontalLogs]:
        for seed in (1, 2):
            s = sim.make_scene(kind, seed)
            _, k = object_points(camera, voxels, reach, s, seed)
            probe = sim.probe(s, planner.plan(to_antenna(k.centroids), 0.0))
            if not probe.labelled():
                print("  %-16s seed %d: %s, not learnt" % (sim.kind_name(kind), seed, probe.outcome.name))
                continue
            memory.add(descriptor.describe(to_ground(k.centroids)), probe.label, float(len(memory)))
            print("  %-16s seed %d: the probe says %s" % (sim.kind_name(kind), seed, probe.label.name))
    print("the memory holds %d records (%d traversable)" % (len(memory), memory.count(feeler.Label.Traversable)))

    step("5. Recall the new object (II.D)")
    recall = memory.recall(values)
    print("recalled %s with confidence %.2f (novelty %.2f spreads) from neighbours %s" % (
        recall.label.name, recall.confidence, recall.novelty, list(recall.neighbor_ids)))

    step("6. Plan where to touch it, fewer probes the surer the memory (II.E-F)")
    obj_A = to_antenna(kept.centroids)
    plan = planner.plan(obj_A, recall.confidence)
    print("cutoff %.2f: %d targets, %d points cut (%d below the cutoff, %d too close)" % (
        plan.cutoff, len(plan.targets), len(plan.cut), plan.cut_count(feeler.CutReason.BelowCutoff),
        plan.cut_count(feeler.CutReason.TooClose)))
    for i, t in enumerate(plan.targets[:5]):
        print("  target %d: score %.2f (C_h %.2f, C_d %.2f, C_rho %.2f), pan %5.1f deg, tilt %5.1f deg, ext %.2f m" % (
            i, t.score, t.height_score, t.centroid_score, t.density_score, np.degrees(t.joints.pan_rad),
            np.degrees(t.joints.tilt_rad), t.joints.extension_m))

    step("7. Probe, and learn the outcome (II.F)")
    probe = sim.probe(scene, plan)
    truth = feeler.Label.Traversable if scene.object.traversable else feeler.Label.NotTraversable
    print("probe: %s after %d moves; the ground truth is %s" % (probe.outcome.name, len(probe.trace), truth.name))
    if probe.labelled():
        memory.add(values, probe.label, float(len(memory)))

    step("8. Drive on, watching the scene's gist (II.G: gate at |gist - reference| > 0.03)")
    meter, gate = feeler.GistMeter(), feeler.GistGate(rho=0.03)
    gate.start(meter.measure(frame), 0.0)
    print("reference gist %.4f: voxels / points of the whole frame" % gate.reference)
    pose = scene.T_world_camera.copy()
    for t in range(1, 5):
        pose[2, 3] += 0.05  # 5 cm forward, into the shrub
        g = meter.measure(camera.render(scene, 7 + t, pose))
        opened = gate.update(g, float(t))
        print("  t=%d s: gist %.4f, difference %.4f, gate %s" % (
            t, g.value, abs(g.value - gate.reference), "OPEN" if opened else "closed"))
        if opened:  # the agent looks again at what is ahead, then watches from the new view
            print("         the view changed: reassess, and restart the gate from this frame")
            gate.start(g, float(t))
    wall = sim.make_scene(sim.ObjectKind.Wall, 3)  # something else suddenly fills the view
    g = meter.measure(camera.render(wall, 3))
    opened = gate.update(g, 5.0)
    print("  t=5 s: a wall appears: gist %.4f, difference %.4f, gate %s" % (
        g.value, abs(g.value - gate.reference), "OPEN: reassess" if opened else "closed"))

    step("9. Figures")
    draw(args.out, grid, grid.descriptor, obj_A, plan)
    print("\ndone")
    return 0


if __name__ == "__main__":
    sys.exit(main())
