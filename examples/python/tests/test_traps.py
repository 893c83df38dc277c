"""What a new user gets wrong: a transposed cloud, a cloud too small to describe, a descriptor of the wrong dtype,
Label.Unknown stored, and an AddResult printed. Each is refused or shown in words, naming what was passed."""
import re

import numpy as np
import pytest

import feeler

DESCRIPTORS = [feeler.LineHistogram, feeler.LocalGeometry, feeler.Concatenation]


@pytest.mark.parametrize("n", [4, 50, 1000])
def test_a_3_by_n_cloud_is_refused_as_transposed(n, rng):
    points = np.ascontiguousarray(rng.uniform(-0.2, 0.2, size=(3, n)).astype(np.float32))
    with pytest.raises(ValueError, match=re.escape(f"shape ({3}, {n}) looks transposed") + ".*points.T"):
        feeler.LocalGeometry().describe(points)
    with pytest.raises(ValueError, match="looks transposed"):
        feeler.VoxelGrid().downsample(points)
    assert feeler.VoxelGrid(0.001).downsample(np.ascontiguousarray(points.T)).counts.kept == n  # one point a row


def test_three_points_with_three_columns_are_still_a_cloud():
    points = np.eye(3, dtype=np.float32)
    assert feeler.VoxelGrid().downsample(points).counts.kept == 3


@pytest.mark.parametrize("kind", DESCRIPTORS)
def test_a_cloud_below_min_points_is_refused_by_name(kind, rng):
    d = kind()
    need = d.min_points
    points = rng.uniform(0, 0.3, size=(need + 20, 3)).astype(np.float32)
    small = points[: need - 1].copy()
    with pytest.raises(ValueError, match=f"describe: the cloud has {need - 1} finite points, fewer than the {need}"):
        d.describe(small)
    with pytest.raises(ValueError, match=f"describe_many: cloud 1 has {need - 1} finite points"):
        d.describe_many([points, small])
    padded = np.vstack([points[:need], np.full((10, 3), np.nan, np.float32)])  # NaN rows do not count
    assert d.describe(padded).shape == (d.layout.dimension,)
    with pytest.raises(ValueError, match=f"has {need - 1} finite points"):
        d.describe(np.vstack([points[: need - 1], np.full((10, 3), np.nan, np.float32)]))


def test_min_points_follows_the_settings():
    assert feeler.LocalGeometry().min_points == 5  # LocalGeometry::Settings::min_neighbors
    assert feeler.LocalGeometry(min_neighbors=8).min_points == 8
    assert feeler.LineHistogram().min_points == 1


def test_errors_name_the_dtype_and_shape_passed():
    memory = feeler.Memory(feeler.DescriptorLayout.plain(3))
    with pytest.raises(ValueError, match=r"got an array of dtype float64 and shape \(3,\); pass values.astype\(np.float32\)"):
        memory.add(np.zeros(3), feeler.Label.Traversable)
    with pytest.raises(ValueError, match=r"got an array of dtype float32 and shape \(1, 3\)"):
        memory.recall(np.zeros((1, 3), np.float32))
    with pytest.raises(ValueError, match=r"got an array of dtype int64 and shape \(4, 3\)"):
        feeler.LocalGeometry().describe(np.zeros((4, 3), np.int64))
    with pytest.raises(ValueError, match=r"got a list"):
        feeler.LocalGeometry().describe([[0, 0, 0]])


def test_label_unknown_is_refused_in_words():
    memory = feeler.Memory(feeler.DescriptorLayout.plain(3))
    with pytest.raises(ValueError, match=r"got Unknown \(what a recall without evidence says; never stored\)"):
        memory.add(np.zeros(3, np.float32), feeler.Label.Unknown)


def test_add_result_has_a_readable_repr():
    memory = feeler.Memory(feeler.DescriptorLayout.plain(3), capacity=2)
    first = memory.add(np.zeros(3, np.float32), feeler.Label.Traversable)
    assert repr(first) == f"AddResult(id={first.id}, evicted=None)"
    memory.add(np.ones(3, np.float32), feeler.Label.Traversable)
    third = memory.add(np.full(3, 2, np.float32), feeler.Label.Traversable)
    assert repr(third) == f"AddResult(id={third.id}, evicted={third.evicted})" and third.evicted == first.id
