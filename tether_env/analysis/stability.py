"""Parametric (Mathieu) stability of the tethered floater: closed form and Floquet analysis.

Two predictions of the critical wave amplitude a_c(w) above which a perturbation of the
floater in a regular wave of frequency w grows:

- **closed form** (physics.md section 4), the averaging result for the principal pitch
  tongue of the single-mode Mathieu equation,

      a_c(w) = J w^2 sqrt(mu^2 + 4 (delta - 1/4)^2) / (f_z (1 - lambda) L2),
      delta = (w1/w)^2, mu = C_0/(J w), C_0 = 2 zeta J w1, J = I + A55(w1),

  with f_z = |X_heave(w)|, lambda the coupled pitch mode's motion ratio
  (`modes.coupled_modes`), w1 and zeta the natural frequency and damping ratio of the pitch
  mode of the simulator's linearisation (an eigenvalue of the Floquet system below at
  a = 0; for the SPM buoy 4.822 rad/s and 3.40 %, against the configured 3.5 %);
- **Floquet**, the monodromy matrix over one wave period of the simulator's own coupled
  (surge, pitch) linearisation about rest (`linear.LinearModel`: mass rigid + A(inf), the
  linear damping, the state-space radiation states that couple to surge and pitch) with the
  periodic restoring of the tether at the instantaneous tension and line length,

      K(t) = T(t)/r(t) [[1, -L2], [-L2, L2^2]] + T(t) [[0, 0], [0, L2]] + K_hs(Z(t)),
      T(t) = T_eq + a Re(R_T e^{-i w t}),  r(t) = L1 + a Re(R_Z e^{-i w t}),

  R_T and R_Z being the linear tension and heave RAOs (so the wave's vertical force f_z and
  the heave dynamics are both in), K_hs the kernel's hydrostatic pitch stiffness at the
  instantaneous heave (frozen for the nc ablations); the linear-mooring ablations keep
  T = T_eq in the pitch and surge forces, as their kernel does. Only first-order terms in
  a are kept: the harmonic surge and pitch response modulates the restoring at second
  order only (the forces are odd in (X, theta) by symmetry).
  The largest |Floquet multiplier| > 1 means growth; a_c is found by a geometric scan of
  the amplitude up to the Miche breaking limit then bisection, and each unstable region is
  labelled by the frequency content of its growing solution (the dominant eigenvector
  propagated over one period and Fourier-analysed into modal energies): a real multiplier
  locks the solution to n w/2 in one mode, n = 1 'principal_pitch' / 'surge', n = 2
  'second_pitch' / 'second_surge', n >= 3 'pitch_order_n' / 'surge_order_n'; a complex pair
  (a pitch and a surge frequency summing to a multiple of w) is a 'combination' tongue.
  Tongues whose minimum lies above the slack amplitude (linear tension reaching zero) are
  flagged `beyond_slack`: the linear analysis does not hold there.

  What this first-order model leaves out are the second-order effects of the harmonic surge
  and pitch response itself; for the SPM buoy at a = 3.44 cm they move the tongue up by
  about 2 % (see `experiments.onset.orbit_floquet`, the exact Floquet analysis about the
  simulated periodic orbit, which reproduces the time domain's growth rates).

`monodromy` is a general batched fixed-step RK4 Floquet solver for x' = (A0 + A_c cos wt +
A_s sin wt) x; `mathieu_system` builds the damped Mathieu equation it is tested on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from tether_env.analysis.linear import LinearModel, check_omegas
from tether_env.errors import ConfigError
from tether_env.waves.limits import amplitude_limit

LABELS = ("principal_pitch", "second_pitch", "surge", "second_surge", "combination")
# (plus 'pitch_order_n' and 'surge_order_n' for n >= 3)
STEP_RATE = 0.2  # RK4 step times the fastest eigenvalue of A(t) (|lambda| h)
MIN_STEPS = 48  # RK4 steps per period at least
SCAN_LEVELS = 12  # geometric amplitude levels of the coarse scan
SCAN_FLOOR = 1e-3  # lowest scanned amplitude, fraction of the breaking limit
BISECTIONS = 12  # bisection steps on log(amplitude) after the scan (relative 2e-4)
CLOSED_FORM_DELTA_MAX = 0.625  # the closed form describes the principal tongue only: it is
# reported for delta = (w1/w)^2 below the midpoint 5/8 between the first two tongues
UNITS = {"omega": "rad/s", "critical_amplitude": "m", "breaking_limit": "m",
         "slack_amplitude": "m", "amplitude": "m", "growth_rate": "1/s",
         "multiplier": "-", "natural_frequencies": "rad/s", "response_frequency": "rad/s",
         "pretension": "N"}


# ----------------------------------------------------------------------------- Floquet core


@njit(cache=True)
def _set_matrix(out, a0, ac, as_, c, s):
    n = a0.shape[0]
    for i in range(n):
        for j in range(n):
            out[i, j] = a0[i, j] + c * ac[i, j] + s * as_[i, j]


@njit(cache=True)
def _stage(mat, phi, k_prev, f, tmp, out):
    """out <- mat @ (phi + f k_prev), using tmp (BLAS product)."""
    for i in range(phi.shape[0]):
        for j in range(phi.shape[1]):
            tmp[i, j] = phi[i, j] + f * k_prev[i, j]
    np.dot(mat, tmp, out)


@njit(cache=True)
def _copy(src, dst):
    """dst <- src, two-dimensional (loops: numba compiles slice assignments slowly)."""
    for i in range(src.shape[0]):
        for j in range(src.shape[1]):
            dst[i, j] = src[i, j]


@njit(cache=True)
def _rk4_period(a0, ac, as_, m, x, every, samples):
    """RK4 of x' = (a0 + ac cos tau + as sin tau) x over tau in [0, 2 pi] in m steps, in
    place; with every > 0, samples[k // every] <- x at every every-th step start."""
    n, c = x.shape
    h = 2.0 * math.pi / m
    ma = np.empty((n, n))
    mb = np.empty((n, n))
    mc = np.empty((n, n))
    k1 = np.empty((n, c))
    k2 = np.empty((n, c))
    k3 = np.empty((n, c))
    k4 = np.empty((n, c))
    tmp = np.empty((n, c))
    _set_matrix(ma, a0, ac, as_, 1.0, 0.0)
    for k in range(m):
        if every > 0 and k % every == 0:
            _copy(x, samples[k // every])
        tau = k * h
        _set_matrix(mb, a0, ac, as_, math.cos(tau + 0.5 * h), math.sin(tau + 0.5 * h))
        _set_matrix(mc, a0, ac, as_, math.cos(tau + h), math.sin(tau + h))
        np.dot(ma, x, k1)
        _stage(mb, x, k1, 0.5 * h, tmp, k2)
        _stage(mb, x, k2, 0.5 * h, tmp, k3)
        _stage(mc, x, k3, h, tmp, k4)
        for i in range(n):
            for j in range(c):
                x[i, j] += (h / 6.0) * (k1[i, j] + 2.0 * k2[i, j] + 2.0 * k3[i, j] + k4[i, j])
        _copy(mc, ma)


@njit(cache=True, parallel=True)
def _monodromy_batch(a0, ac, as_, n_steps, out):
    """RK4 of Phi' = (a0 + ac cos tau + as sin tau) Phi over tau in [0, 2 pi], Phi(0) = I,
    for each batch element b (matrices already scaled to the normalised time tau)."""
    nb, n, _ = a0.shape
    no_samples = np.empty((0, n, n))
    for b in prange(nb):
        phi = out[b]
        for i in range(n):
            for j in range(n):
                phi[i, j] = 1.0 if i == j else 0.0
        _rk4_period(a0[b], ac[b], as_[b], n_steps[b], phi, 0, no_samples)


@njit(cache=True, parallel=True)
def _propagate_batch(a0, ac, as_, n_steps, x0, n_samples, out):
    """RK4 of x' = A(tau) x (columns of x0 (nb, n, c)) over one period; out (nb, n_samples,
    n, c) receives x at tau = 2 pi s/n_samples (n_steps a multiple of n_samples)."""
    for b in prange(x0.shape[0]):
        x = np.empty(x0.shape[1:])
        _copy(x0[b], x)
        _rk4_period(a0[b], ac[b], as_[b], n_steps[b], x, n_steps[b] // n_samples, out[b])


def steps_per_period(a0, a_cos, a_sin, omega, rate: float = STEP_RATE,
                     minimum: int = MIN_STEPS) -> np.ndarray:
    """RK4 steps per period 2 pi/omega so that h |lambda| <= rate, lambda the fastest
    eigenvalue of A(t) = A0 + A_c cos + A_s sin at eight phases of the period (1/s)."""
    a0, a_cos, a_sin = (np.asarray(x, float) for x in (a0, a_cos, a_sin))
    fastest = np.zeros(np.broadcast_shapes(a0.shape, a_cos.shape, a_sin.shape)[:-2])
    for tau in np.linspace(0, 2 * np.pi, 8, endpoint=False):
        mat = a0 + np.cos(tau) * a_cos + np.sin(tau) * a_sin
        fastest = np.maximum(fastest, np.abs(np.linalg.eigvals(mat)).max(axis=-1))
    n = np.ceil(2 * np.pi * fastest / (np.asarray(omega, float) * rate))
    return np.maximum(n, minimum).astype(np.int64)


def monodromy(a0, a_cos, a_sin, omega, n_steps=None) -> np.ndarray:
    """Monodromy matrices of x' = (A0 + A_c cos(w t) + A_s sin(w t)) x over one period.

    a0, a_cos, a_sin: (..., n, n) in 1/s, broadcast together with omega (...,) in rad/s.
    Returns Phi(2 pi/w), (..., n, n). n_steps: RK4 steps per period (default from the
    fastest rate, `steps_per_period`).
    """
    omega = np.asarray(omega, float)
    a0, a_cos, a_sin = np.broadcast_arrays(*(np.asarray(x, float) for x in (a0, a_cos, a_sin)))
    shape = np.broadcast_shapes(a0.shape[:-2], omega.shape)
    n = a0.shape[-1]
    w = np.broadcast_to(omega, shape).reshape(-1)
    flat = [np.ascontiguousarray(np.broadcast_to(x, shape + (n, n)).reshape(-1, n, n)
                                 / w[:, None, None]) for x in (a0, a_cos, a_sin)]
    if n_steps is None:
        steps = steps_per_period(flat[0], flat[1], flat[2], np.ones_like(w))
    else:
        steps = np.broadcast_to(np.asarray(n_steps, np.int64), shape).reshape(-1).copy()
    out = np.empty_like(flat[0])
    _monodromy_batch(flat[0], flat[1], flat[2], np.ascontiguousarray(steps), out)
    return out.reshape(shape + (n, n))


def dominant_multiplier(phi: np.ndarray):
    """(multiplier of largest modulus (complex), its eigenvector) of each monodromy matrix
    (..., n, n)."""
    vals, vecs = np.linalg.eig(phi)
    i = np.argmax(np.abs(vals), axis=-1)
    mult = np.take_along_axis(vals, i[..., None], axis=-1)[..., 0]
    vec = np.take_along_axis(vecs, i[..., None, None], axis=-1)[..., 0]
    return mult, vec


def mathieu_system(delta, epsilon, zeta=0.0):
    """(A0, A_c, A_s) of x'' + 2 zeta x' + (delta + epsilon cos t) x = 0 (omega = 1) in the
    state (x, x'); arrays broadcast over delta, epsilon, zeta."""
    delta, epsilon, zeta = np.broadcast_arrays(*(np.asarray(v, float)
                                                 for v in (delta, epsilon, zeta)))
    a0 = np.zeros(delta.shape + (2, 2))
    a0[..., 0, 1] = 1.0
    a0[..., 1, 0] = -delta
    a0[..., 1, 1] = -2.0 * zeta
    ac = np.zeros_like(a0)
    ac[..., 1, 0] = -epsilon
    return a0, ac, np.zeros_like(a0)


def mathieu_multiplier(delta, epsilon, zeta=0.0, n_steps=400) -> np.ndarray:
    """Largest |Floquet multiplier| of the damped Mathieu equation (period 2 pi)."""
    a0, ac, as_ = mathieu_system(delta, epsilon, zeta)
    phi = monodromy(a0, ac, as_, np.ones(np.shape(a0)[:-2]), n_steps)
    return np.abs(np.linalg.eigvals(phi)).max(axis=-1)


# ----------------------------------------------------------------------------- the floater


@dataclass(frozen=True)
class FloquetSystem:
    """x' = (A0 + a Re(A1(w) e^{-i w t})) x for the floater's (surge, pitch) perturbation.

    State: (X, theta2, dX/dt, dtheta2/dt, radiation states coupled to surge or pitch)."""

    lin: LinearModel
    a0: np.ndarray  # (n, n) 1/s
    n_rad: int  # radiation states kept
    modulated: bool  # False for the linear-mooring ablations (tension fixed at T_eq)
    mode_shapes: np.ndarray  # (2, 2): columns (X, theta2) of the pitch and surge modes
    mode_frequencies: np.ndarray  # (2,) rad/s
    mode_masses: np.ndarray  # (2,) modal masses phi^T M phi

    @property
    def n(self) -> int:
        return self.a0.shape[0]

    def stiffness_modulation(self, omega) -> np.ndarray:
        """dK(w) per unit wave amplitude, complex (n_w, 2, 2) in (X, theta2):
        K(t) = K0 + a Re(dK e^{-i w t})."""
        lin = self.lin
        w = np.atleast_1d(np.asarray(omega, float))
        out = np.zeros((w.size, 2, 2), complex)
        if lin.ablation in ("full", "lm"):  # hydrostatics follow the heave
            out[:, 1, 1] += lin.pitch_hydrostatic_heave * lin.heave_response(w)
        if not self.modulated:
            return out
        l1, l2 = lin.l1, lin.l2
        r_t = lin.tension_response(w)
        # T/r with r = L1 + Z: d(T/r) = dT/L1 - T_eq Z/L1^2 (rigid: Z = 0)
        over_r = r_t / l1 - (0.0 if lin.rigid else lin.t_eq * lin.heave_response(w) / l1**2)
        out += over_r[:, None, None] * np.array([[1.0, -l2], [-l2, l2 * l2]])
        out[:, 1, 1] += r_t * l2
        return out

    def modulation(self, omega) -> np.ndarray:
        """A1(w) per unit wave amplitude, complex (n_w, n, n)."""
        dk = self.stiffness_modulation(omega)
        m2 = self.lin.mass[np.ix_([0, 2], [0, 2])]
        out = np.zeros((dk.shape[0], self.n, self.n), complex)
        out[:, 2:4, 0:2] = -np.linalg.solve(m2, dk)
        return out

    def monodromy(self, omega, amplitude) -> np.ndarray:
        """Monodromy matrices for each (omega rad/s, amplitude m) pair (broadcast)."""
        omega, amplitude = np.broadcast_arrays(np.asarray(omega, float),
                                               np.asarray(amplitude, float))
        a1 = self.modulation(omega.reshape(-1)).reshape(omega.shape + (self.n, self.n))
        amp = amplitude[..., None, None]
        return monodromy(self.a0, amp * a1.real, amp * a1.imag, omega)



def floquet_system(lin: LinearModel) -> FloquetSystem:
    """The (surge, pitch) Floquet system of a linearised floater (module docstring)."""
    if lin.radiation == "bem":
        raise ConfigError("the Floquet analysis needs a time-domain radiation model "
                          "(memory or constant), not 'bem'")
    sel = [0, 2]
    m2 = lin.mass[np.ix_(sel, sel)]
    c2 = lin.damping[np.ix_(sel, sel)]
    k2 = lin.stiffness[np.ix_(sel, sel)]
    keep = _coupled_radiation_states(lin)
    nr = keep.size
    n = 4 + nr
    a0 = np.zeros((n, n))
    a0[0:2, 2:4] = np.eye(2)
    minv = np.linalg.inv(m2)
    a0[2:4, 0:2] = -minv @ k2
    a0[2:4, 2:4] = -minv @ c2
    if nr:
        a0[2:4, 4:] = -minv @ lin.rad_c[np.ix_(sel, keep)]
        a0[4:, 2:4] = lin.rad_b[np.ix_(keep, sel)]
        a0[4:, 4:] = lin.rad_a[np.ix_(keep, keep)]
    w2, vecs = np.linalg.eig(np.linalg.solve(m2, k2))
    order = np.argsort(-w2.real)
    shapes = vecs.real[:, order]
    masses = np.einsum("ik,ij,jk->k", shapes, m2, shapes)
    return FloquetSystem(lin=lin, a0=a0, n_rad=nr, modulated=lin.ablation in ("full", "nc"),
                         mode_shapes=shapes, mode_frequencies=np.sqrt(w2.real[order]),
                         mode_masses=masses)


def _coupled_radiation_states(lin: LinearModel) -> np.ndarray:
    """Indices of radiation states reachable from surge/pitch velocity or feeding their
    forces (closure over a_r's blocks); heave-only states are dropped."""
    nr = lin.rad_a.shape[0]
    if nr == 0:
        return np.zeros(0, int)
    sel = [0, 2]
    linked = (np.abs(lin.rad_b[:, sel]).sum(axis=1) > 0) | (np.abs(lin.rad_c[sel, :]).sum(
        axis=0) > 0)
    adj = np.abs(lin.rad_a) > 0
    while True:
        grown = linked | adj[:, linked].any(axis=1) | adj[linked, :].any(axis=0)
        if np.array_equal(grown, linked):
            break
        linked = grown
    return np.flatnonzero(linked)


@dataclass(frozen=True)
class FloquetPoint:
    """Floquet result at one (omega, amplitude): multiplier, growth rate, label."""

    omega: float  # rad/s
    amplitude: float  # m
    multiplier: complex  # dominant Floquet multiplier
    growth_rate: float  # 1/s, ln|multiplier| w / (2 pi)
    label: str  # see LABELS: the kind of the dominant (growing or least-decaying) solution
    response_frequency: tuple  # rad/s, frequencies of the dominant Floquet solution

    @property
    def unstable(self) -> bool:
        return abs(self.multiplier) > 1.0


def _pair_matrices(system: FloquetSystem, omega, amplitude):
    omega, amplitude = np.broadcast_arrays(np.atleast_1d(np.asarray(omega, float)),
                                           np.atleast_1d(np.asarray(amplitude, float)))
    a1 = system.modulation(omega.reshape(-1))
    amp = amplitude.reshape(-1)[:, None, None]
    w = omega.reshape(-1)[:, None, None]
    a0 = np.broadcast_to(system.a0, a1.shape) / w
    return (np.ascontiguousarray(a0), np.ascontiguousarray(amp * a1.real / w),
            np.ascontiguousarray(amp * a1.imag / w), omega.reshape(-1))


def solution_content(system: FloquetSystem, omega, amplitude, multiplier, vector,
                     n_samples: int = 64):
    """Frequency content of the Floquet solutions x(t) = eigenvector propagated over one
    period: for each pair, (frequencies nu_k (rad/s, signed), modal energies (k, 2) of the
    pitch and surge modes). x(t) = sum_k c_k exp(i nu_k t) times the growth, nu_k =
    w (arg(multiplier)/(2 pi) + k)."""
    a0, ac, as_, w = _pair_matrices(system, omega, amplitude)
    nb, n = a0.shape[0], a0.shape[1]
    steps = steps_per_period(a0, ac, as_, np.ones(nb))
    steps = (np.ceil(steps / n_samples) * n_samples).astype(np.int64)
    vec = np.asarray(vector, complex).reshape(nb, n)
    x0 = np.ascontiguousarray(np.stack([vec.real, vec.imag], axis=-1))
    out = np.empty((nb, n_samples, n, 2))
    _propagate_batch(a0, ac, as_, steps, x0, n_samples, out)
    x = out[..., 0] + 1j * out[..., 1]  # (nb, S, n)
    mult = np.asarray(multiplier, complex).reshape(nb)
    tau = 2 * np.pi * np.arange(n_samples) / n_samples
    periodic = x * np.exp(-np.log(mult)[:, None] * tau[None, :] / (2 * np.pi))[..., None]
    coef = np.fft.fft(periodic, axis=1) / n_samples  # c_k of exp(i k tau)
    k = np.fft.fftfreq(n_samples, 1.0 / n_samples)
    nu = w[:, None] * (np.angle(mult)[:, None] / (2 * np.pi) + k[None, :])  # (nb, S)
    q = np.linalg.solve(system.mode_shapes, coef[..., 0:2].transpose(0, 2, 1)).transpose(
        0, 2, 1)  # (nb, S, 2) modal displacement amplitudes
    wm = system.mode_frequencies
    energy = 0.5 * system.mode_masses * (nu[..., None] ** 2 + wm**2) * np.abs(q) ** 2
    return nu, energy


def classify(system: FloquetSystem, omega, amplitude, multiplier, vector):
    """Labels and response frequencies (rad/s) of dominant Floquet solutions.

    Real multiplier: the solution is period-locked; its dominant (mode, harmonic) gives the
    order n = 2 nu/w of the tongue: pitch n = 1 'principal_pitch', n = 2 'second_pitch',
    n >= 3 'pitch_order_n'; surge likewise 'surge', 'second_surge', 'surge_order_n'.
    Complex pair: 'combination' (the pitch and surge frequencies sum to a multiple of w).
    """
    omega = np.atleast_1d(np.asarray(omega, float))
    mult = np.atleast_1d(np.asarray(multiplier, complex))
    nu, energy = solution_content(system, omega, amplitude, mult, vector)
    labels, freqs = [], []
    for b in range(mult.size):
        e = energy[b]
        kk, mode = np.unravel_index(np.argmax(e), e.shape)
        f = abs(float(nu[b, kk]))
        w = float(omega.reshape(-1)[b])
        if abs(np.sin(np.angle(mult[b]))) > 1e-6:
            fp = abs(float(nu[b, np.argmax(e[:, 0])]))
            fs = abs(float(nu[b, np.argmax(e[:, 1])]))
            labels.append("combination")
            freqs.append((fp, fs))
            continue
        order = max(1, int(round(2 * f / w)))
        base = ("principal_pitch", "second_pitch") if mode == 0 else ("surge", "second_surge")
        name = base[order - 1] if order <= 2 else (
            f"{'pitch' if mode == 0 else 'surge'}_order_{order}")
        labels.append(name)
        freqs.append((f,))
    return np.array(labels, dtype=object), freqs


def floquet_points(system: FloquetSystem, omega, amplitude) -> list[FloquetPoint]:
    """FloquetPoint for each pair of the broadcast (omega rad/s, amplitude m)."""
    omega, amplitude = np.broadcast_arrays(np.atleast_1d(np.asarray(omega, float)),
                                           np.atleast_1d(np.asarray(amplitude, float)))
    phi = system.monodromy(omega, amplitude)
    mult, vec = dominant_multiplier(phi)
    labels, freqs = classify(system, omega, amplitude, mult, vec)
    out = []
    for w, a, m, lab, f in zip(omega.ravel(), amplitude.ravel(), mult.ravel(),
                               np.ravel(labels), freqs, strict=True):
        out.append(FloquetPoint(float(w), float(a), complex(m),
                                float(np.log(abs(m)) * w / (2 * np.pi)), str(lab), f))
    return out


def floquet_critical_amplitude(system: FloquetSystem, omega, limit=None,
                               levels: int = SCAN_LEVELS, floor: float = SCAN_FLOOR,
                               bisections: int = BISECTIONS) -> dict:
    """Lowest unstable wave amplitude a_c (m) at each omega (rad/s), up to `limit` (m,
    default the Miche breaking limit at the floater's depth); NaN where stable up to it.

    A geometric scan of `levels` amplitudes from floor*limit to limit finds the first
    unstable level; bisection (in log a) between it and the level below refines a_c. The
    label and response frequency are those of the dominant solution just above a_c.
    Returns arrays omega, critical_amplitude, limit, label (str, '' where stable) and the
    list response_frequency.
    """
    w = check_omegas(system.lin, omega)
    cfg = system.lin.cfg
    lim = (np.array([amplitude_limit(x, cfg.water_depth, cfg.g) for x in w]) if limit is None
           else np.broadcast_to(np.asarray(limit, float), w.shape).copy())
    scale = np.geomspace(floor, 1.0, levels)
    amps = lim[:, None] * scale[None, :]
    phi = system.monodromy(np.repeat(w[:, None], levels, axis=1), amps)
    rho = np.abs(np.linalg.eigvals(phi)).max(axis=-1)
    unstable = rho > 1.0
    first = np.where(unstable.any(axis=1), unstable.argmax(axis=1), -1)
    crit = np.full(w.shape, np.nan)
    labels = np.array([""] * w.size, dtype=object)
    freqs: list = [()] * w.size
    idx = np.flatnonzero(first >= 0)
    at_zero = idx[first[idx] == 0]
    # unstable already at the floor: check a = 0 (static or self-excited instability)
    if at_zero.size:
        phi0 = system.monodromy(w[at_zero], np.zeros(at_zero.size))
        rho0 = np.abs(np.linalg.eigvals(phi0)).max(axis=-1)
        for j, r0 in zip(at_zero, rho0, strict=True):
            if r0 > 1.0:
                crit[j] = 0.0
    todo = np.array([j for j in idx if not crit[j] == 0.0], int)
    if todo.size:
        hi = amps[todo, first[todo]]
        lo = np.where(first[todo] > 0, amps[todo, np.maximum(first[todo] - 1, 0)], 0.0)
        lo = np.where(lo > 0, lo, hi * floor)
        for _ in range(bisections):
            mid = np.sqrt(lo * hi)
            rho_mid = np.abs(np.linalg.eigvals(system.monodromy(w[todo], mid))).max(axis=-1)
            up = rho_mid > 1.0
            hi = np.where(up, mid, hi)
            lo = np.where(up, lo, mid)
        crit[todo] = hi
    onset = np.flatnonzero(np.isfinite(crit))
    if onset.size:
        a_on = np.maximum(crit[onset] * (1 + 1e-3), 1e-12)
        phi = system.monodromy(w[onset], a_on)
        mult, vec = dominant_multiplier(phi)
        lab, fr = classify(system, w[onset], a_on, mult, vec)
        for k, j in enumerate(onset):
            labels[j] = str(lab[k])
            freqs[j] = fr[k]
    return {"omega": w, "critical_amplitude": crit, "limit": lim,
            "label": labels, "response_frequency": freqs}


# ----------------------------------------------------------------------------- closed form


def system_modes(system: FloquetSystem) -> dict:
    """Natural frequency |s| (rad/s) and damping ratio -Re s/|s| of the pitch and surge
    modes of the unmodulated system (eigenvalues s of A0 nearest the coupled modes)."""
    ev = np.linalg.eigvals(system.a0)
    ev = ev[ev.imag > 0]
    out = {}
    for name, ref in (("pitch", system.lin.pitch_frequency),
                      ("surge", system.lin.surge_frequency)):
        s = ev[np.argmin(np.abs(np.abs(ev) - ref))]
        out[name] = {"omega": float(abs(s)), "damping_ratio": float(-s.real / abs(s))}
    return out


def closed_form_parameters(lin: LinearModel, system: FloquetSystem | None = None) -> dict:
    """The constants of physics.md section 4 for the simulator: w1 (rad/s) and zeta, the
    natural frequency and damping ratio of the pitch mode of its linearisation (the
    eigenvalue of the unmodulated Floquet system: A(inf) + state-space radiation + linear
    damping), lambda its motion ratio, J = I + A55(w1) (kg m^2), C_theta = 2 zeta J w1
    (N m s/rad), L2 (m). For reference also the coupled-modes frequency (A(w1), the
    configured T0) and the configured damping ratio."""
    cfg = lin.cfg
    system = system or floquet_system(lin)
    modes = system_modes(system)
    w1 = modes["pitch"]["omega"]
    zeta = modes["pitch"]["damping_ratio"]
    j = cfg.pitch_inertia + float(lin.db.interp_added_mass(w1)[2, 2])
    return {"omega1": w1, "motion_ratio": lin.pitch_motion_ratio, "inertia": j,
            "damping": 2 * zeta * j * w1, "damping_ratio": zeta, "cog_height": lin.l2,
            "omega1_coupled_modes": lin.pitch_frequency,
            "configured_damping_ratio": cfg.damping.pitch_ratio}


def closed_form_critical_amplitude(lin: LinearModel, omega,
                                   system: FloquetSystem | None = None) -> np.ndarray:
    """a_c(w) (m) of the principal pitch tongue, physics.md section 4 (not capped)."""
    w = check_omegas(lin, omega)
    c = closed_form_parameters(lin, system)
    delta = (c["omega1"] / w) ** 2
    mu = c["damping"] / (c["inertia"] * w)
    f_z = np.abs(lin.excitation(w)[:, 1])
    with np.errstate(divide="ignore"):
        return (c["inertia"] * w**2 * np.sqrt(mu**2 + 4 * (delta - 0.25) ** 2)
                / (f_z * (1 - c["motion_ratio"]) * c["cog_height"]))


# ----------------------------------------------------------------------------- diagram


def tongues_of(omega, critical, labels, method: str, slack=None) -> list[dict]:
    """Contiguous runs of omega with a finite critical amplitude and one label; the
    minimum is refined by a parabola through the grid minimum and its neighbours.
    `slack` (m, per omega): flag tongues whose minimum lies beyond the slack amplitude."""
    out = []
    i, n = 0, len(omega)
    while i < n:
        if not np.isfinite(critical[i]):
            i += 1
            continue
        j = i
        while j + 1 < n and np.isfinite(critical[j + 1]) and labels[j + 1] == labels[i]:
            j += 1
        seg = slice(i, j + 1)
        k = i + int(np.argmin(critical[seg]))
        w_min, a_min = float(omega[k]), float(critical[k])
        if i < k < j:
            x, y = omega[k - 1:k + 2], critical[k - 1:k + 2]
            c2, c1, c0 = np.polyfit(x - x[1], y, 2)
            if c2 > 0:
                shift = -c1 / (2 * c2)
                if abs(shift) <= x[2] - x[1]:
                    w_min, a_min = float(x[1] + shift), float(c0 - c1**2 / (4 * c2))
        entry = {"name": str(labels[i]), "method": method,
                 "omega_range": [float(omega[i]), float(omega[j])],
                 "minimum": {"omega": w_min, "amplitude": a_min,
                             "grid_omega": float(omega[k]),
                             "grid_amplitude": float(critical[k])}}
        if slack is not None:
            entry["beyond_slack"] = bool(critical[k] > slack[k])
        out.append(entry)
        i = j + 1
    return out


def default_omegas(lin: LinearModel, n: int = 241) -> np.ndarray:
    """A grid (rad/s) from 0.9 w2 to 2.6 w1 (inside the hydro database): every tongue of
    physics.md section 4 (second surge, surge, combination, second and principal pitch)."""
    lo = max(0.9 * lin.surge_frequency, float(lin.db.omega[0]))
    hi = min(2.6 * lin.pitch_frequency, float(lin.db.omega[-1]))
    return np.linspace(lo, hi, n)


def slack_amplitude(lin: LinearModel, omega) -> np.ndarray:
    """Wave amplitude (m) at which the linear dynamic tension reaches the static tension
    (the tether goes slack for part of each cycle; the linear analysis ends there)."""
    return lin.t_eq / np.abs(lin.tension_response(omega))


def stability_diagram(lin: LinearModel, omega=None, system: FloquetSystem | None = None
                      ) -> dict:
    """Both predictions over `omega` (rad/s): a dict ready for JSON (NaN = stable up to the
    breaking limit) with omega, critical_amplitude {closed_form, floquet}, breaking_limit,
    slack_amplitude, floquet_label, response_frequency, tongues, natural frequencies and
    the closed form's constants."""
    w = check_omegas(lin, default_omegas(lin) if omega is None else omega)
    system = system or floquet_system(lin)
    fl = floquet_critical_amplitude(system, w)
    slack = slack_amplitude(lin, w)
    cf = closed_form_critical_amplitude(lin, w, system)
    delta = (closed_form_parameters(lin, system)["omega1"] / w) ** 2
    # the closed form's modulation is the tether tension: none in the linear-mooring models
    valid = (cf <= fl["limit"]) & (delta < CLOSED_FORM_DELTA_MAX) & system.modulated
    cf = np.where(valid, cf, np.nan)
    cf_labels = np.array(["principal_pitch"] * w.size, dtype=object)
    tongues = (tongues_of(w, fl["critical_amplitude"], fl["label"], "floquet", slack)
               + tongues_of(w, cf, cf_labels, "closed_form", slack))
    return {
        "floater": lin.cfg.name, "tether": lin.tether, "model": lin.ablation,
        "radiation": lin.radiation, "pretension": lin.cfg.tether.pretension,
        "omega": w,
        "critical_amplitude": {"closed_form": cf, "floquet": fl["critical_amplitude"]},
        "floquet_label": [lab or None for lab in fl["label"]],
        "response_frequency": [list(f) or None for f in fl["response_frequency"]],
        "breaking_limit": fl["limit"], "slack_amplitude": slack,
        "tongues": tongues,
        "natural_frequencies": {"pitch": lin.pitch_frequency, "surge": lin.surge_frequency},
        "closed_form_parameters": closed_form_parameters(lin, system),
        "linear_modes": system_modes(system),
        "units": UNITS,
    }


def principal_minimum(diagram: dict, method: str) -> dict | None:
    """The principal pitch tongue's minimum {omega, amplitude} of `method` (or None)."""
    best = None
    for t in diagram["tongues"]:
        if t["method"] == method and t["name"] == "principal_pitch":
            if best is None or t["minimum"]["amplitude"] < best["amplitude"]:
                best = t["minimum"]
    return best


def is_stable(lin: LinearModel, omega: float, amplitude: float,
              system: FloquetSystem | None = None) -> dict:
    """Verdicts of both methods at one wave (omega rad/s, amplitude m)."""
    system = system or floquet_system(lin)
    (pt,) = floquet_points(system, [omega], [amplitude])
    cf = float(closed_form_critical_amplitude(lin, [omega], system)[0])
    if not system.modulated:
        cf = math.inf
    return {"floquet_stable": not pt.unstable, "floquet_multiplier": abs(pt.multiplier),
            "floquet_growth_rate": pt.growth_rate, "floquet_label": pt.label,
            "closed_form_stable": amplitude < cf, "closed_form_critical_amplitude": cf}


def band_edges(system: FloquetSystem, amplitude: float, omega) -> list[tuple]:
    """Frequency intervals (rad/s) where the Floquet system at wave amplitude `amplitude`
    (m) is unstable, edges by linear interpolation of the growth rate on the grid `omega`
    (None where the interval is open at the grid's end)."""
    w = check_omegas(system.lin, omega)
    pts = floquet_points(system, w, np.full(w.shape, amplitude))
    g = np.array([p.growth_rate for p in pts])
    out = []
    i = 0
    while i < w.size:
        if g[i] <= 0:
            i += 1
            continue
        j = i
        while j + 1 < w.size and g[j + 1] > 0:
            j += 1
        lo = None if i == 0 else float(w[i - 1] + (0 - g[i - 1]) * (w[i] - w[i - 1])
                                       / (g[i] - g[i - 1]))
        hi = None if j == w.size - 1 else float(w[j] + (0 - g[j]) * (w[j + 1] - w[j])
                                                / (g[j + 1] - g[j]))
        out.append((lo, hi))
        i = j + 1
    return out
