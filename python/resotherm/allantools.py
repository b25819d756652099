"""A drop-in for allantools (https://github.com/aewallin/allantools) on
resotherm's C++ Allan family:

    import resotherm.allantools as allantools
    taus, devs, errs, ns = allantools.oadev(phase, rate=1.0, data_type="phase", taus="octave")

Same names, signatures, defaults and return values as allantools: ``data``
is phase (x in s, data_type="phase", the default) or fractional frequency
(data_type="freq"); ``rate`` the sample rate in Hz; ``taus`` a list/array of
τ in s or "all", "octave", "decade", "log10" (allantools' tau_generator: m =
round(τ·rate), 0 < m < len(phase), unique, sorted; results with n ≤ 1 terms
dropped); errs = dev/√n and ns as allantools computes them.

Where allantools departs from NIST SP 1065 / Stable32 this module follows
allantools (see each docstring): its τ grids run to m < len(phase) (Stable32
stops at N/4 or N/5), and a τ off the sample grid is rounded to the nearest
m; totdev goes to m = len(phase) − 1 (SP 1065/Stable32: N/2) and theo1
takes every even m ≥ 2 (SP 1065: m ≥ 10) — the library's extended reach
(analysis::Reach); the total deviations carry no bias correction.

The functions come from a table keyed by the library's statistic names
(analysis::name(Statistic), listed by resotherm.statistics()): a statistic
added to the library becomes available here by its entry in
_LIBRARY_PROVIDES. A function whose statistic the library lacks raises
NotImplementedError naming it.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import _resotherm as _c

__all__ = ["adev", "oadev", "mdev", "hdev", "ohdev", "tdev", "totdev", "mtotdev", "ttotdev", "htotdev",
           "theo1", "mtie", "tierms", "gradev", "pdev", "tau_generator", "frequency2phase",
           "phase2frequency", "available"]

# Library statistic (analysis::name) -> the allantools function it computes.
# One entry per statistic.
_LIBRARY_PROVIDES = {
    "adev": "adev",
    "oadev": "oadev",
    "mdev": "mdev",
    "tdev": "tdev",
    "hdev": "hdev",      # non-overlapping Hadamard, SP 1065 eq. (17)
    "ohdev": "ohdev",    # overlapping Hadamard, SP 1065 eq. (18)
    "totdev": "totdev",
    "mtotdev": "mtotdev",
    "ttotdev": "ttotdev",
    "htotdev": "htotdev",
    "theo1": "theo1",
    "mtie": "mtie",
    "tierms": "tierms",
    "gradev": "gradev",
    "pdev": "pdev",
}


@functools.lru_cache(maxsize=None)
def _library() -> dict[str, dict]:  # fixed for the module's life: asked once
    return {s["name"]: s for s in _c.statistics()}


def _provider(function: str) -> str | None:
    """The library statistic that computes allantools' `function`, or None.

    Today's library calls its overlapping Hadamard deviation "hdev": it
    serves allantools' ohdev while the library has no "ohdev", and
    allantools' (non-overlapping) hdev only from a library "hdev" whose
    variance kind is non-overlapping."""
    lib = _library()
    hadamard_overlapping = lib.get("hdev", {}).get("overlapping", False)
    for name, provides in _LIBRARY_PROVIDES.items():
        if provides != function or name not in lib:
            continue
        if name == "hdev" and hadamard_overlapping:
            continue
        return name
    if function == "ohdev" and "ohdev" not in lib and hadamard_overlapping:
        return "hdev"
    return None


def available() -> dict[str, str | None]:
    """allantools function -> the library statistic computing it (None: not yet)."""
    return {f: _provider(f) for f in _SPECS}


# ---------------------------------------------------------------------------
# allantools' conventions, per function: how many terms n it reports at
# averaging factor m for len(phase) = n_phase points (results with n ≤ 1 are
# dropped, allantools' remove_small_ns), its error bars, its τ-grid options.

def _ceil_div(a: int, b: int) -> int:
    return -(-a // b) if a > 0 else 0


@dataclass(frozen=True)
class _Spec:
    n: Callable[[int, int], float]             # (n_phase, m) -> allantools' ns
    err: Callable[[float, float, int, int], float] = lambda dev, n, n_phase, m: dev / np.sqrt(n)
    even: bool = False                          # theo1: even m only
    max_m_third: bool = False                   # mtotdev, ttotdev, htotdev: m ≤ len/3
    grid_on_freq: bool = False                  # htotdev: the grid of the frequency data
    doc: str = ""


_SPECS: dict[str, _Spec] = {
    "adev": _Spec(lambda n, m: _ceil_div(n - 2 * m, m),
                  doc="Allan deviation (non-overlapping), NIST SP 1065 eq. (6)-(7)."),
    "oadev": _Spec(lambda n, m: max(n - 2 * m, 0),
                   doc="Overlapping Allan deviation, NIST SP 1065 eq. (11)."),
    "mdev": _Spec(lambda n, m: max(n - 3 * m, 0) + 1,
                  doc="Modified Allan deviation, NIST SP 1065 eq. (14)."),
    "tdev": _Spec(lambda n, m: max(n - 3 * m, 0) + 1,
                  doc="Time deviation τ/√3·MDEV (s), NIST SP 1065 eq. (15)."),
    "hdev": _Spec(lambda n, m: max(_ceil_div(n - 3 * m, m), 1),
                  doc="Hadamard deviation (non-overlapping), NIST SP 1065 eq. (17)-(18) with stride m."),
    "ohdev": _Spec(lambda n, m: max(n - 3 * m, 1),
                   doc="Overlapping Hadamard deviation, NIST SP 1065 eq. (20)."),
    "totdev": _Spec(lambda n, m: n - 2,
                    doc="Total deviation, NIST SP 1065 eq. (25). As allantools: no bias correction, "
                        "n = len(phase) − 2 at every τ."),
    "mtotdev": _Spec(lambda n, m: max(n - 3 * m + 1, 0), max_m_third=True,
                     doc="Modified total deviation, NIST SP 1065 eq. (27). As allantools: no bias "
                         "correction, m ≤ len(phase)/3."),
    "ttotdev": _Spec(lambda n, m: max(n - 3 * m + 1, 0), max_m_third=True,
                     doc="Time total deviation τ/√3·MTOTDEV (s), NIST SP 1065 eq. (28) (allantools: "
                         "SP 1065 has τ³ there by mistake)."),
    "htotdev": _Spec(lambda n, m: (n - 3) if m == 1 else max((n - 1) - 3 * m + 1, 0),
                     max_m_third=True, grid_on_freq=True,
                     doc="Hadamard total deviation. As allantools: the overlapping Hadamard deviation "
                         "at m = 1, no bias correction, the τ grid on the frequency data, m ≤ N/3."),
    "theo1": _Spec(lambda n, m: (n - m) * m / 2, even=True,
                   err=lambda dev, n, n_phase, m: dev / np.sqrt(n_phase - m),
                   doc="Theo1, NIST SP 1065 eq. (30). As allantools: even m only, τ = m/rate "
                       "(Stable32 reports 0.75·m·τ0), no bias correction, ns = (N − m)·m/2, "
                       "errs = dev/√(N − m)."),
    "mtie": _Spec(lambda n, m: n - m, doc="Maximum time interval error (s), allantools' definition: "
                                          "max over windows of m + 1 phase points of max − min. As "
                                          "allantools: frequency data lose their mean before they are "
                                          "integrated (frequency2phase); `resotherm adev --stat mtie` keeps "
                                          "it (NIST SP 1065: the phase as the data give it)."),
    "tierms": _Spec(lambda n, m: n - m, err=lambda dev, n, n_phase, m: np.zeros(len(dev)),
                    doc="RMS time interval error (s): √mean((x[i+m] − x[i])²). As allantools: errs are 0 "
                        "(one per τ), frequency data lose their mean first (see mtie)."),
    "gradev": _Spec(lambda n, m: max(n - 2 * m, 0),
                    doc="Gap-resistant overlapping Allan deviation (NaN gaps skipped); errs are "
                        "[err_lo, err_hi] from allantools' simple edf and a χ² interval at `ci`."),
    "pdev": _Spec(lambda n, m: max(n - 2, 0) if m == 1 else max(n - 2 * m, 0),
                  doc="Parabolic deviation (Vernotte 2015/2020); equals OADEV at m = 1."),
}


def frequency2phase(freqdata, rate):
    """Phase x (s) from fractional frequency, as allantools: leading and
    trailing NaN trimmed, the mean frequency removed (allantools does, for
    precision), x[0] = 0, x[k] = Σ_{i<k} (y_i − ȳ) / rate."""
    dt = 1.0 / float(rate)
    y = np.asarray(freqdata, dtype=float)
    present = np.flatnonzero(~np.isnan(y))
    y = y[present[0]:present[-1] + 1] if len(present) else y[:0]
    y = y - np.nanmean(y) if len(y) else y
    return np.insert(np.cumsum(y) * dt, 0, 0)


def phase2frequency(phase, rate):
    """Fractional frequency from phase: y_i = (x[i+1] − x[i])·rate."""
    return np.diff(np.asarray(phase)) * float(rate)


def tau_generator(data, rate, taus=None, v=False, even=False, maximum_m=-1):
    """allantools' τ-list rules: returns (data, m, taus) with m = round(τ·rate),
    0 < m < len(data), m ≤ maximum_m, unique and sorted; taus = m/rate."""
    if rate == 0:
        raise RuntimeError("Warning! rate==0")
    n = len(data)
    if taus is None or (isinstance(taus, list) and taus == []):
        taus = "octave"
    if isinstance(taus, np.ndarray) or (isinstance(taus, (list, tuple)) and len(taus)):
        pass
    elif taus == "all":
        taus = (1.0 / rate) * np.linspace(1.0, n, n)
    elif taus == "octave":
        maxn = np.floor(np.log2(n))
        taus = (1.0 / rate) * np.logspace(0, int(maxn), int(maxn + 1), base=2.0)
    elif taus == "log10":
        maxn = np.log10(n)
        taus = (1.0 / rate) * np.logspace(0, maxn, int(10 * maxn), base=10.0)
    elif taus == "decade":
        maxn = np.floor(np.log10(n))
        taus = [f * (1.0 / rate) * pow(10.0, k) for k in range(int(maxn + 1)) for f in (1.0, 2.0, 4.0)]
    taus = np.array(taus, dtype=float)
    rate = float(rate)
    if maximum_m == -1:
        maximum_m = n
    m = np.round(taus * rate)
    m = np.unique(m[(m < n) & (m > 0) & (m <= maximum_m)])
    taus2 = m / rate
    if even:
        keep = (m % 2) == 0
        m, taus2 = m[keep], taus2[keep]
    return data, m, taus2


def _check_data_type(data_type):
    if data_type not in ("phase", "freq"):
        raise ValueError("unknown data_type: " + str(data_type))


class RateError(ValueError, RuntimeError):
    """A rate that is not a finite number > 0: a ValueError, and the
    RuntimeError allantools raises for rate = 0 (code that catches that
    still does)."""


def _check_rate(rate) -> float:
    """rate as a float; RateError naming it unless a finite number > 0."""
    try:
        r = float(rate)
    except (TypeError, ValueError):
        raise TypeError(f"rate must be a number (Hz), not {type(rate).__name__}") from None
    if not (math.isfinite(r) and r > 0):
        raise RateError(f"rate must be a finite number > 0 (Hz), not {r!r}")
    return r


def _samples(data) -> np.ndarray:
    """data as a one-dimensional float64 array (no copy of one already so);
    TypeError or ValueError with a plain message otherwise."""
    try:
        a = np.asarray(data, dtype=float)
    except (TypeError, ValueError) as e:
        raise TypeError(f"data must be an array of numbers ({e})") from None
    if a.ndim != 1:
        raise ValueError(f"data must be a one-dimensional array, not {a.ndim}-dimensional")
    if a.size == 0:
        raise ValueError("data is empty")
    return a


def _grid(function: str, n_phase: int, rate: float, taus):
    """allantools' grid for `function` on n_phase points: (m as a list of
    int, m as floats, taus, ns), results with ns ≤ 1 dropped."""
    spec = _SPECS[function]
    n_grid = n_phase - 1 if spec.grid_on_freq else n_phase
    maximum_m = float(n_grid) / 3.0 if spec.max_m_third else -1
    _, ms, _ = tau_generator(range(n_grid), rate, taus, even=spec.even, maximum_m=maximum_m)
    ms = [int(m) for m in ms]
    ms = [m for m in ms if spec.n(n_phase, m) > 1]
    m_float = np.array(ms, dtype=float)
    ns = np.array([float(spec.n(n_phase, m)) for m in ms], dtype=float)
    return ms, m_float, m_float / rate, ns


# A named grid ("octave", ...) depends on the length and rate only: kept for
# repeated calls (a notebook's loop; the Python side of a call at 10^5 points
# was a fifth of it). Callers copy what they hand out.
_named_grid = functools.lru_cache(maxsize=64)(_grid)


def _compute(function: str, data, rate, data_type, taus):
    spec = _SPECS[function]
    _check_data_type(data_type)
    stat = _provider(function)
    if stat is None:
        missing = "ohdev (or an overlapping hdev)" if function == "ohdev" else function
        if function == "hdev":
            missing = "hdev (non-overlapping; today's library hdev is the overlapping one, see ohdev)"
        raise NotImplementedError(f"resotherm.allantools.{function}: the resotherm library has no statistic "
                                  f"{missing} yet (analysis::Statistic)")
    data = _samples(data)
    rate = _check_rate(rate)
    if data_type == "freq" and function in ("mtie", "tierms"):
        # Of the phase: allantools' (the mean frequency removed).
        data, data_type = frequency2phase(data, rate), "phase"
    n_phase = len(data) + (1 if data_type == "freq" else 0)
    grid = _named_grid if taus is None or isinstance(taus, str) else _grid
    ms, m_float, taus_used, ns = grid(function, n_phase, rate, taus)
    if ms:
        _, devs, _ = _c.allan_at(stat, data, rate, ms, "phase" if data_type == "phase" else "rate",
                                 reach="extended")
    else:
        devs = np.zeros(0)
    errs = np.asarray(spec.err(devs, ns, n_phase, m_float), dtype=float)
    return taus_used.copy(), devs, errs, ns.copy()


def _make(function: str):
    def f(data, rate=1.0, data_type="phase", taus=None):
        return _compute(function, data, rate, data_type, taus)

    f.__name__ = f.__qualname__ = function
    f.__doc__ = (f"{_SPECS[function].doc}\n\n"
                 f"{function}(data, rate=1.0, data_type=\"phase\", taus=None) -> (taus, devs, errs, ns), as "
                 f"allantools.{function}. Computed by the resotherm library's statistic "
                 f"'{_provider(function) or 'not available yet'}'.")
    return f


adev = _make("adev")
oadev = _make("oadev")
mdev = _make("mdev")
tdev = _make("tdev")
hdev = _make("hdev")
ohdev = _make("ohdev")
totdev = _make("totdev")
mtotdev = _make("mtotdev")
ttotdev = _make("ttotdev")
htotdev = _make("htotdev")
theo1 = _make("theo1")
mtie = _make("mtie")
tierms = _make("tierms")
pdev = _make("pdev")


# allantools' gradev: noisetype -> α of its simple edf ('fp' is −2 there,
# not +1; any other name: N − 1 degrees of freedom).
_GRADEV_ALPHA = {"wp": 2, "wf": 0, "fp": -2}


def _edf_simple(n_points, m, alpha):
    """NIST SP 1065 Table 5 as allantools' ci.edf_simple: N phase points
    (gradev: the non-NaN ones), factor m; α outside Table 5's (None): N − 1.
    The library's analysis::simple_edf at allantools' range (any m)."""
    return _c.simple_edf(alpha, int(m), int(n_points), "allantools")


def _chi2_bounds(dev, edf, ci):
    """(low, high) of σ at two-sided confidence ci with edf degrees of
    freedom, SP 1065 eq. (45), as allantools' ci.confidence_interval; NaN
    where the edf is not a positive number."""
    if not (edf > 0):
        return (float("nan"), float("nan"))
    tail = min(abs(ci), abs(ci - 1)) / 2
    return (dev * np.sqrt(edf / _c.chi2_quantile(1 - tail, edf)), dev * np.sqrt(edf / _c.chi2_quantile(tail, edf)))


def gradev(data, rate=1.0, data_type="phase", taus=None, ci=0.9, noisetype="wp"):
    """Gap-resistant overlapping Allan deviation (allantools' gradev, after
    Sesia et al.): NaN samples are missing, and σ² is the mean of the squared
    overlapping second differences x[i+2m] − 2x[i+m] + x[i] that are not NaN,
    over 2τ²; ns counts them. Without NaN it is oadev.

    gradev(data, rate=1.0, data_type="phase", taus=None, ci=0.9, noisetype="wp")
    -> (taus, devs, [err_lo, err_hi], ns), as allantools.gradev; the grid is
    allantools' (tau_generator on the phase, results with ns ≤ 1 dropped).

    As allantools: frequency data are integrated by cumsum first, so a NaN
    makes every later phase point NaN and only the terms before the first
    gap count (give phase data; `resotherm adev --missing skip --stat
    gradev` takes a gapped rate record, each term needing only its own 2m
    samples).

    err_lo, err_hi are the bounds (not distances) of the χ² interval at
    confidence ci with allantools' simple edf (NIST SP 1065 Table 5 with N
    the non-NaN phase points; noisetype 'wp' α = 2, 'wf' 0, 'fp' −2 as
    allantools maps it, otherwise N − 1 degrees of freedom). allantools'
    own gradev passes ci and edf to ci.confidence_interval in swapped order
    (its source as read), which makes its bounds NaN for
    edf > 3; here they are the interval its code means to compute."""
    _check_data_type(data_type)
    if _provider("gradev") is None:
        raise NotImplementedError("resotherm.allantools.gradev: the resotherm library has no statistic "
                                  "gradev yet (analysis::Statistic)")
    data = _samples(data)
    rate = _check_rate(rate)
    phase = data if data_type == "phase" else frequency2phase(data, rate)
    _, ms, _ = tau_generator(phase, rate, taus)
    ms = [int(m) for m in ms if 2 * int(m) <= len(phase) - 1]  # larger m: no term (allantools: n = 1, dropped)
    if ms:
        _, devs, ns = _c.gradev_at(phase, rate, ms, "phase")
        ns = np.asarray(ns, dtype=float)
    else:
        devs, ns = np.zeros(0), np.zeros(0)
    keep = ns > 1
    ms, devs, ns = np.asarray(ms, dtype=float)[keep], np.asarray(devs)[keep], ns[keep]
    n_points = int(np.count_nonzero(~np.isnan(phase)))
    alpha = _GRADEV_ALPHA.get(noisetype)
    bounds = [_chi2_bounds(d, _edf_simple(n_points, m, alpha), ci) for d, m in zip(devs, ms)]
    err_lo = np.array([b[0] for b in bounds], dtype=float)
    err_hi = np.array([b[1] for b in bounds], dtype=float)
    return ms / rate, devs, [err_lo, err_hi], ns
