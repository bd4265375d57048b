"""Geometry of a floater made of coaxial vertical cylinder sections stacked from the keel up.

All lengths in metres, measured along the floater's axis from the keel. Functions accept a
scalar draft or an array of drafts (used by the simulator for the instantaneous draft).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Section:
    """One cylinder section of the hull."""

    diameter: float  # m
    height: float  # m, along the axis


def section_bounds(sections: tuple[Section, ...]) -> np.ndarray:
    """Heights above the keel of the section boundaries, shape (n+1,), m."""
    return np.concatenate([[0.0], np.cumsum([s.height for s in sections])])


def _areas(sections: tuple[Section, ...]) -> np.ndarray:
    return np.array([np.pi * s.diameter**2 / 4.0 for s in sections])


def submerged_volume(sections, draft):
    """Displaced volume below `draft` (m, from the keel), m^3."""
    z = section_bounds(sections)
    d = np.asarray(draft, dtype=float)[..., None]
    wet = np.clip(d - z[:-1], 0.0, z[1:] - z[:-1])
    return (wet * _areas(sections)).sum(-1)


def buoyancy_centre(sections, draft):
    """Height of the centre of buoyancy above the keel (KB), m."""
    z = section_bounds(sections)
    d = np.asarray(draft, dtype=float)[..., None]
    wet = np.clip(d - z[:-1], 0.0, z[1:] - z[:-1])
    vol = wet * _areas(sections)
    moment = vol * (z[:-1] + wet / 2.0)
    return moment.sum(-1) / vol.sum(-1)


def _waterline_section(sections, draft):
    z = section_bounds(sections)
    idx = np.searchsorted(z, np.asarray(draft, dtype=float), side="right") - 1
    return np.clip(idx, 0, len(sections) - 1)


def waterplane_area(sections, draft):
    """Area of the waterplane at `draft`, m^2."""
    return _areas(sections)[_waterline_section(sections, draft)]


def waterplane_inertia(sections, draft):
    """Second moment of the waterplane area about a diameter, m^4."""
    dia = np.array([s.diameter for s in sections])[_waterline_section(sections, draft)]
    return np.pi * dia**4 / 64.0


def metacentric_height(sections, draft, cog_height):
    """GM = KB + BM - KG for an upright floater, m."""
    vol = submerged_volume(sections, draft)
    return buoyancy_centre(sections, draft) + waterplane_inertia(sections, draft) / vol - cog_height


def total_height(sections) -> float:
    """Height of the hull from keel to top, m."""
    return float(section_bounds(sections)[-1])
