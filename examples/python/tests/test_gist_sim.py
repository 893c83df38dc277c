"""The simulator, the gist and the gate against the C++ golden run and numpy references."""
import numpy as np
import pytest

import feeler
from feeler import sim


def numpy_gist(frame, leaf=0.01):
    finite = frame[np.isfinite(frame).all(axis=1)]
    keys = np.floor(finite * (np.float32(1) / np.float32(leaf))).astype(np.int64)
    return len(np.unique(keys, axis=0)) / len(finite), len(finite)


@pytest.fixture(scope="module")
def rendered(golden):
    camera = sim.DepthCamera()
    out = []
    for g in golden["scenes"]:
        scene = sim.make_scene(sim.ObjectKind(g["kind"]), g["seed"])
        out.append((g, scene, camera.render(scene, g["seed"])))
    return out


def test_frames_gists_and_objects_equal_the_cpp_golden_run(rendered):
    reach = feeler.ReachAboveGround(feeler.Sphere((0.05, 0.1, 0.0), 1.0), feeler.GroundPlane.level(0.3), 0.02)
    for g, scene, frame in rendered:
        assert frame.shape == (640 * 480, 3) and frame.dtype == np.float32
        finite = frame[np.isfinite(frame).all(axis=1)]
        assert finite.astype(np.float64).sum() == pytest.approx(g["finite_sum"], rel=1e-12)
        gist = feeler.GistMeter().measure(frame)
        assert (gist.voxel_count, gist.point_count) == (g["voxel_count"], g["point_count"])
        assert gist.value == pytest.approx(g["gist"], rel=1e-12)
        obj = feeler.VoxelGrid().downsample(frame, reach).centroids.copy()
        assert len(obj) == g["object_voxels"]
        obj[:, 1] -= np.float32(0.3)  # the ground frame of the descriptors
        np.testing.assert_allclose(feeler.LocalGeometry().describe(obj), g["local_geometry"], rtol=1e-6, atol=1e-7)


def test_gist_matches_a_numpy_voxel_count(rendered):
    for _, _, frame in rendered:
        value, points = numpy_gist(frame)
        gist = feeler.GistMeter().measure(frame)
        assert gist.point_count == points and gist.value == pytest.approx(value, rel=1e-12)


def test_gate_opens_when_the_gist_moves_more_than_rho():
    gate = feeler.GistGate(rho=0.03, consecutive_frames=2)
    gate.start(0.5, 0.0)
    series = [0.51, 0.54, 0.52, 0.535, 0.54, 0.6]
    opened = [gate.update(v, float(t + 1)) for t, v in enumerate(series)]
    # Exceeds at 0.54 (alone: hysteresis of 2), then 0.535 and 0.54 in a row: open from the fifth frame.
    assert opened == [False, False, False, False, True, True]
    assert gate.opened_at_evaluation == 5 and gate.evaluations == 5
    assert [s.exceeded for s in gate.series[:5]] == [abs(v - 0.5) > 0.03 for v in series[:5]]
    assert not gate.series[5].evaluated  # the gate was already open
    with pytest.raises(ValueError, match="not earlier"):
        gate.update(0.5, 0.0)


def test_scenes_are_seeded_and_probes_label_them(rendered):
    a, b = sim.make_scene(sim.ObjectKind.Rock, 4), sim.make_scene(sim.ObjectKind.Rock, 4)
    np.testing.assert_array_equal(a.T_world_camera, b.T_world_camera)
    assert a.object.bounds[0].tolist() == b.object.bounds[0].tolist()
    assert not sim.is_traversable(sim.ObjectKind.Rock) and sim.is_traversable(sim.ObjectKind.Shrub)
    assert len(sim.ALL_OBJECT_KINDS) == 24 and sim.ObjectKind.Rock in sim.DATA_SET_1
    planner = sim.haptic_planner()
    for g, scene, frame in rendered:
        reach = feeler.ReachAboveGround(feeler.Sphere((0.05, 0.1, 0.0), 1.0), feeler.GroundPlane.level(0.3), 0.02)
        obj = feeler.VoxelGrid().downsample(frame, reach).centroids
        obj_A, _ = feeler.transform(obj, sim.T_antenna_camera().astype(np.float32))
        result = sim.probe(scene, planner.plan(obj_A, 0.0))
        assert result.labelled()
        assert (result.label == feeler.Label.Traversable) == (result.outcome == sim.ProbeOutcome.Traversable)
        if result.label == feeler.Label.NotTraversable:
            assert result.trace[result.final_step].status == sim.MoveStatus.Blocked
    rock = rendered[1][1]
    assert rock.object.kind == sim.ObjectKind.Rock


def test_camera_settings_are_validated():
    with pytest.raises(ValueError, match="width_px"):
        sim.DepthCamera(width_px=0)
    with pytest.raises(ValueError, match="unknown"):
        sim.DepthCamera(resolution=3)


def test_lidar_sweeps_feed_the_cloud_functions_in_place():
    scene = sim.make_scene(sim.ObjectKind.Rock, 2)
    lidar = sim.SpinningLidar("VLP-16", azimuth_min_deg=-30, azimuth_max_deg=30)
    rows = lidar.scan(scene, sim.lidar_pose(1.0), 5)
    assert rows.dtype == np.float32 and rows.shape[1] == 4 and len(rows) > 100
    np.testing.assert_array_equal(rows, lidar.scan(scene, sim.lidar_pose(1.0), 5))  # seeded
    assert set(np.unique(rows[:, 3]).astype(int)) <= set(range(16))
    elevation = np.degrees(np.arctan2(-rows[:, 1], np.hypot(rows[:, 0], rows[:, 2])))
    rings = np.asarray(lidar.elevations_deg)[rows[:, 3].astype(int)]
    assert np.abs(elevation - rings).max() < 0.5  # each return lies along its ring's ray (range noise only)
    assert feeler._debug_view(rows)["data"] == rows.ctypes.data
    np.testing.assert_array_equal(feeler.VoxelGrid(0.1).downsample(rows).centroids,
                                  feeler.VoxelGrid(0.1).downsample(np.ascontiguousarray(rows[:, :3])).centroids)
    with pytest.raises(ValueError, match="model must be"):
        sim.SpinningLidar("HDL-32")
