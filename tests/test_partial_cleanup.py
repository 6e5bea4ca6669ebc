"""An ended worker removes the folder it was writing whole even while its own thread is
still writing files into it (the parent has died: the watcher thread cleans up beside
the writer), and leaves every other path alone."""

import threading
import time

from auv_mujoco.processes import discard_partial


def _writer(folder, stop):
    """Write file after file into ``folder`` until it is gone (as a run's save does)."""
    i = 0
    while not stop.is_set():
        try:
            (folder / f"part{i}.bin").write_bytes(b"x" * 4096)
        except OSError:  # the folder is gone: the next file cannot be opened
            return
        i += 1


def test_a_folder_written_by_another_thread_is_removed_whole(tmp_path):
    for attempt in range(20):
        folder = tmp_path / f".run{attempt}.tmp"
        folder.mkdir()
        (folder / "trajectory.parquet").write_bytes(b"p" * 65536)
        stop = threading.Event()
        thread = threading.Thread(target=_writer, args=(folder, stop))
        thread.start()
        time.sleep(0.002)
        discard_partial([str(folder)])
        gone = not folder.exists()
        stop.set()
        thread.join()
        assert gone, f"attempt {attempt}: {sorted(p.name for p in folder.iterdir())[:3]}"


def test_only_the_given_paths_are_removed(tmp_path):
    keep, partial, file = tmp_path / "keep", tmp_path / ".x.tmp", tmp_path / ".y.tmp"
    keep.mkdir()
    partial.mkdir()
    (partial / "a").write_text("a")
    file.write_text("b")
    discard_partial([str(partial), str(file), str(tmp_path / "missing")])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep"]
