"""Slow-drift wave force by Newman's approximation, as a time series for the force tables.

For a sea eta = sum_i a_i cos(w_i t + phi_i) and mean-drift coefficients D_i = D(w_i)
(N/m^2, `hydro.drift`), Newman's approximation takes the difference-frequency transfer
function T_ij = sqrt(D_i D_j). With the complex envelope A(t) = sum_i a_i sqrt(D_i)
e^{-i (w_i t + phi_i)}, the square 2 [Re A]^2 = |A|^2 + Re A^2 splits into the
difference-frequency part |A|^2 and the sum-frequency part Re A^2; the slow drift is the
first, exactly (no filter):

    F(t) = |A(t)|^2 = sum_ij a_i a_j sqrt(D_i D_j) cos((w_i - w_j) t + phi_i - phi_j)

so its mean is sum_i D_i a_i^2 and a regular wave gives the steady D a^2. Components with
D_i < 0 form their own envelope A_- (with sqrt|D_i|), subtracted: F = |A_+|^2 - |A_-|^2,
which keeps the mean sum_i D_i a_i^2 (T_ij = 0 between components of opposite sign).
The force is quadratic in the wave, so the wave's ramp r(t) enters as r(t)^2.
"""

from __future__ import annotations

import numpy as np

from tether_env.errors import WaveError
from tether_env.waves.synthesis import WaveComponents, harmonic_sum, ramp_factor

MODES = ("off", "newman")


def check_mode(mode) -> str:
    """`mode` if it is one of MODES, else WaveError naming them."""
    if mode not in MODES:
        raise WaveError(f"drift must be one of {', '.join(MODES)}, got {mode!r}")
    return mode


def mean_force(components: WaveComponents, coeff) -> float:
    """Mean drift force sum_i D_i a_i^2 (N) for coefficients `coeff` (n,) N/m^2."""
    return float(np.sum(np.asarray(coeff, float) * components.amplitude ** 2))


def newman_series(components: WaveComponents, coeff, t, ramp: float = 0.0) -> np.ndarray:
    """Slow-drift force F(t) (N) at times `t` (s) of the sea `components` with drift
    coefficients `coeff` (n,) N/m^2 (module docstring), under the wave ramp `ramp` s."""
    d = np.asarray(coeff, float).reshape(-1)
    if d.size != components.n or not np.all(np.isfinite(d)):
        raise WaveError(f"drift needs one finite coefficient per wave component "
                        f"({components.n}), got {d.size}")
    s = np.sqrt(np.abs(d)) * components.amplitude
    pos = np.where(d >= 0, s, 0.0)
    neg = np.where(d < 0, s, 0.0)
    coeffs = np.stack([pos, 1j * pos, neg, 1j * neg], axis=1).astype(complex)
    parts = harmonic_sum(components.omega, components.phase, coeffs, t)
    force = parts[..., 0] ** 2 + parts[..., 1] ** 2 - parts[..., 2] ** 2 - parts[..., 3] ** 2
    if ramp > 0:
        force = force * ramp_factor(np.asarray(t, float), ramp) ** 2
    return force
