"""Strict-JSON conversion of results (tether_env.jsonable): numpy to Python, non-finite to null."""

import json
import math

import numpy as np

from tether_env.jsonable import to_jsonable


def test_finite_arrays_become_plain_python_lists():
    out = to_jsonable({"f": np.array([[0.5, -2.0]]), "i": np.arange(3, dtype=np.int32),
                       "b": np.array([True, False])})
    assert out == {"f": [[0.5, -2.0]], "i": [0, 1, 2], "b": [True, False]}
    assert type(out["f"][0][0]) is float and type(out["i"][0]) is int
    assert type(out["b"][0]) is bool


def test_non_finite_values_become_null_at_any_depth():
    out = to_jsonable({"a": np.array([1.0, np.nan, np.inf]), "s": np.float32(-np.inf),
                       "l": [math.nan, (np.float64(2.0),)], 3: np.int64(7)})
    assert out == {"a": [1.0, None, None], "s": None, "l": [None, [2.0]], "3": 7}
    json.dumps(out, allow_nan=False)  # strict JSON: raises on any NaN left
