"""agents.disk_cache: a stored result comes back bit-identical without recomputing; another
key, other code or a damaged entry recompute; `off` never stores."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from agents import disk_cache as D


@pytest.fixture()
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("TETHER_ENV_CACHE_DIR", str(tmp_path))
    return tmp_path


def _counting(result):
    calls = []

    def compute():
        calls.append(1)
        return result
    return compute, calls


def test_second_call_is_read_back_identical(folder):
    rng = np.random.default_rng(3)
    value = (rng.normal(size=(4, 5)), np.array([1.5, np.nan, np.inf]), np.arange(3))
    compute, calls = _counting(value)
    first = D.cached_arrays("t", "key", compute)
    second = D.cached_arrays("t", "key", compute)
    assert len(calls) == 1 and len(list(folder.glob("t-*.npz"))) == 1
    for a, b, c in zip(value, first, second, strict=True):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)
        assert c.dtype == a.dtype


def test_other_key_or_code_recomputes(folder, monkeypatch):
    compute, calls = _counting((np.zeros(2),))
    D.cached_arrays("t", "key", compute)
    D.cached_arrays("t", "other key", compute)
    assert len(calls) == 2
    monkeypatch.setattr(D, "code_digest", lambda: "edited code")
    D.cached_arrays("t", "key", compute)
    assert len(calls) == 3


def test_damaged_entry_is_recomputed(folder):
    compute, calls = _counting((np.ones(3),))
    D.cached_arrays("t", "key", compute)
    (entry,) = folder.glob("t-*.npz")
    entry.write_bytes(b"not an npz")
    out = D.cached_arrays("t", "key", compute)
    assert len(calls) == 2
    np.testing.assert_array_equal(out[0], np.ones(3))


def test_off_never_stores(tmp_path, monkeypatch):
    monkeypatch.setenv("TETHER_ENV_CACHE_DIR", "off")
    compute, calls = _counting((np.ones(1),))
    D.cached_arrays("t", "key", compute)
    D.cached_arrays("t", "key", compute)
    assert len(calls) == 2 and D.cache_dir() is None


def test_code_digest_sees_a_package_file_change():
    """The digest covers the packages' files: adding one changes it."""
    import tether_env

    D.code_digest.cache_clear()
    before = D.code_digest()
    probe = Path(tether_env.__file__).parent / "_digest_probe.txt"
    try:
        probe.write_text("a change")
        D.code_digest.cache_clear()
        assert D.code_digest() != before
    finally:
        probe.unlink()
        D.code_digest.cache_clear()
    assert D.code_digest() == before
