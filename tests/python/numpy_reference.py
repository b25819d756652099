"""Direct numpy implementations of the 15 allantools statistics, written
from NIST SP 1065 (Riley 2008) and allantools' documented conventions (its
τ grid, term counts n, error bars dev/√n), to check resotherm.allantools
against and to time it against. Phase x in s, τ0 = 1/rate; each function
takes phase data and returns (taus, devs, errs, ns) like allantools.

They are vectorised where that is plain numpy (one pass per τ), and kept
independent of resotherm: the τ grid is re-derived here too.
"""
import numpy as np
from numpy.lib.stride_tricks import sliding_window_view


def to_phase(data, rate, data_type, dtype=float, remove_mean=False):
    """remove_mean: the mean frequency first, as allantools' frequency2phase."""
    data = np.asarray(data, dtype=dtype)
    if data_type == "phase":
        return data
    if remove_mean:
        data = data - np.mean(data)
    if data_type == "freq":  # SP 1065 eq. (5): x_k = τ0·Σ_{i<k} y_i, x_0 = 0
        return np.concatenate((np.zeros(1, dtype=dtype), np.cumsum(data) / rate))
    raise ValueError(data_type)


def grid(n, rate, taus=None, even=False, maximum_m=None):
    """allantools' τ list: m = round(τ·rate) with 0 < m < n (n: points the
    grid is built on), m ≤ maximum_m, unique; "octave" 2^k up to 2^⌊log2 n⌋,
    "decade" 1, 2, 4 × 10^k up to 10^⌊log10 n⌋, "all" 1..n."""
    if taus is None or (isinstance(taus, list) and not taus):
        taus = "octave"
    if isinstance(taus, str):
        if taus == "all":
            m = np.arange(1, n + 1, dtype=float)
        elif taus == "octave":
            m = 2.0 ** np.arange(0, int(np.log2(n)) + 1)
        elif taus == "decade":
            m = np.array([f * 10.0 ** k for k in range(int(np.log10(n)) + 1) for f in (1, 2, 4)])
        elif taus == "log10":
            top = np.log10(n)
            m = np.logspace(0, top, int(10 * top))
        else:
            raise ValueError(taus)
    else:
        m = np.asarray(taus, dtype=float) * rate
    m = np.round(m)
    ok = (m > 0) & (m < n)
    if maximum_m is not None:
        ok &= m <= maximum_m
    m = np.unique(m[ok]).astype(int)
    if even:
        m = m[m % 2 == 0]
    return m


def _finish(ms, devs, ns, rate, errs=None):
    ms, devs, ns = np.asarray(ms, dtype=float), np.asarray(devs, dtype=float), np.asarray(ns, dtype=float)
    errs = devs / np.sqrt(ns) if errs is None else np.asarray(errs, dtype=float)
    keep = ns > 1
    return ms[keep] / rate, devs[keep], errs[keep], ns[keep]


def _second_diff(x, m, stride):
    """x[i+2m] − 2x[i+m] + x[i] for i = 0, stride, 2·stride, ..."""
    a, b, c = x[2 * m::stride], x[m::stride], x[::stride]
    n = min(len(a), len(b), len(c))
    return a[:n] - 2 * b[:n] + c[:n]


def _third_diff(x, m, stride):
    a, b, c, d = x[3 * m::stride], x[2 * m::stride], x[m::stride], x[::stride]
    n = min(len(a), len(b), len(c), len(d))
    return a[:n] - 3 * b[:n] + 3 * c[:n] - d[:n]


def _allan(x, rate, taus, overlapping):
    ms = grid(len(x), rate, taus)
    devs, ns = [], []
    for m in ms:  # SP 1065 eq. (7) (stride m) and (11) (stride 1)
        v = _second_diff(x, m, 1 if overlapping else m)
        n = max(len(v), 1)
        devs.append(np.sqrt(np.dot(v, v) / (2.0 * n)) * rate / m)
        ns.append(n)
    return _finish(ms, devs, ns, rate)


def adev(data, rate=1.0, data_type="phase", taus=None):
    return _allan(to_phase(data, rate, data_type), rate, taus, False)


def oadev(data, rate=1.0, data_type="phase", taus=None):
    return _allan(to_phase(data, rate, data_type), rate, taus, True)


def _hadamard(x, rate, taus, overlapping):
    ms = grid(len(x), rate, taus)
    devs, ns = [], []
    for m in ms:  # SP 1065 eq. (18) with stride m, (20) with stride 1
        v = _third_diff(x, m, 1 if overlapping else m)
        n = max(len(v), 1)
        devs.append(np.sqrt(np.dot(v, v) / (6.0 * n)) * rate / m)
        ns.append(n)
    return _finish(ms, devs, ns, rate)


def hdev(data, rate=1.0, data_type="phase", taus=None):
    return _hadamard(to_phase(data, rate, data_type), rate, taus, False)


def ohdev(data, rate=1.0, data_type="phase", taus=None):
    return _hadamard(to_phase(data, rate, data_type), rate, taus, True)


def mdev(data, rate=1.0, data_type="phase", taus=None, exact=True):
    """SP 1065 eq. (14): the inner sums Σ_{i=j}^{j+m−1} (x_{i+2m} − 2x_{i+m} + x_i)
    as differences of one running sum C of x (exact: in long double, since C
    grows like N·x while the sums are of order m·Δ²x; the benchmark times
    the plain float64 version, exact=False)."""
    wide = np.longdouble if exact else float
    x = to_phase(data, rate, data_type, dtype=wide)
    c = np.concatenate((np.zeros(1, dtype=wide), np.cumsum(x)))
    ms = grid(len(x), rate, taus)
    devs, ns = [], []
    for m in ms:
        n = len(x) - 3 * m + 1
        if n < 1:
            devs.append(0.0), ns.append(1)
            continue
        j = np.arange(n)
        s = (c[j + 3 * m] - c[j + 2 * m]) - 2 * (c[j + 2 * m] - c[j + m]) + (c[j + m] - c[j])
        s = s.astype(float)
        tau = m / rate
        devs.append(float(np.sqrt(np.dot(s, s) / (2.0 * m * m * tau * tau * n))))
        ns.append(n)
    return _finish(ms, devs, ns, rate)


def tdev(data, rate=1.0, data_type="phase", taus=None):
    t, d, _, n = mdev(data, rate, data_type, taus)
    td = t * d / np.sqrt(3.0)  # SP 1065 eq. (15)
    return t, td, td / np.sqrt(n), n


def totdev(data, rate=1.0, data_type="phase", taus=None):
    """SP 1065 eq. (25): x reflected at both ends, x*_{1−j} = 2x_1 − x_{1+j},
    x*_{N+j} = 2x_N − x_{N−j} (j = 1..N−2); the N − 2 second differences
    centred on x_2..x_{N−1}; no bias correction."""
    x = to_phase(data, rate, data_type)
    n_x = len(x)
    left = 2 * x[0] - x[1:-1][::-1]
    right = 2 * x[-1] - x[1:-1][::-1]
    xs = np.concatenate((left, x, right))
    off = n_x - 2
    i = np.arange(1, n_x - 1) + off
    ms = grid(n_x, rate, taus)
    devs, ns = [], []
    for m in ms:
        v = xs[i - m] - 2 * xs[i] + xs[i + m]
        devs.append(np.sqrt(np.dot(v, v) / (2.0 * (m / rate) ** 2 * (n_x - 2))))
        ns.append(n_x - 2)
    return _finish(ms, devs, ns, rate)


def _detrended_reflections(xs, slope, centre):
    """Rows of xs less slope·(k − centre), extended to 9m by uninverted even
    reflection: [flip, x, flip]."""
    k = np.arange(xs.shape[1])
    x0 = xs - slope[:, None] * (k - centre)[None, :]
    return np.concatenate((x0[:, ::-1], x0, x0[:, ::-1]), axis=1)


def _half_slope(xs, m):
    """Slope (per sample) between the means of the first and last ⌊3m/2⌋
    points of each row (Howe 1999; SP 1065 §5.2.12)."""
    h1, h2 = (3 * m) // 2, -(-(3 * m) // 2)
    d = xs[:, h2:].mean(axis=1) - xs[:, :h1].mean(axis=1)
    return d / ((3 * m - 1) / 2 + 1 if (3 * m) % 2 else 1.5 * m)


def _mean_diff_squares(xstar, m):
    """Σ_{j<6m} ((Σ_{3 blocks of m from j}: a − 2b + c)/m)² per row."""
    c = np.concatenate((np.zeros((xstar.shape[0], 1)), np.cumsum(xstar, axis=1)), axis=1)
    j = np.arange(6 * m)
    s = (c[:, j + m] - c[:, j]) - 2 * (c[:, j + 2 * m] - c[:, j + m]) + (c[:, j + 3 * m] - c[:, j + 2 * m])
    return ((s / m) ** 2).sum(axis=1)


def mtotdev(data, rate=1.0, data_type="phase", taus=None):
    """SP 1065 eq. (27): per subsequence of 3m phase points, the linear trend
    (half-means) removed, extended to 9m by even reflection, the 6m modified
    second differences averaged; no bias correction; m ≤ N/3."""
    x = to_phase(data, rate, data_type)
    n_x = len(x)
    ms = grid(n_x, rate, taus, maximum_m=n_x / 3.0)
    devs, ns = [], []
    for m in ms:
        k = n_x - 3 * m + 1
        if k < 1:
            devs.append(0.0), ns.append(0)
            continue
        xs = sliding_window_view(x, 3 * m)
        slope = _half_slope(xs, m)  # per sample (phase per τ0)
        xstar = _detrended_reflections(xs, slope, 0.0)
        inner = _mean_diff_squares(xstar, m) / (6.0 * m)
        devs.append(np.sqrt(inner.sum() / (2.0 * (m / rate) ** 2 * k)))
        ns.append(k)
    return _finish(ms, devs, ns, rate)


def ttotdev(data, rate=1.0, data_type="phase", taus=None):
    t, d, _, n = mtotdev(data, rate, data_type, taus)
    td = t * d / np.sqrt(3.0)  # SP 1065 eq. (28) with τ² (allantools: τ³ there is a misprint)
    return t, td, td / np.sqrt(n), n


def htotdev(data, rate=1.0, data_type="phase", taus=None):
    """Hadamard total deviation (Howe et al.; SP 1065 §5.2.14) on the
    frequency data: per subsequence of 3m points, the half-means trend
    removed, 9m by even reflection, the 6m Hadamard differences of m-point
    means; at m = 1 the overlapping Hadamard deviation (allantools, after
    Riley); no bias correction; grid on the N frequency points, m ≤ N/3."""
    if data_type == "phase":
        x = np.asarray(data, dtype=float)
        y = np.diff(x) * rate
    else:
        y = np.asarray(data, dtype=float)
        x = to_phase(y, rate, "freq")
    n_y = len(y)
    ms = grid(n_y, rate, taus, maximum_m=n_y / 3.0)
    devs, ns = [], []
    for m in ms:
        if m == 1:
            v = _third_diff(x, 1, 1)
            devs.append(np.sqrt(np.dot(v, v) / (6.0 * len(v))) * rate)
            ns.append(len(v))
            continue
        k = n_y - 3 * m + 1
        ys = sliding_window_view(y, 3 * m)
        slope = _half_slope(ys, m)
        ystar = _detrended_reflections(ys, slope, float((3 * m) // 2))
        inner = _mean_diff_squares(ystar, m) / (6.0 * 6 * m)
        devs.append(np.sqrt(inner.sum() / k))
        ns.append(k)
    return _finish(ms, devs, ns, rate)


def theo1(data, rate=1.0, data_type="phase", taus=None):
    """SP 1065 eq. (30) with allantools' normalisation 1/(0.75·(N−m)·τ²):
    even m, Σ_{i<N−m} Σ_{δ<m/2} [x_i − x_{i−δ+m/2} + x_{i+m} − x_{i+δ+m/2}]²/(m/2 − δ);
    τ = m/rate as allantools reports it, errs dev/√(N − m), ns (N − m)·m/2."""
    x = to_phase(data, rate, data_type)
    n_x = len(x)
    ms = grid(n_x, rate, taus, even=True)
    devs, ns, errs = [], [], []
    for m in ms:
        i = np.arange(n_x - m)
        h = m // 2
        total = 0.0
        for d in range(h):
            v = x[i] - x[i - d + h] + x[i + m] - x[i + d + h]
            total += np.dot(v, v) / (h - d)
        dev = np.sqrt(total / (0.75 * (n_x - m) * (m / rate) ** 2))
        devs.append(dev), ns.append((n_x - m) * h), errs.append(dev / np.sqrt(n_x - m))
    return _finish(ms, devs, ns, rate, errs)


def mtie(data, rate=1.0, data_type="phase", taus=None):
    """Maximum time interval error: the largest max − min of x over a window
    of m + 1 points (allantools; ITU-T G.810); ns = N − m. Frequency data
    lose their mean first, as in allantools."""
    x = to_phase(data, rate, data_type, remove_mean=True)
    ms = grid(len(x), rate, taus)
    devs, ns = [], []
    for m in ms:
        w = sliding_window_view(x, m + 1)
        devs.append(float((w.max(axis=1) - w.min(axis=1)).max()))
        ns.append(len(x) - m)
    return _finish(ms, devs, ns, rate)


def tierms(data, rate=1.0, data_type="phase", taus=None):
    """RMS time interval error √mean((x_{i+m} − x_i)²); errs 0 as allantools;
    frequency data lose their mean first, as in allantools."""
    x = to_phase(data, rate, data_type, remove_mean=True)
    ms = grid(len(x), rate, taus)
    devs, ns = [], []
    for m in ms:
        d = x[m:] - x[:-m]
        devs.append(np.sqrt(np.mean(d * d)))
        ns.append(len(x) - m)
    return _finish(ms, devs, ns, rate, np.zeros(len(ms)))


def gradev(data, rate=1.0, data_type="phase", taus=None, ci=0.9, noisetype="wp"):
    """Gap-resistant OADEV (Sesia et al.): the overlapping second differences
    that are not NaN, n their count. Returns (taus, devs, None, ns): the χ²
    error bars need scipy and are not compared."""
    x = to_phase(data, rate, data_type)
    ms = grid(len(x), rate, taus)
    devs, ns = [], []
    for m in ms:
        v = _second_diff(x, m, 1)
        ok = ~np.isnan(v)
        n = max(int(ok.sum()), 1)
        devs.append(np.sqrt(np.dot(v[ok], v[ok]) / (2.0 * n)) * rate / m)
        ns.append(n)
    t, d, _, n = _finish(ms, devs, ns, rate)
    return t, d, None, n


def pdev(data, rate=1.0, data_type="phase", taus=None):
    """Parabolic deviation (Vernotte et al. 2015, 2020; allantools):
    σ² = 72/(M·m⁴·τ²) Σ_{i<M} (Σ_{k<m} ((m−1)/2 − k)(x_{i+k} − x_{i+k+m}))²,
    M = N − 2m; at m = 1 the OADEV."""
    x = to_phase(data, rate, data_type)
    ms = grid(len(x), rate, taus)
    devs, ns = [], []
    for m in ms:
        if m == 1:
            v = _second_diff(x, 1, 1)
            devs.append(np.sqrt(np.dot(v, v) / (2.0 * len(v))) * rate), ns.append(len(v))
            continue
        big_m = len(x) - 2 * m
        if big_m < 1:
            devs.append(0.0), ns.append(0)
            continue
        w = (m - 1) / 2.0 - np.arange(m)
        d = x[:len(x) - m] - x[m:]
        a = np.correlate(d, w, mode="valid")[:big_m]
        devs.append(np.sqrt(72.0 * np.dot(a, a) / (big_m * m ** 4 * (m / rate) ** 2)))
        ns.append(big_m)
    return _finish(ms, devs, ns, rate)


FUNCTIONS = {f.__name__: f for f in (adev, oadev, mdev, hdev, ohdev, tdev, totdev, mtotdev, ttotdev, htotdev,
                                     theo1, mtie, tierms, gradev, pdev)}
