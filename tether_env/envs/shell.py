"""The compiled per-step shell of `core.FloaterBatch`: actions in, rewards, ends, episode
statistics and observations out, one loop over the batch each, no temporary arrays.

Each function does what the numpy code it replaces did, in the same order of operations, so
the values are the same to the last bit (`tests/test_env_shell.py` checks them against that
numpy form).
"""

from __future__ import annotations

import math

from numba import njit

from tether_env.analysis.online import track_one
from tether_env.dynamics.layout import (
    C_ANGLE,
    C_TENSION,
    E_DAMPER_ENERGY,
    E_NONFINITE,
    E_RAM_WORK,
    E_SLACK_TIME,
    E_TMAX,
    E_TMIN,
    Y_DAMPER,
    Y_STROKE,
    Y_TH,
    Y_VTH,
    Y_VX,
    Y_X,
    Y_Z,
)

DAMPER, TENSIONER = 0, 1  # actuator kinds, in the order of the action's components
RUNNING, TIME_LIMIT, CAPSIZE, BREAKING, DIVERGED = range(5)  # metrics.TERMINATIONS
N_RAW = 11  # the physical channels of settings.OBSERVATIONS


@njit(cache=True)
def apply_actions(a, kinds, scale, cmd, effort, clipped):
    """Checked actions a (n, k) -> actuator efforts (n, k) (damper c / c_max in [0, 1], ram
    s / s_max in [-1, 1]), commands cmd (n, 2) (stroke m, damper N m s/rad) and clipped (n,)
    (a component outside [-1, 1])."""
    n, k = a.shape
    for e in range(n):
        c = False
        for j in range(k):
            v = a[e, j]
            if abs(v) > 1.0:
                c = True
            u = min(max(v, -1.0), 1.0)
            if kinds[j] == DAMPER:
                u = 0.5 * (u + 1.0)
                cmd[e, 1] = u * scale[j]
            else:
                cmd[e, 0] = u * scale[j]
            effort[e, j] = u
        clipped[e] = c


@njit(cache=True)
def _failure(y, ev, max_pitch, breaking_load):
    """The termination reason of a floater now (0: none)."""
    finite = True
    for i in range(y.shape[0]):
        if not math.isfinite(y[i]):
            finite = False
    if not finite:
        return DIVERGED
    if ev[E_TMAX] > breaking_load:
        return BREAKING
    th = y[Y_TH]
    if abs(th) > max_pitch or ev[E_NONFINITE] > 0:
        return CAPSIZE
    return RUNNING


@njit(cache=True)
def finish_step(y, ev, effort, clipped, steps, horizon, termination, max_pitch, pitch_scale,
                action_cost, worst_step, breaking_load, rewards, terms, terminated, truncated,
                sections, state, squares, sums, counts, sum_sq, max_abs, n_clipped, returns):
    """After the kernel's control step: step counts, ends (terminated: failed now, its reason
    into termination; truncated: at the horizon), reward terms (3, n) = (pitch, effort,
    terminal) and rewards (n,), and the episode statistics (metrics.EpisodeTracker's arrays).
    Returns the largest sample count, so the caller can grow `squares` in time."""
    n = y.shape[0]
    most = 0
    for e in range(n):
        steps[e] += 1
        reason = _failure(y[e], ev[e], max_pitch, breaking_load)
        failed = reason > 0 and termination[e] == 0
        if failed:
            termination[e] = reason
        terminated[e] = failed
        trunc = steps[e] >= horizon and not failed
        if trunc:
            termination[e] = TIME_LIMIT
        truncated[e] = trunc
        th = y[e, Y_TH]
        pitch = max_pitch if math.isnan(th) else min(max(th, -max_pitch), max_pitch)
        cost = 0.0
        for j in range(effort.shape[1]):
            cost += effort[e, j] ** 2
        terms[0, e] = -((pitch / pitch_scale) ** 2)
        terms[1, e] = -action_cost * cost
        terms[2, e] = -worst_step * max(horizon - steps[e], 0) if failed else 0.0
        rewards[e] = terms[0, e] + terms[1, e] + terms[2, e]
        track_one(e, pitch, sections, state, squares, sums, counts, sum_sq, max_abs)
        returns[e] += rewards[e]
        n_clipped[e] += clipped[e]
        most = max(most, counts[e])
    return most


@njit(cache=True)
def raw_channels(y, ch, eta, steps, k0, last, rate_dt, out):
    """(n, 11) channels of settings.OBSERVATIONS in their physical units: the state y, the
    kernel's channels ch (tension, tether angle) and the elevation block eta (n, 2, m) from
    step k0 (n,) on, at step `steps` (at most `last`) and rate_dt s before it, whose
    difference is the rate."""
    for e in range(y.shape[0]):
        k = min(steps[e], last) - k0[e]
        out[e, 0] = y[e, Y_TH]
        out[e, 1] = y[e, Y_VTH]
        out[e, 2] = y[e, Y_X]
        out[e, 3] = y[e, Y_VX]
        out[e, 4] = y[e, Y_Z]
        out[e, 5] = ch[e, C_TENSION]
        out[e, 6] = ch[e, C_ANGLE]
        out[e, 7] = y[e, Y_STROKE]
        out[e, 8] = y[e, Y_DAMPER]
        out[e, 9] = eta[e, 0, k]
        out[e, 10] = (eta[e, 0, k] - eta[e, 1, k]) / rate_dt


@njit(cache=True)
def measure(raw, pretension, scale, select, tension, limit, out):
    """What the agent sees without noise (sensing.Sensors.measure): raw (n, 11) scaled,
    tension relative to the pretension (n,), channels `select`, non-finite values to 0 or
    +-limit, clipped to +-limit -> out (n, k) float32."""
    for e in range(raw.shape[0]):
        for j in range(select.shape[0]):
            c = select[j]
            v = raw[e, c] / scale[c]
            if c == tension:
                v = v / pretension[e] - 1.0
            if math.isnan(v):
                v = 0.0
            out[e, j] = min(max(v, -limit), limit)


@njit(cache=True)
def metric_values(e, sums, counts, sum_sq, max_abs, ev, clock, g0, table_dt, n_clipped,
                  returns, out):
    """Member e's numeric episode metrics into out (13,), in the order of metrics.KEYS
    without `termination` (metrics.EpisodeTracker.metrics for one member); its episode time
    is clock[e] + g0[e] table_dt (s, core.FloaterBatch.time). Returns whether all are
    finite."""
    k = counts[e]
    width = k - k // 2
    for b in range(2):
        out[b] = math.sqrt(2.0) * math.sqrt(max(sums[e, b], 0.0) / width) if width > 0 else 0.0
    out[2] = math.sqrt(sum_sq[e] / max(k, 1))
    out[3] = max_abs[e]
    out[4] = ev[E_TMIN]
    out[5] = ev[E_TMAX]
    out[6] = ev[E_SLACK_TIME]
    out[7] = ev[E_DAMPER_ENERGY]
    out[8] = ev[E_RAM_WORK]
    out[9] = ev[E_DAMPER_ENERGY] + ev[E_RAM_WORK]
    out[10] = n_clipped[e]
    out[11] = returns[e]
    out[12] = clock[e] + g0[e] * table_dt
    finite = True
    for k in range(out.shape[0]):
        finite = finite and math.isfinite(out[k])
    return finite
