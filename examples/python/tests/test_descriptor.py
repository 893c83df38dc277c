"""Descriptors against the C++ golden outputs and, for the line histogram's grid, a numpy histogram."""
import numpy as np
import pytest

import feeler


def numpy_grid(points, columns, lines):
    """Counts over the points' xy bounding box: half-open bins, the last one also takes the max edge. The bin of v
    is (v/2 - lo/2) * (n / (hi/2 - lo/2)) in double, halved so that no extent overflows (the library's arithmetic)."""
    x, y = points[:, 0].astype(np.float64), points[:, 1].astype(np.float64)

    def index(v, n):
        lo, hi = v.min(), v.max()
        if hi == lo:
            return np.zeros(len(v), int)
        t = (0.5 * v - 0.5 * lo) * (n / (0.5 * hi - 0.5 * lo))
        return np.where(t < n, t, n - 1).astype(int)

    grid = np.zeros((lines, columns), int)
    np.add.at(grid, (index(y, lines), index(x, columns)), 1)
    return grid


def test_line_histogram_bins_match_numpy(golden):
    d = feeler.LineHistogram()
    for points in golden["objects"]:
        r = d.compute(points)
        assert r.bins.shape == (14, 16)
        np.testing.assert_array_equal(r.bins, numpy_grid(points, 16, 14))
        assert r.counts.used == len(points)
        assert r.window.x_min_m == pytest.approx(points[:, 0].min())
        assert r.window.y_max_m == pytest.approx(points[:, 1].max())


def test_dynamic_line_histogram_is_the_same_descriptor(golden):
    fixed, dynamic = feeler.LineHistogram(), feeler.DynamicLineHistogram(16, 14)
    points = golden["objects"][0]
    np.testing.assert_array_equal(fixed.describe(points), dynamic.describe(points))
    np.testing.assert_array_equal(feeler.DynamicLineHistogram(8, 5).compute(points).bins, numpy_grid(points, 8, 5))


@pytest.mark.parametrize(
    "name, make", [("line_histogram", feeler.LineHistogram), ("local_geometry", feeler.LocalGeometry)])
def test_descriptors_equal_the_cpp_golden_values(golden, name, make):
    d = make()
    for points, expected in zip(golden["objects"], golden[name]):
        got = d.describe(points)
        assert got.dtype == np.float32 and got.shape == (d.layout.dimension,)
        np.testing.assert_allclose(got, np.asarray(expected, np.float32), rtol=1e-6, atol=1e-7)
    many = d.describe_many(golden["objects"])
    assert many.shape == (len(golden["objects"]), d.layout.dimension)
    np.testing.assert_allclose(many, np.asarray(golden[name], np.float32), rtol=1e-6, atol=1e-7)


def test_double_points_describe_like_float_ones(golden):
    points = golden["objects"][4]
    d = feeler.LocalGeometry()
    np.testing.assert_allclose(d.describe(points.astype(np.float64)), d.describe(points), atol=1e-5)


def test_concatenation_puts_the_parts_side_by_side(golden):
    cat = feeler.Concatenation(weights=(0.25, 0.75))
    points = golden["objects"][2]
    expected = np.concatenate([feeler.LineHistogram().describe(points), feeler.LocalGeometry().describe(points)])
    np.testing.assert_array_equal(cat.describe(points), expected)
    assert cat.layout.name == "line_histogram+local_geometry"
    assert cat.layout.blocks[0].name == "line_histogram.N"
    assert sum(b.weight for b in cat.layout.blocks[:4]) == pytest.approx(0.25)


def test_layouts_describe_their_values():
    lh = feeler.LineHistogram().layout
    assert (lh.name, lh.dimension, [b.name for b in lh.blocks]) == ("line_histogram", 56, ["N", "W", "P", "rho"])
    lg = feeler.RecommendedDescriptor().layout
    assert lg.name == feeler.RECOMMENDED_DESCRIPTOR_NAME == "local_geometry"
    assert sum(b.size for b in lg.blocks) == lg.dimension
    assert feeler.LocalGeometry(radii_m=[0.2]).layout.dimension < lg.dimension


def test_descriptor_settings_are_validated():
    with pytest.raises(ValueError, match="radii_m must be in"):
        feeler.LocalGeometry(radii_m=[-1.0])
    with pytest.raises(ValueError, match="unknown setting"):
        feeler.LocalGeometry(radius=0.1)
    with pytest.raises(ValueError, match="columns must be in"):
        feeler.DynamicLineHistogram(0, 14)


def test_empty_objects_are_refused_by_describe_and_compute_gives_zeros_not_nan():
    empty = np.zeros((0, 3), np.float32)
    with pytest.raises(ValueError, match="has 0 finite points"):
        feeler.LineHistogram().describe(empty)
    assert np.all(feeler.LineHistogram().compute(empty).descriptor == 0)
    assert np.all(feeler.LocalGeometry().compute(empty).values == 0)
