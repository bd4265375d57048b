"""Radiation memory (physics.md section 5): retardation functions, A(inf) and a state space.

Cummins' equation [M + A(inf)] x'' + int_0^t K(t - tau) x'(tau) dtau + ... = F, with

    K(t) = (2/pi) int_0^inf B(w) cos(w t) dw                        (retardation, below)
    B(w) = int_0^inf K(t) cos(w t) dt                               (`rebuilt_damping`)
    A(inf) = A(w) + (1/w) int_0^inf K(t) sin(w t) dt   for every w   (`implied_added_mass`)

DOFs are surge, heave, pitch about the CoG ([influenced, radiating], SI units: K in kg/s^2,
kg m/s^2, kg m^2/s^2 for the diagonal blocks). In the Laplace domain (s = i w)

    K^(i w) = int_0^inf K(t) exp(-i w t) dt = B(w) + i w (A(w) - A(inf)),

which `fit_state_space` approximates by a stable rational function per independent term and
realises as x_r' = A_r x_r + B_r v, F_mem = C_r x_r (the force on the body is -F_mem, v the
body velocity (surge m/s, heave m/s, pitch rad/s)), K(t) ~ C_r exp(A_r t) B_r.

Damping data: B(w) is the piecewise-linear interpolant of the database, taken linearly to 0
at w = 0 from the first grid point and truncated at `omega_cut`. The default "auto" is
`reliable_omega_max`: the last grid point for a clean database, else a little below the
first frequency where B(w) stops being positive semi-definite (BEM junk such as the
irregular frequencies of the thin layer over an interior lid; the shipped SPM and TLSPAR
databases have it above ~57 and ~22.5 rad/s). Truncation is exact for the interpolant
(B rebuilt from K matches it below w_cut) but adds a slowly decaying ripple
(2/pi) B(w_cut) sin(w_cut t)/t to K(t) and leaves out the Hilbert transform of the tail
beyond w_cut, so A(inf) comes out slightly high (the tail's contribution is nearly
constant in w << w_cut, so A(w) - A(inf) in the wave band is hardly affected). `taper` > 0
ramps B to zero with a raised cosine over the last fraction `taper` of [0, w_cut] instead,
which removes the ripple and changes B only near w_cut. Default: no taper.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field

import numpy as np

from tether_env.errors import ConfigError
from tether_env.hydro.database import HydroDatabase

DOF_NAMES = ("surge", "heave", "pitch")
# Independent terms of the symmetric 3x3 kernel, (name, i, j).
TERMS = (("surge-surge", 0, 0), ("heave-heave", 1, 1), ("pitch-pitch", 2, 2),
         ("surge-pitch", 0, 2), ("surge-heave", 0, 1), ("heave-pitch", 1, 2))
# Bands carrying the wave energy of the tests of each built-in floater, rad/s.
WAVE_BANDS = {"spm": (1.0, 20.0), "tlspar": (0.5, 12.0)}
MAX_POLE_DEFAULT = 1000.0  # rad/s, `fit_state_space`'s limit on |pole|


# --------------------------------------------------------------------------- retardation


def _j1_over_x(x: np.ndarray) -> np.ndarray:
    """(sin x - x cos x) / x^2 (spherical Bessel j1), with its series for small |x|."""
    x = np.asarray(x, float)
    out = np.empty_like(x)
    small = np.abs(x) < 1e-2
    xs = x[small]
    out[small] = xs / 3 - xs**3 / 30 + xs**5 / 840
    xl = x[~small]
    out[~small] = (np.sin(xl) - xl * np.cos(xl)) / xl**2
    return out


def damping_nodes(omega: np.ndarray, damping: np.ndarray, omega_cut: float | None = None,
                  taper: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Nodes (w rad/s, B) of the piecewise-linear damping used for K(t).

    Prepends (0, 0), truncates at `omega_cut` (interpolated end node) and optionally applies
    the raised-cosine taper over the last fraction `taper` of [0, omega_cut]. `damping` is
    (n, ...) over `omega`; the result keeps the trailing shape.
    """
    omega = np.asarray(omega, float)
    damping = np.asarray(damping, float)
    cut = float(omega[-1] if omega_cut is None else min(omega_cut, omega[-1]))
    keep = omega < cut
    flat = damping.reshape(len(omega), -1)
    end = np.array([np.interp(cut, omega, flat[:, k]) for k in range(flat.shape[1])])
    w = np.concatenate([[0.0], omega[keep], [cut]])
    b = np.concatenate([np.zeros((1, flat.shape[1])), flat[keep], end[None]])
    if taper > 0:
        w0 = cut * (1 - taper)
        u = np.clip((w - w0) / (cut - w0), 0.0, 1.0)
        b = b * (0.5 * (1 + np.cos(np.pi * u)))[:, None]
    return w, b.reshape((len(w),) + damping.shape[1:])


def cosine_transform_linear(w: np.ndarray, b: np.ndarray, t: np.ndarray,
                            chunk: int = 1 << 20) -> np.ndarray:
    """(2/pi) int_{w_0}^{w_end} b(w) cos(w t) dw for the piecewise-linear b through (w, b).

    Exact per segment: with centre c, half-width h, mean m and slope s of a segment,
    int_{-h}^{h} (m + s u) cos((c + u) t) du = 2 h [m cos(c t) sin(x)/x - s h sin(c t) j1(x)]
    with x = h t and j1(x) = (sin x - x cos x)/x^2; no cancellation as t -> 0 (t = 0 gives
    the trapezoid rule). `b` is (n_w, ...); returns (n_t, ...). Works on blocks of about
    `chunk` (t, segment) pairs to bound memory.
    """
    w = np.asarray(w, float)
    t = np.atleast_1d(np.asarray(t, float))
    flat = np.asarray(b, float).reshape(len(w), -1)
    c = 0.5 * (w[1:] + w[:-1])
    h = 0.5 * (w[1:] - w[:-1])
    mean = 2 * h[:, None] * 0.5 * (flat[1:] + flat[:-1])
    slope = 2 * h[:, None] * h[:, None] * (flat[1:] - flat[:-1]) / (2 * h)[:, None]
    out = np.empty((len(t), flat.shape[1]))
    rows = max(1, chunk // len(h))
    for k in range(0, len(t), rows):
        tk = t[k:k + rows]
        x = np.outer(tk, h)
        ct = np.outer(tk, c)
        out[k:k + rows] = ((np.cos(ct) * np.sinc(x / np.pi)) @ mean
                           - (np.sin(ct) * _j1_over_x(x)) @ slope)
    return (2 / np.pi) * out.reshape((len(t),) + np.shape(b)[1:])


def reliable_omega_max(db: HydroDatabase, tol: float = 1e-2, margin: float = 0.05) -> float:
    """Highest frequency (rad/s) where the BEM damping is trusted.

    B(w) must be positive semi-definite. With B scaled by the peaks of its diagonal over the
    grid (D^-1/2 B D^-1/2, unit-free), the first grid frequency where the smallest
    eigenvalue falls below -tol marks BEM junk (irregular frequencies of the thin layer above
    an interior lid, or too coarse panels). The cut sits a fraction `margin` below it, to
    leave the spike's shoulders out; with no such frequency it is the last grid point.
    """
    sym = 0.5 * (db.radiation_damping + np.swapaxes(db.radiation_damping, 1, 2))
    peak = np.abs(np.diagonal(sym, axis1=1, axis2=2)).max(axis=0)
    peak[peak == 0] = 1.0
    scaled = sym / np.sqrt(np.outer(peak, peak))
    bad = np.nonzero(np.linalg.eigvalsh(scaled)[:, 0] < -tol)[0]
    if bad.size == 0:
        return float(db.omega[-1])
    return float(max(db.omega[bad[0]] * (1 - margin), db.omega[1]))


def resolve_cut(db: HydroDatabase, omega_cut: float | str | None) -> float:
    """`omega_cut` as a number (rad/s): None -> the last grid point, "auto" ->
    `reliable_omega_max`."""
    if omega_cut is None:
        return float(db.omega[-1])
    if omega_cut == "auto":
        return reliable_omega_max(db)
    return float(min(omega_cut, db.omega[-1]))


def retardation(db: HydroDatabase, t, omega_cut: float | str | None = "auto",
                taper: float = 0.0) -> np.ndarray:
    """Retardation functions K(t), (n_t, 3, 3): kg/s^2 | kg m/s^2 | kg m^2/s^2, t in s.

    K(t) = (2/pi) int_0^w_cut B(w) cos(w t) dw, exact for the piecewise-linear B of the
    database (see the module notes on the w = 0 ramp, truncation and `taper`); `omega_cut`
    as in `resolve_cut`.
    """
    cut = resolve_cut(db, omega_cut)
    w, b = damping_nodes(db.omega, db.radiation_damping, cut, taper)
    return cosine_transform_linear(w, b, np.atleast_1d(t))


def default_time_grid(db: HydroDatabase, omega_cut: float | str | None = "auto"
                      ) -> tuple[float, float]:
    """(t_max, dt) in s for the time-domain transforms of K.

    dt resolves the highest frequency in K (w_cut dt = 0.05); t_max = 0.8 * 2 pi / dw stays
    before the first revival of the grid's kinks (at 2 pi / dw, dw the grid step) while K has
    decayed by then for both built-in floaters.
    """
    cut = resolve_cut(db, omega_cut)
    dw = float(np.median(np.diff(db.omega)))
    return 0.8 * 2 * np.pi / dw, 0.05 / cut


def time_grid(t_max: float, dt: float) -> np.ndarray:
    """Uniform grid 0, dt, ..., >= t_max, s."""
    return np.arange(int(np.ceil(t_max / dt)) + 1) * dt


# --------------------------------------------------------------------- Ogilvie relations


def _trapezoid_weights(t: np.ndarray) -> np.ndarray:
    wts = np.zeros_like(t)
    d = np.diff(t)
    wts[:-1] += d / 2
    wts[1:] += d / 2
    return wts


def rebuilt_damping(K: np.ndarray, t, omega) -> np.ndarray:
    """B(w) = int_0^t_max K(t) cos(w t) dt, (n_w, ...) in the units of K times s.

    Trapezoid on the given grid (K even in t, so the t = 0 end needs no correction); the grid
    must be fine (w_max dt << 1) and long enough that K has decayed.
    """
    t = np.asarray(t, float)
    omega = np.atleast_1d(np.asarray(omega, float))
    kern = np.cos(np.outer(omega, t)) * _trapezoid_weights(t)
    flat = np.asarray(K, float).reshape(len(t), -1)
    return (kern @ flat).reshape((len(omega),) + np.shape(K)[1:])


def sine_transform(K: np.ndarray, t, omega) -> np.ndarray:
    """int_0^t_max K(t) sin(w t) dt, (n_w, ...): trapezoid plus the Euler-Maclaurin end term
    dt^2/12 K(0) w of a uniform grid that starts at t = 0."""
    t = np.asarray(t, float)
    omega = np.atleast_1d(np.asarray(omega, float))
    flat = np.asarray(K, float).reshape(len(t), -1)
    out = (np.sin(np.outer(omega, t)) * _trapezoid_weights(t)) @ flat
    if t[0] == 0.0 and np.allclose(np.diff(t), t[1] - t[0]):
        out += (t[1] - t[0]) ** 2 / 12 * np.outer(omega, flat[0])
    return out.reshape((len(omega),) + np.shape(K)[1:])


def implied_added_mass(db: HydroDatabase, K: np.ndarray, t, omega) -> np.ndarray:
    """A(inf) implied at each w: A(w) + (1/w) int_0^inf K(t) sin(w t) dt, (n_w, 3, 3) in
    kg | kg m | kg m^2; A(w) linearly interpolated from the database."""
    omega = np.atleast_1d(np.asarray(omega, float))
    a = np.stack([db.interp_added_mass(w) for w in omega])
    return a + sine_transform(K, t, omega) / omega[:, None, None]


@dataclass(frozen=True)
class InfiniteAddedMass:
    """A(inf) from the Ogilvie relation: per-w values and their mean over `band`."""

    value: np.ndarray  # (3, 3) kg | kg m | kg m^2, mean of per_omega over the band
    omega: np.ndarray  # (n,) rad/s, the database grid
    per_omega: np.ndarray  # (n, 3, 3) implied A(inf) at each w
    band: tuple[float, float]  # rad/s, where the mean is taken

    def in_band(self) -> np.ndarray:
        """Boolean mask of `omega` inside `band`."""
        return (self.omega >= self.band[0]) & (self.omega <= self.band[1])

    def spread(self) -> np.ndarray:
        """max over the band of |per_omega - value|, (3, 3), same units."""
        return np.abs(self.per_omega[self.in_band()] - self.value).max(axis=0)


def default_ogilvie_band(db: HydroDatabase, omega_cut: float | str | None = "auto"
                         ) -> tuple[float, float]:
    """Band (rad/s) where the per-w A(inf) is well conditioned: from the second grid point
    (at the lowest w the factor 1/w amplifies errors, and B below the grid is the assumed
    ramp) to half of w_cut (away from the truncation, whose effect grows near w_cut)."""
    cut = resolve_cut(db, omega_cut)
    return float(db.omega[1]), 0.5 * cut


def added_mass_infinity(db: HydroDatabase, t_max: float | None = None, dt: float | None = None,
                        band: tuple[float, float] | None = None,
                        omega_cut: float | str | None = "auto", taper: float = 0.0
                        ) -> InfiniteAddedMass:
    """A(inf) (kg | kg m | kg m^2) from the Ogilvie relation at every grid frequency.

    K is sampled on [0, t_max] with step dt (defaults: `default_time_grid`) and the per-w
    values are averaged over `band` (default: `default_ogilvie_band`).
    """
    cut = resolve_cut(db, omega_cut)
    d_tmax, d_dt = default_time_grid(db, cut)
    t = time_grid(t_max or d_tmax, dt or d_dt)
    K = retardation(db, t, cut, taper)
    per = implied_added_mass(db, K, t, db.omega)
    band = tuple(band or default_ogilvie_band(db, cut))
    mask = (db.omega >= band[0]) & (db.omega <= band[1])
    return InfiniteAddedMass(per[mask].mean(axis=0), db.omega.copy(), per, band)


# ------------------------------------------------------------- rational fit (vector fitting)


def _basis(s: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """Partial-fraction columns at s: 1/(s-p) for a real pole; for a complex pole p (listed
    once, Im p > 0) the pair 1/(s-p) + 1/(s-p*) and i/(s-p) - i/(s-p*)."""
    cols = []
    for p in poles:
        if p.imag == 0:
            cols.append(1 / (s - p.real))
        else:
            a, b = 1 / (s - p), 1 / (s - np.conj(p))
            cols += [a + b, 1j * (a - b)]
    return np.column_stack(cols)


def _block(poles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Real (A, b) with (sI - A)^-1 b = the `_basis` columns: [p] and 1, or
    [[Re p, Im p], [-Im p, Re p]] and (2, 0)."""
    blocks, bs = [], []
    for p in poles:
        if p.imag == 0:
            blocks.append(np.array([[p.real]]))
            bs.append([1.0])
        else:
            blocks.append(np.array([[p.real, p.imag], [-p.imag, p.real]]))
            bs.append([2.0, 0.0])
    n = sum(len(b) for b in bs)
    a = np.zeros((n, n))
    k = 0
    for blk in blocks:
        m = len(blk)
        a[k:k + m, k:k + m] = blk
        k += m
    return a, np.concatenate(bs)


def _canonical(eigs: np.ndarray, max_pole: float) -> np.ndarray:
    """Stable pole list from eigenvalues: reflect Re > 0, keep one of each conjugate pair,
    pull poles faster than `max_pole` back onto |p| = max_pole."""
    eigs = np.where(eigs.real > 0, -np.conj(eigs), eigs)
    eigs = np.where(np.abs(eigs) > max_pole, eigs * max_pole / np.abs(eigs), eigs)
    real = np.sort(eigs[np.abs(eigs.imag) <= 1e-9 * np.abs(eigs)].real)
    cplx = eigs[eigs.imag > 1e-9 * np.abs(eigs)]
    real = np.minimum(real, -1e-6 * max_pole)  # never a pole exactly at s = 0
    return np.concatenate([real.astype(complex), cplx[np.argsort(cplx.imag)]])


def _real_ls(m: np.ndarray, rhs: np.ndarray, wr: np.ndarray, wi: np.ndarray) -> np.ndarray:
    """Least squares of complex rows m x = rhs (x real), real and imaginary parts weighted
    by wr, wi; columns normalised for conditioning."""
    a = np.vstack([m.real * wr[:, None], m.imag * wi[:, None]])
    y = np.concatenate([rhs.real * wr, rhs.imag * wi])
    norm = np.linalg.norm(a, axis=0)
    norm[norm == 0] = 1.0
    x = np.linalg.lstsq(a / norm, y, rcond=None)[0]
    return x / norm


def _starting_poles(order: int, w_lo: float, w_hi: float) -> np.ndarray:
    """Gustavsen's start: complex pairs with Im spread linearly over [w_lo, w_hi] and
    Re = -Im/100; one real pole at -(w_lo + w_hi)/2 for an odd order."""
    n_c = order // 2
    beta = np.linspace(w_lo, w_hi, n_c + 2)[1:-1] if n_c else np.array([])
    poles = [-b / 100 + 1j * b for b in beta]
    if order % 2:
        poles.insert(0, complex(-(w_lo + w_hi) / 2))
    return np.array(poles, complex)


def vector_fit(omega: np.ndarray, f: np.ndarray, wr: np.ndarray, wi: np.ndarray, order: int,
               max_pole: float = 1000.0, n_iter: int = 30, start=None
               ) -> tuple[np.ndarray, np.ndarray]:
    """Strictly proper, stable rational fit f(iw) ~ sum r_k / (iw - p_k) (real system).

    Vector fitting (Gustavsen & Semlyen 1999) with pole reflection and the fast-pole limit
    at every iteration; the residues of the pole set with the smallest weighted residual
    are returned. Returns (poles, coefficients) in the `_basis` convention; rad/s.
    """
    s = 1j * np.asarray(omega, float)
    poles = _starting_poles(order, max(omega.min(), 1e-3), omega.max()) if start is None \
        else np.asarray(start, complex)
    best = (np.inf, poles, None)
    for _ in range(n_iter + 1):
        phi = _basis(s, poles)
        coef = _real_ls(phi, f, wr, wi)
        resid = phi @ coef - f
        cost = np.sum((resid.real * wr) ** 2 + (resid.imag * wi) ** 2)
        if cost < best[0]:
            best = (cost, poles, coef)
        x = _real_ls(np.hstack([phi, -f[:, None] * phi]), f, wr, wi)
        a, b = _block(poles)
        poles = _canonical(np.linalg.eigvals(a - np.outer(b, x[phi.shape[1]:])), max_pole)
    return best[1], best[2]


def _realise(poles: np.ndarray, coef: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SISO (A, b, c) with c (sI - A)^-1 b = sum of the `_basis` columns times coef."""
    a, b = _block(poles)
    return a, b, np.asarray(coef, float)


# ------------------------------------------------------------------ state-space assembly


@dataclass(frozen=True)
class TermFit:
    """Rational fit of one independent kernel term K_ij (i <= j)."""

    name: str  # e.g. "surge-pitch"
    i: int
    j: int
    order: int  # states of the SISO realisation (0: negligible, skipped)
    n_states: int  # states it takes in the assembled model (2 * order for i != j)
    poles: np.ndarray  # (order,) complex, rad/s
    err_added_mass: float  # max |A - A(inf)| error over the band / its scale
    err_damping: float  # max |B| error over the band / its scale
    scale_added_mass: float  # kg | kg m | kg m^2; sqrt(max_ii max_jj) for i != j
    scale_damping: float  # kg/s | kg m/s | kg m^2/s, same rule
    converged: bool  # both errors <= tol
    note: str = ""


@dataclass(frozen=True)
class RadiationStateSpace:
    """x_r' = a_r x_r + b_r v, F_mem = c_r x_r (force on the body -F_mem), v = (surge m/s,
    heave m/s, pitch rad/s); K(t) ~ c_r exp(a_r t) b_r; a_r in 1/s. `a_inf` (3, 3) is the
    A(inf) the fit is relative to (kg | kg m | kg m^2)."""

    a_r: np.ndarray  # (n, n) 1/s, block diagonal
    b_r: np.ndarray  # (n, 3)
    c_r: np.ndarray  # (3, n) kg/s^2 | kg m/s^2 | kg m^2/s^2 (per unit state)
    a_inf: np.ndarray  # (3, 3)
    terms: tuple[TermFit, ...]
    omega_band: tuple[float, float]  # rad/s, where the errors are measured
    omega_cut: float  # rad/s, highest BEM frequency used
    tol: float
    max_pole: float  # rad/s
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self):
        for arr in (self.a_r, self.b_r, self.c_r, self.a_inf):
            arr.flags.writeable = False

    @property
    def A_r(self) -> np.ndarray:  # the names of the physics notes
        return self.a_r

    @property
    def B_r(self) -> np.ndarray:
        return self.b_r

    @property
    def C_r(self) -> np.ndarray:
        return self.c_r

    @property
    def n_states(self) -> int:
        return self.a_r.shape[0]

    @property
    def poles(self) -> np.ndarray:
        """Eigenvalues of a_r, rad/s."""
        return np.linalg.eigvals(self.a_r) if self.n_states else np.zeros(0, complex)

    @property
    def fastest_pole(self) -> float:
        """max |lambda| of a_r, rad/s (RK4 is stable for |lambda| dt < ~2.7)."""
        return float(np.abs(self.poles).max()) if self.n_states else 0.0

    def orders(self) -> dict[str, int]:
        """SISO order per fitted term."""
        return {t.name: t.order for t in self.terms}

    def errors(self) -> dict[str, tuple[float, float]]:
        """(A - A(inf), B) relative errors over the band per fitted term."""
        return {t.name: (t.err_added_mass, t.err_damping) for t in self.terms}

    def transfer(self, omega) -> np.ndarray:
        """K^(i w) = c_r (i w I - a_r)^-1 b_r, (n_w, 3, 3) complex, kg/s | kg m/s | ..."""
        omega = np.atleast_1d(np.asarray(omega, float))
        eye = np.eye(self.n_states)
        out = np.zeros((len(omega), 3, 3), complex)
        for k, w in enumerate(omega):
            if self.n_states:
                out[k] = self.c_r @ np.linalg.solve(1j * w * eye - self.a_r, self.b_r)
        return out

    def frequency_response(self, omega) -> tuple[np.ndarray, np.ndarray]:
        """(A(w) - A(inf), B(w)) of the realisation, each (n_w, 3, 3): B = Re K^(i w),
        A - A(inf) = Im K^(i w) / w (K^(i w) = int K(t) exp(-i w t) dt; w > 0, rad/s)."""
        omega = np.atleast_1d(np.asarray(omega, float))
        k = self.transfer(omega)
        return k.imag / omega[:, None, None], k.real

    def kernel(self, t) -> np.ndarray:
        """K(t) = c_r exp(a_r t) b_r, (n_t, 3, 3), t in s (eigen-decomposition of the
        block-diagonal a_r, whose 1x1 and 2x2 blocks are normal)."""
        t = np.atleast_1d(np.asarray(t, float))
        if not self.n_states:
            return np.zeros((len(t), 3, 3))
        lam, vec = np.linalg.eig(self.a_r)
        left = self.c_r @ vec
        right = np.linalg.solve(vec, self.b_r)
        e = np.exp(np.outer(t, lam))
        return np.einsum("ik,tk,kj->tij", left, e, right).real


def _symmetric(x: np.ndarray) -> np.ndarray:
    return 0.5 * (x + np.swapaxes(x, -1, -2))


def _scales(a: np.ndarray, b: np.ndarray, band: np.ndarray, i: int, j: int):
    """(scale of A - A(inf), scale of B) of term ij: max magnitude over the band for a
    diagonal term, sqrt of the product of the diagonal ones for a coupling term."""
    def peak(x, k):
        return np.abs(x[band, k, k]).max()
    return np.sqrt(peak(a, i) * peak(a, j)), np.sqrt(peak(b, i) * peak(b, j))


def _fit_term(omega, a_rel, b, band, scale_a, scale_b, tol, max_order, max_pole, w_out):
    """Lowest-order fit meeting tol (or the best up to max_order): (poles, coef, ea, eb)."""
    f = b + 1j * omega * a_rel
    wt = np.where(band, 1.0, w_out)
    # K^(0) = B(0) = 0: the point w = 0 (real row only).
    w_fit = np.concatenate([[0.0], omega])
    f_fit = np.concatenate([[0.0], f])
    wr = np.concatenate([[1.0], wt]) / scale_b
    wi = np.concatenate([[0.0], wt / (omega * scale_a)])
    best = None
    for order in range(1, max_order + 1):
        poles, coef = vector_fit(w_fit, f_fit, wr, wi, order, max_pole)
        g = _basis(1j * omega, poles) @ coef
        ea = np.abs(g.imag / omega - a_rel)[band].max() / scale_a
        eb = np.abs(g.real - b)[band].max() / scale_b
        if best is None or max(ea, eb) < max(best[2], best[3]):
            best = (poles, coef, ea, eb)
        if ea <= tol and eb <= tol:
            return poles, coef, ea, eb
    return best


MAX_ORDER = 40  # largest SISO order of one term
MAX_POLE = 1.0e6  # rad/s, fastest pole that may be asked for


def _check_fit_options(tol: float, max_order: int, max_pole: float) -> None:
    """ConfigError unless 0 < tol <= 1, 1 <= max_order <= MAX_ORDER, 0 < max_pole <= MAX_POLE."""
    if not (math.isfinite(tol) and 0 < tol <= 1):
        raise ConfigError(f"--tol must be above 0 and at most 1, got {tol!r}")
    if not 1 <= max_order <= MAX_ORDER:
        raise ConfigError(f"--max-order must be from 1 to {MAX_ORDER}, got {max_order!r}")
    if not (math.isfinite(max_pole) and 0 < max_pole <= MAX_POLE):
        raise ConfigError(f"--max-pole must be above 0 and at most {MAX_POLE:g} rad/s, "
                          f"got {max_pole!r}")


def fit_state_space(db: HydroDatabase, omega_band: tuple[float, float], tol: float = 0.05,
                    max_order: int = 10, max_pole: float = MAX_POLE_DEFAULT,
                    omega_cut: float | str | None = "auto", a_inf: np.ndarray | None = None,
                    negligible: float = 1e-3, out_of_band_weight: float = 0.2
                    ) -> RadiationStateSpace:
    """Block-diagonal state space of the radiation memory, order chosen per term.

    Each independent term (surge-surge, heave-heave, pitch-pitch, and the couplings that are
    not negligible) gets the lowest-order stable rational fit of K^(i w) = B + i w (A - A(inf))
    over the database (w <= omega_cut, weight 1 in `omega_band` (rad/s), `out_of_band_weight`
    elsewhere, K^(0) = 0 imposed) whose errors in A - A(inf) and B over the band are both
    <= tol times the term's scale (see `_scales`). A coupling ij (K_ij = K_ji, symmetrised
    data) is realised twice with the same matrices (v_j -> F_i and v_i -> F_j), so it takes
    2 * order states. A term is skipped if both its A - A(inf) and B stay below `negligible`
    times its scale. Poles are kept stable (reflected) and |p| <= max_pole (rad/s).
    A(inf) defaults to the symmetrised `added_mass_infinity` value.
    """
    _check_fit_options(tol, max_order, max_pole)
    cut = resolve_cut(db, omega_cut)
    if a_inf is None:
        a_inf = _symmetric(added_mass_infinity(db, omega_cut=cut).value)
    keep = db.omega <= cut
    omega = db.omega[keep]
    band = (omega >= omega_band[0]) & (omega <= omega_band[1])
    if band.sum() < 3:
        raise ConfigError(f"--band {omega_band[0]:g} {omega_band[1]:g} rad/s holds fewer than "
                          f"3 database frequencies below omega_cut = {cut:.3g} rad/s")
    a_rel = _symmetric(db.added_mass[keep]) - a_inf
    b = _symmetric(db.radiation_damping[keep])
    terms, blocks, notes = [], [], []
    for name, i, j in TERMS:
        sa, sb = _scales(a_rel, b, band, i, j)
        if i != j:
            peak_a = np.abs(a_rel[band, i, j]).max() / sa
            peak_b = np.abs(b[band, i, j]).max() / sb
            if max(peak_a, peak_b) < negligible:
                terms.append(TermFit(name, i, j, 0, 0, np.zeros(0, complex), peak_a, peak_b,
                                     sa, sb, True, "negligible"))
                continue
        poles, coef, ea, eb = _fit_term(omega, a_rel[:, i, j], b[:, i, j], band, sa, sb, tol,
                                        max_order, max_pole, out_of_band_weight)
        a, bv, cv = _realise(poles, coef)
        ok = ea <= tol and eb <= tol
        note = "" if ok else f"tolerance {tol} not met up to order {max_order}"
        if np.any(np.abs(poles) >= max_pole * (1 - 1e-9)):
            note = (note + "; " if note else "") + f"pole(s) limited to |p| = {max_pole}"
        if note:
            notes.append(f"{name}: {note}")
        blocks.append((a, bv, cv, i, j))
        if i != j:
            blocks.append((a, bv, cv, j, i))
        eig = np.linalg.eigvals(a)
        terms.append(TermFit(name, i, j, len(bv), len(bv) * (1 + (i != j)), eig, ea, eb, sa,
                             sb, ok, note))
    a_r, b_r, c_r = _assemble(blocks)
    return RadiationStateSpace(a_r, b_r, c_r, np.asarray(a_inf, float), tuple(terms),
                               (float(omega_band[0]), float(omega_band[1])), cut, tol,
                               max_pole, tuple(notes))


def _assemble(blocks) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Block-diagonal (a_r, b_r, c_r) from SISO blocks (a, b, c, output i, input j)."""
    n = sum(len(b) for _, b, _, _, _ in blocks)
    a_r, b_r, c_r = np.zeros((n, n)), np.zeros((n, 3)), np.zeros((3, n))
    k = 0
    for a, b, c, i, j in blocks:
        m = len(b)
        a_r[k:k + m, k:k + m] = a
        b_r[k:k + m, j] = b
        c_r[i, k:k + m] = c
        k += m
    return a_r, b_r, c_r


def wave_band(db: HydroDatabase) -> tuple[float, float]:
    """Band (rad/s) carrying the wave energy: `WAVE_BANDS` for the built-in floaters (over
    the square root of the scale for one Froude-scaled from them, `hydro.scaling`), else
    from the first grid point to half the trusted frequency range."""
    name, factor = froude_origin(db)
    if name in WAVE_BANDS:
        lo, hi = WAVE_BANDS[name]
        return lo / math.sqrt(factor), hi / math.sqrt(factor)
    return float(db.omega[0]), 0.5 * reliable_omega_max(db)


def fit_for_floater(cfg, db: HydroDatabase | None = None, **kwargs) -> RadiationStateSpace:
    """`fit_state_space` of a floater config's database over its `wave_band`; the pole
    limit, too, follows a Froude-scaled database's frequencies, so that the fit is the
    original's in non-dimensional form."""
    if db is None:
        from tether_env.hydro.database import load_for

        db = load_for(cfg)
    band = kwargs.pop("omega_band", None) or WAVE_BANDS.get(cfg.name) or wave_band(db)
    kwargs.setdefault("max_pole", MAX_POLE_DEFAULT / math.sqrt(froude_origin(db)[1]))
    if any(isinstance(v, np.ndarray) for v in kwargs.values()):
        return fit_state_space(db, band, **kwargs)
    key = (_fit_key(db), tuple(band), tuple(sorted(kwargs.items())))
    if key not in _FITS:  # every env and model of a floater refits the same data otherwise
        _FITS[key] = fit_state_space(db, band, **kwargs)
    return _FITS[key]


_FITS: dict = {}  # fit_for_floater's fits in this process, by database content and options


def _fit_key(db: HydroDatabase) -> str:
    """Digest of what `fit_state_space` reads from a database."""
    digest = hashlib.sha256(repr((db.floater, db.attrs)).encode())
    for arr in (db.omega, db.added_mass, db.radiation_damping):
        digest.update(np.ascontiguousarray(arr, float).tobytes())
    return digest.hexdigest()


def froude_origin(db: HydroDatabase) -> tuple[str, float]:
    """(floater the database was Froude-scaled from, length factor); (its own name, 1) for
    one that was not."""
    attrs = db.attrs or {}
    if "froude_factor" not in attrs:
        return db.floater, 1.0
    return str(attrs.get("scaled_from", "")), float(np.asarray(attrs["froude_factor"]).item())


# ------------------------------------------------------------------------------ checks


def ogilvie_check(db: HydroDatabase, band: tuple[float, float] | None = None,
                  omega_cut: float | str | None = "auto", t_max: float | None = None,
                  dt: float | None = None) -> dict[str, dict[str, float]]:
    """Per fitted term: A(inf), the spread of the per-w A(inf) over the Ogilvie `band` and
    the error of B rebuilt from K(t) over the same band, both relative (to |A(inf)_ii| and
    max |B_ii| for a diagonal term, to the geometric mean of the diagonals for a coupling)."""
    cut = resolve_cut(db, omega_cut)
    d_tmax, d_dt = default_time_grid(db, cut)
    t = time_grid(t_max or d_tmax, dt or d_dt)
    K = retardation(db, t, cut)
    band = tuple(band or default_ogilvie_band(db, cut))
    mask = (db.omega >= band[0]) & (db.omega <= band[1])
    w = db.omega[mask]
    per = implied_added_mass(db, K, t, w)
    a_inf = per.mean(axis=0)
    b_ref = db.radiation_damping[mask]
    b_err = np.abs(rebuilt_damping(K, t, w) - b_ref).max(axis=0)
    out = {}
    for name, i, j in TERMS[:4]:
        sa = np.sqrt(abs(a_inf[i, i] * a_inf[j, j]))
        sb = np.sqrt(np.abs(b_ref[:, i, i]).max() * np.abs(b_ref[:, j, j]).max())
        out[name] = {"a_inf": float(a_inf[i, j]),
                     "a_inf_spread": float(np.abs(per[:, i, j] - a_inf[i, j]).max() / sa),
                     "rebuilt_damping_error": float(b_err[i, j] / sb)}
    return out
