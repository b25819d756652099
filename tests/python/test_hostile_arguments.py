"""Hostile arguments from Python: messages name the Python arguments (not
the command's flags), bad types and values raise TypeError / ValueError
with a plain message (never pybind11's list of signatures or an
OverflowError), and resotherm.allantools' mtie, tierms and errs are
allantools' own."""
import math

import numpy as np
import pytest

import numpy_reference as ref
import resotherm
import resotherm.allantools as at

SIGNATURE_DUMP = "incompatible function arguments"


def white(n=4000, seed=3):
    return np.random.default_rng(seed).normal(size=n)


def test_messages_name_the_python_arguments_not_the_command_flags():
    y = white()
    y[10] = np.nan
    with pytest.raises(ValueError) as e:
        resotherm.deviation(y, rate_hz=10.0, stat="oadev", missing="skip")
    assert "stat='gradev'" in str(e.value) and "--" not in str(e.value), str(e.value)
    with pytest.raises(ValueError) as e:
        resotherm.stability(white(), rate_hz=10.0, tau_s=0.0)
    assert "tau_s" in str(e.value) and "--tau" not in str(e.value), str(e.value)


@pytest.mark.parametrize("call", [
    lambda bad: resotherm.deviation(bad, rate_hz=1.0),
    lambda bad: resotherm.stability(bad, rate_hz=1.0),
    lambda bad: resotherm.noise_parameters(tau_s=bad, deviation=bad),
    lambda bad: at.oadev(bad),
    lambda bad: at.gradev(bad),
])
def test_object_arrays_raise_a_plain_type_error(call):
    for bad in (np.array(["a", "b", "c"], dtype=object), [object(), object()], b"text"):
        with pytest.raises(TypeError) as e:
            call(bad)
        assert SIGNATURE_DUMP not in str(e.value), str(e.value)
        assert "must be an array of numbers" in str(e.value), str(e.value)


@pytest.mark.parametrize("call", [
    lambda path: resotherm.deviation(path, rate_hz=1.0),
    lambda path: resotherm.stability(path, rate_hz=1.0),
    lambda path: resotherm.noise(path, rate_hz=1.0),
])
def test_a_string_is_a_files_path_and_a_missing_file_a_value_error_naming_it(call, tmp_path):
    with pytest.raises(ValueError, match=r"no-such\.csv: cannot open"):
        call(str(tmp_path / "no-such.csv"))
    with pytest.raises(ValueError, match=r"no-such\.csv: cannot open"):
        call(tmp_path / "no-such.csv")


@pytest.mark.parametrize("seed", [-1, 2**64, 1.5, "7"])
def test_a_seed_out_of_range_is_a_plain_error(seed):
    with pytest.raises((ValueError, TypeError)) as e:
        resotherm.simulate("paper-chamber", seed=seed, duration_s=10.0)
    assert SIGNATURE_DUMP not in str(e.value) and "seed" in str(e.value), str(e.value)


@pytest.mark.parametrize("function", ["oadev", "mtie", "tierms", "gradev", "totdev"])
def test_an_empty_array_is_a_value_error(function):
    with pytest.raises(ValueError, match="empty"):
        getattr(at, function)(np.array([]))
    with pytest.raises(ValueError, match="empty"):
        resotherm.deviation(np.array([]), rate_hz=1.0)


@pytest.mark.parametrize("rate", [math.nan, math.inf, -math.inf, 0.0, -1.0])
@pytest.mark.parametrize("function", ["oadev", "mdev", "mtie", "tierms", "gradev"])
def test_a_rate_that_is_not_a_finite_positive_number_names_rate(function, rate):
    with pytest.raises(ValueError, match="^rate must be a finite number > 0"):
        getattr(at, function)(np.cumsum(white(100)), rate=rate)


@pytest.mark.parametrize("rate_hz", [math.nan, math.inf, 0.0, -2.0])
def test_a_bad_rate_hz_names_rate_hz(rate_hz):
    with pytest.raises(ValueError, match="rate_hz"):
        resotherm.deviation(white(), rate_hz=rate_hz)


def test_tierms_errs_have_one_value_per_tau_as_allantools():
    taus, devs, errs, ns = at.tierms(np.cumsum(white(1000)), rate=1.0, taus="octave")
    assert np.shape(errs) == np.shape(taus) and len(taus) > 3
    assert np.all(errs == 0)


@pytest.mark.parametrize("function", ["mtie", "tierms"])
def test_mtie_and_tierms_of_frequency_data_remove_the_mean_frequency_as_allantools(function):
    y = 1e-9 + 1e-11 * white(2000)  # a frequency offset 100× the noise
    got = getattr(at, function)(y, rate=2.0, data_type="freq", taus="octave")
    phase = ref.to_phase(y - np.mean(y), 2.0, "freq")
    want = getattr(ref, function)(phase, rate=2.0, data_type="phase", taus="octave")
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_allclose(got[1], want[1], rtol=1e-9, atol=0)
    # The offset is gone: the frequency offset alone would give ≥ 1e-9·τ.
    assert np.all(got[1] < 1e-9 * got[0])


def test_bool_arrays_and_a_period_two_record_are_analysed():
    flip = np.array([True, False] * 2000)
    d = resotherm.deviation(flip, rate_hz=1.0, stat="oadev", taus="octave")
    assert len(d.tau_s) > 3 and np.all(np.isfinite(d.deviation))
    taus, devs, errs, ns = at.oadev(flip, data_type="freq")
    assert len(taus) > 3


@pytest.mark.parametrize("scale, words", [(1e200, "too large"), (1e-200, "below 1e-150")])
def test_values_whose_squares_overflow_or_underflow_are_refused_plainly(scale, words):
    with pytest.raises(ValueError, match=words):
        resotherm.deviation(white() * scale, rate_hz=1.0)
