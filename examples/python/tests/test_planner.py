"""The haptic plan against the C++ golden plan and numpy scores; kinematics round trips."""
import numpy as np
import pytest

import feeler
from feeler import sim


def numpy_scores(points, s):
    """C_h, C_d, C_rho and C of paper II.E as the planner defines them (PlannerSettings), in double."""
    p = points.astype(np.float64)
    h = np.maximum(0.0, s.joint_height_m - p[:, 1])
    d = np.linalg.norm(p - p.mean(axis=0), axis=1)
    diff = p[:, None, :] - p[None, :, :]
    n = ((diff ** 2).sum(axis=2) < s.neighbor_radius_m ** 2).sum(axis=1)
    c_h = 1 - h / h.max() if h.max() > 0 else np.ones(len(p))
    c_d = 1 - d / d.max() if d.max() > 0 else np.ones(len(p))
    c_rho = n / n.max()
    return c_h, c_d, c_rho, s.weight_height * c_h + s.weight_centroid * c_d + s.weight_density * c_rho


def test_plan_equals_the_cpp_golden_plan(golden):
    plan = sim.haptic_planner().plan(golden["plan_input"], 0.5)
    expected = golden["plan"]
    assert plan.cutoff == pytest.approx(expected["cutoff"], rel=1e-7)
    np.testing.assert_array_equal(plan.target_indices, expected["indices"])
    np.testing.assert_allclose(plan.scores, expected["scores"], rtol=1e-6)
    np.testing.assert_allclose(plan.positions_A, np.reshape(expected["positions_A"], (-1, 3)), atol=1e-7)
    np.testing.assert_allclose(plan.joints, np.reshape(expected["joints"], (-1, 3)), atol=1e-9)


def test_target_scores_match_numpy(golden):
    points = golden["plan_input"]
    planner = sim.haptic_planner()
    plan = planner.plan(points, 0.5)
    assert len(plan.targets) > 0 and plan.approach is not None
    c_h, c_d, c_rho, c = numpy_scores(points, planner.settings)
    i = plan.target_indices
    np.testing.assert_allclose(plan.height_scores, c_h[i], atol=2e-5)
    np.testing.assert_allclose(plan.centroid_scores, c_d[i], atol=2e-5)
    np.testing.assert_allclose(plan.density_scores, c_rho[i], atol=1e-6)
    np.testing.assert_allclose(plan.scores, c[i], atol=2e-5)
    assert (plan.scores >= plan.cutoff).all()
    np.testing.assert_allclose(plan.centroid_A, points.astype(np.float64).mean(axis=0), atol=1e-6)
    below = [x for x in plan.cut if x.reason == feeler.CutReason.BelowCutoff]
    assert len(below) == plan.cut_count(feeler.CutReason.BelowCutoff)
    np.testing.assert_allclose([x.score for x in below], c[[x.index for x in below]], atol=2e-5)
    assert len(plan.targets) + len(plan.cut) == len(points)
    surface = plan.surface_points_A
    gaps = np.linalg.norm(surface[:, None] - surface[None], axis=2) + np.eye(len(surface))
    assert gaps.min() >= planner.settings.spacing_m - 1e-6  # paper II.E: no two targets closer than 5 cm


def test_joints_are_the_inverse_kinematics_of_the_tip_goals(golden):
    plan = sim.haptic_planner().plan(golden["plan_input"], 0.5)
    for t in plan.targets:
        np.testing.assert_allclose(feeler.AntennaKinematics.forward(t.joints), t.position_A, atol=1e-6)
        x, y, z = t.position_A.astype(np.float64)
        assert t.joints.pan_rad == pytest.approx(np.arctan2(x, z), abs=1e-9)
        assert t.joints.tilt_rad == pytest.approx(np.arctan2(-y, np.hypot(x, z)), abs=1e-9)
    assert feeler.AntennaKinematics().inverse((0, 0, 2.0)).reach == feeler.Reach.TooFar


def test_higher_confidence_never_adds_targets(golden):
    planner = sim.haptic_planner()
    counts = [len(planner.plan(golden["plan_input"], c).targets) for c in (0.0, 0.5, 0.8, 0.95)]
    assert counts == sorted(counts, reverse=True)


def test_planner_settings_are_validated():
    s = feeler.PlannerSettings()
    s.weight_height = 0.9
    with pytest.raises(ValueError, match="sum to 1"):
        feeler.HapticPlanner(s)
