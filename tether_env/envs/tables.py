"""Wave tables of the environments' members in blocks, generated as the episodes run.

A member's force table (the kernel's excitation table, every TABLE_DT s) holds `rows` rows
of its episode from global row g0 on; the simulator's clock of the member runs from that
origin (its episode time is the clock plus g0 TABLE_DT). Before a control step would read
past the table's end, the rows still ahead are moved to the front, the rest are
synthesised, and g0 and the clock move on by the same number of rows. The elevation at the
control steps (and RATE_DT s earlier) is kept the same way in blocks of BLOCK steps.

Rows are synthesised as `synthesis.uniform_harmonic_sum` does (rotation from one sample to
the next, exact phasors every BLOCK samples counted from the episode's start, which blocks
keep aligned, the same compiled row loop), so every row equals the row of a table of the
whole episode; only the clock's
origin moves, which changes its round-off. Memory: about 19 kB of force table and 4 kB of
elevation per member, whatever the episode's length.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from tether_env.waves.synthesis import _BLOCK as BLOCK
from tether_env.waves.synthesis import rotating_rows


def table_rows(control_dt: float, table_dt: float) -> int:
    """Rows of a member's force table: a control step's reach plus 3 for the interpolation,
    rounded up to whole blocks, plus two blocks of lead."""
    reach = int(math.ceil(control_dt / table_dt)) + 4
    return BLOCK * (-(-reach // BLOCK) + 2)


@njit(cache=True)
def _ramp(t, ramp):
    """synthesis.ramp_factor at one time t (s)."""
    if ramp == 0.0:
        return 1.0 if t >= 0.0 else 0.0
    if t >= ramp:
        return 1.0  # 0.5 (1 - cos pi), exactly: no call to libm for every row after the ramp
    x = max(t / ramp, 0.0)
    return 0.5 * (1.0 - math.cos(math.pi * x))


@njit(cache=True)
def _block(omega, phase, c_re, c_im, n, t0, dt, g0, ramp, bias, out):
    """out[k, j] = r(t_g) (Re sum_{i < n} (c_re + i c_im)[j, i] e^{-i (omega_i t_g + phase_i)}
    + bias[j]) for t_g = t0 + g dt, g = g0 + k (a zero bias leaves the sum's value as it is).

    The rows of each stretch between exact phasors come from `synthesis.rotating_rows` on
    contiguous copies of the member's coefficients, as the whole-episode table's do, so the
    rows are those of `uniform_harmonic_sum` on the same grid."""
    m = out.shape[1]
    zr = np.empty(n)
    zi = np.empty(n)
    wr = np.empty(n)
    wi = np.empty(n)
    a_re = np.empty((m, n))
    a_im = np.empty((m, n))
    for i in range(n):
        wr[i] = math.cos(omega[i] * dt)
        wi[i] = -math.sin(omega[i] * dt)
        for j in range(m):
            a_re[j, i] = c_re[j, i]
            a_im[j, i] = c_im[j, i]
    acc = np.empty((BLOCK, m))
    k = 0
    while k < out.shape[0]:
        g = g0 + k
        rows = min(BLOCK - g % BLOCK, out.shape[0] - k)  # not past an exact phasor
        for i in range(n):
            a = omega[i] * (t0 + g * dt) + phase[i]
            zr[i] = math.cos(a)
            zi[i] = -math.sin(a)
        rotating_rows(zr, zi, wr, wi, a_re, a_im, rows, acc)
        for q in range(rows):
            r = _ramp(t0 + (g + q) * dt, ramp)
            for j in range(m):
                out[k + q, j] = (acc[q, j] + bias[j]) * r
        k += rows


@njit(cache=True)
def _fill_one(q, members, omega, phase, c_re, c_im, sizes, bias, t0, dt, ramp, g0, start,
              out):
    e = members[q]
    n = sizes[e]
    _block(omega[e, :n], phase[e, :n], c_re[e, :, :n], c_im[e, :, :n], n, t0, dt,
           g0[e] + start[q], ramp, bias, out[e, start[q]:])


@njit(cache=True)
def _fill_serial(members, omega, phase, c_re, c_im, sizes, bias, t0, dt, ramp, g0, start,
                 out):
    for q in range(members.shape[0]):
        _fill_one(q, members, omega, phase, c_re, c_im, sizes, bias, t0, dt, ramp, g0, start,
                  out)


@njit(cache=True, parallel=True)
def _fill_parallel(members, omega, phase, c_re, c_im, sizes, bias, t0, dt, ramp, g0, start,
                   out):
    for q in prange(members.shape[0]):
        _fill_one(np.int64(q), members, omega, phase, c_re, c_im, sizes, bias, t0, dt, ramp,
                  g0, start, out)  # an int64 index: prange's is unsigned, a second compilation


PARALLEL_MEMBERS = 8  # members per fill above which both threads work (a lone member's
# refill would wait longer for the thread pool than it takes)


def fill(members, omega, phase, c_re, c_im, sizes, bias, t0, dt, ramp, g0, start, out):
    """Rows start[q]: of out[e], e = members[q], as global rows g0[e] + start[q] on (whole
    blocks); out (n, rows, m), the sea of member e in omega, phase (n, W), c_re, c_im
    (n, m, W), sizes (n,), plus a steady bias (m,) under the same ramp; times t0 + g dt (s),
    ramp (s)."""
    run = _fill_parallel if len(members) >= PARALLEL_MEMBERS else _fill_serial
    run(members, omega, phase, c_re, c_im, sizes, bias, t0, dt, ramp, g0, start, out)


@njit(cache=True)
def due(t, steps, k0, horizon, control_dt, table_dt, rows, forces, elevations):
    """Which members need new rows before the next control step: forces (the step would
    read past the force table, clock t (n,) s) and elevations (the observation after it
    falls past the elevation block starting at step k0). Returns whether any does."""
    any_due = False
    for e in range(t.shape[0]):
        forces[e] = math.floor((t[e] + control_dt) / table_dt) + 3 >= rows
        k = min(steps[e] + 1, horizon + 1)
        elevations[e] = k - k0[e] >= BLOCK
        any_due = any_due or forces[e] or elevations[e]
    return any_due


@njit(cache=True)
def shift(members, t, g0, table_dt, tables):
    """Move the rows still ahead of each member's clock to the front of its table (whole
    blocks, keeping the row before the clock); returns, per member, the rows moved by (the
    clock and g0 follow) and so the first row to synthesise."""
    rows = tables.shape[1]
    start = np.empty(members.shape[0], np.int64)
    for q in range(members.shape[0]):
        e = members[q]
        s = (int(math.floor(t[e] / table_dt)) - 1) // BLOCK * BLOCK
        s = min(max(s, BLOCK), rows)
        for k in range(rows - s):
            for j in range(tables.shape[2]):
                tables[e, k, j] = tables[e, k + s, j]
        t[e] -= s * table_dt
        g0[e] += s
        start[q] = rows - s
    return start
