"""stability, deviation and noise on a mapping of columns against the
commands on the same columns written as CSV: the workflow's run halves on
the arrays, so the same numbers to the bit (the JSON documents parsed and
compared key by key, except the keys naming where the data came from); and
on a file's path, the command's own reading of it."""
import json
import math

import numpy as np
import pytest

import resotherm
from conftest import SHARED, run_cli, write_csv

PROVENANCE = {"input", "column", "tau0_from"}
ULOG = SHARED / "data" / "real" / "ulog" / "sample_log_small.ulg"


@pytest.fixture(scope="module")
def log(tmp_path_factory, resotherm_exe):
    rng = np.random.default_rng(23)
    n = 12000
    # A host clock: 100 Hz with 0.2 % jitter, two axes of white noise, a walk and an offset.
    t = np.arange(n) * 0.01 + rng.uniform(-2e-5, 2e-5, size=n)
    cols = {"time_s": t,
            "gx_dps": 0.1 + 0.02 * rng.normal(size=n) + 1e-4 * np.cumsum(rng.normal(size=n)),
            "gy_dps": -0.3 + 0.03 * rng.normal(size=n)}
    path = tmp_path_factory.mktemp("parity") / "log.csv"
    write_csv(path, cols)
    return path, cols


def same_document(py: dict, cli: dict):
    assert set(py) == set(cli)
    for key in set(cli) - PROVENANCE:
        assert py[key] == cli[key], key


def test_stability_with_a_time_column_is_the_command_to_the_bit(log):
    path, cols = log
    cli = json.loads(run_cli("stability", "--input", path, "--col", "gx_dps", "--time-col", "time_s", "--tau", 5,
                             "--json").stdout)
    s = resotherm.stability(cols, col="gx_dps", time_col="time_s", tau_s=5)
    same_document(s.to_dict(), cli)
    assert s.stability == cli["stability"] and s.mean == cli["mean"] and s["n_windows"] == cli["n_windows"]
    assert s.tau0_from == "time column 'time_s'" and "gx_dps" in str(s)
    # time_s is the command's default time column too.
    assert resotherm.stability(cols, col="gx_dps", tau_s=5).to_dict() == s.to_dict()


@pytest.mark.parametrize("stat", ["oadev", "mdev", "hdev", "totdev"])
def test_deviation_of_a_column_is_the_adev_command_to_the_bit(log, stat):
    path, cols = log
    cli = json.loads(run_cli("adev", "--input", path, "--col", "gy_dps", "--stat", stat, "--taus", "decade",
                             "--json").stdout)
    d = resotherm.deviation(cols, col="gy_dps", stat=stat, taus="decade")
    same_document(d.to_dict(), cli)
    assert list(d.deviation) == cli["deviation"]


def test_noise_is_the_noise_command_to_the_bit(log):
    path, cols = log
    cli = json.loads(run_cli("noise", "--input", path, "--col", "gx_dps,gy_dps", "--format", "json").stdout)
    n = resotherm.noise(cols, col=["gx_dps", "gy_dps"])
    py = n.to_dict()
    assert set(py) == set(cli)
    for key in set(cli) - PROVENANCE - {"axes"}:
        assert py[key] == cli[key], key
    assert len(n.axes) == 2 and [a.column for a in n.axes] == ["gx_dps", "gy_dps"]
    for a, b in zip(py["axes"], cli["axes"]):
        for key in set(b) - PROVENANCE:
            assert a[key] == b[key], key
    assert "gx_dps" in str(n)
    # "a,b" as the command's --col
    assert resotherm.noise(cols, col="gx_dps,gy_dps").to_dict() == py


def test_noise_at_a_rate_on_a_dataframe_is_the_command(log):
    pd = pytest.importorskip("pandas")
    path, cols = log
    cli = json.loads(run_cli("noise", "--input", path, "--col", "gx_dps", "--rate-hz", 100, "--format",
                             "json").stdout)
    py = resotherm.noise(pd.DataFrame(cols), col="gx_dps", rate_hz=100).to_dict()
    for a, b in zip(py["axes"], cli["axes"]):
        for key in set(b) - PROVENANCE:
            assert a[key] == b[key], key


def test_a_csv_path_is_read_as_the_command_reads_its_input(log):
    path, _ = log
    cli = json.loads(run_cli("adev", "--input", path, "--col", "gx_dps", "--taus", "decade", "--json").stdout)
    d = resotherm.deviation(path, col="gx_dps", taus="decade")
    # the same input, so the provenance too
    assert d.to_dict() == cli
    cli = json.loads(run_cli("stability", "--input", path, "--col", "gy_dps", "--tau", 5, "--json").stdout)
    assert resotherm.stability(str(path), col="gy_dps", tau_s=5).to_dict() == cli


def test_a_ulog_topic_is_read_as_the_command_reads_it():
    if not ULOG.exists():
        pytest.skip(f"no {ULOG}")
    # PX4's defaults: the time column `timestamp` (µs), the gyro fields in rad/s;
    # this log's sensor_combined has a start-up gap, so its rate is given.
    axes = "gyro_rad[0],gyro_rad[1],gyro_rad[2]"
    cli = json.loads(run_cli("noise", "--input", ULOG, "--topic", "sensor_combined", "--col", axes, "--rate-hz", 200,
                             "--format", "json").stdout)
    n = resotherm.noise(ULOG, topic="sensor_combined", col=axes, rate_hz=200)
    assert n.to_dict() == cli
    assert [a["unit"] for a in cli["axes"]] == ["radps"] * 3
    cli = json.loads(run_cli("adev", "--input", ULOG, "--topic", "sensor_combined:0", "--col", "gyro_rad[1]",
                             "--rate-hz", 200, "--json").stdout)
    d = resotherm.deviation(ULOG, topic="sensor_combined:0", col="gyro_rad[1]", rate_hz=200)
    assert d.to_dict() == cli and d.n_samples == 1298
    cli = json.loads(run_cli("stability", "--input", ULOG, "--topic", "sensor_combined", "--col", "gyro_rad[2]",
                             "--rate-hz", 200, "--tau", 1, "--json").stdout)
    assert resotherm.stability(ULOG, topic="sensor_combined", col="gyro_rad[2]", rate_hz=200,
                               tau_s=1).to_dict() == cli


def test_a_ulog_without_its_topic_or_a_topic_without_a_ulog_is_refused(log):
    path, cols = log
    if ULOG.exists():
        with pytest.raises(ValueError, match=r"is a ULog: give topic='NAME\[:INSTANCE\]'"):
            resotherm.stability(ULOG, col="x")
    with pytest.raises(ValueError, match=r"^topic is for a ULog input \(FILE\.ulg\); .*log\.csv is not one$"):
        resotherm.deviation(path, col="gx_dps", topic="sensor_gyro")
    with pytest.raises(TypeError, match=r"^topic= picks a topic of a ULog file; data is not a file's path"):
        resotherm.noise(cols, col="gx_dps", topic="sensor_gyro")


def test_a_time_column_the_command_refuses_is_refused_naming_the_row(log):
    _, cols = log
    bad = dict(cols)
    bad["time_s"] = cols["time_s"].copy()
    bad["time_s"][700:] += 0.5
    with pytest.raises(ValueError, match=r"^data\['time_s'\]\[700\]: time step .* differs from the median step .* "
                                         r"time_jitter F accepts .* rate_hz ignores"):
        resotherm.stability(bad, col="gx_dps")
    assert resotherm.stability(bad, col="gx_dps", rate_hz=100).n_windows == 12


def test_out_of_scale_values_are_refused_as_the_command_refuses_them(log):
    _, cols = log
    big = dict(cols)
    big["gx_dps"] = cols["gx_dps"].copy()
    big["gx_dps"][9] = 1e200
    with pytest.raises(ValueError, match=r"^data\['gx_dps'\]\[9\]: 1e\+200 is too large for the statistics"):
        resotherm.deviation(big, col="gx_dps")
    with pytest.raises(ValueError, match=r"^rate\[9\]: 1e\+200 is too large"):
        resotherm.stability(big["gx_dps"], rate_hz=100)


@pytest.mark.parametrize("rate", [0.0, -1.0, math.nan, math.inf])
def test_bad_rates_and_empty_data_are_value_errors_naming_them(log, rate):
    _, cols = log
    with pytest.raises(ValueError, match=r"^rate_hz must be a finite number > 0"):
        resotherm.stability(cols, col="gx_dps", rate_hz=rate)
    with pytest.raises(ValueError, match=r"^rate_hz must be a finite number > 0"):
        resotherm.deviation(cols["gx_dps"], rate_hz=rate)
    with pytest.raises(ValueError, match=r"^rate_hz must be a finite number > 0"):
        resotherm.noise(cols, col="gx_dps", rate_hz=rate)
    with pytest.raises(ValueError, match=r"^data\['gx_dps'\] is empty$"):
        resotherm.noise({"gx_dps": []}, col="gx_dps", rate_hz=10)
    with pytest.raises(ValueError, match=r"^rate is empty$"):
        resotherm.stability([], rate_hz=10)
    with pytest.raises(KeyError, match=r"data has no column 'gz_dps'"):
        resotherm.stability(cols, col="gz_dps")
    with pytest.raises(TypeError, match=r"^col must be a column name"):
        resotherm.noise(cols, col=5)
    with pytest.raises(TypeError, match=r"^col must be a column name \(str\), not list"):
        resotherm.stability(cols, col=["gx_dps"])
    with pytest.raises(TypeError, match=r"^time_col must be a column name \(str\), not int"):
        resotherm.deviation(cols, col="gx_dps", time_col=0)
    with pytest.raises(ValueError, match=r"give rate_hz \(Hz\) or time_col"):
        resotherm.stability({"gx_dps": cols["gx_dps"]}, col="gx_dps")


def test_read_log_of_a_csv_is_its_columns(log):
    path, cols = log
    got = resotherm.read_log(path)
    assert list(got) == list(cols)
    for k in cols:
        assert got[k].dtype == np.float64 and got[k].tobytes() == np.asarray(cols[k]).tobytes()


def test_read_log_of_a_ulog_topic_is_the_convert_command(tmp_path):
    if not ULOG.exists():
        pytest.skip(f"no {ULOG}")
    out = tmp_path / "gyro.csv"
    run_cli("convert", "--input", ULOG, "--topic", "sensor_gyro", "--out", out)
    header = out.read_text().splitlines()[0].split(",")
    want = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)
    got = resotherm.read_log(ULOG, topic="sensor_gyro")
    assert list(got) == ["time_s"] + header
    for i, name in enumerate(header):
        # (convert writes a float field in the shortest text of its float: compared as floats)
        assert np.array_equal(got[name].astype(np.float32), want[:, i].astype(np.float32)), name
    assert np.array_equal(got["timestamp"], want[:, 0])
    assert np.array_equal(got["time_s"], got["timestamp"] * 1e-6)
    with pytest.raises(ValueError, match=r"is a ULog: give topic=, one of .*sensor_gyro:0"):
        resotherm.read_log(ULOG)
    s = resotherm.stability(got, col="x", time_col="time_s", tau_s=1, time_jitter=0.3)
    t = got["time_s"]
    assert s.n_samples == len(t) and s.tau0_s == pytest.approx((t[-1] - t[0]) / (len(t) - 1), rel=1e-12)


def test_read_log_as_a_dataframe():
    pd = pytest.importorskip("pandas")
    if not ULOG.exists():
        pytest.skip(f"no {ULOG}")
    df = resotherm.read_log(ULOG, topic="sensor_gyro", as_dataframe=True)
    assert isinstance(df, pd.DataFrame) and "x" in df.columns and df["time_s"].dtype == np.float64
