"""The Python API against the `resotherm` command on the same data, bit for
bit: the same doubles in (CSV written with repr, the shortest round trip),
the same JSON out (parsed: every number equal, not close)."""
import json

import numpy as np
import pytest

import resotherm
from conftest import run_cli, write_csv

# Keys that name where the data came from (a file for the command, an array here).
PROVENANCE = {"input", "column", "tau0_from"}


@pytest.fixture(scope="module")
def rate_record(tmp_path_factory, resotherm_exe):
    rng = np.random.default_rng(11)
    # White noise plus a random walk and a mean, 10 Hz, in °/h.
    y = 3.0 + 0.5 * rng.normal(size=20000) + 0.002 * np.cumsum(rng.normal(size=20000))
    path = tmp_path_factory.mktemp("cli") / "run.csv"
    write_csv(path, {"rate_dph": y})
    return path, y


@pytest.mark.parametrize("stat", ["oadev", "adev", "mdev", "hdev", "tdev"])
@pytest.mark.parametrize("taus", ["octave", "decade", "1,2.5,10"])
def test_deviation_is_the_adev_command_bit_for_bit(rate_record, stat, taus):
    path, y = rate_record
    cli = json.loads(run_cli("adev", "--input", path, "--col", "rate_dph", "--rate-hz", 10, "--stat", stat,
                             "--taus", taus, "--json").stdout)
    d = resotherm.deviation(y, rate_hz=10.0, stat=stat, taus=taus, unit="dph")
    py = json.loads(d.to_json())
    assert set(py) == set(cli)
    for key in set(cli) - PROVENANCE:
        assert py[key] == cli[key], key
    # The arrays are the JSON's numbers.
    assert list(d.tau_s) == cli["tau_s"] and list(d.deviation) == cli["deviation"]
    assert list(d.edf) == cli["edf"] and list(d.ci_low) == cli["ci_low"] and list(d.alpha) == cli["alpha"]
    assert d.noise_type[0] in resotherm.NOISE_TYPES.values()


@pytest.mark.parametrize("stat", ["totdev", "ttotdev", "htotdev", "theo1", "mtie", "tierms", "pdev"])
def test_every_statistic_is_the_adev_command_bit_for_bit(rate_record, stat):
    path, y = rate_record
    cli = json.loads(run_cli("adev", "--input", path, "--col", "rate_dph", "--rate-hz", 10, "--stat", stat,
                             "--taus", "decade", "--json").stdout)
    py = json.loads(resotherm.deviation(y, rate_hz=10.0, stat=stat, taus="decade", unit="dph").to_json())
    assert set(py) == set(cli)
    for key in set(cli) - PROVENANCE:
        assert py[key] == cli[key], key


@pytest.mark.parametrize("stat", ["oadev", "mdev", "theo1", "mtie"])
def test_phase_data_are_the_commands_angle_column_bit_for_bit(rate_record, tmp_path, stat):
    _, y = rate_record
    x = np.concatenate(([0.0], np.cumsum(y) / 10.0))
    path = tmp_path / "angle.csv"
    write_csv(path, {"angle": x})
    cli = json.loads(run_cli("adev", "--input", path, "--col", "angle", "--kind", "angle", "--rate-hz", 10,
                             "--stat", stat, "--taus", "octave", "--json").stdout)
    py = json.loads(resotherm.deviation(x, rate_hz=10.0, stat=stat, data_type="phase").to_json())
    for key in set(cli) - PROVENANCE:
        assert py[key] == cli[key], key


def test_deviation_of_phase_data_equals_that_of_its_rates(rate_record):
    _, y = rate_record
    x = np.concatenate(([0.0], np.cumsum(y) / 10.0))
    a = resotherm.deviation(y, rate_hz=10.0, taus="decade")
    b = resotherm.deviation(x, rate_hz=10.0, taus="decade", data_type="phase")
    np.testing.assert_allclose(b.deviation, a.deviation, rtol=1e-9)
    np.testing.assert_array_equal(b.n_terms, a.n_terms)


def test_stability_is_the_command_bit_for_bit(rate_record):
    path, y = rate_record
    cli = json.loads(run_cli("stability", "--input", path, "--col", "rate_dph", "--rate-hz", 10, "--tau", 10,
                             "--json").stdout)
    s = resotherm.stability(y, rate_hz=10.0, tau_s=10.0, unit="dph")
    py = json.loads(s["json"])
    for key in set(cli) - PROVENANCE:
        assert py[key] == cli[key], key
    assert s["stability"] == cli["stability"] and s["mean"] == cli["mean"]


def test_bad_input_raises_value_error_with_the_commands_message(rate_record, tmp_path):
    path, y = rate_record
    # Constant record.
    const = tmp_path / "const.csv"
    write_csv(const, {"rate_dph": np.ones(100)})
    p = run_cli("adev", "--input", const, "--col", "rate_dph", "--rate-hz", 1, check=False)
    assert p.returncode == 1
    cli = p.stderr.strip().removeprefix("resotherm: error: ")
    with pytest.raises(ValueError) as e:
        resotherm.deviation(np.ones(100), rate_hz=1.0)
    assert str(e.value) == cli.replace(str(const), "data").replace("'rate_dph'", "'data'")
    # A τ list the record is too short for.
    p = run_cli("adev", "--input", path, "--col", "rate_dph", "--rate-hz", 10, "--taus", "1,5000", check=False)
    assert p.returncode == 1
    with pytest.raises(ValueError) as e:
        resotherm.deviation(y, rate_hz=10.0, taus=[1, 5000])
    assert str(e.value) == p.stderr.strip().removeprefix("resotherm: error: ").replace(str(path), "data")
    # A malformed τ specification: a request error (the command's exit 2).
    p = run_cli("adev", "--input", path, "--col", "rate_dph", "--rate-hz", 10, "--taus", "sometimes", check=False)
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        resotherm.deviation(y, rate_hz=10.0, taus="sometimes")
    # The command names its flag (--taus: ...); the message is otherwise the library's.
    assert "--" + str(e.value) + " (see --help)" == p.stderr.strip().removeprefix("resotherm: ")
    with pytest.raises(ValueError, match=r"^data\[3\]: nan is not a finite number \(a missing sample: missing='skip'\)$"):
        resotherm.deviation(np.array([1.0, 2.0, 3.0, np.nan, 5.0]), rate_hz=1.0)
    with pytest.raises(ValueError, match="stat must be one of"):
        resotherm.deviation(y, stat="qdev")


@pytest.mark.parametrize("kind", ["rate", "angle"])
def test_missing_samples_are_the_adev_commands_missing_skip(tmp_path, resotherm_exe, kind):
    rng = np.random.default_rng(5)
    y = 0.3 * rng.normal(size=3000) + np.cumsum(0.01 * rng.normal(size=3000))
    if kind == "angle":
        y = np.concatenate(([0.0], np.cumsum(y) / 10.0))
    gaps = [17, 18, 500, 2222]
    y[gaps] = np.nan
    path = tmp_path / "gappy.csv"
    write_csv(path, {"rate_dph": y})
    data_type = "phase" if kind == "angle" else "rate"
    args = ("adev", "--input", path, "--col", "rate_dph", "--rate-hz", 10, "--kind", kind, "--missing", "skip")
    cli = json.loads(run_cli(*args, "--stat", "gradev", "--json").stdout)
    d = resotherm.deviation(y, rate_hz=10.0, stat="gradev", data_type=data_type, unit="dph", missing="skip")
    py = json.loads(d.to_json())
    # Where the first gap is: the file's line for the command, the index here.
    assert cli["missing"].pop("first_line") == gaps[0] + 2 and py["missing"].pop("first_line") == gaps[0]
    assert set(py) == set(cli)
    for key in set(cli) - PROVENANCE:
        assert py[key] == cli[key], key
    assert cli["missing"]["count"] == len(gaps) and np.isnan(d.edf).all()
    # Every other statistic refuses a gapped record, as the command does
    # (the array's index of the first missing sample where it names the line).
    p = run_cli(*args, "--stat", "oadev", check=False)
    assert p.returncode == 1
    want = p.stderr.strip().removeprefix("resotherm: error: ")
    # (the file's cell is at column 1: the array has no columns to name)
    want = want.replace(f"{path}:{gaps[0] + 2}:1:", f"data:{gaps[0]}:").replace("'rate_dph'", "'data'")
    # (and the command's option is the function's argument)
    want = want.replace("--stat gradev", "stat='gradev'")
    with pytest.raises(ValueError) as e:
        resotherm.deviation(y, rate_hz=10.0, stat="oadev", data_type=data_type, missing="skip")
    assert str(e.value) == want
    # The default, as the command's: a NaN is an error.
    with pytest.raises(ValueError, match=rf"^data\[{gaps[0]}\]: nan is not a finite number"):
        resotherm.deviation(y, rate_hz=10.0, stat="gradev", data_type=data_type)
    with pytest.raises(ValueError, match="missing must be error or skip, not 'sometimes'"):
        resotherm.deviation(y, rate_hz=10.0, missing="sometimes")
    y[3] = np.inf
    with pytest.raises(ValueError, match=r"^data\[3\]: inf is not a finite number$"):
        resotherm.deviation(y, rate_hz=10.0, stat="gradev", data_type=data_type, missing="skip")


@pytest.fixture(scope="module")
def chamber(tmp_path_factory, resotherm_exe):
    d = tmp_path_factory.mktemp("chamber")
    log = d / "chamber.csv"
    run_cli("simulate", "--scenario", "paper-chamber", "--seed", 3, "--out", log)
    run = d / "run.csv"
    run_cli("simulate", "--scenario", "paper-static", "--seed", 4, "--duration", 3600, "--out", run)
    return d, log, run


def read_csv(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def test_simulate_is_the_command_bit_for_bit(chamber):
    _, log, _ = chamber
    cli = read_csv(log)
    py = resotherm.simulate("paper-chamber", seed=3)
    assert list(py) == list(cli)
    for name in cli:
        np.testing.assert_array_equal(py[name], cli[name], err_msg=name)


def without_provenance(text):
    doc = json.loads(text)
    doc.pop("provenance", None)
    return doc


def test_calibrate_and_compensate_are_the_commands_bit_for_bit(chamber):
    d, log, run = chamber
    run_cli("calibrate", "--input", log, "--out", d / "model.json")
    cli_text = (d / "model.json").read_text()
    c = read_csv(log)
    model = resotherm.calibrate(time_s=c["time_s"], freq_hz=c["freq_hz"], rate=c["rate_dph"],
                                chamber_temp_c=c["chamber_temp_c"])
    assert without_provenance(model.to_json()) == without_provenance(cli_text)
    assert model.summary and "k" in repr(model)
    # Calibrating the file itself gives the command's model too.
    from_file = resotherm.calibrate(input=str(log))
    assert without_provenance(from_file.to_json()) == without_provenance(cli_text)
    # Compensation of a run.
    run_cli("compensate", "--model", d / "model.json", "--input", run, "--out", d / "comp.csv")
    comp = read_csv(d / "comp.csv")
    r = read_csv(run)
    out = model.compensate(r["freq_hz"], r["rate_dph"], time_s=r["time_s"])
    np.testing.assert_array_equal(out, comp["rate_comp"])
    # The file's model, read back, compensates the same.
    np.testing.assert_array_equal(resotherm.Model.read(str(d / "model.json")).compensate(r["freq_hz"], r["rate_dph"]),
                                  comp["rate_comp"])


def test_calibrate_errors_are_the_commands(chamber, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,freq_hz,rate_dph,chamber_temp_c\n0,3837,1,20\n1,3837,x,20\n")
    p = run_cli("calibrate", "--input", bad, "--out", tmp_path / "m.json", check=False)
    assert p.returncode == 1
    with pytest.raises(ValueError) as e:
        resotherm.calibrate(input=str(bad))
    assert str(e.value) == p.stderr.strip().removeprefix("resotherm: error: ")
    # Arrays: the same message, naming `data` instead of a file.
    few = tmp_path / "few.csv"
    write_csv(few, {"time_s": [0.0, 1.0], "freq_hz": [3837.0, 3837.0], "rate_dph": [1.0, 1.0],
                    "chamber_temp_c": [20.0, 20.0]})
    p = run_cli("calibrate", "--input", few, "--out", tmp_path / "m.json", check=False)
    assert p.returncode == 1
    with pytest.raises(ValueError) as e:
        resotherm.calibrate(time_s=[0.0, 1.0], freq_hz=[3837.0, 3837.0], rate=[1.0, 1.0], chamber_temp_c=[20.0, 20.0])
    assert str(e.value) == p.stderr.strip().removeprefix("resotherm: error: ").replace(str(few), "data")
