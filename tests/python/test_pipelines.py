"""resotherm.calibrate(data, **options) and resotherm.compensate(model, data,
**options) against `resotherm calibrate` and `resotherm compensate` on the
same log: the same model and the same compensated rates (the command's run
halves on the arrays in memory), no file written, Python's words in errors."""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import resotherm
from conftest import run_cli, write_csv

RATES = ["rate_x_dph", "rate_y_dph", "rate_z_dph"]
# Keys of the provenance that name where the data came from, or when.
WHERE = {"input", "input_sha256", "date"}


@pytest.fixture(scope="module")
def warmup(tmp_path_factory, resotherm_exe):
    """A three-axis warm-up with a die (case) sensor: the simulator's arrays,
    and the CSV the command reads (the same doubles, shortest round trip)."""
    data = resotherm.simulate("three-axis", seed=4, duration_s=20000.0)
    path = tmp_path_factory.mktemp("pipelines") / "warmup.csv"
    write_csv(path, data)
    return data, path


def without_where(model: dict) -> dict:
    model = json.loads(json.dumps(model))
    for key in WHERE:
        model["provenance"].pop(key, None)
    return model


def test_three_axis_die_sensor_model_and_compensation_are_the_commands(warmup, tmp_path):
    data, path = warmup
    run_cli("calibrate", "--input", path, "--sensor-col", "case_temp_c", "--rate-col", ",".join(RATES),
            "--bias-order", 2, "--out", tmp_path / "m.json")
    cli = json.loads((tmp_path / "m.json").read_text())
    model = resotherm.calibrate(data, sensor_col="case_temp_c", rate_col=RATES, bias_order=2)
    py = model.to_dict()
    assert py["provenance"]["input"] == "data"
    # The same run function on the same doubles: the same model to the bit.
    assert without_where(py) == without_where(cli)
    assert len(py["axes"]) == 3
    for a, b in zip(py["axes"], cli["axes"]):
        np.testing.assert_allclose(a["bias"]["coefficients"], b["bias"]["coefficients"], rtol=1e-12, atol=0)
        assert a["bias"]["coefficients"] == b["bias"]["coefficients"]
    assert model.rows == len(data["time_s"])
    assert model.summary.startswith("Axis rate_x_dph (")
    run_cli("compensate", "--model", tmp_path / "m.json", "--input", path, "--out", tmp_path / "comp.csv")
    comp = np.genfromtxt(tmp_path / "comp.csv", delimiter=",", names=True)
    out = resotherm.compensate(model, data)
    assert list(out)[:len(data)] == list(data)
    for r in RATES:
        np.testing.assert_allclose(out[r + "_comp"], comp[r + "_comp"], rtol=1e-12, atol=0)
        np.testing.assert_array_equal(out[r + "_comp"], comp[r + "_comp"])
    assert out["time_s"] is data["time_s"]  # the input's columns passed through, not copied


def test_plateau_calibration_is_the_commands_to_the_bit(tmp_path, resotherm_exe):
    data = resotherm.simulate("paper-chamber", seed=3)
    write_csv(tmp_path / "chamber.csv", data)
    run_cli("calibrate", "--input", tmp_path / "chamber.csv", "--out", tmp_path / "m.json")
    cli = json.loads((tmp_path / "m.json").read_text())
    py = resotherm.calibrate(data).to_dict()
    assert without_where(py) == without_where(cli)
    # The arrays given by keyword give the same model.
    old = resotherm.calibrate(time_s=data["time_s"], freq_hz=data["freq_hz"], rate=data["rate_dph"],
                              chamber_temp_c=data["chamber_temp_c"])
    assert old.to_dict()["axes"] == py["axes"]


# The calls between two markers (stat of files that do not exist) are those traced.
STRACED = r"""
import os
import numpy as np
import resotherm


def mark(name):
    try:
        os.stat(name)
    except FileNotFoundError:
        pass


data = resotherm.simulate("three-axis", seed=4, duration_s=4000.0)
rates = ["rate_x_dph", "rate_y_dph", "rate_z_dph"]
mark("/resotherm-trace-begin")
model = resotherm.calibrate(data, sensor_col="case_temp_c", rate_col=rates, bias_order=2)
out = resotherm.compensate(model, data)
mark("/resotherm-trace-end")
assert np.isfinite(out["rate_x_dph_comp"]).all()
print(model.n_axes)
"""


@pytest.mark.skipif(shutil.which("strace") is None, reason="strace is not installed")
def test_calibrate_and_compensate_write_no_file(tmp_path):
    trace = tmp_path / "trace.txt"
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(["strace", "-f", "-qq", "-o", str(trace), "-e",
                        "trace=open,openat,openat2,creat,rename,renameat,renameat2,mkdir,mkdirat,unlink,unlinkat,"
                        "newfstatat,stat,statx",
                        sys.executable, "-c", STRACED], capture_output=True, text=True, env=env)
    if p.returncode != 0 and "ptrace" in p.stderr:
        pytest.skip(f"strace cannot trace here: {p.stderr.strip()}")
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "3"
    lines = trace.read_text().splitlines()
    begin = next(i for i, l in enumerate(lines) if "/resotherm-trace-begin" in l)
    end = next(i for i, l in enumerate(lines) if "/resotherm-trace-end" in l)
    assert end - begin > 0
    written = []
    for line in lines[begin:end]:
        if any(call in line for call in ("creat(", "rename", "mkdir", "unlink")):
            written.append(line)
        elif "open" in line and any(flag in line for flag in ("O_WRONLY", "O_RDWR", "O_CREAT")):
            path = line.split('"')[1] if '"' in line else ""
            if not (path.startswith("/proc") or path.startswith("/dev")):
                written.append(line)
    assert written == []


@pytest.fixture(scope="module")
def small_model():
    data = resotherm.simulate("three-axis", seed=4, duration_s=4000.0)
    return data, resotherm.calibrate(data, sensor_col="case_temp_c", rate_col=RATES, bias_order=2)


def test_errors_speak_python(small_model):
    data, model = small_model
    with pytest.raises(ValueError, match=r"no column 'temperature' \(columns: time_s"):
        resotherm.calibrate(data, sensor_col="temperature", rate_col=RATES)
    bad = dict(data)
    bad["case_temp_c"] = np.array(data["case_temp_c"])
    bad["case_temp_c"][17] = np.nan
    with pytest.raises(ValueError, match=r"^data, row 17: column 'case_temp_c': 'nan' is"):
        resotherm.calibrate(bad, sensor_col="case_temp_c", rate_col=RATES)
    with pytest.raises(ValueError, match=r"rate_unit: expected deg/h") as e:
        resotherm.calibrate(data, sensor_col="case_temp_c", rate_col=RATES, rate_unit="furlongs")
    assert "--" not in str(e.value)
    with pytest.raises(ValueError, match="method must be one of"):
        resotherm.calibrate(data, method="fast")
    with pytest.raises(ValueError, match="bias_order must be 'auto' or an integer from 1 to 7"):
        resotherm.calibrate(data, bias_order=9)
    with pytest.raises(TypeError, match="unexpected keyword argument 'sensor'"):
        resotherm.calibrate(data, sensor="case_temp_c")
    with pytest.raises(TypeError, match="rate_col must be a column name or a non-empty list"):
        resotherm.calibrate(data, rate_col=3)
    with pytest.raises(ValueError, match=r"^data\['(time_s|freq_hz)'\] has"):
        resotherm.calibrate({"time_s": np.arange(3.0), "freq_hz": np.arange(4.0)})
    with pytest.raises(ValueError, match=r"out_of_range fail") as e:
        narrow = dict(data)
        narrow["case_temp_c"] = data["case_temp_c"] + 100.0
        resotherm.compensate(model, narrow, out_of_range="fail")
    assert "--" not in str(e.value)
    with pytest.raises(TypeError, match="model must be a resotherm.Model"):
        resotherm.compensate("model.json", data)


def test_compensate_columns_and_options(small_model):
    data, model = small_model
    out = resotherm.compensate(model, data, out_col=["gx", "gy", "gz"])
    assert list(out)[-3:] == ["gx", "gy", "gz"]
    clamped = resotherm.compensate(model, data, out_of_range="clamp")
    np.testing.assert_array_equal(clamped["rate_y_dph_comp"], out["gy"])  # all inside the range
    ms = dict(data)
    ms["time_ms"] = data["time_s"] * 1e3
    # The time in ms, made s: the same Δt to rounding (the rate term's, if the model has one).
    np.testing.assert_allclose(resotherm.compensate(model, ms, time_col="time_ms", time_unit="ms")["rate_x_dph_comp"],
                               out["gx"], rtol=1e-9, atol=1e-9)


def test_a_dataframe_comes_back_as_one(small_model):
    pd = pytest.importorskip("pandas")
    data, model = small_model
    frame = pd.DataFrame(data)
    frame["label"] = "unit-7"  # a column that is not numbers is passed through, not read
    again = resotherm.calibrate(frame, sensor_col="case_temp_c", rate_col=RATES, bias_order=2)
    assert again.to_dict()["axes"] == model.to_dict()["axes"]
    out = resotherm.compensate(model, frame)
    assert isinstance(out, pd.DataFrame)
    assert list(out.columns) == list(frame.columns) + [r + "_comp" for r in RATES]
    np.testing.assert_array_equal(out["rate_z_dph_comp"].to_numpy(),
                                  resotherm.compensate(model, data)["rate_z_dph_comp"])
    assert "samples" in out.attrs["summary"]


def test_a_ulog_run_and_chamber_are_reported_as_the_command_does(tmp_path, resotherm_exe):
    ulg = tmp_path / "warmup.ulg"
    run_cli("simulate", "--scenario", "three-axis", "--duration", 600, "--seed", 4, "--out", ulg)
    run_cli("calibrate", "--input", ulg, "--topic", "sensor_gyro", "--sensor-col", "temperature", "--rate-col", "x",
            "--out", tmp_path / "m.json")
    cli = run_cli("report", "--model", tmp_path / "m.json", "--chamber", ulg, "--run", ulg, "--topic", "sensor_gyro",
                  "--temp-col", "temperature", "--out", tmp_path / "cli")
    py = resotherm.report(str(tmp_path / "py"), model=str(tmp_path / "m.json"), chamber=str(ulg), run=str(ulg),
                          topic="sensor_gyro", temp_col="temperature")
    assert py["run_samples"] == 601
    assert py["rate_unit"] == "rad/s"
    assert py["figures"] == 3
    assert f"run of 601 samples, bias stability at τ = 10 s: {py['stability_before']:.4g} → " in cli.stdout
    with pytest.raises(ValueError, match=r"is a ULog: give topic='NAME\[:INSTANCE\]'"):
        resotherm.report(str(tmp_path / "none"), model=str(tmp_path / "m.json"), run=str(ulg))
    with pytest.raises(ValueError, match=r"^topic is for ULog logs \(chamber or run FILE\.ulg\)$"):
        resotherm.report(str(tmp_path / "csv"), model=str(tmp_path / "m.json"), run=str(tmp_path / "m.json"),
                         topic="sensor_gyro")


def test_a_ulog_topic_is_calibrated_as_the_command_does(tmp_path, resotherm_exe):
    ulg = tmp_path / "warmup.ulg"
    run_cli("simulate", "--scenario", "three-axis", "--duration", 4000, "--seed", 4, "--out", ulg)
    run_cli("calibrate", "--input", ulg, "--topic", "sensor_gyro", "--sensor-col", "temperature", "--rate-col", "x,y,z",
            "--bias-order", 2, "--out", tmp_path / "m.json")
    cli = json.loads((tmp_path / "m.json").read_text())
    py = resotherm.calibrate(input=str(ulg), topic="sensor_gyro", sensor_col="temperature", rate_col=["x", "y", "z"],
                             bias_order=2).to_dict()
    cli["provenance"].pop("date")
    py["provenance"].pop("date")
    assert py == cli
    assert py["units"]["rate"] == "rad/s"
    with pytest.raises(ValueError, match=r"is a ULog: give topic='NAME\[:INSTANCE\]' \(the topics: resotherm inspect "):
        resotherm.calibrate(input=str(ulg), sensor_col="temperature", rate_col="x")
    csv = tmp_path / "chamber.csv"
    run_cli("simulate", "--scenario", "paper-chamber", "--duration", 600, "--out", csv)
    with pytest.raises(ValueError, match=r"^topic is for a ULog input \(FILE\.ulg\); .*chamber\.csv is not one$"):
        resotherm.calibrate(input=str(csv), topic="sensor_gyro")
    with pytest.raises(ValueError, match=r"topic sensor_gyro:0: no field 'temp' \(fields: timestamp"):
        resotherm.calibrate(input=str(ulg), topic="sensor_gyro", sensor_col="temp", rate_col="x")
