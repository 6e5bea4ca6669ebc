"""Result file formats and metrics."""

import json

import numpy as np
import pytest

from auv_mujoco import ConfigError, Result, simulate
from auv_mujoco.metrics import (
    compute_metrics,
    fft_length,
    hf_power_fraction,
    out_of_plane_excursions,
    total_variation_rate,
)
from auv_mujoco.result import COLUMNS, CSV_COLUMNS

REQUIRED = ("e_x_max", "e_x_min", "e_y_max", "e_y_min", "rms_e_x", "rms_e_y", "tv_tau_X",
            "tv_tau_Y", "hf_power_fraction", "wall_s")


@pytest.fixture(scope="module")
def short_run():
    return simulate("hybrid", duration=0.5, dt=1e-3, seed=3)


def test_time_major_shapes(short_run):
    r = short_run
    assert r.t.shape == (501,)
    for a in (r.eta, r.nu, r.eta_d, r.tau):
        assert a.shape == (501, 3)
    np.testing.assert_allclose(r.t[:3], [0.0, 1e-3, 2e-3])
    np.testing.assert_allclose(r.eta_d[:, 0], 8 * np.sin(0.01 * r.t))


@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_save_load_round_trip(short_run, tmp_path, fmt):
    short_run.save(tmp_path, format=fmt)
    if fmt == "csv":
        header = (tmp_path / "trajectory.csv").read_text().splitlines()[0]
        assert header == ",".join(CSV_COLUMNS)
    else:  # one call of pyarrow reads it, columns named
        import pyarrow.parquet as pq

        table = pq.read_table(tmp_path / "trajectory.parquet")
        stored = tuple(c for c in CSV_COLUMNS if c not in ("x_d", "y_d", "psi_d"))
        assert tuple(table.column_names) == stored and table.num_rows == short_run.t.size
        np.testing.assert_array_equal(table.column("tau_X").to_numpy(), short_run.tau[:, 0])
    loaded = Result.load(tmp_path)
    for name in ("t", "eta", "nu", "eta_d", "tau"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(short_run, name))
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert set(REQUIRED) <= set(metrics)
    assert metrics["rms_e_x"] == pytest.approx(short_run.metrics()["rms_e_x"])
    assert loaded.metadata["controller"] == "hybrid"
    assert not list(tmp_path.glob("*.tmp"))


def test_parquet_is_the_compact_default_and_none_keeps_only_metrics(short_run, tmp_path):
    short_run.save(tmp_path / "p")
    short_run.save(tmp_path / "c", format="csv")
    short_run.save(tmp_path / "n", format="none")
    parquet = (tmp_path / "p" / "trajectory.parquet").stat().st_size
    csv = (tmp_path / "c" / "trajectory.csv").stat().st_size
    assert parquet < 0.4 * csv
    assert sorted(p.name for p in (tmp_path / "n").iterdir()) == ["metadata.json",
                                                                  "metrics.json"]
    with pytest.raises(ConfigError, match="format='zip' is invalid"):
        short_run.save(tmp_path / "z", format="zip")


def test_load_rejects_missing_or_foreign_files(tmp_path):
    with pytest.raises(ConfigError, match="trajectory.parquet or trajectory.csv"):
        Result.load(tmp_path)
    (tmp_path / "trajectory.csv").write_text("a,b\n1,2\n")  # a CSV alone is no saved run
    with pytest.raises(ConfigError, match="no metadata.json"):
        Result.load(tmp_path)


def test_total_variation_and_hf_share_closed_forms():
    t = np.arange(0, 10, 1e-3)
    # |sin| total variation over 10 full periods is 4 per period
    assert total_variation_rate(np.sin(2 * np.pi * t), 10.0) == pytest.approx(4.0, rel=1e-3)
    slow = np.column_stack([np.sin(2 * np.pi * 1.0 * t)] * 2)
    fast = np.column_stack([np.sin(2 * np.pi * 50.0 * t)] * 2)
    assert hf_power_fraction(slow, 1e-3) < 1e-6
    assert hf_power_fraction(fast, 1e-3) > 1 - 1e-6
    assert hf_power_fraction(slow + fast, 1e-3) == pytest.approx(0.5, rel=1e-6)


def test_long_windows_are_transformed_at_an_fft_friendly_length():
    # lengths up to 4096 are used whole; longer ones lose at most 2 % at the start
    assert [fft_length(n) for n in (1, 97, 4096)] == [1, 97, 4096]
    assert fft_length(628001) == 627264 == 2**6 * 3**4 * 11**2  # 628001 = 11 * 37 * 1543
    for n in [4097, 10007, 100001, 380901, 628001, *range(50_000, 60_000, 37)]:
        m = fft_length(n)
        assert 0.98 * n <= m <= n
        rest = m
        for p in (2, 3, 5, 7, 11):
            while rest % p == 0:
                rest //= p
        assert rest == 1 or m == n, (n, m)
    # the share is that of the window's last fft_length(n) samples, by definition
    rng = np.random.default_rng(3)
    x = rng.normal(size=(100001, 2)).cumsum(axis=0)
    m = fft_length(100001)
    tail = x[-m:] - x[-m:].mean(axis=0)
    power = np.abs(np.fft.rfft(tail, axis=0)) ** 2
    expected = power[np.fft.rfftfreq(m, 1e-3) > 5.0].sum() / power.sum()
    assert hf_power_fraction(x, 1e-3) == pytest.approx(expected, rel=1e-12)
    # and a long window still separates slow from fast control
    t = np.arange(628001) * 1e-3
    slow, fast = np.sin(2 * np.pi * 0.5 * t), np.sin(2 * np.pi * 40.0 * t)
    assert hf_power_fraction(np.column_stack([slow, slow + fast]), 1e-3) == pytest.approx(
        1 / 3, rel=1e-3)


def test_metrics_take_the_window_by_time():
    t = np.arange(0, 5.0 + 1e-9, 0.01)
    eta = np.zeros((t.size, 3))
    eta_d = np.column_stack([t, -2 * t, 0 * t])
    tau = np.column_stack([np.sin(t), t, t**2])
    m = compute_metrics(t, eta, eta_d, tau, t_from=2.0)
    assert (m["e_x_min"], m["e_x_max"], m["e_y_min"], m["e_y_max"]) == pytest.approx(
        (2.0, 5.0, -10.0, -4.0))
    assert m["final_e_x"] == pytest.approx(5.0) and m["final_e_y"] == pytest.approx(-10.0)
    late = t[t >= 2.0]
    assert m["rms_e_x"] == pytest.approx(np.sqrt(np.mean(late**2)))
    assert m["tv_tau_Y"] == pytest.approx(1.0)  # monotone: (5 - 2) / (5 - 2)
    assert m["tv_tau_N"] == pytest.approx((25 - 4) / 3)
    with pytest.raises(ConfigError, match=r"^t_from=99\.0 is invalid: expected a start of the "
                                          r"metrics window in \[0, 5\) s \(inside the run\)$"):
        compute_metrics(t, eta, eta_d, tau, t_from=99.0)  # never the whole run instead


def test_metrics_window(short_run):
    full, late = short_run.metrics(), short_run.metrics(t_from=0.25)
    assert late["t_from"] == 0.25
    assert late["e_y_max"] <= full["e_y_max"]


COLUMNS_6 = ("t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
             "x_d", "y_d", "psi_d", "tau_X", "tau_Y", "tau_Z", "tau_K", "tau_M", "tau_N")
FIELDS = ("t", "eta", "nu", "eta_d", "tau")


def synthetic(dof: int, n: int = 2001, *, reference: bool = True, seed: int = 0) -> Result:
    """A run of ``dof`` with noisy states (every low bit counts) and, if ``reference``,
    the paper's path as simulate records it (so the file leaves eta_d out)."""
    from auv_mujoco.reference import make_reference

    rng = np.random.default_rng(seed)
    t = np.arange(n) * 1e-3
    eta_d = make_reference("paper").sample(t)
    if not reference:
        eta_d = eta_d + rng.normal(scale=1e-3, size=eta_d.shape)
    eta = rng.normal(size=(n, dof)).cumsum(axis=0) * 1e-3
    eta[:, [0, 1]] += eta_d[:, :2]
    nu, tau = rng.normal(size=(n, dof)), rng.normal(scale=50.0, size=(n, dof))
    meta = {"controller": "synthetic", "wall_s": 1.5,
            "scenario": {"reference": "paper", "dof": dof, "dt": 1e-3}}
    return Result(t=t, eta=eta, nu=nu, eta_d=eta_d, tau=tau, metadata=meta)


def assert_bit_identical(a: Result, b: Result) -> None:
    for name in FIELDS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype == np.float64 and x.shape == y.shape, name
        assert np.ascontiguousarray(x).tobytes() == np.ascontiguousarray(y).tobytes(), name


def test_column_names_per_dof():
    assert CSV_COLUMNS == COLUMNS[3] == ("t", "x", "y", "psi", "u", "v", "r", "x_d", "y_d",
                                         "psi_d", "tau_X", "tau_Y", "tau_N")
    assert COLUMNS[6] == COLUMNS_6
    for dof in (3, 6):
        r = synthetic(dof, n=11)
        assert r.dof == dof and r.columns() == COLUMNS[dof]
        assert r.table().shape == (11, len(COLUMNS[dof]))


@pytest.mark.parametrize("dof", [3, 6])
@pytest.mark.parametrize("fmt", ["parquet", "csv"])
@pytest.mark.parametrize("reference", [True, False])
def test_round_trip_is_bit_identical_and_rewrites_byte_identical(tmp_path, dof, fmt,
                                                                 reference):
    import pyarrow.parquet as pq

    r = synthetic(dof, reference=reference)
    name = "trajectory." + fmt
    r.save(tmp_path / "a", format=fmt)
    loaded = Result.load(tmp_path / "a")
    assert_bit_identical(loaded, r)
    assert loaded.dof == dof and loaded.metadata == r.metadata
    loaded.save(tmp_path / "b", format=fmt)  # the loaded run writes the same bytes
    r.save(tmp_path / "c", format=fmt)
    for other in ("b", "c"):
        for file in (name, "metrics.json", "metadata.json"):
            assert (tmp_path / other / file).read_bytes() == (tmp_path / "a" / file).read_bytes()
    if fmt == "csv":  # every column, as before
        header = (tmp_path / "a" / name).read_text().splitlines()[0]
        assert header == ",".join(COLUMNS[dof])
        return
    table = pq.read_table(tmp_path / "a" / name)  # one call reads it, columns named
    info = json.loads(table.schema.metadata[b"auv_mujoco"])
    assert info["columns"] == list(COLUMNS[dof]) and info["dof"] == dof
    derived = ["x_d", "y_d", "psi_d"] if reference else []
    assert info["derived"] == derived
    assert table.column_names == [c for c in COLUMNS[dof] if c not in derived]
    np.testing.assert_array_equal(table.column("tau_N").to_numpy(), r.tau[:, -1])
    if reference:
        assert info["eta_d"]["reference"] == "paper"
        assert info["eta_d"]["params"] == {"amplitude_x": 8.0, "amplitude_y": 10.0,
                                           "omega": 0.01}


def test_simulated_run_leaves_the_reference_out(short_run, tmp_path):
    import pyarrow.parquet as pq

    short_run.save(tmp_path / "p")
    short_run.save(tmp_path / "c", format="csv")
    assert pq.read_table(tmp_path / "p" / "trajectory.parquet").column_names == [
        "t", "x", "y", "psi", "u", "v", "r", "tau_X", "tau_Y", "tau_N"]
    for d in ("p", "c"):
        assert_bit_identical(Result.load(tmp_path / d), short_run)
    # t is exactly simulate's grid (kept in the file all the same: it costs 0.3 %)
    np.testing.assert_array_equal(short_run.t, np.arange(501) * 1e-3)


def test_a_changed_reference_is_refused_not_returned(tmp_path, monkeypatch):
    import auv_mujoco.reference as reference

    synthetic(3).save(tmp_path)
    original = reference.make_reference

    class Shifted:  # a path law that has changed since the run was saved
        def __init__(self, ref):
            self.ref = ref

        def sample(self, t):
            return self.ref.sample(t) + 1e-12

    monkeypatch.setattr(reference, "make_reference",
                        lambda *a, **k: Shifted(original(*a, **k)))
    with pytest.raises(ConfigError, match="bit for bit"):
        Result.load(tmp_path)


def test_runs_saved_by_earlier_versions_are_refused(tmp_path):
    import pyarrow as pa
    import pyarrow.parquet as pq

    r = synthetic(3)
    columns = {name: r.table()[:, i] for i, name in enumerate(CSV_COLUMNS)}
    pq.write_table(pa.table(columns), tmp_path / "trajectory.parquet")  # as written before
    with pytest.raises(ConfigError, match="no metadata.json"):
        Result.load(tmp_path)
    (tmp_path / "metadata.json").write_text(json.dumps(r.metadata))  # no record of the files
    with pytest.raises(ConfigError, match=r"metadata.json='no saved_run record' is "
                                          r"invalid: expected a run saved by Result.save of "
                                          r"this version"):
        Result.load(tmp_path)


def test_planar_views():
    r3 = synthetic(3, n=50)
    assert r3.planar_eta() is r3.eta and r3.planar_nu() is r3.nu and r3.planar_tau() is r3.tau
    np.testing.assert_array_equal(r3.error, r3.eta_d - r3.eta)
    r6 = synthetic(6, n=50)
    np.testing.assert_array_equal(r6.planar_eta(), r6.eta[:, [0, 1, 5]])
    np.testing.assert_array_equal(r6.planar_nu(), r6.nu[:, [0, 1, 5]])
    np.testing.assert_array_equal(r6.planar_tau(), r6.tau[:, [0, 1, 5]])
    np.testing.assert_array_equal(r6.error, r6.eta_d - r6.eta[:, [0, 1, 5]])


@pytest.mark.parametrize("t_from", [0.0, 0.7, 99.0])
def test_metrics_are_the_planar_metrics(t_from):
    r3 = synthetic(3)
    if t_from >= r3.t[-1]:  # outside the run: refused by both, never the whole run
        for r in (r3, synthetic(6)):
            with pytest.raises(ConfigError, match=r"^t_from=99\.0 is invalid"):
                r.metrics(t_from)
        return
    expected = compute_metrics(r3.t, r3.eta, r3.eta_d, r3.tau, t_from=t_from)
    expected["wall_s"] = 1.5
    assert r3.metrics(t_from) == expected  # bit for bit, nothing added
    r6 = synthetic(6)
    m = r6.metrics(t_from)
    planar = compute_metrics(r6.t, r6.eta[:, [0, 1, 5]], r6.eta_d, r6.tau[:, [0, 1, 5]],
                             t_from=t_from)
    assert {k: m[k] for k in planar} == planar
    window = r6.eta[r6.t >= t_from] if t_from < r6.t[-1] else r6.eta
    assert (m["max_abs_z"], m["max_abs_phi"], m["max_abs_theta"]) == tuple(
        float(np.abs(window[:, i]).max()) for i in (2, 3, 4))
    assert set(m) == set(planar) | {"max_abs_z", "max_abs_phi", "max_abs_theta", "wall_s"}


def test_out_of_plane_excursions_closed_form():
    t = np.arange(0, 2.0 + 1e-9, 0.01)
    eta = np.zeros((t.size, 6))
    eta[:, 2], eta[:, 3], eta[:, 4] = -t, np.sin(np.pi * t), 0.1
    eta[0, 4] = -5.0  # before the window
    m = out_of_plane_excursions(t, eta, t_from=1.0)
    assert m == pytest.approx({"max_abs_z": 2.0, "max_abs_phi": 1.0, "max_abs_theta": 0.1},
                              abs=1e-3)
    assert out_of_plane_excursions(t, eta)["max_abs_theta"] == 5.0


def test_bad_widths_name_the_field():
    good = synthetic(6, n=10)
    fields = {name: getattr(good, name) for name in FIELDS}
    cases = {"eta": np.zeros((10, 4)), "nu": np.zeros((10, 3)), "tau": np.zeros((10, 5)),
             "eta_d": np.zeros((10, 6)), "t": np.zeros((10, 1))}
    for name, bad in cases.items():
        with pytest.raises(ConfigError, match=rf"Result\.{name}=.*is invalid"):
            Result(**{**fields, name: bad})
    with pytest.raises(ConfigError, match=r"Result\.tau=.*\(9, 3\)"):
        Result(t=np.zeros(9), eta=np.zeros((9, 3)), nu=np.zeros((9, 3)),
               eta_d=np.zeros((9, 3)), tau=np.zeros((9, 6)))
    with pytest.raises(ConfigError, match=r"Result\.eta="):
        Result(t=np.zeros(9), eta=np.zeros((8, 3)), nu=np.zeros((8, 3)),
               eta_d=np.zeros((8, 3)), tau=np.zeros((8, 3)))


def test_repr_is_a_few_lines_naming_the_run_and_its_tracking():
    from auv_mujoco import simulate

    r = simulate("pd", duration=0.2, noise_std=0.0)
    text = repr(r)
    m = r.metrics()
    assert text.startswith("Result(controller='pd', engine='analytic', vehicle='planar',\n")
    assert len(text.splitlines()) == 3 and len(text) < 250
    assert "0.2 s in 201 samples, eta/nu/tau 201 x 3," in text
    assert f"rms error x {m['rms_e_x'] * 1e3:.3g} mm" in text or \
        f"rms error x {m['rms_e_x'] * 1e6:.3g} um" in text or \
        f"rms error x {m['rms_e_x'] * 1e2:.3g} cm" in text
