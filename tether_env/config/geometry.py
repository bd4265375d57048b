"""Geometry of a floater made of coaxial vertical cylinder sections stacked from the keel up.

All lengths in metres, measured along the floater's axis from the keel. Functions accept a
scalar draft or an array of drafts (used by the simulator for the instantaneous draft).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tether_env.numerics import interval_index, pairwise_sum


@dataclass(frozen=True)
class Section:
    """One cylinder section of the hull."""

    diameter: float  # m
    height: float  # m, along the axis


def section_bounds(sections: tuple[Section, ...]) -> np.ndarray:
    """Heights above the keel of the section boundaries, shape (n+1,), m."""
    return _hull(sections)[0].copy()


def _hull(sections) -> tuple[np.ndarray, ...]:
    """Read-only arrays of a hull: section bounds (n+1,), the sections' lower and upper ends,
    heights, areas and diameters (n,), in m and m^2; computed once per tuple of sections
    (they are frozen)."""
    try:
        return _hull_cached(tuple(sections))
    except TypeError:  # sections that do not hash
        return _hull_arrays(sections)


@lru_cache(maxsize=64)
def _hull_cached(sections: tuple[Section, ...]):
    return _hull_arrays(sections)


def _hull_arrays(sections):
    z = np.concatenate([[0.0], np.cumsum([s.height for s in sections])])
    out = (z, z[:-1], z[1:], z[1:] - z[:-1], np.array([np.pi * s.diameter**2 / 4.0
                                                       for s in sections]),
           np.array([s.diameter for s in sections]))
    for a in out:
        a.setflags(write=False)
    return out


def _areas(sections: tuple[Section, ...]) -> np.ndarray:
    return _hull(sections)[4]


def _wet(sections, draft) -> tuple[np.ndarray, np.ndarray]:
    """(wetted height of each section (..., n) m, the sections' lower ends (n,) m)."""
    _, low, _, height, _, _ = _hull(sections)
    d = np.asarray(draft, dtype=float)[..., None]
    return np.minimum(np.maximum(d - low, 0.0), height), low  # np.clip's operations


def submerged_volume(sections, draft):
    """Displaced volume below `draft` (m, from the keel), m^3."""
    wet, _ = _wet(sections, draft)
    return (wet * _areas(sections)).sum(-1)


def buoyancy_centre(sections, draft):
    """Height of the centre of buoyancy above the keel (KB), m."""
    wet, low = _wet(sections, draft)
    vol = wet * _areas(sections)
    moment = vol * (low + wet / 2.0)
    return moment.sum(-1) / vol.sum(-1)


def _waterline_section(sections, draft):
    z = _hull(sections)[0]
    idx = np.searchsorted(z, np.asarray(draft, dtype=float), side="right") - 1
    return np.clip(idx, 0, len(sections) - 1)


def waterplane_area(sections, draft):
    """Area of the waterplane at `draft`, m^2."""
    return _areas(sections)[_waterline_section(sections, draft)]


def waterplane_inertia(sections, draft):
    """Second moment of the waterplane area about a diameter, m^4."""
    dia = _hull(sections)[5][_waterline_section(sections, draft)]
    return np.pi * dia**4 / 64.0


def metacentric_height(sections, draft, cog_height):
    """GM = KB + BM - KG for an upright floater, m."""
    vol = submerged_volume(sections, draft)
    return buoyancy_centre(sections, draft) + waterplane_inertia(sections, draft) / vol - cog_height


def installed(sections, draft: float, cog_height: float) -> tuple[float, float, float]:
    """(submerged_volume m^3, metacentric_height m, waterplane_area m^2) at one draft (m,
    finite, within the hull) as floats: the array functions' values to the last bit, without
    their arrays (the scalar reset's path)."""
    z, low, _, height, areas, dia = _hull_lists(sections)
    wet = [min(max(draft - lo, 0.0), h) for lo, h in zip(low, height, strict=True)]
    vol = [w * a for w, a in zip(wet, areas, strict=True)]
    moment = [v * (lo + w / 2.0) for v, lo, w in zip(vol, low, wet, strict=True)]
    volume = pairwise_sum(vol)
    kb = pairwise_sum(moment) / volume
    i = min(max(interval_index(z, draft), 0), len(areas) - 1)
    inertia = np.pi * float(np.power(dia[i], 4.0)) / 64.0
    return volume, kb + inertia / volume - cog_height, areas[i]


def _hull_lists(sections) -> tuple[list, ...]:
    """`_hull` as lists of floats."""
    try:
        return _hull_lists_cached(tuple(sections))
    except TypeError:
        return tuple(a.tolist() for a in _hull_arrays(sections))


@lru_cache(maxsize=64)
def _hull_lists_cached(sections: tuple[Section, ...]):
    return tuple(a.tolist() for a in _hull_cached(sections))


def total_height(sections) -> float:
    """Height of the hull from keel to top, m."""
    return float(_hull(sections)[0][-1])
