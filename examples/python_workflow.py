"""The Python package on real logs: read a log as a DataFrame (a dict
without pandas), calibrate each gyro axis against the die temperature,
compensate, compare the bias stability before and after, and the noise
table of a static log; a figure when matplotlib is importable.

    make python
    PYTHONPATH=build/python /usr/bin/python3 examples/python_workflow.py [--data DIR] [--out DIR]

DIR defaults to $RESOTHERM_SHARED_DIR/data/real or ../shared/data/real (the BMI270 cold/hot log and the
MPU-6050 static log, README.md "Real logs"); --out: where the figure goes
(default: the current folder).
"""
import argparse
import os
import pathlib

import numpy as np

import resotherm

HERE = pathlib.Path(__file__).resolve().parent


def shared_dir() -> pathlib.Path:
    """$RESOTHERM_SHARED_DIR, else ../shared beside the clone, else /work/shared."""
    if os.environ.get("RESOTHERM_SHARED_DIR"):
        return pathlib.Path(os.environ["RESOTHERM_SHARED_DIR"])
    beside = HERE.parent.parent / "shared"
    return beside if beside.exists() else pathlib.Path("/work/shared")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", default=str(shared_dir() / "data" / "real"))
    p.add_argument("--out", default=".")
    a = p.parse_args()
    data = pathlib.Path(a.data)
    try:
        import pandas  # noqa: F401
        as_dataframe = True
    except ImportError:
        as_dataframe = False

    # A BMI270 at two die temperatures (13 °C and 48 °C), 50 Hz, °/s.
    log = resotherm.read_log(data / "bmi270" / "bmi270_cold_hot.csv", as_dataframe=as_dataframe)
    axes = ["gx_dps", "gy_dps", "gz_dps"]
    # The die temperature is the thermometer: one three-axis model, the bias of each axis a
    # polynomial in it (as `resotherm calibrate --sensor-col temp_c --rate-col gx_dps,gy_dps,gz_dps`).
    model = resotherm.calibrate(log, sensor_col="temp_c", rate_col=axes)
    out_cols = [a + "_comp" for a in axes]
    compensated = resotherm.compensate(model, log, sensor_col="temp_c", rate_col=axes, out_col=out_cols)
    # Each session alone (the log has a 10 s gap between them): the hot one, 130 s.
    hot = np.asarray(log["segment_id"]) == 1
    print("axis    slope °/s/°C   intercept °/s   stability before → after (10 s, °/s)")
    for axis, out_col, ax in zip(axes, out_cols, model.to_dict()["axes"]):
        before = resotherm.stability(np.asarray(log[axis])[hot], rate_hz=50.0, tau_s=10.0)
        after = resotherm.stability(np.asarray(compensated[out_col])[hot], rate_hz=50.0, tau_s=10.0)
        c0, c1 = ax["bias"]["coefficients"][:2]
        print(f"{axis}  {c1:12.6f}   {c0:13.4f}   {before.stability:.4f} → {after.stability:.4f}")

    # The noise table of a static MPU-6050 (host clock at 99.3 Hz mean rate, jittery: the rate given).
    static = resotherm.read_log(data / "mpu6050" / "mpu6050_static10min.csv", as_dataframe=as_dataframe)
    noise = resotherm.noise(static, col=axes, rate_hz=99.3)
    print()
    print(noise)
    # The same figures as fields: each fitted term in the customary gyro units (°/√h, °/h, ...).
    for axis in noise.axes:
        fitted = [(name, t) for name, t in axis.terms.to_dict().items() if t["fitted"]]
        print(f"{axis.column}: " + ", ".join(f"{t['symbol']} = {t['customary']['value']:.3g} {t['customary']['unit']}"
                                             for name, t in fitted if "customary" in t))

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not importable: no figure")
        return
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    def one_s_means(v):  # 50 samples: the raw readout's 0.061 °/s steps averaged out
        v = np.asarray(v)[: len(v) // 50 * 50]
        return v.reshape(-1, 50).mean(axis=1)

    temp_c = np.asarray(log["temp_c"])
    for axis, out_col in zip(axes, out_cols):
        raw = left.plot(one_s_means(temp_c), one_s_means(log[axis]), ".", ms=3, label=f"{axis} raw")[0]
        left.plot(one_s_means(temp_c), one_s_means(compensated[out_col]), "x", ms=3, color=raw.get_color(),
                  label=f"{axis} compensated")
        d = resotherm.deviation(static, col=axis, rate_hz=99.3, stat="oadev", taus="octave")
        right.loglog(d.tau_s, d.deviation, "o-", ms=3, label=axis)
    left.set(xlabel="die temperature, °C", ylabel="rate, °/s (1 s means)", title="BMI270: before and after")
    right.set(xlabel="τ, s", ylabel="overlapping Allan deviation, °/s", title="MPU-6050, static")
    left.legend(markerscale=2, fontsize=7)
    right.legend(fontsize=7)
    fig.tight_layout()
    path = pathlib.Path(a.out) / "resotherm_python_workflow.png"
    fig.savefig(path, dpi=110)
    print(f"figure: {path}")


if __name__ == "__main__":
    main()
