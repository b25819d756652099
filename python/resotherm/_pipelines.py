"""``resotherm.calibrate`` and ``resotherm.compensate`` on a mapping of
arrays: the commands' run halves (workflow::calibrate_log,
workflow::compensate_record) on the columns in memory, no file written.

``data`` is a mapping of column name to 1-D array (a dict of numpy arrays or
lists, a pandas DataFrame); the options are the command's, snake_case, with
Python types: ``rate_col=["gx", "gy", "gz"]``, ``sensor_col="temp_c"``,
``method="ramp"``, ``bias_order=2`` or ``"auto"``. Errors are ValueError
(bad data, an option the data cannot meet) or TypeError (a wrong type),
naming the argument and, for data, ``data, row I: column 'x'``.
"""
from __future__ import annotations

import math
import numbers

from . import _resotherm as _c
from ._resotherm import Model

_CALIBRATE_TEXT = ("time_col", "temp_col", "sensor_col", "ref_rate_col", "time_unit", "freq_unit", "temp_unit",
                   "rate_unit", "unit_id")
_CALIBRATE_COLUMNS = ("freq_col", "rate_col")  # one name or a list (several axes)
_CALIBRATE_FLAGS = ("no_reference", "strict", "points")
# (name, low, high): an integer order, or "auto".
_CALIBRATE_ORDERS = (("bias_order", 1, 7), ("sf_order", 1, 6))
# (name, strictly positive): a finite number.
_CALIBRATE_NUMBERS = (("outlier_threshold", True), ("max_outliers", False), ("window_s", True),
                      ("settle_rate", True), ("min_settled_s", False))
_CHOICES = {"method": ("auto", "plateaus", "ramp"), "rate_term": ("auto", "on", "off"),
            "out_of_range": ("extrapolate", "clamp", "fail")}
_TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6}

def _text(value, name: str) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a str, not {type(value).__name__}")
    return value


def _columns(value, name: str) -> str:
    """One column name, or a list of them, as the command's comma-separated
    list (a name holding a comma or a quote in double quotes, as a CSV
    header writes it)."""
    if isinstance(value, str):
        names = [value]
    elif isinstance(value, (list, tuple)) and value and all(isinstance(v, str) for v in value):
        names = list(value)
    else:
        raise TypeError(f"{name} must be a column name or a non-empty list of names, not {value!r}")
    quoted = ['"' + n.replace('"', '""') + '"' if ("," in n or '"' in n) else n for n in names]
    return ",".join(quoted)


def _choice(value, name: str) -> str:
    if not isinstance(value, str) or value not in _CHOICES[name]:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, _CHOICES[name]))}, not {value!r}")
    return value


def _finite(value, name: str, positive: bool) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, not {type(value).__name__}")
    v = float(value)
    if not math.isfinite(v) or (v <= 0 if positive else v < 0):
        raise ValueError(f"{name} must be a finite number {'> 0' if positive else '>= 0'}, not {value!r}")
    return v


def _order(value, name: str, low: int, high: int) -> int:
    if isinstance(value, str) and value == "auto" or (isinstance(value, numbers.Integral) and value == 0
                                                     and not isinstance(value, bool)):
        return 0  # 0: "auto"
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not low <= int(value) <= high:
        raise ValueError(f"{name} must be 'auto' or an integer from {low} to {high}, not {value!r}")
    return int(value)


def calibrate_options(options: dict) -> dict:
    """`resotherm calibrate`'s options checked and in the command's spelling."""
    out = {}
    for name, value in options.items():
        if name in _CALIBRATE_TEXT:
            out[name] = _text(value, name)
        elif name in _CALIBRATE_COLUMNS:
            out[name] = _columns(value, name)
        elif name in _CALIBRATE_FLAGS:
            if not isinstance(value, bool):
                raise TypeError(f"{name} must be True or False, not {value!r}")
            out[name] = value
        elif name in ("method", "rate_term"):
            out[name] = _choice(value, name)
        elif name in dict((n, 0) for n, _, _ in _CALIBRATE_ORDERS):
            low, high = next((lo, hi) for n, lo, hi in _CALIBRATE_ORDERS if n == name)
            out[name] = _order(value, name, low, high)
        elif name == "rate_tau":
            out[name] = 0.0 if value == "auto" else _finite(value, name, True)
        elif name in dict(_CALIBRATE_NUMBERS):
            out[name] = _finite(value, name, dict(_CALIBRATE_NUMBERS)[name])
        else:
            raise TypeError(f"calibrate() got an unexpected keyword argument '{name}'")
    return out


def _keyword_arrays(time_s, freq_hz, rate, chamber_temp_c, rate_unit: str) -> tuple[dict, dict]:
    """The arrays given by keyword (time_s=, freq_hz=, rate=,
    chamber_temp_c=, rate_unit=) as data and options."""
    data = {n: v for n, v in (("time_s", time_s), ("freq_hz", freq_hz), ("rate_" + rate_unit, rate),
                               ("chamber_temp_c", chamber_temp_c)) if v is not None}
    return data, {"rate_col": "rate_" + rate_unit}


def calibrate(data=None, *, input: str | None = None, topic: str | None = None, delimiter: str = "", time_s=None,
              freq_hz=None, rate=None, chamber_temp_c=None, **options) -> Model:
    """Calibrate a chamber log into a Model, as ``resotherm calibrate`` does.

    ``data``: a mapping of column name to array (a DataFrame works), read by
    the command's rules (finite numbers, a time that increases) and
    calibrated by its run half; or ``input=`` a file the command reads: a
    CSV (``delimiter=`` as --delimiter) or a PX4 ULog with ``topic=``
    "NAME[:INSTANCE]" (its time `timestamp` in µs, PX4's gyro fields in
    rad/s, unless time_col / time_unit / rate_unit say otherwise).
    Options: the command's, snake_case (time_col, freq_col, rate_col — a
    name or a list, one per axis —, temp_col, sensor_col, no_reference,
    ref_rate_col, method, bias_order, rate_term, rate_tau, sf_order,
    time_unit, freq_unit, temp_unit, rate_unit, strict, points,
    outlier_threshold, max_outliers, window_s, settle_rate, min_settled_s,
    unit_id). The Model has the command's summary, warnings and notes, rows,
    stability_after / stability_tau_s, and to_dict() (MODEL.json).

    Arrays may also be given by keyword (time_s=, freq_hz=, rate=,
    chamber_temp_c=, with rate_unit= "dph")."""
    if data is None and input is None:
        if freq_hz is None or rate is None:
            raise ValueError("calibrate: give data (a mapping of column name to array) or input= (a CSV file)")
        data, keyword_options = _keyword_arrays(time_s, freq_hz, rate, chamber_temp_c, options.pop("rate_unit", "dph"))
        options = {**keyword_options, **options}
    elif data is not None and input is not None:
        raise ValueError("calibrate: give data or input=, not both")
    args = calibrate_options(options)
    if input is not None:
        input = _text(input, "input")
    r = _c.calibrate(data, args, input or "", _text(topic or "", "topic"), _text(delimiter, "delimiter"))
    model = r.model
    model.summary = r.summary
    model.warnings = list(r.warnings)
    model.notes = list(r.notes)
    model.rows = r.rows
    model.stability_after = r.stability_after
    model.stability_tau_s = r.stability_tau_s
    return model


def _is_dataframe(obj) -> bool:
    return any(c.__name__ == "DataFrame" and c.__module__.startswith("pandas") for c in type(obj).__mro__)


def compensate(model: Model, data, *, freq_col="freq_hz", rate_col="rate_dph", out_col="rate_comp",
               time_col: str = "time_s", sensor_col: str = "", out_of_range: str = "extrapolate",
               time_unit: str = "s", freq_unit: str = "", temp_unit: str = ""):
    """Compensate a log with a model sample by sample (seed paper eq. (17)),
    as ``resotherm compensate`` does: ``data``'s columns with the
    compensated rate of each axis appended (a DataFrame back when one went
    in; a dict of arrays otherwise). Options: the command's, snake_case
    (freq_col, rate_col, out_col — a name or a list, one per axis; a model
    of several axes: its own names by default —, time_col, sensor_col,
    out_of_range, time_unit, freq_unit, temp_unit). The command's summary
    line is the result's ``attrs["summary"]`` for a DataFrame."""
    if not isinstance(model, Model):
        raise TypeError(f"model must be a resotherm.Model, not {type(model).__name__}")
    if time_unit not in _TIME_UNITS:
        raise ValueError(f"time_unit must be one of 's', 'ms', 'us', not {time_unit!r}")
    options = {"freq_col": _columns(freq_col, "freq_col"), "rate_col": _columns(rate_col, "rate_col"),
               "out_col": _columns(out_col, "out_col"), "time_col": _text(time_col, "time_col"),
               "sensor_col": _text(sensor_col, "sensor_col"), "out_of_range": _choice(out_of_range, "out_of_range"),
               "time_scale_to_s": _TIME_UNITS[time_unit], "freq_unit": _text(freq_unit, "freq_unit"),
               "temp_unit": _text(temp_unit, "temp_unit")}
    names, arrays, summary = _c.compensate(model, data, options)
    if _is_dataframe(data):
        out = data.copy()
        for n, a in zip(names, arrays):
            out[n] = a
        out.attrs["summary"] = summary
        return out
    out = {k: data[k] for k in data.keys()}
    out.update(zip(names, arrays))
    return out
