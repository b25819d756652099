"""resotherm.allantools.gradev against a direct numpy implementation of
allantools' gradev written here from its documented definition (allantools
gradev/calc_gradev_phase: the overlapping second differences of the phase
that are not NaN, σ² = Σ v²/(2n·τ²), n their count; frequency data
integrated by cumsum; errs the χ² bounds with SP 1065 Table 5's edf for the
non-NaN phase points), with and without NaN gaps, on phase and freq input:
τ grid and ns exactly, devs and both bounds to 1e-9 relative."""
import math

import numpy as np
import pytest

import numpy_reference as ref
import resotherm.allantools as at

RTOL = 1e-9


def _gamma_p(a, x):
    """Regularised lower incomplete gamma P(a, x): series below a + 1, else
    the continued fraction of Q (Numerical Recipes §6.2)."""
    if x <= 0:
        return 0.0
    log_front = -x + a * math.log(x) - math.lgamma(a)
    if x < a + 1:
        term = total = 1.0 / a
        k = a
        while abs(term) > 1e-17 * abs(total):
            k += 1
            term *= x / k
            total += term
        return total * math.exp(log_front)
    b, c, d = x + 1 - a, 1e300, 1 / (x + 1 - a)
    h = d
    for i in range(1, 100000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1 / d
        h *= d * c
        if abs(d * c - 1) < 1e-16:
            break
    return 1.0 - math.exp(log_front) * h


def chi2_ppf(p, k):
    lo, hi = 0.0, max(1.0, 2.0 * k)
    while _gamma_p(k / 2, hi / 2) < p:
        hi *= 2
    for _ in range(400):
        mid = 0.5 * (lo + hi)
        if _gamma_p(k / 2, mid / 2) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    return 0.5 * (lo + hi)


def table5_edf(n, m, alpha):
    """NIST SP 1065 Table 5 (allantools' edf_simple), α ∈ {2, 0, −2}; else N − 1."""
    n, m = float(n), float(m)
    if alpha == 2:
        return (n + 1) * (n - 2 * m) / (2 * (n - m))
    if alpha == 0:
        return (3 * (n - 1) / (2 * m) - 2 * (n - 2) / n) * 4 * m * m / (4 * m * m + 5)
    if alpha == -2:
        return (n - 2) / (m * (n - 3) ** 2) * ((n - 1) ** 2 - 3 * m * (n - 1) + 4 * m * m)
    return n - 1


def direct_gradev(data, rate=1.0, data_type="phase", taus=None, ci=0.9, noisetype="wp"):
    x = np.asarray(data, dtype=float)
    if data_type == "freq":  # allantools' frequency2phase: a NaN propagates to every later point
        x = np.concatenate(([0.0], np.cumsum(x) / rate))
    alpha = {"wp": 2, "wf": 0, "fp": -2}.get(noisetype)
    n_points = int(np.count_nonzero(~np.isnan(x)))
    tail = min(abs(ci), abs(ci - 1)) / 2
    taus_out, devs, lows, highs, ns = [], [], [], [], []
    for m in ref.grid(len(x), rate, taus):
        if 2 * m >= len(x):  # no term (allantools: n = 1, dropped)
            continue
        v = x[2 * m:] - 2 * x[m:len(x) - m] + x[:len(x) - 2 * m]
        v = v[~np.isnan(v)]
        if len(v) <= 1:
            continue
        dev = np.sqrt(np.dot(v, v) / (2.0 * len(v))) * rate / m
        edf = table5_edf(n_points, m, alpha)
        taus_out.append(m / rate), devs.append(dev), ns.append(len(v))
        if not edf > 0:  # Table 5 beyond its range (few points left, large m): no interval, as scipy's NaN
            lows.append(math.nan), highs.append(math.nan)
            continue
        lows.append(dev * math.sqrt(edf / chi2_ppf(1 - tail, edf)))
        highs.append(dev * math.sqrt(edf / chi2_ppf(tail, edf)))
    return np.array(taus_out), np.array(devs), [np.array(lows), np.array(highs)], np.array(ns, dtype=float)


def same(got, want):
    t, d, (lo, hi), n = got
    t0, d0, (lo0, hi0), n0 = want
    np.testing.assert_array_equal(t, t0)
    np.testing.assert_array_equal(n, n0)
    np.testing.assert_allclose(d, d0, rtol=RTOL, atol=0)
    np.testing.assert_allclose(lo, lo0, rtol=RTOL, atol=0)
    np.testing.assert_allclose(hi, hi0, rtol=RTOL, atol=0)
    assert len(t) > 0


def record(n, seed=3):
    rng = np.random.default_rng(seed)
    y = 1e-11 * rng.normal(size=n) + 1e-12 * np.cumsum(rng.normal(size=n)) + 2e-10
    return y, ref.to_phase(y, 10.0, "freq")


def with_gaps(v, seed=5):
    v = v.copy()
    rng = np.random.default_rng(seed)
    v[rng.choice(len(v), size=len(v) // 20, replace=False)] = np.nan
    v[len(v) // 3:len(v) // 3 + 50] = np.nan
    return v


def test_the_chi2_quantile_written_here_is_right():
    # χ²(2) is exponential: quantile −2 ln(1 − p); χ²(1) at 0.6827 is 1 (±1σ of a normal law).
    assert chi2_ppf(0.3, 2) == pytest.approx(-2 * math.log(0.7), rel=1e-12)
    assert chi2_ppf(math.erf(1 / math.sqrt(2)), 1) == pytest.approx(1.0, rel=1e-10)


@pytest.mark.parametrize("data_type", ["phase", "freq"])
def test_without_gaps_gradev_is_oadev_with_allantools_error_bounds(data_type):
    for n, taus in ((3000, None), (3000, "decade"), (600, "all"), (3000, [0.1, 0.25, 1.0, 7.3, 100.0])):
        y, x = record(n)
        data = x if data_type == "phase" else y
        got = at.gradev(data, rate=10.0, data_type=data_type, taus=taus)
        same(got, direct_gradev(data, rate=10.0, data_type=data_type, taus=taus))
        t, d, _, n = at.oadev(data, rate=10.0, data_type=data_type, taus=taus)
        np.testing.assert_array_equal(got[0], t)
        np.testing.assert_array_equal(got[3], n)
        np.testing.assert_allclose(got[1], d, rtol=RTOL)


def test_phase_gaps_drop_the_terms_that_touch_a_missing_point():
    for n, taus in ((3000, None), (600, "all")):
        xg = with_gaps(record(n)[1])
        same(at.gradev(xg, rate=10.0, taus=taus), direct_gradev(xg, rate=10.0, taus=taus))
    _, x = record(3000)
    xg = with_gaps(x)
    _, _, _, n_full = at.gradev(x, rate=10.0)
    _, _, _, n_gap = at.gradev(xg, rate=10.0)
    assert np.all(n_gap[: len(n_full)] < n_full[: len(n_gap)])


def test_freq_gaps_follow_allantools_cumsum_every_term_after_the_first_nan_is_lost():
    y, _ = record(3000)
    yg = y.copy()
    yg[2000] = np.nan
    got = at.gradev(yg, rate=10.0, data_type="freq")
    same(got, direct_gradev(yg, rate=10.0, data_type="freq"))
    m = np.round(got[0] * 10.0)
    np.testing.assert_array_equal(got[3], 2001 - 2 * m)  # the phase points x_0..x_2000 only


@pytest.mark.parametrize("noisetype", ["wp", "wf", "fp", "ff", "rf"])
def test_noise_types_and_confidence_as_allantools_maps_them(noisetype):
    _, x = record(1000, seed=11)
    xg = with_gaps(x, seed=12)
    for ci in (0.9, 0.6826894921370859):
        got = at.gradev(xg, rate=1.0, taus="octave", ci=ci, noisetype=noisetype)
        same(got, direct_gradev(xg, rate=1.0, taus="octave", ci=ci, noisetype=noisetype))
        _, d, (lo, hi), _ = got
        assert np.all(lo < d) and np.all(d < hi)


def test_returns_allantools_shapes_and_defaults():
    _, x = record(500)
    out = at.gradev(x)  # rate=1.0, data_type="phase", taus=None (octave), ci=0.9, noisetype="wp"
    assert isinstance(out, tuple) and len(out) == 4
    taus, devs, (err_lo, err_hi), ns = out
    assert isinstance(out[2], list) and len(out[2]) == 2
    for a in (taus, devs, err_lo, err_hi, ns):
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and len(a) == len(taus)
    np.testing.assert_array_equal(taus, [1, 2, 4, 8, 16, 32, 64, 128])  # 256: 501 − 512 < 2 terms
    with pytest.raises(Exception, match="unknown data_type"):
        at.gradev(x, data_type="frequency")
