"""The benchmark's score of one episode, and the sub-harmonic reduction it rests on.

Fixed on 2026-12-17, before any policy was tuned or trained against it (not tuned to a
result):

    score = remaining + ENERGY_WEIGHT * actuator_energy / energy_reference

- `remaining` = subharmonic_pitch / max(passive subharmonic_pitch, TONGUE_THRESHOLD): the
  fraction of the passive floater's sub-harmonic pitch left (same case, same seed) in a
  tongue cell; outside the tongue it is measured against the threshold, so a policy that
  creates sub-harmonic pitch where the passive floater has none is charged for it.
- `energy_reference` (J) = c_max (w1 TONGUE_THRESHOLD)^2 / 2 * episode duration: the energy
  a fully-on damper takes from a pitch oscillation at w1 of the threshold amplitude over
  the episode (the floater's nominal c_max and w1, also for the tensioner ids).
- ENERGY_WEIGHT = 0.01: spending the reference energy costs as much as leaving 1 % of the
  sub-harmonic. A constant c_max damper, which also damps the wave-frequency pitch, spends
  about 5 (SPM) to 10 (TLSPAR) references in a regular tongue cell, so energy separates
  policies that remove about the same sub-harmonic without outweighing the removal.

A tongue cell is one where the passive floater's sub-harmonic pitch reaches
TONGUE_THRESHOLD while the wave frequency (a regular wave's, a spectrum's peak) lies within
WAVE_RATIO_BAND of w1: the sub-harmonic metric measures the pitch within +-25 % of w1, so a
wave near w1 itself (the paper's SPM_06 to SPM_09) puts its harmonic response in that band
without any parametric motion; such cells are not tongue cells.

Lower is better; a passive floater scores 1 in every tongue cell.
"""

from __future__ import annotations

TONGUE_THRESHOLD = 0.02  # rad: passive subharmonic_pitch at or above it marks a tongue cell
ENERGY_WEIGHT = 0.01
WAVE_RATIO_BAND = (1.5, 2.5)  # w / w1 whose half lies in the metric's band of +-25 % of w1


def in_tongue(passive_subharmonic: float, wave_ratio: float | None = None) -> bool:
    """Whether a cell is in the tongue: the passive floater's sub-harmonic pitch (rad) and
    the wave frequency over w1 (None: not checked)."""
    lo, hi = WAVE_RATIO_BAND
    return passive_subharmonic >= TONGUE_THRESHOLD and \
        (wave_ratio is None or lo <= wave_ratio <= hi)


def subharmonic_reduction(subharmonic: float, passive_subharmonic: float,
                          wave_ratio: float | None = None) -> float | None:
    """Fraction of the passive sub-harmonic pitch removed (1: all; negative: more than
    passive); None outside the tongue (`in_tongue`)."""
    if not in_tongue(passive_subharmonic, wave_ratio):
        return None
    return 1.0 - subharmonic / passive_subharmonic


def energy_reference(c_max: float, w1: float, duration: float) -> float:
    """J: c_max (N m s/rad) (w1 (rad/s) * TONGUE_THRESHOLD)^2 / 2 over `duration` (s)."""
    if c_max <= 0 or w1 <= 0 or duration <= 0:
        raise ValueError(f"energy_reference needs positive c_max, w1 and duration, got "
                         f"{c_max}, {w1}, {duration}")
    return 0.5 * c_max * (w1 * TONGUE_THRESHOLD) ** 2 * duration


def score(subharmonic: float, passive_subharmonic: float, actuator_energy: float,
          reference_energy: float) -> float:
    """The module docstring's score of one episode (lower is better)."""
    remaining = subharmonic / max(passive_subharmonic, TONGUE_THRESHOLD)
    return remaining + ENERGY_WEIGHT * actuator_energy / reference_energy
