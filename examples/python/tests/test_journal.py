"""The journal from Python: close() beside calls in flight, NUL paths, the whole load report, JournalError's verdict,
and the same verdict from every Python entry point as from the library's reader on damaged bytes."""
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import textwrap

import numpy as np
import pytest

import feeler

T, N = feeler.Label.Traversable, feeler.Label.NotTraversable


def small_journal(path, records=4, removed=None):
    layout = feeler.DescriptorLayout.plain(4)
    with feeler.PersistentMemory.open(str(path), layout, fsync="never") as pm:
        for i in range(records):
            pm.add(np.full(4, i, np.float32), T if i % 2 else N, float(i))
        if removed is not None:
            pm.remove(removed, 9.0)
    return layout


def test_close_waits_for_a_recall_in_flight_in_another_thread(tmp_path):
    # In a child process: before, close() freed the memory under a recall_many running without the GIL (SIGSEGV).
    script = textwrap.dedent(
        """
        import sys, threading, time
        import numpy as np
        import feeler
        layout = feeler.DescriptorLayout.plain(256)
        rng = np.random.default_rng(7)
        pm = feeler.PersistentMemory.open(sys.argv[1], layout, fsync="never")
        for i, d in enumerate(rng.uniform(size=(600, 256)).astype(np.float32)):
            pm.add(d, feeler.Label.Traversable, float(i))
        queries = rng.uniform(size=(3000, 256)).astype(np.float32)
        outcome = []
        def recall():
            try:
                while True:
                    assert len(pm.recall_many(queries)) == 3000
            except ValueError as e:
                outcome.append(str(e))
        t = threading.Thread(target=recall)
        t.start()
        time.sleep(0.3)  # a recall_many (about 0.1 s) is in flight
        pm.close()
        t.join()
        assert outcome and "closed" in outcome[0], outcome
        """
    )
    env = dict(os.environ)
    run = subprocess.run([sys.executable, "-c", script, str(tmp_path / "m.journal")], env=env, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, (run.returncode, run.stderr[-2000:])


def test_a_path_with_a_nul_byte_is_refused_and_the_journal_it_names_is_untouched(tmp_path):
    path = tmp_path / "j"
    layout = small_journal(path, records=10)
    before = path.read_bytes()
    for open_ in (feeler.PersistentMemory.open, feeler.PersistentMemory.open_read_only):
        with pytest.raises(ValueError, match="NUL"):
            open_(str(path) + "\0x", layout)
    with pytest.raises(ValueError, match="NUL"):
        feeler.read_journal(str(path) + "\0x")
    assert path.read_bytes() == before
    with feeler.PersistentMemory.open(str(path), layout) as pm:
        assert len(pm) == 10


def test_the_load_report_names_a_damaged_final_frame_its_event_id_and_side_file(tmp_path):
    path = tmp_path / "d.journal"
    layout = small_journal(path, records=4, removed=2)
    data = bytearray(path.read_bytes())
    report = feeler.read_journal(str(path))
    assert report.verdict.ok and report.removes == 1
    data[-6] ^= 0x01  # inside the final Remove's payload: complete, failing its CRC
    path.write_bytes(bytes(data))
    pm = feeler.PersistentMemory.open(str(path), layout)
    r = pm.load_report
    assert (r.verdict.kind, r.tail.kind, r.tail.event, r.tail.id) == ("damaged", "damaged", "remove", 2)
    assert r.verdict.offset == r.tail.offset == r.valid_bytes
    assert r.tail.salvaged and pm.find(2) is None  # the removal is applied and journalled anew
    assert r.tail.quarantine_path and r.tail.quarantine_error == ""
    with open(r.tail.quarantine_path, "rb") as f:
        assert f.read() == bytes(data[r.tail.offset:])
    assert (r.frames, r.adds, r.removes, r.evidence, r.version) == (4, 4, 0, 0, 3)
    assert r.written.dimension == 4 and r.written.origin == "local" and r.latest.origin == "local"
    pm.close()
    assert feeler.read_journal(str(path)).verdict.ok


def test_journal_error_carries_the_readers_verdict(tmp_path):
    path = tmp_path / "r.journal"
    layout = small_journal(path, records=3)
    data = bytearray(path.read_bytes())
    first_frame = feeler.read_journal(str(path)).header_bytes
    data[first_frame + 20] ^= 0x10  # the first frame's payload: damage before the end
    path.write_bytes(bytes(data))
    for open_ in (feeler.PersistentMemory.open, feeler.PersistentMemory.open_read_only):
        with pytest.raises(feeler.JournalError) as e:
            open_(str(path), layout)
        assert (e.value.verdict, e.value.offset) == ("refused", first_frame)
        assert "payload damaged" in e.value.reason
    v = feeler.read_journal(str(path)).verdict
    assert (v.kind, v.offset) == ("refused", first_frame) and str(v).startswith("refused at byte")
    with pytest.raises(feeler.JournalError) as e:  # a failed call has no verdict
        feeler.read_journal(str(tmp_path / "absent"))
    assert e.value.verdict is None


def python_verdict(path, layout, read_only):
    """(kind, offset) as PersistentMemory reports it: the load report's verdict, or JournalError's."""
    open_ = feeler.PersistentMemory.open_read_only if read_only else feeler.PersistentMemory.open
    try:
        pm = open_(path, layout)
    except feeler.JournalError as e:
        return (e.verdict, e.offset)
    v = pm.load_report.verdict
    pm.close()
    return (v.kind, v.offset)


@pytest.fixture
def scratch_dir(tmp_path):
    """A directory in memory where the system has a tmpfs: hundreds of openings, each with its syncs."""
    if not os.path.isdir("/dev/shm"):
        yield tmp_path
        return
    d = tempfile.mkdtemp(dir="/dev/shm", prefix="feeler_python_")
    yield pathlib.Path(d)
    shutil.rmtree(d, ignore_errors=True)


def test_every_truncation_and_bit_flip_gets_the_readers_verdict_from_open_and_open_read_only(scratch_dir):
    tmp_path = scratch_dir
    good_path = tmp_path / "good.journal"
    layout = small_journal(good_path, records=3, removed=1)
    good = good_path.read_bytes()
    path = str(tmp_path / "case.journal")
    cases = [good] + [good[:n] for n in range(0, len(good), 3)] + [
        good[:i] + bytes([good[i] ^ (1 << (i % 8))]) + good[i + 1:] for i in range(len(good))
    ]
    kinds = set()
    for data in cases:
        with open(path, "wb") as f:
            f.write(data)
        reader = feeler.read_journal(path).verdict
        want = (reader.kind, reader.offset)
        kinds.add(reader.kind)
        assert python_verdict(path, layout, read_only=True) == want
        with open(path, "wb") as f:
            f.write(data)
        assert python_verdict(path, layout, read_only=False) == want
        for name in os.listdir(tmp_path):  # a writer sets tails aside: start every case clean
            if name.startswith("case.journal."):
                os.remove(os.path.join(tmp_path, name))
    assert kinds == {"ok", "torn", "damaged", "refused"}
