"""Crops, the finite filter, transforms and the voxel grid against independent numpy computations."""
import numpy as np
import pytest

import feeler


def numpy_voxels(points, leaf):
    """Centroids per occupied voxel in order of first occupancy, keys floor(p * (1 / leaf)) in the points' dtype."""
    inverse = points.dtype.type(1) / points.dtype.type(leaf)
    finite = points[np.isfinite(points).all(axis=1)]
    keys = np.floor(finite * inverse).astype(np.int64)
    unique, first, inverse_index = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)  # first-occupancy order
    sums = np.zeros((len(unique), 3))
    np.add.at(sums, inverse_index.ravel(), finite.astype(np.float64))
    counts = np.bincount(inverse_index.ravel(), minlength=len(unique))
    return unique[order], (sums / counts[:, None])[order], counts[order]


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_voxel_centroids_match_a_numpy_groupby(dtype, rng):
    points = rng.uniform(-0.3, 0.3, size=(5000, 3)).astype(dtype)
    points[::97] = np.nan
    grid = feeler.VoxelGrid(0.05)
    r = grid.downsample(points)
    keys, centroids, counts = numpy_voxels(points, 0.05)
    assert r.centroids.dtype == dtype
    np.testing.assert_array_equal(grid.keys(), keys)
    np.testing.assert_array_equal(r.points_per_voxel, counts)
    np.testing.assert_allclose(r.centroids, centroids, rtol=0, atol=1e-6)
    assert r.counts.non_finite == len(points[::97]) and r.counts.kept == counts.sum()


def test_voxel_grid_with_the_agents_crop_equals_crop_then_voxels(rng):
    frame = rng.uniform(-1.5, 1.5, size=(20000, 3)).astype(np.float32)
    reach = feeler.ReachAboveGround(feeler.Sphere((0.05, 0.1, 0.0), 1.0), feeler.GroundPlane.level(0.3), 0.02)
    fused = feeler.VoxelGrid().downsample(frame, reach)
    cropped, _ = feeler.crop(frame, reach)
    _, centroids, counts = numpy_voxels(cropped, 0.01)
    np.testing.assert_allclose(fused.centroids, centroids, atol=1e-6)
    np.testing.assert_array_equal(fused.points_per_voxel, counts)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_crops_match_numpy_masks(dtype, rng):
    points = rng.uniform(-2, 2, size=(3000, 3)).astype(dtype)
    points[5] = [np.inf, 0, 0]
    finite = np.isfinite(points).all(axis=1)
    c = np.array([0.2, -0.1, 0.3], dtype)
    r = dtype(1.1)
    d = points - c
    in_sphere = finite & ((d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) + d[:, 2] * d[:, 2] <= r * r)
    got, counts = feeler.crop(points, feeler.Sphere(c, float(r)))
    np.testing.assert_array_equal(got, points[in_sphere])
    assert counts.kept == in_sphere.sum() and counts.non_finite == 1 and counts.outside == (~in_sphere).sum() - 1
    indices, _ = feeler.crop_indices(points, feeler.Sphere(c, float(r)))
    np.testing.assert_array_equal(indices, np.flatnonzero(in_sphere))

    lo, hi = np.array([-1, -0.5, 0], dtype), np.array([1, 0.5, 1.5], dtype)
    in_box = finite & (points >= lo).all(axis=1) & (points <= hi).all(axis=1)
    got, _ = feeler.crop(points, feeler.Box(lo, hi))
    np.testing.assert_array_equal(got, points[in_box])

    ground_y = 0.3
    above = finite & (points[:, 1] < dtype(np.float32(ground_y)) - dtype(np.float32(0.02)))
    reach = feeler.ReachAboveGround(feeler.Sphere(c, float(r)), feeler.GroundPlane.level(ground_y), 0.02)
    got, _ = feeler.crop(points, reach)
    np.testing.assert_array_equal(got, points[in_sphere & above])


def test_finite_and_transform_match_numpy(rng):
    points = rng.normal(size=(200, 3))
    points[[3, 50]] = np.nan
    kept, counts = feeler.finite(points)
    np.testing.assert_array_equal(kept, points[np.isfinite(points).all(axis=1)])
    assert counts.non_finite == 2
    angle = 0.3
    T = np.eye(4)
    T[:3, :3] = [[np.cos(angle), 0, np.sin(angle)], [0, 1, 0], [-np.sin(angle), 0, np.cos(angle)]]
    T[:3, 3] = [0.1, -0.2, 0.5]
    moved, _ = feeler.transform(points, T)
    np.testing.assert_allclose(moved, kept @ T[:3, :3].T + T[:3, 3], atol=1e-12)


def test_regions_validate_their_fields():
    with pytest.raises(ValueError, match="radius_m must be finite"):
        feeler.crop(np.zeros((3, 3), np.float32), feeler.Sphere((0, 0, 0), -1.0))
    with pytest.raises(ValueError, match="min must not exceed max"):
        feeler.crop(np.zeros((3, 3), np.float32), feeler.Box((1, 1, 1), (0, 0, 0)))
    with pytest.raises(ValueError, match="3 numbers"):
        feeler.Sphere((0, 0), 1.0)
