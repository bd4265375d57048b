"""Gymnasium shells over `envs.core.FloaterBatch`: a scalar Env and a native VectorEnv."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from tether_env.envs.core import FloaterBatch, check_actions
from tether_env.envs.metrics import KEYS
from tether_env.envs.sensing import OBS_LIMIT
from tether_env.envs.settings import EnvSettings

RENDER_MODES = ["rgb_array"]
RENDERED_MEMBERS = 4  # the vector env draws its first few members side by side


def _spaces(batch: FloaterBatch):
    obs = spaces.Box(-OBS_LIMIT, OBS_LIMIT, (batch.sensors.size,), np.float32)
    act = spaces.Box(-1.0, 1.0, (batch.action_dim,), np.float32)
    return obs, act


def _settings(settings: EnvSettings | None, overrides: dict) -> EnvSettings:
    base = settings or EnvSettings()
    return base.replace(**overrides) if overrides else base


def _render_mode(mode):
    if mode is not None and mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None or one of {RENDER_MODES} ('human' comes "
                         f"through gymnasium.make, which wraps rgb_array in HumanRendering), "
                         f"got {mode!r}")
    return mode


class TetheredFloaterEnv(gym.Env):
    """Suppress the sub-harmonic (Mathieu) pitch of a floater held by one tether.

    ## Description
    A buoy or spar on one pre-tensioned tether in seas near twice its pitch natural
    frequency w1, where the wave-driven tension variation pumps sub-harmonic pitch. The agent
    commands a semi-active keel-hinge damper, an anchor tensioner (a ram that pays line out
    or pulls it in), or both. The physics is the validated batched simulator of
    `tether_env.dynamics` (elastic tether by default; `tether="rigid"` or `"lumped"`).

    ## Action Space
    `Box(-1, 1, (k,), float32)` in the order of `control`: damper coefficient
    (-1 -> 0, +1 -> c_max) and/or ram stroke (-1 -> -s_max, +1 -> +s_max; + pays out line,
    lowering the tension). Components outside [-1, 1] are clipped (and counted in
    `episode_metrics.clipped_actions`); a non-finite action or one of another shape raises
    ValueError. Actuator limits (each floater's YAML, `actuators`): SPM c_max = 0.01
    N m s/rad, s_max = 5 mm at up to 0.05 m/s; TLSPAR c_max = 1.0 N m s/rad, s_max = 10 mm
    at up to 0.1 m/s; the ram lags its command by 0.05 s, the damper valve by 0.02 s.

    ## Observation Space
    `Box(-100, 100, (k,), float32)`: the channels `observations` (default all 11, in this
    order): pitch / pitch_scale, pitch rate / (pitch_scale w1), surge / (L2 pitch_scale),
    surge rate / (L2 pitch_scale w1), heave / (0.1 r_wl), tension / T0 - 1, tether angle /
    pitch_scale, stroke / s_max, damper / c_max, wave elevation at the floater / r_wl and its
    rate / (r_wl w1) (`tether_env.envs.sensing`). `obs_noise` adds Gaussian noise with a std
    per channel in its physical unit (rad, rad/s, m, m/s, m, N, rad, m, N m s/rad, m, m/s);
    `obs_latency` delays the observation by whole control steps.

    ## Rewards
    Per step `reward_terms` = {"pitch": -(pitch / pitch_scale)^2, "effort": -action_cost
    |u|^2, "terminal": 0}, u the actuator effort as fractions of the limits (c / c_max in
    [0, 1], off is free; s / s_max in [-1, 1]). On failure "terminal" is minus the largest
    cost a step can have ((max_pitch / pitch_scale)^2 + action_cost k) times the steps left
    in the episode, so failing never pays. The reward is the sum of the terms.
    `reward="subharmonic"` aims the terms at the benchmark's score instead: "pitch" is
    -(p / pitch_scale)^2 with p the pitch band-passed within +-25 % of w1 (the filter of the
    `subharmonic_pitch` metric, its output at this step), and "effort" is -action_cost
    dE / E_u, dE (J) the actuator energy of this step (damper energy plus positive ram work,
    the increments of `actuator_energy`) and E_u = c_max (w1 pitch_scale)^2 / 2 control_dt
    (J) what a fully-on damper takes in one step from a pitch oscillation at w1 of amplitude
    pitch_scale (the floater's nominal c_max, also for the tensioner ids). Its "terminal"
    term is the pitch form's, which bounds the band-passed pitch term but not the energy
    term: there failing is expensive, not provably never paying.

    ## Starting State
    Rest in the pitch mode shape with pitch `initial_pitch` x N(0, 1) rad (or the exact
    `initial_pitch` option). The sea (default: regular waves at 1.85-2.15 w1 and JONSWAP
    seas peaking there, heights scaled by the waterline radius; `sea` fixes or redraws it)
    and the installation pretension (`pretension_range` of the nominal, or `pretension`)
    are drawn from the episode's generator; the waves ramp in over `ramp` s.
    `reset(seed, options)` takes `sea`, `pretension` (N) or `pretension_fraction`, and
    `initial_pitch` (rad) for that episode (`tether_env.envs.tasks`).

    ## Episode End
    Terminated when the floater capsizes (|pitch| > `max_pitch`, default 0.5 rad), the
    tension exceeds `breaking_load` (default 10 x the nominal pretension) or the state
    diverges; truncated after `episode_duration` s (default 300 s: in the default TLSPAR
    seas a third of passive episodes develop sub-harmonic pitch and reach 90 % of its final
    amplitude after a median 65 s, 90th percentile 152 s; the default SPM seas rarely reach
    its tongue, none of 64 episodes did: aim them with `sea`; measured by
    `benchmarks/subharmonic_growth.py`). The registered
    `max_episode_steps` is the default episode's 6000 steps; with `gymnasium.make`, an
    episode ends at the shorter of `episode_duration` and `max_episode_steps` (-1 removes
    the latter). `episode_metrics` (`tether_env.envs.metrics`) is in every step's info,
    current to that step, so the final step carries it however the episode was truncated;
    `episode_metrics.termination` names the reason.

    ## Info
    Every step: `reward_terms` {pitch, effort, terminal}, `episode_metrics` {subharmonic_pitch,
    harmonic_pitch, rms_pitch, max_abs_pitch (rad); min_tension, max_tension (N); slack_time,
    duration (s); damper_energy, ram_work, actuator_energy (J); clipped_actions;
    episode_return; termination} (`tether_env.envs.metrics`) and `time` (s). Reset: `sea`
    (the episode's sea as a dict), `pretension` (N), `time`. All strict-JSON-able.

    ## Arguments
    `render_mode` (None or "rgb_array"), `settings` (EnvSettings) and/or any EnvSettings
    field as a JSON-serialisable keyword, e.g.
    `gym.make("tether_env:SPMDamper-v1", sea={"kind": "regular", "omega": 9.6,
    "amplitude": 0.03}, episode_duration=120.0)`.

    ## Version History
    - v1: reset options, JSON-serialisable settings (sea dicts), 300 s episodes with a
      registered horizon, reward terms and episode metrics in the info, capsize and breaking
      limits with a terminal penalty, wave kinematics in the hull drag, 10 s ramp, sensing
      options, observation limits +-100, rendering, strict action checks.
    - v0: first release.
    """

    metadata = {"render_modes": RENDER_MODES, "render_fps": 20}

    def __init__(self, render_mode: str | None = None, settings: EnvSettings | None = None,
                 **overrides):
        self.render_mode = _render_mode(render_mode)
        self.settings = _settings(settings, overrides)
        self._batch = FloaterBatch(self.settings, 1)
        self.observation_space, self.action_space = _spaces(self._batch)
        self.metadata = {**self.metadata,
                         "render_fps": int(round(1.0 / self.settings.control_dt))}
        self._renderer = None

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        b = self._batch
        b.reset(0, self.np_random, b.options(options))
        obs = b.observe(self.np_random)
        b.sensors.prime([0], obs)
        return obs[0], b.describe(0)

    def step(self, action):
        obs, reward, (pitch, effort, terminal), terminated, truncated, metrics = \
            self._batch.step_one(action, self.np_random)
        info = {"reward_terms": {"pitch": pitch, "effort": effort, "terminal": terminal},
                "episode_metrics": metrics, "time": metrics["duration"]}
        return obs, reward, terminated, truncated, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() needs render_mode='rgb_array' at construction")
            return None
        return self._frame(0)

    def _frame(self, i: int) -> np.ndarray:
        from tether_env.envs.render import renderer_for, scene_of

        if self._renderer is None:
            self._renderer = renderer_for(self._batch)
        return self._renderer.draw(scene_of(self._batch, i))

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_renderer"] = None  # matplotlib figures do not pickle; redrawn on demand
        return state


class TetheredFloaterVectorEnv(VectorEnv):
    """`num_envs` TetheredFloaterEnv episodes integrated together by the batched kernel.

    Autoreset follows Gymnasium's next-step mode: the step after an episode ends returns
    the first observation of the next one (reward 0, not done). `reset(seed=s)` seeds member
    i with s + i (or a list of seeds); `options` is one dict for every member, a list of
    `num_envs` dicts (None entries: no options), and may carry `reset_mask` (bool array:
    reset only those members). Infos: `reward_terms` every step and `episode_metrics` on the
    steps where members end, each a dict of arrays with Gymnasium's `_key` masks.
    `max_episode_steps` (from `gymnasium.make_vec`): the episode ends at the shorter of it
    and `episode_duration`; -1 or None: `episode_duration` alone. With `obs_noise`, the
    noise comes from one generator seeded by reset(seed) for the whole batch.
    """

    metadata = {"render_modes": RENDER_MODES, "autoreset_mode": AutoresetMode.NEXT_STEP,
                "render_fps": 20}

    def __init__(self, num_envs: int = 1, render_mode: str | None = None,
                 max_episode_steps: int | None = None, settings: EnvSettings | None = None,
                 **overrides):
        self.render_mode = _render_mode(render_mode)
        self.settings = _settings(settings, overrides)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or \
                not 1 <= num_envs <= 65_536:
            raise ValueError(f"num_envs must be an integer 1-65536, got {num_envs!r}")
        self.num_envs = int(num_envs)
        self._batch = FloaterBatch(self.settings, self.num_envs)
        self._batch.set_horizon(max_episode_steps)
        self.single_observation_space, self.single_action_space = _spaces(self._batch)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.metadata = {**self.metadata,
                         "render_fps": int(round(1.0 / self.settings.control_dt))}
        self._rngs = [np.random.default_rng() for _ in range(self.num_envs)]
        self._noise_rng = np.random.default_rng()
        self._needs_reset = np.zeros(self.num_envs, dtype=bool)
        self._shape = (self.num_envs, self._batch.action_dim)
        self._renderers: dict = {}

    @property
    def pitch_frequency(self) -> float:
        """w1 (rad/s): the pitch natural frequency of the nominal floater."""
        return self._batch.w1

    def _member_options(self, options) -> tuple[list, np.ndarray]:
        n = self.num_envs
        if options is None:
            return [self._batch.options(None)] * n, np.ones(n, bool)
        if isinstance(options, (list, tuple)):
            if len(options) != n:
                raise ValueError(f"options must be one dict or a list of num_envs = {n} "
                                 f"dicts, got a list of {len(options)}")
            return [self._batch.options(o, f"options[{i}]") for i, o in enumerate(options)], \
                np.ones(n, bool)
        if not isinstance(options, dict):
            raise ValueError(f"options must be a dict or a list of {n} dicts, got "
                             f"{type(options).__name__}")
        options = dict(options)
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = np.ones(n, bool)
        else:
            mask = np.asarray(mask)
            if mask.shape != (n,) or mask.dtype != bool:
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({n},), "
                                 f"got {mask!r}")
        return [self._batch.options(options)] * n, mask

    def reset(self, *, seed=None, options=None):
        opts, mask = self._member_options(options)
        if seed is not None:
            seeds = list(seed) if isinstance(seed, (list, tuple, np.ndarray)) else \
                [int(seed) + i for i in range(self.num_envs)]
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed must be an int or {self.num_envs} seeds, got "
                                 f"{len(seeds)}")
            for i in np.flatnonzero(mask):
                self._rngs[i] = np.random.default_rng(seeds[i])
            first = seed if not isinstance(seed, (list, tuple, np.ndarray)) else seeds[0]
            self._noise_rng = np.random.default_rng([int(first), 1])
        b = self._batch
        members = np.flatnonzero(mask)
        b.reset_many(members, [self._rngs[i] for i in members], [opts[i] for i in members])
        obs = b.observe(self._noise_rng)
        b.sensors.prime(np.flatnonzero(mask), obs[mask])
        self._needs_reset[mask] = False
        return obs, {}

    def reset_member(self, i: int, seed: int | None = None, options=None):
        """Start member i's next episode now (for same-step autoreset adapters such as SB3's).

        `seed` re-seeds the member's generator; None continues it. Returns the member's
        first observation and its reset info; the next `step` does not reset it again.
        """
        if seed is not None:
            self._rngs[i] = np.random.default_rng(seed)
        b = self._batch
        b.reset(i, self._rngs[i], b.options(options))
        obs = b.sensors.measure(b.raw_channels()[i:i + 1], b.pretension[i:i + 1],
                                self._noise_rng)
        b.sensors.prime([i], obs)
        self._needs_reset[i] = False
        return obs[0], b.describe(i)

    def describe(self, i: int) -> dict:
        """Member i's episode: its sea (the dict form of `tasks`) and pretension (N)."""
        return self._batch.describe(i)

    def member_metrics(self, i: int) -> dict:
        """Member i's episode_metrics now (plain Python values)."""
        return self._batch.member_metrics(i)

    def measure_all(self) -> np.ndarray:
        """(num_envs, 11) float32: every observation channel (OBSERVATIONS, scaled as the
        default observation) of every member now, without noise or latency, whatever
        channels the env's `observations` select."""
        return self._batch.measure_all()

    def step(self, actions):
        b = self._batch
        a = check_actions(actions, self._shape)
        rewards, terms, terminated, truncated = b.step(a)
        done = terminated | truncated
        ended = np.flatnonzero(done & ~self._needs_reset)
        restart = np.flatnonzero(self._needs_reset)
        info = {"reward_terms": {**terms, **{f"_{k}": ~self._needs_reset for k in terms}},
                "_reward_terms": ~self._needs_reset}
        if len(ended):
            info.update(self._ended_info(ended))
        if len(restart):
            b.reset_many(restart, [self._rngs[i] for i in restart],
                         [b.options(None)] * len(restart))
        obs = b.sensors.push(b.observe(self._noise_rng))
        if len(restart):
            b.sensors.prime(restart, obs[restart])
            rewards[restart] = 0.0
            for v in terms.values():
                v[restart] = 0.0
            terminated[restart] = truncated[restart] = False
        self._needs_reset = (terminated | truncated).copy()
        self._needs_reset[restart] = False
        return obs, rewards, terminated, truncated, info

    def _ended_info(self, ended: np.ndarray) -> dict:
        n = self.num_envs
        values = self._batch.metrics(ended)
        mask = np.zeros(n, bool)
        mask[ended] = True
        out = {}
        for key in KEYS:
            v = values[key]
            full = np.full(n, "", dtype=object) if v.dtype == object else np.zeros(n, v.dtype)
            full[ended] = v
            out[key] = full
            out[f"_{key}"] = mask
        return {"episode_metrics": out, "_episode_metrics": mask}

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() needs render_mode='rgb_array' at construction")
            return None
        from tether_env.envs.render import renderer_for, scene_of

        frames = []
        for i in range(min(RENDERED_MEMBERS, self.num_envs)):
            if i not in self._renderers:
                self._renderers[i] = renderer_for(self._batch)
            frames.append(self._renderers[i].draw(scene_of(self._batch, i)))
        return np.concatenate(frames, axis=1)

    def close_extras(self, **kwargs):
        for r in self._renderers.values():
            r.close()
        self._renderers = {}

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_renderers"] = {}
        return state
