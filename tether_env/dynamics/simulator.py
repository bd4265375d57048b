"""A batch of floaters of one design, stepped together by the numba kernel.

The scalar environment is a batch of one; the vector environment a batch of N. Each floater
has its own state, time, parameter row (so installations may differ, e.g. in pretension),
excitation table and actuator commands.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tether_env.dynamics import kernel
from tether_env.dynamics import layout as L
from tether_env.dynamics.model import FloaterModel
from tether_env.errors import SimulationError


@dataclass
class Events:
    """Safety events of one floater since its last reset (SI units)."""

    min_tension: float  # N
    max_tension: float  # N
    slack_time: float  # s (rigid: time with negative constraint tension)
    slack_events: int
    snap_load: float  # N, largest tension within 1 s after a slack period (0 if none)
    first_slack: float | None  # s after reset when the tension first went slack (rigid:
    # negative), None if never
    diverged: bool  # state non-finite or capsized; the floater was frozen
    damper_energy: float = 0.0  # J dissipated by the keel damper
    ram_work: float = 0.0  # J, positive mechanical work of the tensioner's ram on the line


PARALLEL_WORK = 20_000  # floater-steps x states per call above which threads are used (256
# members of 23 states at 5 steps: 2x on an idle 2-core machine; far slower when the other
# core is busy, as any parallel region)


class BatchSimulator:
    """`n` floaters of `model`, each with an excitation table sampled every `table_dt` s."""

    def __init__(self, model: FloaterModel, n: int, table_dt: float = 0.005):
        self.model = model
        self.n = n
        self.table_dt = float(table_dt)
        self.y = np.zeros((n, model.n_state))
        self.t = np.zeros(n)
        self.params = np.tile(model.params, (n, 1))
        self.tables = np.zeros((n, 4, 3))
        self.kinematics = np.zeros((n, 4, model.kin_width))
        self.cmd = np.zeros((n, 2))
        self.events = np.zeros((n, L.N_EVENTS))
        self._no_rec = np.zeros((n, 0, len(L.CHANNELS)))
        self.reset(np.arange(n))

    # --- setting up ---------------------------------------------------------------------
    def reset(self, idx, state=None, table=None, params=None, kinematics=None) -> None:
        """Put floaters `idx` back to t = 0 with `state` (default rest), force `table`
        ((n_t, 3) or (len(idx), n_t, 3), default still water), parameter rows and, for
        Morison hull drag and nonlinear hydrostatics, the kinematics table ((n_t,
        model.kin_width), same sampling as the table; default still water)."""
        idx = np.atleast_1d(idx)
        if idx.size == 1 and idx.dtype.kind in "iu":  # one floater: a slice, not a gather
            idx = slice(int(idx[0]), int(idx[0]) + 1)
        self.y[idx] = self.model.rest_state() if state is None else state
        self.t[idx] = 0.0
        self.cmd[idx] = 0.0
        self.events[idx] = 0.0
        self.events[idx, L.E_TMIN] = np.inf
        self.events[idx, L.E_TMAX] = -np.inf
        self.events[idx, L.E_FIRST_SLACK] = -1.0
        self.params[idx] = self.model.params if params is None else params
        self.tables = _store(self.tables, idx, table, 3)
        if self.model.kin_width:
            self.kinematics = _store(self.kinematics, idx, kinematics, self.model.kin_width)

    def command(self, stroke=None, damper=None, idx=None) -> None:
        """Actuator commands in physical units: ram stroke (m, + pays out line) and keel
        damper coefficient (N m s/rad). The kernel clips them to the actuator limits."""
        sel = slice(None) if idx is None else idx
        if stroke is not None:
            self.cmd[sel, 0] = stroke
        if damper is not None:
            self.cmd[sel, 1] = damper

    def cut_tether(self, idx) -> None:
        """Tether failure of floaters `idx` from now on: the elastic line's stiffness and
        damping and the keel damper (which reacts through the line) are gone, so the
        floater floats free. Only the elastic massless tether (not its linearised form)
        models it."""
        m = self.model
        if m.tether != "elastic" or m.linear_mooring:
            raise SimulationError(f"a tether failure is modelled on the elastic tether only "
                                  f"(this model: {m.tether}"
                                  f"{', linearised mooring' if m.linear_mooring else ''})")
        self.params[idx, L.P_K] = 0.0
        self.params[idx, L.P_CAX] = 0.0
        self.params[idx, L.P_CMAX] = 0.0

    # --- running ------------------------------------------------------------------------
    def _args(self):
        m = self.model
        shared = (m.section_bounds, m.section_areas, m.section_inertias, m.strip_heights,
                  m.strip_drag, m.rad_cols, m.rad_vals, m.rad_b, m.rad_c, m.fk_slices,
                  m.fk_grid)
        flags = (m.tether_code, m.hydrostatics_code, m.linear_mooring)
        return (self.params, self.tables, self.kinematics, self.table_dt, self.cmd, shared,
                flags)

    def advance(self, n_steps: int, record_every: int = 0) -> np.ndarray | None:
        """Step every floater `n_steps` times; with record_every > 0 return the channels
        (n, n_steps // record_every, 5) sampled at the start of every record_every-th step."""
        rec = self._no_rec
        if record_every > 0:
            rec = np.full((self.n, n_steps // record_every, len(L.CHANNELS)), np.nan)
        step = kernel.advance if self._threaded(n_steps) else kernel.advance_serial
        step(self.y, self.t, *self._args(), self.model.dt, int(n_steps), rec,
             int(record_every), self.events)
        return rec if record_every > 0 else None

    def advance_observed(self, n_steps: int, out: np.ndarray | None = None) -> np.ndarray:
        """`advance` without recording, then the channels of `observe` (into `out`, (n, 5),
        if given): on the elastic tether in one kernel call, the observation computed while
        each block of floaters is at hand."""
        out = np.empty((self.n, len(L.CHANNELS))) if out is None else out
        step = kernel.advance_observed if self._threaded(n_steps) else \
            kernel.advance_observed_serial
        step(self.y, self.t, *self._args(), self.model.dt, int(n_steps), self.events, out)
        return out

    def _threaded(self, n_steps: int) -> bool:
        """Whether a call of n_steps carries enough floater-steps for threads to pay off."""
        return self.n > 1 and self.n * n_steps * self.model.n_state > PARALLEL_WORK

    def observe(self) -> np.ndarray:
        """Channels now, (n, 5): pitch rad, surge m, heave m, tether angle rad, tension N."""
        out = np.empty((self.n, len(L.CHANNELS)))
        kernel.observe(self.y, self.t, *self._args(), out)
        return out

    def events_of(self, i: int) -> Events:
        ev = self.events[i]
        return Events(min_tension=float(ev[L.E_TMIN]), max_tension=float(ev[L.E_TMAX]),
                      slack_time=float(ev[L.E_SLACK_TIME]),
                      slack_events=int(ev[L.E_SLACK_EVENTS]), snap_load=float(ev[L.E_SNAP_MAX]),
                      first_slack=float(ev[L.E_FIRST_SLACK]) if ev[L.E_FIRST_SLACK] >= 0
                      else None,
                      diverged=bool(ev[L.E_NONFINITE] > 0),
                      damper_energy=float(ev[L.E_DAMPER_ENERGY]),
                      ram_work=float(ev[L.E_RAM_WORK]))


def _store(buffer: np.ndarray, idx, series, width: int) -> np.ndarray:
    """Write per-floater time series into `buffer` (n, n_t, width), growing it if needed;
    None means zeros (still water)."""
    if series is None:
        buffer[idx] = 0.0
        return buffer
    series = np.asarray(series, float)
    n_t = series.shape[-2]
    if n_t != buffer.shape[1]:
        grown = np.zeros((buffer.shape[0], n_t, width))
        keep = min(n_t, buffer.shape[1])
        grown[:, :keep] = buffer[:, :keep]
        buffer = grown
    buffer[idx] = series
    return buffer
