"""resotherm.allantools against direct numpy implementations of the same
definitions (numpy_reference.py), for all 15 allantools functions: τ grid
and ns exactly, devs and errs to 1e-9 relative. A function whose statistic
the library lacks today is skipped with the reason (and checked to raise
NotImplementedError naming it); it runs as soon as the library's statistic
is in the table."""
import numpy as np
import pytest

import numpy_reference as ref
import resotherm
import resotherm.allantools as at

ALL = list(ref.FUNCTIONS)
RTOL = 1e-9

# Where SP 1065 and Stable32 stop and allantools goes further: totdev to
# m = len(phase) − 1 (SP 1065 §5.2.11: N/2) and Thêo1 from m = 2 (§5.2.15:
# m ≥ 10). resotherm.allantools asks the library for its extended reach
# (analysis::Reach), so allantools' grids are computed whole.
BEYOND_SP1065 = {"totdev", "theo1"}


def noise(n, kind, seed=7):
    rng = np.random.default_rng(seed)
    w = rng.normal(size=n)
    if kind == "white_fm":      # y white: phase a random walk
        return w * 1e-11
    if kind == "random_walk":   # y a random walk (RW FM), plus a drift
        return (np.cumsum(w) + 0.01 * np.arange(n)) * 1e-12
    if kind == "white_pm_offset":  # white PM with a mean 100× the noise
        return 1e-10 + 1e-12 * np.diff(rng.normal(size=n + 1))
    raise ValueError(kind)


def need(function):
    if at.available()[function] is None:
        pytest.skip(f"the library has no statistic for allantools.{function} yet (runs once it is in the table)")


def same(got, want, rtol=RTOL):
    t, d, e, n = got
    t0, d0, e0, n0 = want
    np.testing.assert_array_equal(t, t0)
    np.testing.assert_array_equal(n, n0)
    np.testing.assert_allclose(d, d0, rtol=rtol, atol=0)
    if e0 is not None:
        np.testing.assert_allclose(e, e0, rtol=rtol, atol=0)
    assert len(t) > 0


@pytest.mark.parametrize("function", ALL)
@pytest.mark.parametrize("kind", ["white_fm", "random_walk", "white_pm_offset"])
@pytest.mark.parametrize("data_type", ["freq", "phase"])
def test_matches_the_numpy_definition_on_octave_and_decade_grids(function, kind, data_type):
    need(function)
    y = noise(3000, kind)
    data = y if data_type == "freq" else ref.to_phase(y, 10.0, "freq")
    for taus in (None, "octave", "decade"):
        got = getattr(at, function)(data, rate=10.0, data_type=data_type, taus=taus)
        same(got, ref.FUNCTIONS[function](data, rate=10.0, data_type=data_type, taus=taus))


@pytest.mark.parametrize("function", ALL)
def test_matches_on_every_tau_and_on_a_list(function):
    need(function)
    x = ref.to_phase(noise(400, "white_fm"), 1.0, "freq")
    same(getattr(at, function)(x, taus="all"), ref.FUNCTIONS[function](x, taus="all"))
    # A list: rounded to m, off-grid, duplicate and too-long τ dropped as allantools does.
    taus = [0.5, 1, 2, 2.2, 7, 7, 50.0, 133, 399, 400, 1e6]
    same(getattr(at, function)(x, rate=2.0, taus=taus), ref.FUNCTIONS[function](x, rate=2.0, taus=taus))


@pytest.mark.parametrize("function", sorted(BEYOND_SP1065))
@pytest.mark.parametrize("data_type", ["freq", "phase"])
def test_totdev_and_theo1_match_inside_and_beyond_the_sp1065_range(function, data_type):
    y = noise(3000, "random_walk")
    data = y if data_type == "freq" else ref.to_phase(y, 10.0, "freq")
    m = ([2, 4, 6, 8, 10, 20, 40, 100, 200, 400, 1000, 1500, 2998, 3000] if function == "theo1"
         else [1, 2, 4, 10, 100, 1000, 1500, 1501, 2500, 3000])
    taus = [k / 10.0 for k in m]
    got = getattr(at, function)(data, rate=10.0, data_type=data_type, taus=taus)
    assert len(got[0]) == len(m)
    same(got, ref.FUNCTIONS[function](data, rate=10.0, data_type=data_type, taus=taus))


@pytest.mark.parametrize("function", ALL)
def test_missing_statistics_raise_not_implemented_naming_them(function):
    if at.available()[function] is not None:
        pytest.skip(f"{function} is available")
    with pytest.raises(NotImplementedError, match=function):
        getattr(at, function)(np.arange(100.0))


def test_todays_library_provides_the_allan_family_and_maps_ohdev_to_its_overlapping_hdev():
    names = {s["name"]: s for s in resotherm.statistics()}
    avail = at.available()
    for f in ("adev", "oadev", "mdev", "tdev"):
        assert avail[f] == f
    if "ohdev" not in names:
        assert names["hdev"]["overlapping"] and names["hdev"]["d"] == 3
        assert avail["ohdev"] == "hdev"
        assert avail["hdev"] is None  # not the overlapping one under the non-overlapping name


def test_ohdev_is_the_overlapping_hadamard_not_the_strided_one():
    x = ref.to_phase(noise(2000, "random_walk"), 1.0, "freq")
    t, d, _, n = at.ohdev(x, taus=[4.0])
    _, d_over, _, n_over = ref.ohdev(x, taus=[4.0])
    _, d_strided, _, _ = ref.hdev(x, taus=[4.0])
    assert n[0] == n_over[0] == len(x) - 12
    np.testing.assert_allclose(d, d_over, rtol=RTOL)
    assert abs(d[0] - d_strided[0]) > 1e-3 * d[0]


def test_signature_defaults_and_return_types_are_allantools():
    x = ref.to_phase(noise(1000, "white_fm"), 1.0, "freq")
    out = at.oadev(x)  # rate=1.0, data_type="phase", taus=None (octave)
    assert isinstance(out, tuple) and len(out) == 4
    taus, devs, errs, ns = out
    for a in out:
        assert isinstance(a, np.ndarray) and a.dtype == np.float64
    np.testing.assert_array_equal(taus, [1, 2, 4, 8, 16, 32, 64, 128, 256])  # 512: n = 1001 − 1024 < 2
    np.testing.assert_array_equal(ns, len(x) - 2 * taus)
    np.testing.assert_allclose(errs, devs / np.sqrt(ns), rtol=1e-15)
    with pytest.raises(Exception, match="unknown data_type"):
        at.oadev(x, data_type="frequency")
    with pytest.raises(RuntimeError):
        at.oadev(x, rate=0)


def test_grid_rules_follow_allantools_not_stable32():
    # allantools' octave grid runs to m < len(phase) with n > 1 (Stable32 stops at N/4).
    x = np.cumsum(noise(1024, "white_fm"))
    taus, _, _, ns = at.adev(x)  # len 1024: m up to 2^10 − but adev needs ⌈(1024 − 2m)/m⌉ > 1
    assert list(taus) == [1, 2, 4, 8, 16, 32, 64, 128, 256]
    assert ns[-1] == 2
    taus, *_ = at.oadev(x, taus="decade")
    assert list(taus) == [1, 2, 4, 10, 20, 40, 100, 200, 400]


@pytest.mark.parametrize("function", ["adev", "oadev", "mdev", "tdev", "ohdev"])
def test_float32_lists_and_strided_views_give_the_float64_results(function):
    need(function)
    x64 = ref.to_phase(noise(2000, "white_fm"), 1.0, "freq") * 1e9
    f = getattr(at, function)
    want = f(x64.astype(np.float32).astype(np.float64))
    for variant in (x64.astype(np.float32), list(x64.astype(np.float32).astype(np.float64))):
        got = f(variant)
        for a, b in zip(got, want):
            np.testing.assert_array_equal(a, b)
    big = np.zeros(2 * len(x64))
    big[::2] = x64
    view = big[::2]
    assert not view.flags.c_contiguous
    for a, b in zip(f(view), f(x64)):
        np.testing.assert_array_equal(a, b)


def test_float64_contiguous_input_is_read_in_place():
    x = ref.to_phase(noise(5000, "white_fm"), 1.0, "freq")
    at.oadev(x, data_type="freq")
    assert resotherm._resotherm._last_input_address() == x.ctypes.data
    at.mdev(x)  # phase: read in place too (the rates are built in the library's working array)
    assert resotherm._resotherm._last_input_address() == x.ctypes.data
    x32 = x.astype(np.float32)
    at.oadev(x32)
    assert resotherm._resotherm._last_input_address() != x32.ctypes.data  # converted once


def test_large_record_agrees_with_the_long_double_definition():
    # 10^6 samples of white FM with a mean: the library's centred sums keep ~12 digits.
    y = noise(1_000_000, "white_pm_offset")
    got = at.oadev(y, data_type="freq", taus="octave")
    x = np.concatenate(([0.0], np.cumsum(y.astype(np.longdouble))))
    for tau, dev in zip(got[0][:12], got[1][:12]):
        m = int(tau)
        v = x[2 * m:] - 2 * x[m:-m] + x[:-2 * m]
        want = float(np.sqrt(np.mean(v * v) / 2) / m)
        assert dev == pytest.approx(want, rel=1e-9)


@pytest.mark.parametrize("function", ["oadev", "ohdev", "mdev", "tdev", "totdev", "adev", "hdev", "pdev"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_phase_point_is_named(function, bad):
    # oadev, ohdev, mdev, tdev use every point at every τ and are checked by
    # their σ; the others before computing: the same message either way.
    x = ref.to_phase(noise(3000, "white_fm"), 1.0, "freq")
    for where in (0, 1, 1234, len(x) - 1):
        y = x.copy()
        y[where] = bad
        with pytest.raises(ValueError, match=f"data: sample {where} is "):
            getattr(at, function)(y, taus="octave")
