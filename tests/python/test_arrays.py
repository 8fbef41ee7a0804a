"""Points from numpy: read in place (no copy) whatever the strides a frame can walk, copied only
where documented (float64, layouts a frame cannot walk), and refused with TypeError / ValueError
for what is not N x 3 or H x W x 3 floats."""
import threading
import tracemalloc

import numpy as np
import pytest

import cbostm


@pytest.fixture(scope="module")
def door(sample):
    """An inspector, and one door frame's points (H x W x 3 float32) with its pose."""
    frame = next(f for f in sample.test_frames if "door_101" in f)
    f = cbostm.read_frame(frame)
    return cbostm.Inspector(str(sample.site), str(sample.templates)), f.points, f.W_T_S


def answers(results):
    return [r.to_json() for r in results]


def test_strided_views_give_the_same_answer(door):
    inspector, points, W_T_S = door
    want = answers(inspector.inspect(points, W_T_S))
    assert want
    # x y z as the first three floats of a 16-byte point (a PointCloud2 / pcl::PointXYZ layout).
    padded = np.full(points.shape[:2] + (4,), 7.0, np.float32)
    padded[..., :3] = points
    assert answers(inspector.inspect(padded[..., :3], W_T_S)) == want
    # Rows apart by more than a row (a crop's rows inside a wider image): the left half.
    wide = np.full((points.shape[0], points.shape[1] * 2, 3), np.nan, np.float32)
    wide[:, :points.shape[1]] = points
    assert answers(inspector.inspect(wide[:, :points.shape[1]], W_T_S)) == want
    # Read-only memory is fine: nothing is written.
    frozen = points.copy()
    frozen.flags.writeable = False
    assert answers(inspector.inspect(frozen, W_T_S)) == want


def cloud2(points):
    """The points as the records of a PointCloud2 from a depth camera (x y z, padding, intensity,
    rgb: 32 bytes a point), H x W, as ros_numpy gives them."""
    record = np.dtype({"names": ["x", "y", "z", "intensity", "rgb"], "formats": ["<f4"] * 4 + ["<u4"],
                       "offsets": [0, 4, 8, 16, 20], "itemsize": 32})
    cloud = np.zeros(points.shape[:2], record)
    for k, name in enumerate("xyz"):
        cloud[name] = points[..., k]
    return cloud


def test_structured_records(door):
    inspector, points, W_T_S = door
    want = answers(inspector.inspect(points, W_T_S))
    cloud = cloud2(points)
    assert answers(inspector.inspect(cloud, W_T_S)) == want
    # float64 fields (copied), and the records as one unorganised row.
    wide = np.zeros(points.shape[:2], [("x", "f8"), ("y", "f8"), ("z", "f8")])
    for k, name in enumerate("xyz"):
        wide[name] = points[..., k]
    assert answers(inspector.inspect(wide, W_T_S)) == want
    flat = [(r.object, r.label, r.score) for r in inspector.inspect(points.reshape(-1, 3), W_T_S)]
    assert [(r.object, r.label, r.score) for r in inspector.inspect(cloud.reshape(-1), W_T_S)] == flat
    with pytest.raises(ValueError, match="fields x, y, z"):
        inspector.inspect(np.zeros(4, [("x", "f4"), ("y", "f4")]), W_T_S)


def test_no_copy_of_float32_points(door):
    """numpy's allocations are traced by tracemalloc: a copy of 480 x 640 x 3 float32 (3.7 MB) would
    show; the library's own working memory (C++) does not."""
    inspector, points, W_T_S = door
    padded = np.zeros(points.shape[:2] + (4,), np.float32)
    padded[..., :3] = points
    size = points.nbytes

    def peak(array):
        tracemalloc.start()
        inspector.inspect(array, W_T_S)
        _, top = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        return top

    assert peak(points) < size / 10
    assert peak(padded[..., :3]) < size / 10
    assert peak(cloud2(points)) < size / 10
    assert peak(points.astype(np.float64)) >= size  # float64 is copied to float32, as documented


def test_copied_inputs_give_the_same_answer(door):
    inspector, points, W_T_S = door
    want = answers(inspector.inspect(points, W_T_S))
    assert answers(inspector.inspect(points.astype(np.float64), W_T_S)) == want  # float32 -> float64 is exact
    assert answers(inspector.inspect(points.astype(">f4"), W_T_S)) == want       # big-endian
    # Transposed twice: the same pixels, strides a frame cannot walk, so copied.
    swapped = np.ascontiguousarray(points.transpose(1, 0, 2)).transpose(1, 0, 2)
    assert not swapped.flags.c_contiguous
    assert answers(inspector.inspect(swapped, W_T_S)) == want


def test_array_likes_are_taken_as_numpy_takes_them(door):
    """Nested lists, memoryviews, objects with __array__ (Open3D's Vector3dVector): numpy.asarray."""
    inspector, points, W_T_S = door
    finite = points.reshape(-1, 3)[np.isfinite(points.reshape(-1, 3)).all(axis=1)][:5000]
    want = answers(inspector.inspect(finite, W_T_S))
    assert answers(inspector.inspect(finite.tolist(), W_T_S)) == want  # float64, copied
    assert answers(inspector.inspect(memoryview(finite), W_T_S)) == want  # float32 buffer, in place

    class Points:
        def __array__(self, dtype=None):
            return finite

    assert answers(inspector.inspect(Points(), W_T_S)) == want


def test_unorganised_points(door):
    inspector, points, W_T_S = door
    cloud = points.reshape(-1, 3)
    finite = cloud[np.isfinite(cloud).all(axis=1)]
    results = inspector.inspect(finite, W_T_S)
    assert results and all(r.visibility is None for r in results)  # sight needs an organised frame
    # The same points in another order: the same cells, the same verdict (the pose fit samples
    # the points in their order, so it may differ in the last digits).
    verdict = lambda rs: [(r.object, r.label, r.score, r.runner_up, r.runner_up_score, r.points) for r in rs]
    assert verdict(inspector.inspect(finite[::-1].copy(), W_T_S)) == verdict(results)
    assert inspector.inspect(np.zeros((0, 3), np.float32), W_T_S) == []


@pytest.mark.parametrize("bad", [np.zeros((10, 3), np.int32), np.zeros((10, 3), np.float16),
                                 np.zeros((10, 3), np.complex64), "xyz", None, [[1.0, 2.0], [3.0]]])
def test_bad_dtype_is_a_type_error(door, bad):
    inspector, _, W_T_S = door
    with pytest.raises(TypeError, match="points"):
        inspector.inspect(bad, W_T_S)


@pytest.mark.parametrize("shape", [(10,), (10, 4), (10, 2), (4, 5, 2), (2, 3, 4, 3)])
def test_bad_shape_is_a_value_error(door, shape):
    inspector, _, W_T_S = door
    with pytest.raises(ValueError, match=r"N x 3 nor H x W x 3"):
        inspector.inspect(np.zeros(shape, np.float32), W_T_S)


@pytest.mark.parametrize("pose", [np.eye(3), np.diag([2.0, 1, 1, 1]), [1, 2, 3], np.full((4, 4), np.nan)])
def test_bad_pose_is_a_value_error(door, pose):
    inspector, points, _ = door
    with pytest.raises(ValueError, match="W_T_S"):
        inspector.inspect(points, pose)


def test_inspections_run_in_threads(door):
    """The GIL is released while the library works: threads inspect at once, with the same answers."""
    inspector, points, W_T_S = door
    want = answers(inspector.inspect(points, W_T_S))
    got = [None] * 4

    def run(i):
        got[i] = answers(inspector.inspect(points, W_T_S))

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(got))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == [want] * len(got)
