"""The mapping → named columns converter (python/src/column_data.hpp),
through its round trip _resotherm._column_data."""
import numpy as np
import pytest

from resotherm import _resotherm as _c


def test_dict_of_arrays_and_lists_round_trips_as_float64():
    out = _c._column_data({"a": np.arange(4, dtype=np.int32), "b": [0.5, 1.5, 2.5, 3.5],
                           "c": np.arange(4, dtype=np.float32)})
    assert list(out) == ["a", "b", "c"]
    for v in out.values():
        assert isinstance(v, np.ndarray) and v.dtype == np.float64 and v.shape == (4,)
    assert out["a"].tolist() == [0.0, 1.0, 2.0, 3.0]
    assert out["b"].tolist() == [0.5, 1.5, 2.5, 3.5]


def test_nan_and_infinity_pass_through_and_the_values_are_exact():
    y = np.array([np.nan, np.inf, -0.0, 1e-300, 0.1])
    out = _c._column_data({"y": y})["y"]
    assert np.isnan(out[0]) and out[1] == np.inf and out[2:].tobytes() == y[2:].tobytes()


def test_selected_columns_in_their_order_and_a_missing_key_named():
    d = {"a": [1.0, 2.0], "b": [3.0, 4.0], "text": ["x", "y"]}
    assert list(_c._column_data(d, columns=["b", "a"])) == ["b", "a"]
    with pytest.raises(KeyError, match=r"data has no column 'z'"):
        _c._column_data(d, columns=["z"])


def test_lengths_that_differ_name_both_keys_and_the_argument():
    with pytest.raises(ValueError, match=r"^log\['b'\] has 3 values, log\['a'\] has 2$"):
        _c._column_data({"a": [1.0, 2.0], "b": [1.0, 2.0, 3.0]}, argument="log")


def test_two_dimensional_column_is_a_value_error():
    with pytest.raises(ValueError, match=r"data\['m'\] must be one-dimensional, not 2-dimensional"):
        _c._column_data({"m": np.zeros((3, 2))})


def test_bool_refused_unless_accepted():
    with pytest.raises(TypeError, match=r"data\['mask'\] is a bool array"):
        _c._column_data({"mask": np.array([True, False])})
    assert _c._column_data({"mask": np.array([True, False])}, accept_bool=True)["mask"].tolist() == [1.0, 0.0]


def test_strings_and_non_numbers_are_type_errors_naming_the_key():
    with pytest.raises(TypeError, match=r"data\['s'\] must hold numbers, not <U1"):
        _c._column_data({"s": ["a", "b"]})
    with pytest.raises(TypeError, match=r"data\['o'\] holds a value that is not a number"):
        _c._column_data({"o": np.array([1.0, "x"], dtype=object)})
    with pytest.raises(TypeError, match=r"data\['c'\] must hold numbers, not complex128"):
        _c._column_data({"c": np.array([1j, 2j])})
    # None in an object array is NaN (what pandas gives for a missing value).
    assert np.isnan(_c._column_data({"o": np.array([1.0, None], dtype=object)})["o"][1])


def test_non_numeric_columns_skipped_when_asked():
    out = _c._column_data({"t": [1.0, 2.0], "id": ["u1", "u2"]}, skip_non_numeric=True)
    assert list(out) == ["t"]


def test_empty_and_not_a_mapping():
    with pytest.raises(ValueError, match=r"^data has no columns$"):
        _c._column_data({})
    with pytest.raises(ValueError, match=r"^data\['a'\] is empty$"):
        _c._column_data({"a": []})
    assert _c._column_data({"a": []}, allow_empty=True)["a"].shape == (0,)
    with pytest.raises(TypeError, match=r"data must be a mapping of column name to array .* not list"):
        _c._column_data([1.0, 2.0])
    with pytest.raises(TypeError, match=r"column names must be strings, not int \(3\)"):
        _c._column_data({3: [1.0]})


def test_any_mapping_with_keys_and_getitem():
    class Columns:
        def keys(self):
            return ["x"]

        def __getitem__(self, k):
            return (1.0, 2.0)

    assert _c._column_data(Columns())["x"].tolist() == [1.0, 2.0]


def test_dataframe_in_dataframe_out():
    pd = pytest.importorskip("pandas")
    df = pd.DataFrame({"t": [0.0, 1.0, 2.0], "n": pd.array([1, None, 3], dtype="Int64"), "u": ["a", "b", "c"]})
    out = _c._column_data(df, skip_non_numeric=True)
    assert isinstance(out, pd.DataFrame) and list(out.columns) == ["t", "n"]
    assert np.isnan(out["n"][1]) and out["n"][2] == 3.0
    assert isinstance(_c._column_data(df, columns=["t"], as_dataframe=False), dict)
