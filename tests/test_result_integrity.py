"""A saved run is one checked unit: written whole, refused whole when anything is off."""

import json
import os
import re
import shutil

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, rule

from auv_mujoco import ConfigError, Result, io
from auv_mujoco.reference import make_reference

FIELDS = ("t", "eta", "nu", "eta_d", "tau")
FORMATS = ("parquet", "csv", "none")
TRAJECTORY = {"parquet": "trajectory.parquet", "csv": "trajectory.csv"}


@pytest.fixture(autouse=True)
def synced(monkeypatch):
    """Record io's syncs to disk instead of waiting for them (~10 ms each here; that
    every file and folder is synced is asserted below, durability itself cannot be)."""
    calls = []
    monkeypatch.setattr(io, "_fsync", lambda path, directory=False: calls.append(
        (os.path.basename(os.fspath(path)), directory)), raising=False)
    return calls


def tiny(seed: int, n: int = 12, dof: int = 3, *, reference: bool = True,
         config_hash: str | None = None) -> Result:
    """A small run with noisy values (every bit counts); ``reference``: eta_d is the
    paper's path, so the Parquet file leaves it out."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 1e-3
    eta_d = make_reference("paper").sample(t)
    if not reference:
        eta_d = eta_d + rng.normal(scale=1e-3, size=eta_d.shape)
    meta = {"controller": f"run{seed}", "wall_s": 0.25 + seed, "seed": seed,
            "scenario": {"reference": "paper", "dt": 1e-3}}
    if config_hash is not None:
        meta["config_hash"] = config_hash
    return Result(t=t, eta=rng.normal(size=(n, dof)), nu=rng.normal(size=(n, dof)),
                  eta_d=eta_d, tau=rng.normal(scale=50.0, size=(n, dof)), metadata=meta)


def same(a: Result, b: Result) -> bool:
    """Bit-identical arrays and equal metadata."""
    return a.metadata == b.metadata and all(
        getattr(a, f).dtype == getattr(b, f).dtype and getattr(a, f).shape == getattr(b, f).shape
        and np.ascontiguousarray(getattr(a, f)).tobytes()
        == np.ascontiguousarray(getattr(b, f)).tobytes() for f in FIELDS)


def leftovers(root) -> list[str]:
    return sorted(p.name for p in root.rglob("*") if p.name.endswith(".tmp"))


def snapshot(d) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(d.iterdir())}


def flip_refused_or_identical(d, name: str, positions, expected: Result) -> int:
    """Flip one bit at each position of ``d/name``: every load refuses (ConfigError) or
    returns exactly ``expected``; returns how many were refused."""
    path = d / name
    original = path.read_bytes()
    refused = 0
    try:
        for pos, bit in positions:
            data = bytearray(original)
            data[pos] ^= 1 << bit
            path.write_bytes(bytes(data))
            try:
                loaded = Result.load(d)
            except ConfigError:
                refused += 1
                continue
            assert same(loaded, expected), (name, pos, bit)
    finally:
        path.write_bytes(original)
    return refused


# ---------------------------------------------------------------- (a) one format at a time

@pytest.mark.parametrize("first", FORMATS)
@pytest.mark.parametrize("second", FORMATS)
def test_a_second_save_replaces_the_first_whole(tmp_path, first, second):
    a, b = tiny(1), tiny(2, reference=False)
    d = tmp_path / "run"
    a.save(d, format=first)
    b.save(d, format=second)
    expected = {"metadata.json", "metrics.json"} | ({TRAJECTORY[second]} if second != "none"
                                                    else set())
    assert {p.name for p in d.iterdir()} == expected  # nothing of the first run remains
    record = json.loads((d / "metadata.json").read_text())["saved_run"]
    assert record["format"] == second and set(record["files"]) == expected - {"metadata.json"}
    assert not leftovers(tmp_path)
    if second == "none":
        with pytest.raises(ConfigError, match=r"format='none' has none"):
            Result.load(d)
    else:
        assert same(Result.load(d), b)
    fresh = tmp_path / "fresh"
    b.save(fresh, format=second)
    assert snapshot(fresh) == snapshot(d)  # the same bytes as a save into a new folder


def test_a_stale_trajectory_beside_a_run_is_refused(tmp_path):
    a, b = tiny(1), tiny(2)
    a.save(tmp_path / "a")
    b.save(tmp_path / "b", format="none")
    b.save(tmp_path / "c", format="csv")
    stale = tmp_path / "a" / "trajectory.parquet"
    shutil.copy(stale, tmp_path / "b" / "trajectory.parquet")
    with pytest.raises(ConfigError, match=r"b/trajectory\.parquet='a file its metadata.json "
                                          r"does not list' is invalid"):
        Result.load(tmp_path / "b")
    shutil.copy(stale, tmp_path / "c" / "trajectory.parquet")
    with pytest.raises(ConfigError, match=r"c/trajectory\.parquet='a file its metadata.json "
                                          r"does not list' is invalid: expected only the "
                                          r"files of the run saved there \(format 'csv'\)"):
        Result.load(tmp_path / "c")


# ---------------------------------------------------------------- (b) bit flips

def bit_positions(size: int, count: int, seed: int):
    rng = np.random.default_rng(seed)
    return list(zip(rng.integers(0, size, count).tolist(), rng.integers(0, 8, count).tolist(),
                    strict=True))


@pytest.mark.parametrize("reference", [True, False])
def test_bit_flips_in_the_parquet_file_are_refused(tmp_path, reference):
    r = tiny(4, n=20, reference=reference, config_hash="0123456789abcdef")
    r.save(tmp_path)
    size = (tmp_path / "trajectory.parquet").stat().st_size
    positions = bit_positions(size, 100, seed=size)
    refused = flip_refused_or_identical(tmp_path, "trajectory.parquet", positions, r)
    assert refused == len(positions)
    assert same(Result.load(tmp_path), r)


@pytest.mark.parametrize("name", ["metadata.json", "metrics.json", "trajectory.csv"])
def test_bit_flips_in_json_and_csv_are_refused_or_harmless(tmp_path, name):
    r = tiny(5, n=6)
    r.save(tmp_path, format="csv")
    size = (tmp_path / name).stat().st_size
    positions = bit_positions(size, 100, seed=len(name))
    refused = flip_refused_or_identical(tmp_path, name, positions, r)
    assert refused == len(positions)


def test_bit_flips_inside_the_parquet_pages_fail_pyarrow_checksums(tmp_path):
    """Page checksums are written: pyarrow itself refuses a damaged page."""
    import pyarrow.parquet as pq

    r = tiny(6, n=200, reference=False)
    r.save(tmp_path)
    path = tmp_path / "trajectory.parquet"
    meta = pq.ParquetFile(path).metadata
    assert meta.num_rows == 200
    column = meta.row_group(0).column(1)  # x: its data page starts after the header
    start = column.data_page_offset
    data = bytearray(path.read_bytes())
    data[start + column.total_compressed_size - 3] ^= 0x10
    path.write_bytes(bytes(data))
    with pytest.raises(OSError, match="(?i)crc|checksum"):
        pq.read_table(path, page_checksum_verification=True)
    with pytest.raises(ConfigError, match=r"trajectory\.parquet='sha256 [0-9a-f]{16}\.\.\.' "
                                          r"is invalid: expected the sha256 its metadata.json "
                                          r"records"):
        Result.load(tmp_path)


def test_the_parquet_file_checks_itself(tmp_path):
    import pyarrow.parquet as pq

    r = tiny(7, config_hash="feedfacecafebeef")
    r.save(tmp_path)
    info = json.loads(pq.read_table(tmp_path / "trajectory.parquet").schema.metadata[
        b"auv_mujoco"])
    assert info["rows"] == 12 and info["config_hash"] == "feedfacecafebeef"
    assert set(info["sha256"]) == set(r.columns())
    assert info["sha256"]["tau_X"] == __import__("hashlib").sha256(
        np.ascontiguousarray(r.tau[:, 0]).tobytes()).hexdigest()
    record = json.loads((tmp_path / "metadata.json").read_text())["saved_run"]
    assert record["trajectory"]["sha256"] == info["sha256"]
    assert record["config_hash"] == "feedfacecafebeef" and record["format"] == "parquet"
    assert set(record["files"]) == {"metrics.json", "trajectory.parquet"}


# ---------------------------------------------------------------- (c) damaged files

@pytest.mark.parametrize("fmt", ["parquet", "csv"])
@pytest.mark.parametrize("name", ["trajectory", "metadata.json", "metrics.json"])
def test_truncated_files_are_refused_with_one_config_error(tmp_path, fmt, name):
    r = tiny(8)
    r.save(tmp_path, format=fmt)
    name = TRAJECTORY[fmt] if name == "trajectory" else name
    path = tmp_path / name
    full = path.read_bytes()
    for keep in (0, 1, len(full) // 2, len(full) - 2):  # (- 1: only the final newline)
        path.write_bytes(full[:keep])
        with pytest.raises(ConfigError) as info:
            Result.load(tmp_path)
        assert info.value.field.startswith(str(path)), (keep, info.value)
    path.write_bytes(full)
    assert same(Result.load(tmp_path), r)


def test_damaged_metadata_is_named(tmp_path):
    r = tiny(9)
    r.save(tmp_path)
    path = tmp_path / "metadata.json"
    good = json.loads(path.read_text())
    cases = {
        b"{not json": r"metadata.json='not JSON' is invalid",
        b"[1, 2]": r"metadata.json='a JSON list' is invalid: expected a JSON object",
        b"\xff\xfe": r"metadata.json='not JSON' is invalid",
    }
    for text, message in cases.items():
        path.write_bytes(text)
        with pytest.raises(ConfigError, match=message):
            Result.load(tmp_path)
    for key, value, message in [
            ("version", "2", r"saved_run.version='2' is invalid: expected an int"),
            ("version", 3, r"saved_run.version=3 is invalid: expected 2"),
            ("format", "zip", r"saved_run.format='zip' is invalid"),
            ("files", [], r"saved_run.files=\[\] is invalid: expected a JSON object"),
            ("trajectory", None, r"saved_run.trajectory=None is invalid"),
            ("metadata_sha256", "0" * 64, r"metadata.json='a metadata digest that does not "
                                          r"check' is invalid")]:
        bad = json.loads(json.dumps(good))
        bad["saved_run"][key] = value
        path.write_text(json.dumps(bad))
        with pytest.raises(ConfigError, match=message):
            Result.load(tmp_path)
    bad = json.loads(json.dumps(good))
    bad["wall_s"] = 99.0  # the metadata changed, the record not
    path.write_text(json.dumps(bad))
    with pytest.raises(ConfigError, match="metadata digest that does not check"):
        Result.load(tmp_path)
    bad = json.loads(json.dumps(good))
    bad["saved_run"]["files"]["../../etc/passwd"] = {"bytes": 1, "sha256": "0"}
    path.write_text(json.dumps(bad))
    with pytest.raises(ConfigError, match=r"saved_run.files='../../etc/passwd' is invalid"):
        Result.load(tmp_path)


def test_metadata_and_metrics_from_another_run_are_refused(tmp_path):
    a, b = tiny(10, config_hash="aaaaaaaaaaaaaaaa"), tiny(11, config_hash="bbbbbbbbbbbbbbbb")
    for fmt in ("parquet", "csv"):
        a.save(tmp_path / fmt / "a", format=fmt)
        b.save(tmp_path / fmt / "b", format=fmt)
        for name, refused in (("metadata.json", rf"metrics\.json|{TRAJECTORY[fmt]}"),
                              ("metrics.json", r"metrics\.json")):
            target = tmp_path / fmt / "a" / name
            kept = target.read_bytes()
            shutil.copy(tmp_path / fmt / "b" / name, target)
            with pytest.raises(ConfigError, match=rf"a/({refused})=.* is invalid: expected "
                                                  r".*damaged or from another run"):
                Result.load(tmp_path / fmt / "a")
            target.write_bytes(kept)
        assert same(Result.load(tmp_path / fmt / "a"), a)


def test_a_rewritten_parquet_that_disagrees_with_its_record_is_refused(tmp_path):
    """Even with metadata.json's file digest updated to match, a Parquet file whose own
    schema metadata or values disagree with the record does not load."""
    import hashlib

    import pyarrow.parquet as pq

    r = tiny(12, reference=False)
    r.save(tmp_path)
    path, meta_path = tmp_path / "trajectory.parquet", tmp_path / "metadata.json"
    table = pq.read_table(path)
    info = json.loads(table.schema.metadata[b"auv_mujoco"])

    def rewrite(new_table):
        pq.write_table(new_table, path)
        data = path.read_bytes()
        meta = json.loads(meta_path.read_text())
        meta["saved_run"]["files"]["trajectory.parquet"] = {
            "bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
        meta_path.write_text(json.dumps(meta))

    rewrite(table.replace_schema_metadata({}))
    with pytest.raises(ConfigError, match=r"trajectory.parquet='schema metadata' is invalid"):
        Result.load(tmp_path)
    other = dict(info, rows=13)
    rewrite(table.replace_schema_metadata({b"auv_mujoco": json.dumps(other).encode()}))
    with pytest.raises(ConfigError, match=r"trajectory.parquet='schema metadata' is invalid: "
                                          r"expected rows, column digests and config_hash"):
        Result.load(tmp_path)
    x = table.column("x").to_numpy().copy()
    x[3] = np.nextafter(x[3], np.inf)  # one ulp
    changed = table.set_column(1, "x", __import__("pyarrow").array(x))
    rewrite(changed.replace_schema_metadata(table.schema.metadata))
    with pytest.raises(ConfigError, match=r"trajectory.parquet: x='values whose sha256 does "
                                          r"not check' is invalid"):
        Result.load(tmp_path)


# ---------------------------------------------------------------- checks before writing

@pytest.mark.parametrize("metadata, message", [
    ([("a", 1)], r"Result.metadata=\[\('a', 1\)\] is invalid: expected a dict"),
    ({"wall_s": float("nan")}, r"Result.metadata\['wall_s'\]=nan is invalid: expected a finite"),
    ({"scenario": {"eta0": [0.0, float("inf")]}},
     r"Result.metadata\['scenario'\]\['eta0'\]\[1\]=inf is invalid"),
    ({"gains": {1: 2.0}}, r"Result.metadata\['gains'\]\[1\]=1 is invalid: expected a str key"),
    ({"seed": np.int64(3)}, r"Result.metadata\['seed'\]=.* is invalid: expected a JSON value"),
    ({"saved_run": {}}, r"Result.metadata\['saved_run'\]=\{\} is invalid: expected no such key"),
])
def test_bad_metadata_writes_nothing(tmp_path, metadata, message):
    r = tiny(13)
    r.metadata = metadata
    with pytest.raises(ConfigError, match=message):
        r.save(tmp_path / "new" / "run")
    assert not (tmp_path / "new").exists()
    tiny(14).save(tmp_path / "old")
    before = snapshot(tmp_path / "old")
    with pytest.raises(ConfigError, match=message):
        r.save(tmp_path / "old", format="csv")
    assert snapshot(tmp_path / "old") == before and not leftovers(tmp_path)


@pytest.mark.parametrize("field, row, col, message", [
    ("eta", 5, 2, r"Result.eta='nan at row 5 \(psi\)' is invalid: expected finite values"),
    ("tau", 0, 1, r"Result.tau='nan at row 0 \(tau_Y\)' is invalid"),
    ("t", 11, None, r"Result.t='nan at row 11' is invalid"),
    ("nu", 3, 0, r"Result.nu='nan at row 3 \(u\)' is invalid"),
])
def test_a_non_finite_run_is_not_saved(tmp_path, field, row, col, message):
    r = tiny(15)
    a = getattr(r, field)
    a[(row,) if col is None else (row, col)] = np.nan
    with pytest.raises(ConfigError, match=message):
        r.save(tmp_path / "run")
    assert not (tmp_path / "run").exists()
    r6 = tiny(16, dof=6)
    r6.tau[2, 4] = -np.inf
    with pytest.raises(ConfigError, match=r"Result.tau='-inf at row 2 \(tau_M\)'"):
        r6.save(tmp_path / "run")


def test_a_directory_holding_other_things_is_refused_not_emptied(tmp_path):
    r = tiny(17)
    d = tmp_path / "mine"
    d.mkdir()
    (d / "notes.txt").write_text("keep me")
    with pytest.raises(ConfigError, match=r"mine=\['notes.txt'\] is invalid: expected an empty "
                                          r"directory or a run saved by Result.save"):
        r.save(d)
    assert [p.name for p in d.iterdir()] == ["notes.txt"] and not leftovers(tmp_path)
    r.save(tmp_path / "run")
    (tmp_path / "run" / "plot.png").write_bytes(b"x")  # a user's file inside a run
    (tmp_path / "run" / "sub").mkdir()
    with pytest.raises(ConfigError, match=r"run=\['plot.png', 'sub'\] is invalid"):
        r.save(tmp_path / "run", format="csv")
    assert (tmp_path / "run" / "trajectory.parquet").is_file()
    (tmp_path / "file").write_text("x")
    with pytest.raises(ConfigError, match=r"file='not a directory' is invalid"):
        r.save(tmp_path / "file")
    (tmp_path / "empty").mkdir()  # an empty directory is used
    assert same(Result.load(r.save(tmp_path / "empty", format="csv")), r)


def test_extra_files_are_part_of_the_unit(tmp_path):
    r = tiny(18)
    d = r.save(tmp_path / "run", extra={"spec.json": {"label": "x"}})
    assert json.loads((d / "spec.json").read_text()) == {"label": "x"}
    r.save(d, format="csv", extra={"spec.json": {"label": "y"}})  # replaced, with its spec
    (d / "spec.json").write_text('{"label": "z"}\n')
    with pytest.raises(ConfigError, match=r"run/spec.json='.*' is invalid: expected .*"
                                          r"damaged or from another run"):
        Result.load(d)
    r.save(d)  # a run with its recorded extra files is replaced as a whole
    assert sorted(p.name for p in d.iterdir()) == ["metadata.json", "metrics.json",
                                                   "trajectory.parquet"]
    with pytest.raises(ConfigError, match=r"extra='metadata.json' is invalid"):
        r.save(d, extra={"metadata.json": {}})


def test_every_file_and_both_folders_are_synced(tmp_path, synced):
    tiny(22).save(tmp_path / "run", extra={"spec.json": {}})
    files = sorted(name for name, directory in synced if not directory)
    folders = [name for name, directory in synced if directory]
    assert files == ["metadata.json", "metrics.json", "spec.json", "trajectory.parquet"]
    assert folders[0].startswith(".run.") and folders[0].endswith(".tmp")  # before the rename
    assert folders[1:] == [tmp_path.name]  # the parent, after it


# ---------------------------------------------------------------- failure while saving

@pytest.mark.parametrize("writer", ["_write_parquet", "_write_csv", "_write_bytes",
                                    "_put_in_place"])
def test_a_failure_while_saving_leaves_the_old_run_and_no_temporary(tmp_path, monkeypatch,
                                                                    writer):
    old, new = tiny(19), tiny(20)
    d = tmp_path / "run"
    old.save(d)
    before = snapshot(d)

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")

    from auv_mujoco import result_files

    monkeypatch.setattr(io if writer == "_put_in_place" else result_files, writer, broken)
    formats = {"_write_parquet": ["parquet"], "_write_csv": ["csv"]}.get(writer, FORMATS)
    for fmt in formats:
        with pytest.raises(OSError, match="No space left"):
            new.save(d, format=fmt)
        assert snapshot(d) == before
        assert sorted(os.listdir(tmp_path)) == ["run"] and not io.partial_files()
        with pytest.raises(OSError, match="No space left"):
            new.save(tmp_path / "fresh", format=fmt)
        assert sorted(os.listdir(tmp_path)) == ["run"]
    assert same(Result.load(d), old)


def test_interrupted_save_removes_its_temporary(tmp_path, monkeypatch):
    r = tiny(21)

    def interrupted(*args, **kwargs):
        assert len(io.partial_files()) == 1  # registered for a worker's exit clean-up
        assert os.path.isdir(io.partial_files()[0])
        raise KeyboardInterrupt

    from auv_mujoco import result_files

    monkeypatch.setattr(result_files, "_write_parquet", interrupted)
    with pytest.raises(KeyboardInterrupt):
        r.save(tmp_path / "run")
    assert os.listdir(tmp_path) == [] and not io.partial_files()


# ---------------------------------------------------------------- stateful

RUNS = {name: tiny(30 + i, n=5 + i, dof=(3, 6)[i % 2], reference=i != 1,
                   config_hash=None if i == 2 else f"{i:016x}")
        for i, name in enumerate("ABC")}


class SaveLoadMachine(RuleBasedStateMachine):
    """Save runs A, B, C in random formats to two folders and damage random bytes; after
    every step each folder loads as the last run saved there, exactly, or raises
    ConfigError (only if it was damaged since, holds a run saved with format='none', or
    was never saved)."""

    @initialize()
    def start(self):
        import tempfile

        self.root = __import__("pathlib").Path(tempfile.mkdtemp(prefix="auv-stateful-"))
        self.last: dict[str, tuple[str, str]] = {}  # folder -> (run, format)
        self.damaged: set[str] = set()

    def teardown(self):
        shutil.rmtree(self.root, ignore_errors=True)

    @rule(folder=st.sampled_from("xy"), run=st.sampled_from("ABC"),
          fmt=st.sampled_from(FORMATS))
    def save(self, folder, run, fmt):
        RUNS[run].save(self.root / folder, format=fmt)
        self.last[folder] = (run, fmt)
        self.damaged.discard(folder)

    @rule(folder=st.sampled_from("xy"), data=st.data())
    def damage(self, folder, data):
        d = self.root / folder
        if folder not in self.last:
            return
        files = sorted(p.name for p in d.iterdir())
        path = d / data.draw(st.sampled_from(files))
        content = bytearray(path.read_bytes())
        if not content:
            return
        pos = data.draw(st.integers(0, len(content) - 1))
        value = data.draw(st.integers(0, 255).filter(lambda v: v != content[pos]))
        content[pos] = value
        path.write_bytes(bytes(content))
        self.damaged.add(folder)

    @invariant()
    def every_folder_loads_as_last_saved_or_is_refused(self):
        if not hasattr(self, "root"):
            return
        for folder in "xy":
            try:
                loaded = Result.load(self.root / folder)
            except ConfigError:
                run, fmt = self.last.get(folder, (None, "none"))
                assert fmt == "none" or folder in self.damaged or run is None
                continue
            run, fmt = self.last[folder]
            assert fmt != "none"
            assert same(loaded, RUNS[run])
        assert not leftovers(self.root) and not io.partial_files()


TestSaveLoadMachine = SaveLoadMachine.TestCase
TestSaveLoadMachine.settings = settings(max_examples=20, stateful_step_count=10,
                                        deadline=None, derandomize=True,
                                        suppress_health_check=[HealthCheck.too_slow])


def test_a_run_saved_as_the_current_directory_is_replaced_whole(tmp_path, monkeypatch):
    d = tmp_path / "run"
    tiny(23).save(d)
    monkeypatch.chdir(d)
    tiny(24).save(".", format="csv")
    monkeypatch.chdir(tmp_path)
    assert sorted(os.listdir(d)) == ["metadata.json", "metrics.json", "trajectory.csv"]
    assert same(Result.load(d), tiny(24)) and sorted(os.listdir(tmp_path)) == ["run"]


# ------------------------------------------- the run's hash, unreadable input, full disk

@pytest.fixture(scope="module")
def simulated():
    """A short run as simulate writes it: its metadata holds ``run`` and ``config_hash``."""
    from auv_mujoco import simulate

    return simulate("pd", duration=0.05, dt=0.01)


def with_metadata(r: Result, **changes) -> Result:
    """``r`` with its metadata as JSON reads it back, and ``changes``."""
    return Result(t=r.t, eta=r.eta, nu=r.nu, eta_d=r.eta_d, tau=r.tau,
                  metadata={**json.loads(json.dumps(r.metadata)), **changes})


def rewrite_metadata(d, change) -> None:
    """Change metadata.json's metadata with ``change(meta)`` and make its record agree
    (digest and config_hash), as a careful forger would."""
    from auv_mujoco.result_files import _metadata_digest

    path = d / "metadata.json"
    meta = json.loads(path.read_text())
    record = meta.pop("saved_run")
    change(meta)
    record.update(metadata_sha256=_metadata_digest(meta), config_hash=meta["config_hash"])
    path.write_text(json.dumps({**meta, "saved_run": record}))


def test_a_simulated_run_saves_and_loads_with_its_own_hash(tmp_path, simulated):
    from auv_mujoco.runconfig import RunConfig

    d = simulated.save(tmp_path / "run")
    loaded = Result.load(d)
    assert same(loaded, with_metadata(simulated))  # tuples read back as lists
    assert RunConfig.from_dict(loaded.metadata["run"]).run_key() == loaded.metadata[
        "config_hash"]


def test_save_refuses_a_config_hash_that_is_not_its_runs(tmp_path, simulated):
    own = simulated.metadata["config_hash"]
    with pytest.raises(ConfigError, match=r"^Result\.metadata\['config_hash'\]="
                       r"'deadbeefdeadbeef' is invalid: expected " + repr(own)
                       + r", the hash of its run \(RunConfig\.from_dict\(metadata\['run'\]\)"
                       r"\.run_key\(\)\)$"):
        with_metadata(simulated, config_hash="deadbeefdeadbeef").save(tmp_path / "run")
    assert os.listdir(tmp_path) == []


def test_save_refuses_a_run_that_runconfig_cannot_read(tmp_path, simulated):
    run = {**simulated.metadata["run"], "controller": "nope"}
    with pytest.raises(ConfigError, match=r"^Result\.metadata\['run'\]=.* is invalid: "
                       r"expected a run RunConfig\.from_dict reads \(RunConfig\.controller="
                       r"'nope' is invalid"):
        with_metadata(simulated, run=run).save(tmp_path / "run")
    assert os.listdir(tmp_path) == []


def test_a_hand_built_run_without_a_run_is_not_checked_against_one(tmp_path):
    r = tiny(40, config_hash="0000000000000000")
    assert same(Result.load(r.save(tmp_path / "run")), r)


@pytest.mark.parametrize("change, field", [
    (lambda meta: meta.update(config_hash="deadbeefdeadbeef"), "config_hash"),
    (lambda meta: meta["run"].update(controller="nope"), "run"),
    (lambda meta: meta.update(run=[1, 2]), "run")])
def test_load_refuses_metadata_whose_hash_is_not_its_runs(tmp_path, simulated, change,
                                                          field):
    d = simulated.save(tmp_path / "run", format="csv")  # no Parquet config_hash to differ
    rewrite_metadata(d, change)
    with pytest.raises(ConfigError, match=r"^" + re.escape(str(d / "metadata.json"))
                       + r": metadata\['" + field + r"'\]="):
        Result.load(d)


@pytest.mark.parametrize("text, value", [
    ("[" * 200000 + "]" * 200000, "'JSON nested too deeply'"),
    ('{"seed": NaN}', "'not JSON'"), ('{"seed": 1e999}', "'not JSON'"),
    ('{"seed": -Infinity}', "'not JSON'")])
def test_load_refuses_unreadable_metadata_json_naming_it(tmp_path, text, value):
    d = tiny(41).save(tmp_path / "run")
    (d / "metadata.json").write_text(text)
    with pytest.raises(ConfigError, match=r"^" + re.escape(str(d / "metadata.json"))
                       + "=" + re.escape(value) + " is invalid: expected the JSON "
                       "Result.save wrote"):
        Result.load(d)


@pytest.mark.parametrize("directory", [None, 123, b"/tmp", 1.5, ["run"]])
def test_a_directory_that_is_no_path_is_refused(tmp_path, directory):
    expected = re.escape(f"directory={directory!r} is invalid: expected a path: a str or "
                         "os.PathLike")
    with pytest.raises(ConfigError, match="^" + expected + "$"):
        Result.load(directory)
    with pytest.raises(ConfigError, match="^" + expected + "$"):
        tiny(43).save(directory)


def test_a_damaged_schema_json_in_the_parquet_file_is_refused(tmp_path, monkeypatch):
    from auv_mujoco import result_files

    monkeypatch.setattr(result_files, "_SCHEMA_KEY", b"auv_mujoco")
    real = result_files.json.dumps
    monkeypatch.setattr(result_files.json, "dumps", lambda obj, **kw: (
        "[" * 200000 + "]" * 200000) if isinstance(obj, dict) and "derived" in obj
        else real(obj, **kw))
    d = tiny(44).save(tmp_path / "run")
    monkeypatch.undo()
    with pytest.raises(ConfigError, match=r"trajectory\.parquet='schema metadata' is "
                       "invalid"):
        Result.load(d)


@pytest.mark.parametrize("content, field", [
    ({1: 2}, "extra['x.json'][1]"), ({"a": {True: 1}}, "extra['x.json']['a'][True]"),
    ({"a": [None, {2.5: 0}]}, "extra['x.json']['a'][1][2.5]"),
    ({"a": {1, 2}}, "extra['x.json']['a']"), ({"a": np.float32(1)}, "extra['x.json']['a']")])
def test_extra_content_that_json_would_coerce_is_refused_before_writing(tmp_path, content,
                                                                        field):
    with pytest.raises(ConfigError, match="^" + re.escape(field) + "="):
        tiny(45).save(tmp_path / "run", extra={"x.json": content})
    assert os.listdir(tmp_path) == []


def test_extra_content_may_hold_nan_as_metrics_do(tmp_path):
    d = tiny(46).save(tmp_path / "run", extra={"x.json": {"a": [float("nan"), 1]}})
    assert json.loads((d / "x.json").read_text())["a"][1] == 1 and Result.load(d)


def test_a_self_holding_value_is_refused_not_a_recursion_error(tmp_path):
    loop: list = []
    loop.append(loop)
    with pytest.raises(ConfigError, match=r"^extra\['x\.json'\]='a value nested too deeply"):
        tiny(47).save(tmp_path / "run", extra={"x.json": loop})
    with pytest.raises(ConfigError, match=r"^Result\.metadata='a value nested too deeply"):
        with_metadata(tiny(47), loop=loop).save(tmp_path / "run")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("error, message", [
    (OSError(28, "No space left on device"), "[Errno 28] No space left on device: '{}'"),
    (OSError("Error writing bytes to file"), "{}: Error writing bytes to file")])
@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_a_full_disk_error_names_the_file_being_written(tmp_path, monkeypatch, error,
                                                        message, fmt):
    import pyarrow.parquet as pq

    old = tiny(48)
    d = old.save(tmp_path / "run")
    before = snapshot(d)

    def full(*args, **kwargs):
        raise error

    monkeypatch.setattr(pq if fmt == "parquet" else np, "write_table" if fmt == "parquet"
                        else "savetxt", full)
    name = d / TRAJECTORY[fmt]
    with pytest.raises(OSError) as caught:
        tiny(49).save(d, format=fmt)
    assert str(caught.value) == message.format(name)
    assert caught.value.errno == error.errno
    assert caught.value.filename == (str(name) if error.errno else None)
    monkeypatch.undo()
    assert snapshot(d) == before and same(Result.load(d), old)
    assert sorted(os.listdir(tmp_path)) == ["run"] and not io.partial_files()


def test_a_full_disk_while_writing_a_json_file_names_it(tmp_path, monkeypatch):
    import builtins

    real = builtins.open

    class Full:
        def __init__(self, f):
            self.f = f

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.f.close()

        def write(self, data):
            raise OSError(28, "No space left on device")

    monkeypatch.setattr(builtins, "open", lambda path, mode="r", *a, **k: Full(
        real(path, mode, *a, **k)) if mode == "wb" and str(path).endswith("metrics.json")
        else real(path, mode, *a, **k))
    with pytest.raises(OSError, match=re.escape(
            f"[Errno 28] No space left on device: '{tmp_path / 'run' / 'metrics.json'}'")):
        tiny(50).save(tmp_path / "run")
    monkeypatch.undo()
    assert os.listdir(tmp_path) == []
