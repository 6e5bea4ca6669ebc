"""Result file formats and metrics."""

import json

import numpy as np
import pytest

from auv_mujoco import ConfigError, Result, simulate
from auv_mujoco.metrics import compute_metrics, fft_length, hf_power_fraction, total_variation_rate
from auv_mujoco.result import CSV_COLUMNS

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
        assert tuple(table.column_names) == CSV_COLUMNS and table.num_rows == short_run.t.size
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
    (tmp_path / "trajectory.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ConfigError, match="header"):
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
    assert compute_metrics(t, eta, eta_d, tau, t_from=99.0)["e_x_min"] == 0.0  # whole run


def test_metrics_window(short_run):
    full, late = short_run.metrics(), short_run.metrics(t_from=0.25)
    assert late["t_from"] == 0.25
    assert late["e_y_max"] <= full["e_y_max"]
