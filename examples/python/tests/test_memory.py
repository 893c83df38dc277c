"""The memory against the C++ golden recalls and a brute-force numpy kNN; the journal round trip and its errors."""
import os

import numpy as np
import pytest

import feeler
from conftest import labels_of

T, N = feeler.Label.Traversable, feeler.Label.NotTraversable


def median32(v):
    """The library's median of float values: the middle one, or the mean of the two middle ones in double."""
    return np.float32(np.median(v.astype(np.float64)))


def numpy_scaled_weights(layout, records):
    """ScaledL1: block weight / (block size x scale), scale = max(1.4826 MAD, 0.5 x the block's nominal scale)."""
    total = sum(b.weight for b in layout.blocks)
    w = np.zeros(layout.dimension, np.float32)
    for b in layout.blocks:
        for i in range(b.offset, b.offset + b.size):
            column = records[:, i]
            mad = median32(np.abs(column - median32(column)))
            scale = max(np.float32(1.4826) * mad, np.float32(0.5) * np.float32(b.nominal_scale))
            w[i] = np.float32(b.weight / total) / (np.float32(b.size) * scale)
    return w


def numpy_paper_weights(layout):
    total = sum(b.weight for b in layout.blocks)
    w = np.zeros(layout.dimension, np.float32)
    for b in layout.blocks:
        w[b.offset : b.offset + b.size] = np.float32(b.weight / total) / np.float32(b.size)
    return w


def numpy_recall(records, labels, weights, query, k, similarity):
    """Brute-force kNN (ties by lowest id) and the paper's vote."""
    d = (np.abs(records - query) * weights).sum(axis=1)
    order = np.lexsort((np.arange(len(d)), d))[:k]
    sims = np.array([similarity(d[i]) for i in order])
    t = sims[[labels[i] == T for i in order]].sum()
    n = sims[[labels[i] == N for i in order]].sum()
    label = T if t > n else N
    return order, d[order], label, (t if label == T else n) / len(order)


def build(kind, layout, descriptors, labels):
    """The memory and the ids it gave, in order (ids are increasing, never reused)."""
    memory = kind(layout)
    ids = np.array([memory.add(d, label, float(i)).id for i, (d, label) in enumerate(zip(descriptors, labels))])
    assert (np.diff(ids) > 0).all()
    np.testing.assert_array_equal(memory.ids(), ids)
    return memory, ids


@pytest.mark.parametrize(
    "kind, descriptor, key",
    [
        (feeler.Memory, feeler.LocalGeometry, "recall_memory"),
        (feeler.KdTreeMemory, feeler.LocalGeometry, "recall_memory"),  # the same records through the kd-tree
        (feeler.PaperMemory, feeler.LineHistogram, "recall_paper_memory"),
    ],
)
def test_recall_equals_the_cpp_golden_recall(golden, kind, descriptor, key):
    d = descriptor()
    values = d.describe_many(golden["objects"])
    memory, _ = build(kind, d.layout, values[:15], labels_of(golden["labels"][:15]))
    for query, expected in zip(values[15:], golden[key]):
        r = memory.recall(query)
        assert int(r.label) == expected["label"]
        np.testing.assert_array_equal(r.neighbor_ids, expected["ids"])
        np.testing.assert_allclose(r.neighbor_distances, expected["distances"], rtol=1e-6)
        assert r.confidence == pytest.approx(expected["confidence"], rel=1e-6)
        assert (r.novelty if np.isfinite(r.novelty) else -1) == pytest.approx(expected["novelty"], rel=1e-6)


def test_robot_memory_matches_a_numpy_knn_with_numpy_fitted_scales(rng):
    layout = feeler.DescriptorLayout.plain(12)
    records = rng.normal(size=(60, 12)).astype(np.float32) * np.linspace(0.1, 5, 12).astype(np.float32)
    labels = [T if x > 0 else N for x in records[:, 0] + rng.normal(size=60)]
    memory, record_ids = build(feeler.Memory, layout, records, labels)
    weights = numpy_scaled_weights(layout, records)
    np.testing.assert_allclose(memory.metric_weights, weights, rtol=1e-6)
    spread = memory.spread
    for query in rng.normal(size=(10, 12)).astype(np.float32):
        similarity = lambda d: np.exp(-d / (8 * spread))  # noqa: E731 (ExponentialSimilarity, width 8)
        rows, d, label, confidence = numpy_recall(records, labels, weights, query, 5, similarity)
        r = memory.recall(query)
        np.testing.assert_array_equal(r.neighbor_ids, record_ids[rows])
        np.testing.assert_allclose(r.neighbor_distances, d, rtol=1e-5)
        assert r.label == label and r.confidence == pytest.approx(confidence, rel=1e-5)
    many = memory.recall_many(rng.normal(size=(4, 12)).astype(np.float32), k=3)
    assert [len(r.neighbors) for r in many] == [3, 3, 3, 3]


def test_paper_memory_and_its_leave_one_out_match_numpy(rng):
    d = feeler.LineHistogram()
    records = rng.uniform(0, 1, size=(30, d.layout.dimension)).astype(np.float32)
    labels = [T if i % 3 else N for i in range(30)]
    memory, record_ids = build(feeler.PaperMemory, d.layout, records, labels)
    weights = numpy_paper_weights(d.layout)
    np.testing.assert_allclose(memory.metric_weights, weights, rtol=1e-7)
    loo = memory.leave_one_out(k=3)
    correct = 0
    for i, p in enumerate(loo.predictions):
        others = np.delete(np.arange(30), i)
        _, _, label, confidence = numpy_recall(
            records[others], [labels[j] for j in others], weights, records[i], 3, lambda d: max(0.0, 1.0 - d))
        assert p.id == record_ids[i] and p.truth == labels[i] and p.predicted == label
        assert p.confidence == pytest.approx(confidence, rel=1e-5)
        correct += label == labels[i]
    assert loo.correct == correct and loo.evaluated == 30 and loo.folds == 30
    grouped = memory.leave_one_out(groups={int(r): i // 3 for i, r in enumerate(record_ids)})
    assert grouped.folds == 10
    interval = feeler.bootstrap_balanced_accuracy(grouped.predictions, resamples=200)
    assert 0 <= interval.low <= grouped.balanced_accuracy <= interval.high <= 1


def test_relabel_remove_find_and_errors():
    layout = feeler.DescriptorLayout.plain(3)
    memory = feeler.Memory(layout, k=1)
    a = memory.add(np.array([0, 0, 0], np.float32), T).id
    b = memory.add(np.array([1, 1, 1], np.float32), N, 1.0, feeler.Source.External).id
    memory.relabel(a, N, 2.0)
    record = memory.find(a)
    assert record.label == N and record.provenance.relabels == 1 and record.provenance.id == a
    assert memory.find(b).provenance.source == feeler.Source.External
    memory.remove(b)
    assert memory.find(b) is None and list(memory.ids()) == [a] and len(memory) == 1
    with pytest.raises(ValueError, match="no record with id"):
        memory.remove(b)
    with pytest.raises(ValueError, match="float32"):
        memory.add(np.zeros(3), T)
    with pytest.raises(ValueError):
        memory.add(np.zeros(4, np.float32), T)  # the library names the dimension
    with pytest.raises(ValueError):
        memory.add(np.zeros(3, np.float32), feeler.Label.Unknown)
    with pytest.raises(ValueError):
        memory.add(np.array([np.nan, 0, 0], np.float32), T)
    with pytest.raises(ValueError, match="groups has no entry"):
        memory.leave_one_out(groups={})
    empty = feeler.Memory(layout)
    r = empty.recall(np.zeros(3, np.float32))
    assert r.label == feeler.Label.Unknown and r.neighbors == [] and np.isinf(r.novelty)


def test_journal_round_trip_recalls_identically(tmp_path, rng):
    layout = feeler.LocalGeometry().layout
    path = str(tmp_path / "memory.journal")
    records = rng.uniform(0, 1, size=(20, layout.dimension)).astype(np.float32)
    queries = rng.uniform(0, 1, size=(5, layout.dimension)).astype(np.float32)
    with feeler.PersistentMemory.open(path, layout, origin="robot-a") as pm:
        added = [pm.add(d, T if i % 2 else N, float(i)).id for i, d in enumerate(records)]
        pm.relabel(added[2], T, 30.0)  # was N
        pm.remove(added[4], 31.0)
        before = pm.recall_many(queries)
        ids = pm.ids()
    assert pm.closed
    with pytest.raises(ValueError, match="closed"):
        pm.recall(queries[0])
    reopened = feeler.PersistentMemory.open(path, layout, origin="robot-a")
    report = reopened.load_report
    assert (report.adds, report.relabels, report.removes, report.tail_kind) == (20, 1, 1, "none")
    np.testing.assert_array_equal(reopened.ids(), ids)
    assert reopened.find(added[2]).label == T and reopened.find(added[4]) is None
    assert reopened.find(added[2]).provenance.relabels == 1 and reopened.origin == "robot-a"
    for a, b in zip(before, reopened.recall_many(queries)):
        np.testing.assert_array_equal(a.neighbor_ids, b.neighbor_ids)
        np.testing.assert_array_equal(a.neighbor_distances, b.neighbor_distances)
        assert (a.label, a.confidence) == (b.label, b.confidence)
    np.testing.assert_array_equal(reopened.find(added[7]).descriptor, records[7])
    reopened.compact()
    reopened.close()
    again = feeler.PersistentMemory.open_read_only(path, layout, origin="robot-a")
    assert again.load_report.removes == 0 and len(again) == 19
    with pytest.raises(feeler.JournalError, match="read-only"):
        again.add(records[0], T)


def test_journal_damage_and_foreign_layouts_raise_journal_error(tmp_path):
    layout = feeler.DescriptorLayout.plain(4)
    path = str(tmp_path / "m.journal")
    with feeler.PersistentMemory.open(path, layout) as pm:
        pm.add(np.ones(4, np.float32), T)
    with pytest.raises(feeler.JournalError) as foreign:
        feeler.PersistentMemory.open(path, feeler.DescriptorLayout.plain(5))
    assert isinstance(foreign.value, OSError) and isinstance(foreign.value, RuntimeError)
    with open(path, "r+b") as f:  # break the header's magic
        f.write(b"XXXX")
    with pytest.raises(feeler.JournalError):
        feeler.PersistentMemory.open(path, layout)
    with pytest.raises(feeler.JournalError, match="no memory journal"):
        feeler.PersistentMemory.open_read_only(str(tmp_path / "absent"), layout)
    with pytest.raises(ValueError, match="fsync must be"):
        feeler.PersistentMemory.open(str(tmp_path / "x"), layout, fsync="sometimes")
    assert not os.path.exists(str(tmp_path / "x"))
