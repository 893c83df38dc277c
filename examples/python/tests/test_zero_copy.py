"""The no-copy rule: C++ reads the numpy buffer itself, and refuses what it cannot read in place."""
import numpy as np
import pytest

import feeler


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_view_reads_the_arrays_own_buffer(dtype, rng):
    points = rng.normal(size=(100, 3)).astype(dtype)
    seen = feeler._debug_view(points)
    assert seen["data"] == points.ctypes.data
    assert seen["count"] == 100
    assert seen["stride_bytes"] == 3 * points.itemsize
    assert seen["itemsize"] == points.itemsize


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_strided_lidar_rows_are_read_in_place(dtype, rng):
    lidar = rng.normal(size=(64, 4)).astype(dtype)  # x, y, z, intensity
    seen = feeler._debug_view(lidar)
    assert seen["data"] == lidar.ctypes.data
    assert seen["stride_bytes"] == 4 * lidar.itemsize
    # A column slice that starts at y is a view too: x of the view is the array's column 1.
    yzw = lidar[:, 1:]
    assert feeler._debug_view(yzw)["data"] == lidar.ctypes.data + lidar.itemsize
    # Every other row: the stride doubles, still no copy.
    assert feeler._debug_view(lidar[::2])["stride_bytes"] == 8 * lidar.itemsize


def test_strided_input_gives_the_same_results_as_a_packed_copy(rng):
    lidar = rng.uniform(-0.5, 0.5, size=(500, 4)).astype(np.float32)
    packed = np.ascontiguousarray(lidar[:, :3])
    d = feeler.LineHistogram()
    np.testing.assert_array_equal(d.describe(lidar), d.describe(packed))
    a = feeler.VoxelGrid(0.05).downsample(lidar)
    b = feeler.VoxelGrid(0.05).downsample(packed)
    np.testing.assert_array_equal(a.centroids, b.centroids)


def test_results_own_their_buffers_without_copies(rng):
    points = rng.normal(size=(50, 3)).astype(np.float32)
    out, counts = feeler.crop(points)
    assert out.dtype == np.float32 and out.shape == (50, 3) and out.flags.c_contiguous
    assert counts.kept == 50
    assert not np.shares_memory(out, points)  # a crop's result is its own (new) cloud
    del points
    assert np.isfinite(out).all()  # still valid: the capsule keeps the C++ vector alive


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.zeros((10, 2), np.float32), "shape"),
        (np.zeros(30, np.float32), "shape"),
        (np.zeros((2, 5, 3), np.float32), "shape"),
        (np.zeros((10, 3), np.int32), "dtype"),
        (np.zeros((10, 3), np.float16), "dtype"),
        (np.zeros((10, 3), np.dtype(">f4")), "dtype"),
        (np.asfortranarray(np.zeros((10, 3), np.float32)), "adjacent"),
        (np.zeros((3, 10), np.float32).T, "adjacent"),
        (np.zeros((10, 6), np.float32)[:, ::2], "adjacent"),
        (np.broadcast_to(np.zeros(3, np.float32), (10, 3)), "rows"),
        ([[0.0, 0.0, 0.0]], "numpy array"),
    ],
)
def test_bad_clouds_raise_value_error(bad, message):
    with pytest.raises(ValueError, match=message):
        feeler.crop(bad)
    with pytest.raises(ValueError, match=message):
        feeler.LocalGeometry().describe(bad)


def test_float_only_calls_refuse_float64_clearly():
    with pytest.raises(ValueError, match="float32"):
        feeler.HapticPlanner().plan(np.zeros((5, 3)), 0.5)
    with pytest.raises(ValueError, match="float32"):
        feeler.GistMeter().measure(np.zeros((5, 3)))


def test_library_errors_carry_the_library_message():
    with pytest.raises(ValueError, match="leaf_size_m must be finite and > 0"):
        feeler.VoxelGrid(0.0)
    with pytest.raises(ValueError, match="confidence must lie in"):
        feeler.HapticPlanner().plan(np.zeros((5, 3), np.float32), 1.5)
