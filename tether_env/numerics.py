"""Small exact helpers for scalar fast paths that must equal numpy's array results bit for
bit (no physics here)."""

from __future__ import annotations

import bisect

_BLOCK = 128  # numpy's pairwise-summation block (PW_BLOCKSIZE)


def pairwise_sum(values) -> float:
    """sum of a sequence of floats in the order numpy's float64 `np.sum` adds a contiguous
    1-D array: sequential below 8 values, eight running sums within a block of 128, halves
    above (numpy's pairwise_sum, added to the reduction's identity 0.0), so the result is
    the same to the last bit, signed zeros included."""
    return 0.0 + _pairwise(values)


def _pairwise(values) -> float:
    n = len(values)
    if n < 8:
        total = 0.0
        for v in values:
            total += v
        return total
    if n <= _BLOCK:
        r = list(values[:8])
        i = 8
        while i < n - n % 8:
            for j in range(8):
                r[j] += values[i + j]
            i += 8
        total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
        for v in values[i:]:
            total += v
        return total
    half = n // 2
    half -= half % 8
    return _pairwise(values[:half]) + _pairwise(values[half:])


def cumulative_sum(values) -> list[float]:
    """np.cumsum of a sequence of floats (sequential), as a list."""
    out, total = [], 0.0
    for v in values:
        total += v
        out.append(total)
    return out


def interval_index(bounds, x: float) -> int:
    """np.searchsorted(bounds, x, side="right") - 1 for a finite x and sorted finite bounds."""
    return bisect.bisect_right(bounds, x) - 1
