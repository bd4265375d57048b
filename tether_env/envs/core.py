"""The batch behind both environment shells: episodes, actions, observations, rewards, ends.

No physics here: the floater is a `dynamics.BatchSimulator`, the sea a sampled
`waves.SeaState` turned into forcing tables by `dynamics.forcing`. This module decides what
an episode is (`tasks`: the sea, the installation's pretension, the initial pitch), what
the agent commands and sees (`sensing`), what it is rewarded for, when an episode ends and
what is reported about it (`metrics`).
"""

from __future__ import annotations

import math

import numpy as np

from tether_env.config.floater import load_floater
from tether_env.dynamics.forcing import wave_forcing
from tether_env.dynamics.loads import Wind, current_drag, wind_loads
from tether_env.dynamics.model import build_model, dividing_step
from tether_env.dynamics.simulator import BatchSimulator
from tether_env.envs import shell, tables
from tether_env.envs.metrics import EpisodeTracker, from_row
from tether_env.envs.sensing import OBS_LIMIT, Sensors
from tether_env.envs.settings import CONTROLS, OBSERVATIONS, REWARDS, EnvSettings
from tether_env.envs.tasks import EpisodeOptions, SeaSampler, episode_options, sea_sampler
from tether_env.hydro import database
from tether_env.waves.excitation import excitation_coefficients_many, excitation_parts_one
from tether_env.waves.sampling import Choice, SeaStateConfig, components_many
from tether_env.waves.synthesis import WaveComponents, make_components

TABLE_DT = 0.005  # s, excitation tables
RATE_DT = 0.005  # s, backward difference of the elevation rate channel
BREAKING_FACTOR = 10.0  # default breaking load, times the nominal pretension
NEVER = 1 << 62  # a control step no episode reaches (no tether failure)
CHECKED_OPTIONS = 256  # distinct reset options whose checked form a batch keeps


def check_actions(actions, shape: tuple[int, ...]) -> np.ndarray:
    """`actions` as a float64 array of exactly `shape` (the action space's), or a ValueError
    saying what was expected: that shape, real numbers (bool, int or float), all finite.

    As Gymnasium's `Box.contains`, the shape must match exactly (a bare scalar is not an
    action of a `Box` of shape (1,)); unlike it, any real dtype is accepted (float64 too).
    """
    if type(actions) is np.ndarray and actions.shape == shape and actions.dtype.kind == "f" \
            and np.isfinite(actions).all():  # the common case, checked at once
        return actions.astype(np.float64, copy=False)
    try:
        a = np.asarray(actions)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"action must be an array of real numbers of shape {shape}; "
                         f"got {type(actions).__name__} ({exc})") from None
    if a.dtype.kind not in "biuf":
        raise ValueError(f"action must be an array of real numbers of shape {shape}; got "
                         f"{type(actions).__name__} of dtype {a.dtype}")
    if a.shape != shape:
        raise ValueError(f"action must have shape {shape} (the action space's), got shape "
                         f"{a.shape}")
    a = a.astype(np.float64, copy=False)
    if not np.isfinite(a).all():
        bad = int(np.size(a) - np.count_nonzero(np.isfinite(a)))
        raise ValueError(f"action must be finite: {bad} of its {a.size} values are NaN or "
                         f"infinite (shape {shape})")
    return a


def default_sea(cfg, pitch_frequency: float) -> SeaSampler:
    """Seas that excite the Mathieu tongue: regular waves at 1.85-2.15 w1 and JONSWAP seas
    peaking there, heights scaled by the waterline radius r (m)."""
    r = np.sqrt(cfg.waterplane_area / np.pi)
    tp = (2 * np.pi / (2.15 * pitch_frequency), 2 * np.pi / (1.85 * pitch_frequency))
    config = SeaStateConfig(kind=Choice(("regular", "irregular")), spectrum="jonswap",
                            hs=(0.2 * r, 0.9 * r), tp=tp, gamma=(1.0, 5.0),
                            omega_ratio=(1.85, 2.15), amplitude=(0.1 * r, 0.7 * r),
                            pitch_frequency=pitch_frequency, depth=cfg.water_depth,
                            on_breaking="resample")
    return SeaSampler((config,), (1.0,))


class FloaterBatch:
    """`n` episodes of one environment design, stepped together."""

    def __init__(self, settings: EnvSettings, n: int):
        s = self.settings = settings
        self.cfg = load_floater(s.floater)
        self.db = database.load_for(self.cfg)
        self.model = dividing_step(build_model(self.cfg, tether=s.tether, ablation=s.ablation,
                                               hydrostatics=s.hydrostatics), s.control_dt)
        self.n = n
        self.sim = BatchSimulator(self.model, n, table_dt=TABLE_DT)
        self.w1 = float(self.model.pitch_frequency)
        self.band = (float(self.db.omega[0]), float(self.db.omega[-1]))
        self.sea = (sea_sampler(s.sea, self.w1, self.cfg.water_depth, self.band)
                    if s.sea is not None else default_sea(self.cfg, self.w1))
        self.substeps = int(round(s.control_dt / self.model.dt))
        self.horizon = s.max_steps  # control steps; the shells may shorten it
        self.actuators = CONTROLS[s.control]
        self.sensors = Sensors(s, self.cfg, self.w1, n)
        self._all_sensors = None  # measure_all's, built at its first call
        self.tracker = EpisodeTracker(n, self.w1, s.control_dt, self.horizon)
        self.breaking_load = s.breaking_load or BREAKING_FACTOR * self.cfg.tether.pretension
        self.steps = np.zeros(n, dtype=np.int64)
        self.pretension = np.full(n, self.cfg.tether.pretension)
        self.termination = np.zeros(n, dtype=np.int64)
        self._fail_step = np.full(n, NEVER, np.int64)  # control step of a tether failure
        self.sea_states: list = [None] * n
        self.components = _Components(self)
        # wave tables in blocks (envs.tables): the force table's first global row, the
        # elevation block (at control steps and RATE_DT earlier) and its first step; the
        # strips, the wave pressure and the gusts take whole-episode tables (wave_forcing)
        whole = bool(self.model.kin_width or (s.wind and s.gust_intensity))
        self._rows = None if whole else tables.table_rows(s.control_dt, TABLE_DT)
        self._g0 = np.zeros(n, np.int64)
        self._eta = np.zeros((2, n, tables.BLOCK, 1))
        self._k0 = np.zeros(n, np.int64)
        self._due = np.zeros((2, n), bool)
        self._sea = _SeaArrays(n, 1)
        fx, my = current_drag(self.cfg, s.current) if s.current else (0.0, 0.0)
        self._bias = np.array([fx, 0.0, my])  # the current's steady load (N, N, N m)
        if s.wind:  # and the steady wind's (the block tables' case: no gusts)
            self._bias += wind_loads(self.cfg, Wind(s.wind), 1, TABLE_DT)[0]
        self._no_bias = np.zeros(1)  # the elevation tables' (m)
        act = self.cfg.actuators
        self._command_scale = np.array([act.damper_max if a == "damper" else
                                        act.tensioner_stroke for a in self.actuators])
        self._kinds = np.array([shell.DAMPER if a == "damper" else shell.TENSIONER
                                for a in self.actuators], np.int64)
        self._effort = np.zeros((n, len(self.actuators)))
        self._clipped = np.zeros(n, bool)
        self._raw = np.zeros((n, shell.N_RAW))
        self._channels = np.zeros((n, 5))  # the kernel's channels after the last step
        self._observed = False  # whether they are the members' present ones
        self._row = np.zeros(shell.N_METRICS)
        self._outputs = (np.empty(n), np.empty((3, n)), np.empty(n, bool), np.empty(n, bool))
        self._obs = np.zeros((n, self.sensors.size), np.float32)  # step_one's observation
        self._one_shape = (len(self.actuators),)
        self._result = np.zeros(shell.N_RESULT)
        self._fast = None  # step_one's shell.StepArrays, built at its first step
        self._checked: dict = {}  # reset options by value -> their EpisodeOptions
        self._obs_row = None  # self._obs[0], made with it
        worst = (s.max_pitch / s.pitch_scale) ** 2 + s.action_cost * len(self.actuators)
        self.worst_step = worst  # the largest cost one step can have (pitch reward)
        self.reward_kind = REWARDS.index(s.reward)
        # J: what a fully-on damper takes in one control step from a pitch oscillation at w1
        # of amplitude pitch_scale (the subharmonic reward's unit of actuator energy)
        c_max = self.cfg.actuators.damper_max or 1.0
        self.energy_unit = 0.5 * c_max * (self.w1 * s.pitch_scale) ** 2 * s.control_dt

    @property
    def action_dim(self) -> int:
        return len(self.actuators)

    def options(self, options, where: str = "options") -> EpisodeOptions:
        """Checked reset options of one member (tasks.episode_options); the same options
        again (by value) give the checked options of before, without checking them again."""
        key = _option_key(options)
        if key is not None and (key, where) in self._checked:
            return self._checked[key, where]
        out = episode_options(options, self.w1, self.cfg.water_depth, self.band,
                              self.settings.max_pitch, where)
        if key is not None:
            if len(self._checked) >= CHECKED_OPTIONS:
                self._checked.clear()
            self._checked[key, where] = out
        return out

    def set_horizon(self, max_steps: int | None) -> None:
        """Truncate episodes after the shorter of episode_duration and `max_steps` control
        steps (None or -1: episode_duration alone)."""
        limit = self.settings.max_steps
        if max_steps is not None and max_steps != -1:
            if isinstance(max_steps, bool) or not isinstance(max_steps, (int, np.integer)) \
                    or max_steps < 1:
                raise ValueError(f"max_episode_steps must be a positive integer or -1, got "
                                 f"{max_steps!r}")
            limit = min(limit, int(max_steps))
        self.horizon = limit
        self._fast = None  # step_one holds the horizon

    # --- episodes -----------------------------------------------------------------------
    def reset(self, i: int, rng: np.random.Generator, opts: EpisodeOptions) -> None:
        """New episode for member i: what `opts` leaves open is drawn from `rng`."""
        self.reset_many([i], [rng], [opts])
        self._fast = None  # a reset may replace arrays (tables, sea): step_one re-gathers

    def reset_many(self, idx, rngs, opts) -> None:
        """New episodes for members idx, member idx[q] drawing from rngs[q] what opts[q]
        leaves open (the same draws, in the same order, as one `reset` each). The members'
        seas, syntheses, installations and tables are computed together as arrays."""
        idx = np.asarray(idx, np.int64).reshape(-1)
        if not idx.size:
            return
        self._observed = False
        rngs, opts = list(rngs), list(opts)
        if len({id(rng) for rng in rngs}) < len(rngs):  # a shared generator: one at a time
            for i, rng, o in zip(idx, rngs, opts, strict=True):
                self.reset_many([i], [rng], [o])
            return
        s = self.settings
        # the members' rows: one member as a slice (basic indexing is cheaper than a gather)
        sel = slice(int(idx[0]), int(idx[0]) + 1) if idx.size == 1 else idx
        seas, (omega, amplitude, phase, sizes), inst, pitch = self._draw(rngs, opts)
        fail_steps = self._failure_steps(rngs, opts)
        winds = self._winds(rngs)
        states = self.model.mode_states(pitch, inst)
        params = self.model.params_many(inst, s.current)
        if len(seas) == 1:  # its coefficients computed in place (the scalar reset)
            self._sea.store_one(int(idx[0]), omega[0], phase[0], amplitude[0], sizes[0],
                                seas[0].depth, self.db)
        else:
            coeffs = np.empty(omega.shape + (3,), complex)
            for depth in {sea.depth for sea in seas}:
                rows = [q for q, sea in enumerate(seas) if sea.depth == depth]
                coeffs[rows] = excitation_coefficients_many(omega[rows], amplitude[rows],
                                                            depth, self.db)
            self._sea.store(idx, omega, phase, amplitude, coeffs, sizes)
        for q, i in enumerate(idx):
            self.sea_states[i] = seas[q]
        self.components.forget(idx)
        if self._rows is None:  # whole-episode tables (strips, wave pressure, gusts)
            duration = self.horizon * s.control_dt
            for q, i in enumerate(idx):
                forcing = wave_forcing(self.model, self.db, self.components[i], duration,
                                       s.ramp, TABLE_DT, elevation=False, current=s.current,
                                       wind=winds[q])
                self.sim.reset([i], state=states[q], params=params[q],
                               table=forcing.excitation, kinematics=forcing.kinematics)
        else:
            size = None if self.sim.tables.shape[1] == self._rows else \
                np.zeros((self._rows, 3))
            self.sim.reset(idx, state=states, params=params, table=size)
        self._g0[sel] = 0
        self._k0[sel] = 0
        zero = np.zeros(idx.size, np.int64)
        if self._rows is not None:
            self._fill_forces(idx, zero)
        self._fill_elevations(idx)
        self.steps[sel] = 0
        self.termination[sel] = 0
        self._fail_step[sel] = fail_steps
        self.pretension[sel] = inst.pretension
        self.tracker.start_many(idx, [sea.omega if sea.kind == "regular" else 2 * math.pi
                                      / sea.tp for sea in seas])

    def _draw(self, rngs, opts) -> tuple:
        """(sea states, their components as `sampling.components_many` arrays, the
        installations, initial pitches (m,) rad) of the episodes of members drawing from
        rngs[q] (distinct generators), each in this order: the sea, its components, the
        pretension, the pitch."""
        s = self.settings
        samplers: dict = {}
        for q, o in enumerate(opts):
            samplers.setdefault(id(o.sea or self.sea), (o.sea or self.sea, []))[1].append(q)
        seas: list = [None] * len(rngs)
        for sampler, rows in samplers.values():
            for q, sea in zip(rows, sampler.sample_many([rngs[q] for q in rows]), strict=True):
                seas[q] = sea
        comps = components_many(seas, rngs, s.n_components)
        nominal = self.cfg.tether.pretension
        pretension = np.empty(len(rngs))
        for q, (rng, o) in enumerate(zip(rngs, opts, strict=True)):
            if o.pretension is not None:
                pretension[q] = o.pretension
            elif o.pretension_fraction is not None:
                pretension[q] = o.pretension_fraction * nominal
            elif s.pretension is not None:
                pretension[q] = s.pretension
            else:
                pretension[q] = rng.uniform(*s.pretension_range) * nominal
        inst = self.cfg.installations(pretension)
        pitch = np.array([o.initial_pitch if o.initial_pitch is not None else
                          s.initial_pitch * rng.standard_normal()
                          for rng, o in zip(rngs, opts, strict=True)])
        return seas, comps, inst, pitch

    def _failure_steps(self, rngs, opts) -> np.ndarray:
        """Control step (from 1) at which each episode's tether fails: its `failure_time`
        option, else a draw from the exponential law of `failure_rate` (1/s; taken after the
        episode's other draws, so a zero rate changes none of them), else NEVER."""
        s, out = self.settings, np.full(len(rngs), NEVER, np.int64)
        for q, (rng, o) in enumerate(zip(rngs, opts, strict=True)):
            t = o.failure_time
            if t is None and s.failure_rate > 0:
                t = rng.exponential(1.0 / s.failure_rate)
            if t is not None and t < s.episode_duration:
                out[q] = max(1, math.ceil(t / s.control_dt - 1e-9))
        return out

    def _winds(self, rngs) -> list:
        """Each episode's `loads.Wind` (None without wind): with gusts, their seed drawn
        from the episode's generator after its other draws (so no wind, or a steady one,
        changes none of them)."""
        s = self.settings
        if not s.wind:
            return [None] * len(rngs)
        if not s.gust_intensity:
            return [Wind(s.wind)] * len(rngs)
        return [Wind(s.wind, s.gust_intensity, int(rng.integers(1 << 63))) for rng in rngs]

    # --- stepping -------------------------------------------------------------------------
    def step(self, a: np.ndarray, reuse: bool = False) -> tuple:
        """Advance every member one control step with checked actions a (n, k).

        Returns (rewards (n,), reward terms {name: (n,)}, terminated (n,), truncated (n,)):
        new arrays, or with `reuse` the same ones every step (for callers that read them at
        once, as the scalar env).
        """
        shell.apply_actions(a, self._kinds, self._command_scale, self.sim.cmd, self._effort,
                            self._clipped)
        self._refill()
        self.sim.advance_observed(self.substeps, self._channels)
        self._observed = True
        n, s, t = self.n, self.settings, self.tracker
        if reuse:
            rewards, terms, terminated, truncated = self._outputs
        else:
            rewards, terms = np.empty(n), np.empty((3, n))
            terminated, truncated = np.empty(n, bool), np.empty(n, bool)
        most = shell.finish_step(
            self.sim.y, self.sim.events, self._effort, self._clipped, self.steps,
            self.horizon, self.termination, s.max_pitch, s.pitch_scale, s.action_cost,
            self.worst_step, self.breaking_load, self._fail_step, self.reward_kind,
            self.energy_unit, t.energy_seen, rewards, terms, terminated, truncated,
            t.sections, t.state, t.squares, t.sums, t.counts, t.sum_sq, t.max_abs, t.clipped,
            t.returns)
        if most >= t.squares.shape[2]:
            t.grow()
        named = dict(zip(("pitch", "effort", "terminal"), terms, strict=True))
        return rewards, named, terminated, truncated

    def step_one(self, action, rng: np.random.Generator | None) -> tuple:
        """The scalar env's step: `step`, `observe` (with `rng` for the noise), the sensors'
        latency and `member_metrics` of a batch of one with action (k,), the common case in
        one compiled call (shell.step_one). Same values as those calls; bad actions raise
        check_actions' ValueError before anything is done.

        Returns (observation (k,) float32, a new array; reward; reward terms (pitch, effort,
        terminal); terminated; truncated; episode_metrics as `member_metrics`).
        """
        fast = self._fast
        if fast is None:
            fast = self._fast = self._step_arrays()
            self._obs_row = self._obs[0]  # a view: made here, as pickling copies views
        if type(action) is not np.ndarray or action.shape != self._one_shape or \
                action.dtype.char not in "fd":
            action = check_actions(action, self._one_shape)
        code = shell.step_one(fast, action)
        if code:
            if code == shell.BAD_ACTION:  # nothing was done
                check_actions(action, self._one_shape)  # raises, saying what is wrong
            elif code == shell.GROW:  # the step was taken
                self.tracker.grow()
                self._fast = None
        sensors = self.sensors
        if sensors.noisy or sensors.latency:
            obs = sensors.push(sensors.measure(self._raw, self.pretension, rng)
                               if sensors.noisy else self._obs.copy())[0]
        else:
            obs = self._obs_row.copy()
        v = self._result.tolist()
        reward, pitch, effort, terminal, terminated, truncated = v[:shell.R_METRICS]
        metrics = from_row(v[shell.R_METRICS:shell.R_TERMINATION], v[shell.R_FINITE],
                           int(v[shell.R_TERMINATION]))
        return obs, reward, (pitch, effort, terminal), terminated != 0.0, truncated != 0.0, \
            metrics

    def _step_arrays(self) -> shell.StepArrays:
        """This batch's arrays for shell.step_one (n = 1; gathered again after a reset or
        when an array is replaced)."""
        if self.n != 1:
            raise ValueError(f"step_one steps a batch of one, this one has {self.n}")
        s, t, sim, sea = self.settings, self.tracker, self.sim, self._sea
        sensors = self.sensors
        return shell.new_step_arrays(
            self._kinds, self._command_scale, sim.cmd, self._effort, self._clipped, sim.t,
            self.steps, self._k0, self._g0, sim.tables, self._due, sea.omega, sea.phase,
            sea.c_re, sea.c_im, sea.amplitude, sea.zeros, sea.sizes, self._bias, self._no_bias,
            self._rows or 1 << 62,
            self.horizon, s.control_dt, TABLE_DT, float(s.ramp), self._eta, RATE_DT, sim.y,
            sim._args(), self.model.dt, self.substeps, sim.events,
            self._channels, self.termination, s.max_pitch, s.pitch_scale,
            s.action_cost, self.worst_step, self.breaking_load, self._fail_step,
            self.reward_kind, self.energy_unit, t.energy_seen, *self._outputs, t.sections,
            t.state, t.squares, t.sums, t.counts, t.sum_sq, t.max_abs, t.clipped, t.returns,
            self._raw, self.pretension, sensors.scale, sensors.select, sensors.tension,
            OBS_LIMIT, not sensors.noisy, self._obs, self._result)

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_fast"] = None  # numba's structref does not pickle; gathered again on demand
        return state

    def _refill(self) -> None:
        """New table rows for the members whose next control step (or the observation
        after it) would run past their blocks (envs.tables)."""
        forces, elevations = self._due
        if not tables.due(self.sim.t, self.steps, self._k0, self.horizon,
                          self.settings.control_dt, TABLE_DT, self._rows or 1 << 62, forces,
                          elevations):
            return
        if forces.any():
            idx = np.flatnonzero(forces)
            start = tables.shift(idx, self.sim.t, self._g0, TABLE_DT, self.sim.tables)
            self._fill_forces(idx, start)
        if elevations.any():
            idx = np.flatnonzero(elevations)
            last = np.minimum(self.steps[idx] + 1, self.horizon + 1)
            self._k0[idx] = last // tables.BLOCK * tables.BLOCK
            self._fill_elevations(idx)

    def _fill_forces(self, idx, start) -> None:
        """Force-table rows start.. of members idx (from their global row g0)."""
        a = self._sea
        tables.fill(idx, a.omega, a.phase, a.c_re, a.c_im, a.sizes, self._bias, 0.0, TABLE_DT,
                    float(self.settings.ramp), self._g0, start, self.sim.tables)

    def _fill_elevations(self, idx) -> None:
        """The elevation blocks of members idx from their step k0."""
        a, s = self._sea, self.settings
        zero = np.zeros(len(idx), np.int64)
        for row, t0 in enumerate((0.0, -RATE_DT)):
            tables.fill(idx, a.omega, a.phase, a.amplitude, a.zeros, a.sizes, self._no_bias, t0,
                        s.control_dt, float(s.ramp), self._k0, zero,
                        self._eta[row])

    def time(self) -> np.ndarray:
        """(n,) s: every member's episode time."""
        return self.sim.t + self._g0 * TABLE_DT

    def time_of(self, i: int) -> float:
        """Member i's episode time (s), as `time`."""
        return float(self.sim.t[i] + self._g0[i] * TABLE_DT)

    # --- what the agent sees ----------------------------------------------------------------
    def raw_channels(self) -> np.ndarray:
        """(n, 11) channels of OBSERVATIONS in their physical units."""
        if not self._observed:
            self._channels[:] = self.sim.observe()
            self._observed = True
        shell.raw_channels(self.sim.y, self._channels, self._eta, self.steps, self._k0,
                           self.horizon + 1, RATE_DT, self._raw)
        return self._raw

    def observe(self, rng) -> np.ndarray:
        """What every member's sensors measure now, (n, k) float32, before latency."""
        return self.sensors.measure(self.raw_channels(), self.pretension, rng)

    def measure_all(self) -> np.ndarray:
        """(n, 11) float32: every channel of OBSERVATIONS as the default sensors scale it
        now, without noise or latency (whatever channels the agent senses)."""
        if self._all_sensors is None:
            every = self.settings.replace(observations=None, obs_noise=None, obs_latency=0)
            self._all_sensors = Sensors(every, self.cfg, self.w1, self.n)
        return self._all_sensors.measure(self.raw_channels(), self.pretension, None)

    def metrics(self, idx) -> dict:
        """episode_metrics of members idx, dict of arrays."""
        return self.tracker.metrics(idx, self.sim.events, self.time(), self.termination)

    def member_metrics(self, i: int) -> dict:
        """Member i's episode_metrics as plain Python values (metrics.member of `metrics`),
        from one compiled call."""
        t = self.tracker
        finite = shell.metric_values(i, t.sums, t.counts, t.sum_sq, t.max_abs,
                                     self.sim.events[i], self.sim.t, self._g0, TABLE_DT,
                                     t.clipped, t.returns, self._row)
        return from_row(self._row.tolist(), finite, self.termination[i])

    def describe(self, i: int) -> dict:
        """Member i's episode: its sea and installation (strict-JSON-able)."""
        sea = self.sea_states[i]
        return {"sea": None if sea is None else _sea_dict(sea),
                "pretension": float(self.pretension[i]), "time": self.time_of(i)}


def _option_key(value):
    """A hashable key equal for equal JSON-like reset options (dicts with string keys,
    lists or tuples, numbers, strings, None); None for anything else (not cached)."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return (type(value).__name__, value)
    if isinstance(value, (list, tuple)):
        items = [_option_key(v) for v in value]
        return None if None in items else ("list", tuple(items))
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        items = [(k, _option_key(v)) for k, v in sorted(value.items())]
        return None if any(v is None for _, v in items) else ("dict", tuple(items))
    return None


class _SeaArrays:
    """Every member's sea as padded arrays for `tables.fill`: frequencies (rad/s) and
    phases (rad) (n, W), force coefficients a X(w) (n, 3, W) real and imaginary (N, N m),
    amplitudes (n, 1, W) m, component counts (n,)."""

    def __init__(self, n: int, width: int):
        self.omega, self.phase = np.zeros((n, width)), np.zeros((n, width))
        self.c_re, self.c_im = np.zeros((n, 3, width)), np.zeros((n, 3, width))
        self.amplitude, self.zeros = np.zeros((n, 1, width)), np.zeros((n, 1, width))
        self.sizes = np.zeros(n, np.int64)

    def store(self, idx, omega, phase, amplitude, coeffs, sizes) -> None:
        """Members idx get the seas of padded arrays omega, phase, amplitude (m, W), force
        coefficients coeffs (m, W, 3) and component counts sizes (m,)."""
        width = omega.shape[1]
        self._fit(width)
        self.omega[idx, :width], self.phase[idx, :width] = omega, phase
        k = coeffs.transpose(0, 2, 1)
        self.c_re[idx, :, :width], self.c_im[idx, :, :width] = k.real, k.imag
        self.amplitude[idx, 0, :width] = amplitude
        self.sizes[idx] = sizes

    def store_one(self, i: int, omega, phase, amplitude, size: int, depth, db) -> None:
        """`store` of member i's sea (omega, phase, amplitude (W,), `size` components at
        depth (m)), its force coefficients from db written in place
        (`excitation_parts_one`: the values of `excitation_coefficients_many`)."""
        width = omega.shape[0]
        self._fit(width)
        self.omega[i, :width], self.phase[i, :width] = omega, phase
        excitation_parts_one(omega, amplitude, depth, db, self.c_re[i], self.c_im[i])
        self.amplitude[i, 0, :width] = amplitude
        self.sizes[i] = size

    def _fit(self, width: int) -> None:
        """Grow the arrays to `width` components, keeping every member's sea."""
        if width > self.omega.shape[1]:
            grown = _SeaArrays(self.omega.shape[0], width)
            grown.store_rows(np.arange(self.sizes.size), self)
            self.__dict__.update(grown.__dict__)

    def store_rows(self, idx, other) -> None:
        """Copy other's arrays (narrower) into these rows idx."""
        w = other.omega.shape[1]
        for name in ("omega", "phase", "c_re", "c_im", "amplitude"):
            getattr(self, name)[idx, ..., :w] = getattr(other, name)[idx]
        self.sizes[idx] = other.sizes[idx]


class _Components:
    """Every member's sea as `WaveComponents` (`batch.components[i]`), built from the
    batch's arrays when first asked for in an episode (rendering and the Morison strips
    need the wavenumbers; the tables do not)."""

    def __init__(self, batch: FloaterBatch):
        self._batch = batch
        self._built: dict = {}

    def __getitem__(self, i) -> WaveComponents | None:
        i = int(i)
        if i not in self._built:
            b = self._batch
            a, n = b._sea, int(b._sea.sizes[i])
            self._built[i] = None if b.sea_states[i] is None else make_components(
                a.omega[i, :n], a.amplitude[i, 0, :n], a.phase[i, :n], b.sea_states[i].depth)
        return self._built[i]

    def forget(self, idx) -> None:
        """Members idx start new episodes."""
        for i in np.asarray(idx).tolist():
            self._built.pop(i, None)


def _sea_dict(sea) -> dict:
    if sea.kind == "regular":
        return {"kind": "regular", "omega": sea.omega, "amplitude": sea.amplitude}
    out = {"kind": sea.spectrum, "hs": sea.hs, "tp": sea.tp}
    if sea.spectrum == "jonswap":
        out["gamma"] = sea.gamma
    return out


__all__ = ["FloaterBatch", "EnvSettings", "OBSERVATIONS", "CONTROLS", "default_sea"]
