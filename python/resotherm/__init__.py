"""resotherm: temperature compensation of vibratory gyroscopes without a
temperature sensor, and the Allan family of stability statistics, on numpy
arrays (the C++ library resotherm underneath; the `resotherm` command's
workflows, one call each).

Units are in the names: ``time_s``, ``freq_hz``, ``rate_hz``, ``tau_s``,
``chamber_temp_c``, ``k_hz_per_c``. Rates are in the unit you give (``unit=``
/ ``rate_unit=``; "dph" for °/h adds the customary gyro units to the noise
parameters). Bad input raises ValueError with the message the command
prints. ``resotherm.allantools`` is a drop-in for the allantools package.

    >>> import numpy as np, resotherm
    >>> y = np.random.default_rng(1).normal(size=100_000)
    >>> d = resotherm.deviation(y, rate_hz=100.0, stat="oadev", taus="decade")
    >>> d.tau_s[:3], d.deviation[:3], d.noise_type[:3]
"""
from __future__ import annotations

import copy
import json
import math
import numbers
import os

import numpy as np

from . import _resotherm as _c
from ._resotherm import Model, __version__
from ._pipelines import calibrate, compensate

__all__ = ["Model", "Deviation", "Stability", "Noise", "Fields", "simulate", "scenarios", "calibrate", "compensate",
           "stability", "deviation", "noise", "noise_parameters", "read_log", "report", "statistics",
           "STABLE32_CONFIDENCE", "__version__"]

# Stable32's confidence factor: ±1σ of a normal law, erf(1/√2) (analysis/confidence.hpp).
STABLE32_CONFIDENCE = 0.6826894921370859

# Power-law noise S_y(f) ∝ f^α by its exponent (NIST SP 1065 Table 3).
NOISE_TYPES = {2: "white PM", 1: "flicker PM", 0: "white FM", -1: "flicker FM",
               -2: "random-walk FM", -3: "flicker-walk FM", -4: "random-run FM"}


def _array(values, name: str, empty_ok: bool = False) -> np.ndarray:
    """`values` as a one-dimensional float64 array (an array already so is
    not copied); TypeError or ValueError naming the argument otherwise, not
    pybind11's list of signatures."""
    try:
        a = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name} must be an array of numbers ({e})") from None
    if a.ndim != 1:
        raise ValueError(f"{name} must be a one-dimensional array, not {a.ndim}-dimensional")
    if a.size == 0 and not empty_ok:
        raise ValueError(f"{name} is empty")
    return a


def _number(value, name: str, positive: bool = False) -> float:
    """`value` as a finite float (> 0 when `positive`); ValueError naming it."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number, not {type(value).__name__}") from None
    if not math.isfinite(v) or (positive and not v > 0):
        raise ValueError(f"{name} must be a finite number{' > 0' if positive else ''}, not {v!r}")
    return v


def _integer(value, name: str, low: int, high: int) -> int:
    """`value` as an int in [low, high]; TypeError / ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, not {type(value).__name__}")
    if not low <= int(value) <= high:
        raise ValueError(f"{name} must be an integer in {low} .. {high}, not {int(value)}")
    return int(value)


def statistics() -> list[dict]:
    """The library's statistics: name, long name and variance kind."""
    return _c.statistics()


def scenarios() -> list[str]:
    """Names of the simulator's scenarios (``resotherm simulate --list``)."""
    return _c.scenarios()


def simulate(scenario: str = "paper-chamber", seed: int = 1, duration_s: float = 0.0,
             rate_hz: float = 0.0, profile: str | None = None) -> dict[str, np.ndarray]:
    """Simulate a gyro log: the columns of ``resotherm simulate`` (time_s,
    chamber_temp_c, case_temp_c, freq_hz, rate_dph and the truth columns) as
    numpy arrays, bit for bit the command's. duration_s / rate_hz ≤ 0 keep the
    scenario's; profile: a CSV of time_s, temp_c for the chamber."""
    return _c.simulate(str(scenario), _integer(seed, "seed", 0, 2**64 - 1), _number(duration_s, "duration_s"),
                       _number(rate_hz, "rate_hz"), profile or "")


def _tau_text(taus) -> str:
    if isinstance(taus, str):
        return taus
    if isinstance(taus, numbers.Real):
        taus = [taus]
    return ",".join(repr(float(t)) for t in taus)


class Deviation:
    """An Allan-family analysis (what ``resotherm adev --json`` gives): per τ
    the averaging factor m, number of terms, deviation, noise type α (lag-1
    ACF, B1/R(n) under 30 averages), edf (Greenhall & Riley 2003) and the χ²
    interval [ci_low, ci_high]; the IEEE Std 952 noise parameters."""

    def __init__(self, d: dict):
        self.stat: str = d["stat"]
        self.statistic: str = d["statistic"]
        self.tau0_s: float = d["tau0_s"]
        self.n_samples: int = d["n_samples"]
        self.mean: float = d["mean"]
        self.tau_s: np.ndarray = d["tau_s"]
        self.m: np.ndarray = d["m"]
        self.n_terms: np.ndarray = d["n_terms"]
        self.deviation: np.ndarray = d["deviation"]
        self.alpha: np.ndarray = d["alpha"]
        self.alpha_float: np.ndarray = d["alpha_float"]
        self.alpha_method: list[str] = d["alpha_method"]
        self.edf: np.ndarray = d["edf"]
        self.ci_low: np.ndarray = d["ci_low"]
        self.ci_high: np.ndarray = d["ci_high"]
        self.confidence: float = d["confidence"]
        self.noise_parameters: dict | None = d["noise_parameters"]
        self._json = d["json"]
        self._text = d["text"]

    @property
    def noise_type(self) -> list[str]:
        return [NOISE_TYPES.get(int(a), str(a)) for a in self.alpha]

    def to_json(self) -> str:
        """The JSON document of ``resotherm adev --json`` for this analysis."""
        return self._json

    def to_dict(self) -> dict:
        """The JSON document of ``resotherm adev --json`` as a dict."""
        return json.loads(self._json)

    def __str__(self) -> str:
        return self._text

    def __repr__(self) -> str:
        return (f"<resotherm.Deviation {self.stat}: {len(self.tau_s)} τ from {self.tau_s[0]:g} to "
                f"{self.tau_s[-1]:g} s, {self.n_samples} samples>") if len(self.tau_s) else "<resotherm.Deviation>"


def _is_mapping(data) -> bool:
    return hasattr(data, "keys") and hasattr(data, "__getitem__")


def _is_path(data) -> bool:
    return isinstance(data, (str, os.PathLike))


def _source(data, col, time_col, rate_hz, array_name: str, default_rate_hz=None, topic=None):
    """(data, label, column(s), time_col, rate_hz) for the library: a file's
    path (a CSV, or a PX4 ULog read with topic=), read as the command reads
    --input; a mapping of columns as given (col: the command's --col,
    "rate_dph" by default; the time column time_s when present and neither
    time_col nor rate_hz is given, as the command); or one array as a column
    named `array_name`."""
    if rate_hz is not None:
        rate_hz = _number(rate_hz, "rate_hz", positive=True)
    if time_col is not None and not isinstance(time_col, str):
        raise TypeError(f"time_col must be a column name (str), not {type(time_col).__name__}")
    if topic is not None and not isinstance(topic, str):
        raise TypeError(f"topic must be a ULog topic name (str), not {type(topic).__name__}")
    if _is_path(data):
        path = os.fspath(data)
        return path, path, "rate_dph" if col is None else col, time_col, rate_hz
    if topic is not None:
        raise TypeError(f"topic= picks a topic of a ULog file; {array_name} is not a file's path")
    if _is_mapping(data):
        cols = "rate_dph" if col is None else col
        if time_col is None and rate_hz is None:
            if "time_s" not in list(data.keys()):
                raise ValueError("give rate_hz (Hz) or time_col (a column in s): data has no column 'time_s'")
            time_col = "time_s"
        return data, "data", cols, time_col, rate_hz
    if col is not None or time_col is not None:
        raise TypeError(f"col and time_col name columns of a mapping (a dict or a DataFrame); {array_name} is an "
                        f"array")
    rate_hz = default_rate_hz if rate_hz is None else rate_hz
    if rate_hz is None:
        raise ValueError(f"give rate_hz (Hz) for the array {array_name}")
    return {array_name: _array(data, array_name)}, array_name, array_name, None, rate_hz


def _unit(unit):
    return None if unit is None or unit == "" else str(unit)


def _fields(value):
    if isinstance(value, dict):
        return Fields(value)
    if isinstance(value, list):
        return [_fields(v) for v in value]
    return value


class Fields:
    """A command's JSON document: its keys as attributes (nested documents
    too), ``d["key"]`` as in a dict, and :meth:`to_dict` the document."""

    def __init__(self, doc: dict):
        self._doc = doc
        for key, value in doc.items():
            setattr(self, key, _fields(value))

    def to_dict(self) -> dict:
        """The document as the command's ``--json`` gives it (a copy)."""
        return copy.deepcopy(self._doc)

    def keys(self):
        return self._doc.keys()

    def __getitem__(self, key):
        return self._doc[key]

    def __contains__(self, key):
        return key in self._doc

    def __repr__(self) -> str:
        return f"<resotherm.{type(self).__name__} {', '.join(self._doc)}>"


class Stability(Fields):
    """Bias and bias stability (``resotherm stability --json``): mean,
    stability, tau_s, n_windows, samples_per_window, n_samples, units,
    definition and where the record came from; str() is the command's text."""

    def __init__(self, d: dict):
        super().__init__(json.loads(d["json"]))
        self._json, self._text = d["json"], d["text"]

    def to_json(self) -> str:
        return self._json

    def __getitem__(self, key):
        return self._json if key == "json" else super().__getitem__(key)

    def __str__(self) -> str:
        return self._text


class Noise(Fields):
    """The noise parameters of one or more axes (``resotherm noise
    --format json``): ``axes[i]`` with the fitted model's terms, their
    intervals and τ ranges, the curve's minimum, the slope-line readings
    and the warnings, as the command's document; str() is its table."""

    def __init__(self, d: dict):
        super().__init__(json.loads(d["json"]))
        self._json, self._text = d["json"], d["text"]

    def to_json(self) -> str:
        return self._json

    def __str__(self) -> str:
        return self._text


def deviation(data, rate_hz: float | None = None, stat: str = "oadev", taus="octave", data_type: str = "rate",
              confidence: float = STABLE32_CONFIDENCE, unit: str | None = None, missing: str = "error", *,
              col: str | None = None, time_col: str | None = None, time_jitter: float = 0.01,
              topic: str | None = None) -> Deviation:
    """The Allan analysis of a record (``resotherm adev``): data one array
    (at rate_hz, 1 Hz by default), a mapping of columns (a dict, a pandas
    DataFrame) or a file's path (a CSV, or a PX4 ULog with topic=, read as
    the command reads --input and --topic: its time column ``timestamp``
    and PX4's rad/s unless said otherwise), with col= the column
    ("rate_dph" by default) and time_col= its time column in s, or
    rate_hz=; with neither, time_s if present.
    stat one of :func:`statistics` (adev, oadev, mdev, tdev, hdev the
    non-overlapping and ohdev the overlapping Hadamard deviation, the total
    family, theo1, ...); taus "octave", "decade", "dense[:N]", "all" or τ
    values in s; data_type "rate" (frequency-type samples, e.g. °/h) or
    "phase" (x in s, the command's --kind angle). The numbers are the
    command's, bit for bit (the workflow's own run on the arrays).

    missing, as ``adev --missing``: "error" (a NaN sample is a ValueError)
    or "skip" (NaN samples and gaps of whole steps in the time column are
    missing; only stat="gradev" takes a record with any, with no edf or
    interval; the other statistics raise ValueError saying so, with the
    index of the first missing sample where the command names its line).
    time_jitter: the command's --time-jitter."""
    if col is not None and not isinstance(col, str):
        raise TypeError(f"col must be a column name (str), not {type(col).__name__}")
    data, label, col, time_col, rate_hz = _source(data, col, time_col, rate_hz, "data",
                                                  default_rate_hz=None if _is_path(data) else 1.0, topic=topic)
    if isinstance(taus, str):
        taus_text = taus
    else:
        taus_text = _tau_text(taus)
    return Deviation(_c.deviation_analysis(data, label, str(col), time_col, rate_hz, stat, taus_text, data_type,
                                           _number(confidence, "confidence"), _unit(unit), missing,
                                           _number(time_jitter, "time_jitter", positive=True), topic))


def stability(data, rate_hz: float | None = None, tau_s: float = 10.0, unit: str | None = None, *,
              col: str | None = None, time_col: str | None = None, time_jitter: float = 0.01,
              topic: str | None = None) -> Stability:
    """Bias and bias stability (``resotherm stability``): the mean, and the
    1σ (n−1) of the means of consecutive non-overlapping τ windows (GJB
    2426A). data one array of rates at rate_hz, a mapping of columns or a
    file's path (a CSV, or a ULog with topic=, as :func:`deviation`), with
    col= ("rate_dph" by default) and time_col= (s) or rate_hz= (with
    neither, time_s if present). The numbers are the command's, bit for
    bit; the result has its JSON document's fields (mean, stability, tau_s,
    n_windows, samples_per_window, ...) and ``to_dict()``."""
    if col is not None and not isinstance(col, str):
        raise TypeError(f"col must be a column name (str), not {type(col).__name__}")
    data, label, col, time_col, rate_hz = _source(data, col, time_col, rate_hz, "rate", topic=topic)
    return Stability(_c.stability(data, label, str(col), time_col, rate_hz, _number(tau_s, "tau_s", positive=True),
                                  _unit(unit), _number(time_jitter, "time_jitter", positive=True), topic))


def noise(data, *, col="rate_dph", time_col: str | None = None, rate_hz: float | None = None,
          unit: str | None = None, confidence: float = 0.95, time_jitter: float = 0.01,
          topic: str | None = None) -> Noise:
    """Gyro noise parameters for navigation filters (``resotherm noise``):
    per axis the noise model fitted to the whole overlapping Allan variance
    curve (N, B, K, Q, R where they show, each with its interval and τ
    range), the curve's minimum, the IEEE 952 slope-line readings beside it
    and the warnings. data: a mapping of columns (a dict, a DataFrame) or
    a file's path (a CSV, or a ULog with topic=, as :func:`deviation`);
    col: the axes, a list or "gx_dps,gy_dps,gz_dps"; time_col (s) or
    rate_hz as for :func:`stability`; unit as the command's --unit."""
    if not _is_mapping(data) and not _is_path(data):
        data = {"rate": _array(data, "data")}
        col = "rate" if col == "rate_dph" else col
    if isinstance(col, str):
        cols = col.split(",")
    elif isinstance(col, (list, tuple)) and all(isinstance(c, str) for c in col):
        cols = list(col)
    else:
        raise TypeError(f"col must be a column name, \"a,b,c\" or a list of names, not {col!r}")
    data, label, cols, time_col, rate_hz = _source(data, cols, time_col, rate_hz, "data", topic=topic)
    if not (0 < _number(confidence, "confidence") < 1):
        raise ValueError(f"confidence must be in (0, 1), not {confidence!r}")
    return Noise(_c.noise(data, label, cols, time_col, rate_hz, _unit(unit), float(confidence),
                          _number(time_jitter, "time_jitter", positive=True), topic))


def read_log(path, topic: str | None = None, *, as_dataframe: bool = False):
    """A log's columns as float64 numpy arrays: a CSV file's every column
    (by its header), or a PX4 ULog's topic ("sensor_gyro" or
    "sensor_gyro:1"; its fields as pyulog names them, x, gyro_rad[0], with
    time_s, the timestamp in s, first). A dict, or a pandas DataFrame with
    as_dataframe=True. A ULog without topic= raises ValueError listing its
    topics."""
    return _c.read_log(os.fspath(path), topic, bool(as_dataframe))


def noise_parameters(data=None, rate_hz: float = 1.0, *, tau_s=None, deviation=None, unit: str = "",
                     slope_tolerance: float = 0.2, min_points: int = 2) -> dict:
    """IEEE Std 952 Annex C noise parameters (Q, N, B, K, R) read from an
    Allan deviation curve: give the rate record (its overlapping ADEV on the
    "dense" grid is read) or the curve (tau_s=, deviation=, or deviation= a
    :class:`Deviation`). Values in u·s, u·√s, u, u/√s, u/s for a rate in u;
    unit="dph" adds °, °/√h, °/h, °/h/√h, °/h²."""
    if isinstance(deviation, Deviation):
        tau_s, deviation = deviation.tau_s, deviation.deviation
    elif data is not None:
        d = globals()["deviation"](data, rate_hz=rate_hz, stat="oadev", taus="dense")
        tau_s, deviation = d.tau_s, d.deviation
    if tau_s is None or deviation is None:
        raise ValueError("noise_parameters: give data and rate_hz, or tau_s and deviation")
    return _c.noise_parameters(_array(tau_s, "tau_s"), _array(deviation, "deviation"), unit,
                               _number(slope_tolerance, "slope_tolerance", positive=True),
                               _integer(min_points, "min_points", 1, 1000))


def report(out_dir: str, model: Model | str | None = None, chamber: str | None = None, run: str | None = None,
           tau_s: float = 10.0, title: str = "resotherm report", topic: str | None = None,
           temp_col: str | None = None) -> dict:
    """The HTML report (``resotherm report``) into out_dir: model a Model
    or a MODEL.json path; chamber: the chamber log; run: a run to
    compensate; each a CSV or a PX4 ULog (FILE.ulg) read with topic
    'NAME[:INSTANCE]' (time `timestamp`, µs). temp_col: the chamber log's
    temperature column (default chamber_temp_c). Returns index (the page's
    path), figures, run_samples, stability_before / stability_after at
    tau_s, rate_unit."""
    obj = model if isinstance(model, Model) else None
    path = model if isinstance(model, str) else ""
    return _c.report(str(out_dir), obj, path, chamber or "", run or "", topic or "", temp_col or "", float(tau_s),
                     title)
