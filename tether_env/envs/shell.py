"""The compiled per-step shell of `core.FloaterBatch`: actions in, rewards, ends, episode
statistics and observations out, one loop over the batch each, no temporary arrays.

Each function does what the numpy code it replaces did, in the same order of operations, so
the values are the same to the last bit (`tests/test_env_shell.py` checks them against that
numpy form). For the scalar env, `step_one` runs all of a step of a batch of one (actions,
table refill, kernel, ends and rewards, statistics, observation, metric row) in one call
over a `StepArrays` that holds the batch's arrays; `tests/test_env_fast_step.py` checks it
against the general calls.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.experimental import structref

from tether_env.analysis.online import track_one
from tether_env.dynamics import kernel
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
from tether_env.envs import tables

DAMPER, TENSIONER = 0, 1  # actuator kinds, in the order of the action's components
RUNNING, TIME_LIMIT, CAPSIZE, BREAKING, DIVERGED, TETHER_FAILURE = range(6)  # TERMINATIONS
N_RAW = 11  # the physical channels of settings.OBSERVATIONS
PITCH_REWARD, SUBHARMONIC_REWARD = range(2)  # settings.REWARDS, in order


@njit(cache=True)
def _apply_member(a, kinds, scale, cmd, effort):
    """One member's checked action a (k,) -> its efforts (k,) and commands cmd (2,) (see
    apply_actions); returns whether a component was outside [-1, 1]."""
    c = False
    for j in range(a.shape[0]):
        v = a[j]
        if abs(v) > 1.0:
            c = True
        u = min(max(v, -1.0), 1.0)
        if kinds[j] == DAMPER:
            u = 0.5 * (u + 1.0)
            cmd[1] = u * scale[j]
        else:
            cmd[0] = u * scale[j]
        effort[j] = u
    return c


@njit(cache=True)
def apply_actions(a, kinds, scale, cmd, effort, clipped):
    """Checked actions a (n, k) -> actuator efforts (n, k) (damper c / c_max in [0, 1], ram
    s / s_max in [-1, 1]), commands cmd (n, 2) (stroke m, damper N m s/rad) and clipped (n,)
    (a component outside [-1, 1])."""
    for e in range(a.shape[0]):
        clipped[e] = _apply_member(a[e], kinds, scale, cmd[e], effort[e])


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
                action_cost, worst_step, breaking_load, fail_step, reward_kind, energy_unit,
                energy_seen, rewards, terms, terminated, truncated, sections, state, squares,
                sums, counts, sum_sq, max_abs, n_clipped, returns):
    """After the kernel's control step: step counts, ends (terminated: failed now, its reason
    into termination; a member reaching its scheduled tether failure fail_step (n,) ends with
    TETHER_FAILURE and no penalty, the failure not being the agent's; truncated: at the
    horizon), reward terms (3, n) = (pitch, effort, terminal) and rewards (n,), and the
    episode statistics (metrics.EpisodeTracker's arrays).
    reward_kind PITCH_REWARD: pitch term of the pitch, effort term of the squared efforts;
    SUBHARMONIC_REWARD: pitch term of the pitch band-passed around w1 (the sub-harmonic
    metric's filter, its output of this step), effort term of the actuator energy of this
    step (J, the increase of ev's damper energy and ram work over energy_seen (n,), updated)
    over energy_unit (J). Returns the largest sample count, so the caller can grow
    `squares` in time."""
    n = y.shape[0]
    most = 0
    for e in range(n):
        steps[e] += 1
        reason = _failure(y[e], ev[e], max_pitch, breaking_load)
        if reason == RUNNING and steps[e] >= fail_step[e]:
            reason = TETHER_FAILURE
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
        track_one(e, pitch, sections, state, squares, sums, counts, sum_sq, max_abs)
        if reward_kind == SUBHARMONIC_REWARD:
            energy = ev[e, E_DAMPER_ENERGY] + ev[e, E_RAM_WORK]
            cost = (energy - energy_seen[e]) / energy_unit if math.isfinite(energy) else 0.0
            energy_seen[e] = energy
            terms[0, e] = -squares[e, 0, counts[e] - 1] / pitch_scale**2
        else:
            cost = 0.0
            for j in range(effort.shape[1]):
                cost += effort[e, j] ** 2
            terms[0, e] = -((pitch / pitch_scale) ** 2)
        terms[1, e] = -action_cost * cost
        penalised = failed and reason != TETHER_FAILURE
        terms[2, e] = -worst_step * max(horizon - steps[e], 0) if penalised else 0.0
        rewards[e] = terms[0, e] + terms[1, e] + terms[2, e]
        returns[e] += rewards[e]
        n_clipped[e] += clipped[e]
        most = max(most, counts[e])
    return most


@njit(cache=True)
def raw_channels(y, ch, eta, steps, k0, last, rate_dt, out):
    """(n, 11) channels of settings.OBSERVATIONS in their physical units: the state y, the
    kernel's channels ch (tension, tether angle) and the elevation blocks eta (2, n, m, 1)
    from step k0 (n,) on, at step `steps` (at most `last`) and rate_dt s before it, whose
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
        out[e, 9] = eta[0, e, k, 0]
        out[e, 10] = (eta[0, e, k, 0] - eta[1, e, k, 0]) / rate_dt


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


# --- the batch of one in one compiled call ------------------------------------------------
# result row of `step_one`: reward, its terms, terminated, truncated, the numeric episode
# metrics (metric_values' order), the termination code, whether the metrics are finite
R_REWARD, R_TERMS, R_TERMINATED, R_TRUNCATED, R_METRICS = 0, 1, 4, 5, 6
N_METRICS = 13
R_TERMINATION = R_METRICS + N_METRICS
R_FINITE = R_TERMINATION + 1
N_RESULT = R_FINITE + 1
OK, BAD_ACTION, GROW = 0, 1, 2  # step_one's return codes (GROW: the step was taken)

STEP_FIELDS = (
    # actions
    "kinds", "command_scale", "cmd", "effort", "clipped",
    # wave tables in blocks (envs.tables)
    "t", "steps", "k0", "g0", "tables", "due", "omega", "phase", "c_re", "c_im",
    "amplitude", "zeros", "sizes", "bias", "no_bias", "rows", "horizon", "control_dt",
    "table_dt", "ramp", "eta", "rate_dt",
    # the kernel: y, t, then kernel_args (BatchSimulator._args), dt, substeps
    "y", "kernel_args", "dt", "substeps", "events", "channels",
    # ends, rewards, episode statistics (finish_step)
    "termination", "max_pitch", "pitch_scale", "action_cost", "worst_step",
    "breaking_load", "fail_step", "reward_kind", "energy_unit", "energy_seen", "rewards",
    "terms", "terminated", "truncated", "sections", "state", "squares", "sums", "counts",
    "sum_sq", "max_abs", "n_clipped", "returns",
    # observation (raw_channels, measure) and the result row
    "raw", "pretension", "obs_scale", "select", "tension", "limit", "measured", "obs",
    "result",
)


@structref.register
class StepArraysType(types.StructRef):
    """numba type of StepArrays."""

    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(t)) for name, t in fields)


class StepArrays(structref.StructRefProxy):
    """Every array and constant of a batch of one's step (STEP_FIELDS), held together so
    that one compiled call receives them as a single argument: numba types and unboxes
    every argument on every call, about 0.085 us per array (2.6 us for 30, as arguments or
    in one tuple), against 0.9 us for one structref, whatever it holds."""


structref.define_proxy(StepArrays, StepArraysType, list(STEP_FIELDS))


@njit(cache=True)
def new_step_arrays(kinds, command_scale, cmd, effort, clipped, t, steps, k0, g0, tables_,
                    due, omega, phase, c_re, c_im, amplitude, zeros, sizes, bias, no_bias,
                    rows, horizon,
                    control_dt, table_dt, ramp, eta, rate_dt, y, kernel_args, dt, substeps,
                    events, channels, termination, max_pitch, pitch_scale, action_cost,
                    worst_step, breaking_load, fail_step, reward_kind, energy_unit,
                    energy_seen, rewards, terms, terminated, truncated,
                    sections, state, squares, sums, counts, sum_sq, max_abs, n_clipped,
                    returns, raw, pretension, obs_scale, select, tension, limit, measured,
                    obs, result):
    """A StepArrays of these (in the order of STEP_FIELDS; compiled and cached, unlike the
    proxy's own constructor)."""
    return StepArrays(kinds, command_scale, cmd, effort, clipped, t, steps, k0, g0, tables_,
                      due, omega, phase, c_re, c_im, amplitude, zeros, sizes, bias, no_bias,
                      rows, horizon,
                      control_dt, table_dt, ramp, eta, rate_dt, y, kernel_args, dt, substeps,
                      events, channels, termination, max_pitch, pitch_scale,
                      action_cost, worst_step, breaking_load, fail_step, reward_kind,
                      energy_unit, energy_seen, rewards, terms, terminated,
                      truncated, sections, state, squares, sums, counts, sum_sq, max_abs,
                      n_clipped, returns, raw, pretension, obs_scale, select, tension, limit,
                      measured, obs, result)


@njit(cache=True)
def _refill_one(s):
    """core.FloaterBatch._refill for the batch of one: new force-table rows and elevation
    blocks when the next control step (or the observation after it) would run past them."""
    forces, elevations = s.due[0], s.due[1]
    if not tables.due(s.t, s.steps, s.k0, s.horizon, s.control_dt, s.table_dt, s.rows,
                      forces, elevations):
        return
    members = np.zeros(1, np.int64)
    if forces[0]:
        start = tables.shift(members, s.t, s.g0, s.table_dt, s.tables)
        tables._fill_serial(members, s.omega, s.phase, s.c_re, s.c_im, s.sizes, s.bias, 0.0,
                           s.table_dt, s.ramp, s.g0, start, s.tables)
    if elevations[0]:
        last = min(s.steps[0] + 1, s.horizon + 1)
        s.k0[0] = last // tables.BLOCK * tables.BLOCK
        zero = np.zeros(1, np.int64)
        for row in range(2):
            t0 = 0.0 if row == 0 else -s.rate_dt
            tables._fill_serial(members, s.omega, s.phase, s.amplitude, s.zeros, s.sizes,
                               s.no_bias, t0, s.control_dt, s.ramp, s.k0, zero,
                               s.eta[row])


@njit(cache=True)
def step_one(s, a):
    """One control step of a batch of one (core.FloaterBatch.step, observe without noise,
    member_metrics) with action a (k,), in one call; s a StepArrays. Returns BAD_ACTION
    (a is not finite: nothing was done), GROW (done; the caller must grow the episode
    statistics' `squares` before the next step) or OK. The outcome is in s.result (R_*),
    the raw channels in s.raw and, if s.measured, the observation in s.obs."""
    for j in range(a.shape[0]):
        if not math.isfinite(a[j]):
            return BAD_ACTION
    s.clipped[0] = _apply_member(a, s.kinds, s.command_scale, s.cmd[0], s.effort[0])
    _refill_one(s)
    kernel.advance_observed_small(s.y, s.t, *s.kernel_args, s.dt, s.substeps, s.events,
                                   s.channels)
    most = finish_step(s.y, s.events, s.effort, s.clipped, s.steps, s.horizon, s.termination,
                       s.max_pitch, s.pitch_scale, s.action_cost, s.worst_step,
                       s.breaking_load, s.fail_step, s.reward_kind, s.energy_unit,
                       s.energy_seen, s.rewards, s.terms, s.terminated, s.truncated,
                       s.sections, s.state, s.squares, s.sums, s.counts, s.sum_sq,
                       s.max_abs, s.n_clipped, s.returns)
    raw_channels(s.y, s.channels, s.eta, s.steps, s.k0, s.horizon + 1, s.rate_dt, s.raw)
    if s.measured:
        measure(s.raw, s.pretension, s.obs_scale, s.select, s.tension, s.limit, s.obs)
    r = s.result
    r[R_REWARD] = s.rewards[0]
    for j in range(3):
        r[R_TERMS + j] = s.terms[j, 0]
    r[R_TERMINATED] = s.terminated[0]
    r[R_TRUNCATED] = s.truncated[0]
    finite = metric_values(0, s.sums, s.counts, s.sum_sq, s.max_abs, s.events[0], s.t, s.g0,
                           s.table_dt, s.n_clipped, s.returns, r[R_METRICS:R_TERMINATION])
    r[R_TERMINATION] = s.termination[0]
    r[R_FINITE] = finite
    return GROW if most >= s.squares.shape[2] else OK
