"""Residual PPO ("residual RL"): PPO learns a correction to a tuned baseline's command.

The env receives a = clip(b + scale * clip(u, -1, 1), -1, 1): b the baseline's action on the
raw observation, u PPO's action, both in the env's action units ([-1, 1]; damper -1 -> c = 0,
+1 -> c_max), so u = 0 leaves the baseline's own command and PPO starts from the baseline.
With `observe_baseline`, PPO's observation is the env's with b appended (one value per action
dimension, in [-1, 1]). With `observe_subharmonic` it also carries the baseline's own
sub-harmonic estimate (its pitch and pitch rate band-passed around w1, `Baseline.
subharmonic_estimate`) as three values: the phase (y / A, v / A) and log10 A, A = hypot(y, v)
in pitch_scale units (clipped to [-6, 1]). The env's observations are instantaneous, and an
MLP cannot tell from them a sub-harmonic of 0.1 mrad under a wave-frequency pitch of 70 mrad;
the baseline's filters can, so this hands PPO what the baseline knows. With `observe_margins`
a detuning law of the env id (`agents.baselines.Detuning`, averaging over ESTIMATOR_TAU)
runs beside the baseline as an estimator only, and PPO sees what its tongue map says of the sea it
estimates: for each of its OFFSETS candidate strokes, clip(ln(a_c / a_hat), -2, 2) and
clip(ln(a_s / a_hat), -2, 2) (`Detuning.offset_margins`: the Floquet critical amplitude and the
slack amplitude at the line tension that stroke gives, against the estimated wave amplitude;
a stable offset reads 2), then 1 once a wave has been seen, a_hat (cm, clipped to [0, 20])
and log10 of its sub-harmonic envelope E (rad, clipped to [-5, 0]); before a wave is seen
the margins read -2. One observation cannot tell the wave's frequency, which decides on
which side of the tongue a tensioner should go, nor the installation's pretension; the map
at the law's estimates carries both, in the units in which they matter.

`channels` limits the env channels PPO sees (the baseline and the estimator still see all);
`actuators` the actuators its correction drives (PPO's action has one value per actuator
named, the others keep the baseline's command: on `passive`, a damper stays off).
`decision_interval` makes PPO act every k control steps (k = interval / control_dt): its
correction is held in between and the k rewards are summed into one; `correction_lag` (s)
passes the correction through a first-order lag, u_f += (u - u_f) control_dt / lag, u_f = 0
at each episode's start. A tensioner's ram work is positive whenever it pulls against the
tension, so exploration noise drawn at every control step costs several full pull-ins an
episode (`benchmarks/reward_ablation/README.md`, session 17); drawn once per decision and
low-passed it costs little, and PPO's credit assignment spans k times fewer steps.

`ResidualSpec` is what a trained model needs to be run again without the config: the
baseline's registry name, its parameters (tuned gains and the env's observation channels,
control_dt and pitch_scale, so a later `agents/gains.json` does not change it), the scale and
whether b is observed; training saves it in the model's sidecar (`agents.checkpoint`).
`ResidualVecEnv` is the SB3 wrapper training runs; `ResidualPolicy` the same composition at
evaluation, around the model's deterministic actions.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnvWrapper

from tether_env.errors import TetherEnvError

ENV_KEYWORDS = ("observations", "control_dt", "pitch_scale")  # taken from the env settings
PARTS = ("damper", "tensioner")  # a two-law baseline's laws (agents.baselines.Combined)
SUBHARMONIC_FEATURES = 3  # observe_subharmonic's values: y / A, v / A, log10 A
LOG_AMPLITUDE = (-6.0, 1.0)  # the range log10 A is clipped to (A in pitch_scale units)
MARGIN_CLIP = 2.0  # observe_margins: ln(a_c / a_hat), ln(a_s / a_hat) clipped to +-this
WAVE_CM = (0.0, 20.0)  # observe_margins: a_hat (cm) clipped to this
LOG_ENVELOPE = (-5.0, 0.0)  # observe_margins: log10 E (E in rad) clipped to this
ESTIMATOR = "detuning"  # observe_margins: the registry law run beside the baseline
ESTIMATOR_TAU = 5.0  # s: its averaging time (Detuning's default: the tuned law's, 22.7 s on
# both floaters, was chosen for the law's own control and would delay PPO's reading of the sea)


def subharmonic_features(y: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(n, 3) float32: the phase (y / A, v / A; 0 at A = 0) and log10 A (clipped to
    LOG_AMPLITUDE) of a sub-harmonic estimate, y the band-passed pitch (pitch_scale), v its
    rate (pitch_scale w1), A = hypot(y, v)."""
    amp = np.hypot(y, v)
    safe = np.where(amp > 0, amp, 1.0)
    log = np.clip(np.log10(np.maximum(amp, 10.0 ** LOG_AMPLITUDE[0])), *LOG_AMPLITUDE)
    return np.stack([y / safe, v / safe, log], axis=1).astype(np.float32)


def margin_features(law) -> np.ndarray:
    """(n, 2 OFFSETS + 3) float32 of a detuning law after a call (module docstring):
    its offsets' clipped ln(a_c / a_hat), then ln(a_s / a_hat), then seen, a_hat (cm) and
    log10 E."""
    critical, slack, amplitude, envelope = law.offset_margins()  # NaN before a wave
    seen = np.isfinite(amplitude)
    out = []
    for ratio in (critical, slack):
        with np.errstate(divide="ignore", invalid="ignore"):
            m = np.log(ratio)
        out.append(np.clip(np.nan_to_num(m, nan=-MARGIN_CLIP, posinf=MARGIN_CLIP,
                                         neginf=-MARGIN_CLIP), -MARGIN_CLIP, MARGIN_CLIP))
    cm = np.clip(100.0 * np.nan_to_num(amplitude), *WAVE_CM)
    log = np.clip(np.log10(np.maximum(envelope, 10.0 ** LOG_ENVELOPE[0])), *LOG_ENVELOPE)
    return np.concatenate(out + [seen[:, None], cm[:, None], log[:, None]],
                          axis=1).astype(np.float32)


def _margin_bounds(offsets: int) -> tuple[np.ndarray, np.ndarray]:
    low = [-MARGIN_CLIP] * (2 * offsets) + [0.0, WAVE_CM[0], LOG_ENVELOPE[0]]
    high = [MARGIN_CLIP] * (2 * offsets) + [1.0, WAVE_CM[1], LOG_ENVELOPE[1]]
    return np.array(low, np.float32), np.array(high, np.float32)


@dataclass(frozen=True)
class ResidualSpec:
    """The composite's definition (module docstring)."""

    baseline: str  # registry name, "<env_id>/<baseline>"
    params: dict  # the baseline's parameters (JSON values; observations as a list)
    scale: float  # env action units per unit PPO action
    observe_baseline: bool
    observe_subharmonic: bool = False
    estimator: dict | None = None  # observe_margins: the detuning law's parameters
    channels: tuple | None = None  # the env channels PPO sees (None: all)
    decision_steps: int = 1  # control steps per PPO decision
    correction_lag: float = 0.0  # s, the correction's first-order lag (0: none)
    actuators: tuple | None = None  # indices of the env's actions PPO drives (None: all)

    @classmethod
    def for_config(cls, config) -> ResidualSpec | None:
        """The spec of an AgentConfig (None without a residual): its baseline (and
        estimator) as `load_policy` builds them on the config's env settings."""
        from agents.config import env_settings
        from agents.policies import load_policy

        r = config.residual
        if not r.baseline:
            return None
        settings = env_settings(config)
        env = config.env_id.split(':', 1)[-1]
        name = f"{env}/{r.baseline}"
        base = load_policy(name, settings)
        estimator = None
        if r.observe_margins:
            law = load_policy(f"{env}/{ESTIMATOR}", settings, tau=ESTIMATOR_TAU)
            estimator = _plain_params(law, ESTIMATOR)
        steps = max(1, int(round(r.decision_interval / settings.control_dt)))
        drives = tuple(base.controls.index(a) for a in r.actuators) or None
        spec = cls(name, _plain_params(base, r.baseline), float(r.scale),
                   bool(r.observe_baseline), bool(r.observe_subharmonic), estimator,
                   tuple(r.channels) or None, steps, float(r.correction_lag), drives)
        if spec.observe_subharmonic:
            base.reset(1)
            base(np.zeros((1, len(base.observations)), np.float32))
            if base.subharmonic_estimate() is None:
                raise TetherEnvError(f"{config.source or 'config'}: residual."
                                     f"observe_subharmonic needs a baseline that estimates "
                                     f"the sub-harmonic; {name} keeps no such estimate")
        return spec

    @classmethod
    def from_dict(cls, data, where: str) -> ResidualSpec:
        """The spec saved in a sidecar (`where`: its path, for messages)."""
        ok = isinstance(data, dict) and isinstance(data.get("baseline"), str) and \
            isinstance(data.get("params"), dict) and \
            isinstance(data.get("scale"), (int, float)) and \
            not isinstance(data.get("scale"), bool) and \
            isinstance(data.get("observe_baseline"), bool) and \
            isinstance(data.get("observe_subharmonic", False), bool) and \
            isinstance(data.get("estimator") or {}, dict) and \
            all(isinstance(c, str) for c in data.get("channels") or []) and \
            isinstance(data.get("decision_steps", 1), int) and \
            not isinstance(data.get("decision_steps", 1), bool) and \
            data.get("decision_steps", 1) >= 1 and \
            isinstance(data.get("correction_lag", 0.0), (int, float)) and \
            not isinstance(data.get("correction_lag", 0.0), bool) and \
            data.get("correction_lag", 0.0) >= 0 and \
            all(isinstance(a, int) and not isinstance(a, bool) and a >= 0
                for a in data.get("actuators") or [])
        if not ok:
            raise TetherEnvError(f"{where}: 'residual' must be an object with baseline (str), "
                                 f"params (object), scale (number), observe_baseline (bool) "
                                 f"and optionally observe_subharmonic (bool), estimator "
                                 f"(object), channels (strings), decision_steps (integer "
                                 f">= 1), correction_lag (s, >= 0) and actuators (action "
                                 f"indices)")
        if not 0 < data["scale"] <= 2:
            raise TetherEnvError(f"{where}: residual scale must lie in (0, 2], got "
                                 f"{data['scale']!r}")
        channels, drives = data.get("channels"), data.get("actuators")
        return cls(data["baseline"], dict(data["params"]), float(data["scale"]),
                   data["observe_baseline"], data.get("observe_subharmonic", False),
                   data.get("estimator"), tuple(channels) if channels else None,
                   int(data.get("decision_steps", 1)), float(data.get("correction_lag", 0.0)),
                   tuple(drives) if drives else None)

    def to_dict(self) -> dict:
        """The fields; the later options only when set (earlier models keep their
        identities)."""
        out = dataclasses.asdict(self)
        for f in dataclasses.fields(self):
            if f.default is not dataclasses.MISSING and out[f.name] == f.default:
                out.pop(f.name)
        for key in ("channels", "actuators"):
            if key in out:
                out[key] = list(out[key])
        return out

    @property
    def observe_margins(self) -> bool:
        return self.estimator is not None

    @functools.cached_property
    def _columns(self) -> np.ndarray | None:
        """The env columns PPO sees (the channels' indices in the baseline's observations,
        which are the env's); None: all."""
        if self.channels is None:
            return None
        names = list(self.params["observations"])
        return np.array([names.index(c) for c in self.channels])

    def extra_observations(self, action_dim: int) -> int:
        """How many values PPO's observation has beyond the env channels it sees."""
        from agents.baselines import OFFSETS

        return action_dim * self.observe_baseline + SUBHARMONIC_FEATURES * \
            self.observe_subharmonic + (2 * OFFSETS + 3) * self.observe_margins

    def observed(self, width: int, action_dim: int) -> int:
        """How many values PPO's observation has on an env of `width` channels."""
        seen = width if self.channels is None else len(self.channels)
        return seen + self.extra_observations(action_dim)

    def observation_space(self, space: spaces.Box, action_dim: int) -> spaces.Box:
        """PPO's observation space around the env's `space`."""
        from agents.baselines import OFFSETS

        keep = slice(None) if self._columns is None else self._columns
        low, high = [space.low[keep]], [space.high[keep]]
        if self.observe_baseline:
            low.append(-np.ones(action_dim, np.float32))
            high.append(np.ones(action_dim, np.float32))
        if self.observe_subharmonic:
            low.append(np.array([-1.0, -1.0, LOG_AMPLITUDE[0]], np.float32))
            high.append(np.array([1.0, 1.0, LOG_AMPLITUDE[1]], np.float32))
        if self.observe_margins:
            lo, hi = _margin_bounds(OFFSETS)
            low.append(lo)
            high.append(hi)
        return spaces.Box(np.concatenate(low), np.concatenate(high), dtype=np.float32)

    def observe(self, laws, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(b, PPO's observation) of env observations (n, d): the laws (`Laws`) step once,
        and PPO sees obs (its `channels`), then b (n, k), then the sub-harmonic estimate the
        baseline holds after giving b, then the estimator's margins, as each option asks."""
        base = laws.baseline(obs)
        parts = [obs if self._columns is None else obs[:, self._columns]]
        if self.observe_baseline:
            parts.append(base)
        if self.observe_subharmonic:
            parts.append(subharmonic_features(*laws.baseline.subharmonic_estimate()))
        if self.observe_margins:
            laws.estimator(obs)
            parts.append(margin_features(laws.estimator))
        if len(parts) == 1:
            return base, parts[0]
        return base, np.concatenate(parts, axis=1).astype(np.float32)

    def build_laws(self) -> Laws:
        """Fresh baseline and estimator (None without observe_margins)."""
        estimator = None
        if self.observe_margins:
            env_id = self.baseline.split("/", 1)[0]
            estimator = _build_law(f"{env_id}/{ESTIMATOR}", self.estimator)
        return Laws(self.build_baseline(), estimator)

    def build_baseline(self):
        """A fresh baseline with the saved parameters (a two-law baseline: each law with
        its own)."""
        from agents import baselines as B

        try:
            parts = {k: v for k, v in self.params.items() if k in PARTS}
            if not parts:
                return _build_law(self.baseline, self.params)
            env_id, _ = self.baseline.split("/", 1)
            laws = {k: _build_law(f"{env_id}/{v['law']}",
                                  {n: x for n, x in v.items() if n != "law"})
                    for k, v in parts.items()}
            own = {k: v for k, v in self.params.items() if k not in PARTS}
            own["observations"] = tuple(own["observations"])
            return B.Combined(env_id=env_id, **laws, **own)
        except (ValueError, KeyError, TypeError) as exc:
            raise TetherEnvError(f"residual baseline {self.baseline}: {exc}") from None

    def correction_dim(self, action_dim: int) -> int:
        """PPO's action size on an env of `action_dim` actions."""
        return action_dim if self.actuators is None else len(self.actuators)

    def compose(self, base: np.ndarray, correction: np.ndarray) -> np.ndarray:
        """The env's action: clip(b + scale * clip(u, -1, 1), -1, 1), float32 (u zero on
        the actions PPO does not drive)."""
        b = np.asarray(base, np.float64)
        u = np.clip(np.asarray(correction, np.float64), -1.0, 1.0)
        if self.actuators is not None:
            full = np.zeros(b.shape)
            full[..., list(self.actuators)] = u
            u = full
        return np.clip(b + self.scale * u, -1.0, 1.0).astype(np.float32)

    def lag_step(self, state: np.ndarray, correction: np.ndarray) -> np.ndarray:
        """The lagged correction after one control step toward clip(`correction`, -1, 1)
        (module docstring; `state` (n, k) updated in place and returned); the correction
        itself without a lag."""
        u = np.clip(np.asarray(correction, np.float64), -1.0, 1.0)
        if self.correction_lag <= 0:
            state[:] = u
        else:
            state += min(1.0, self.params["control_dt"] / self.correction_lag) * (u - state)
        return state


@dataclass
class Laws:
    """The laws a residual runs on the env's observations: the baseline (its action is b)
    and, with observe_margins, the detuning law whose estimates PPO sees."""

    baseline: object
    estimator: object | None = None

    def reset(self, n: int) -> None:
        self.baseline.reset(n)
        if self.estimator is not None:
            self.estimator.reset(n)

    def reset_members(self, members) -> None:
        self.baseline.reset_members(members)
        if self.estimator is not None:
            self.estimator.reset_members(members)


def _build_law(name: str, params: dict):
    from agents.policies import load_policy

    return load_policy(name, **{**params, "observations": tuple(params["observations"])})


def _plain_params(base, law: str) -> dict:
    """The JSON parameters of the baseline `base` (registry law `law`): its init fields but
    env_id, observations as a list; a two-law baseline's "damper" and "tensioner" entries
    are each law's own, with its registry name under "law"."""
    from agents import baselines as B
    from agents.policies import COMBINED

    scalar = (bool, int, float, str, type(None))
    params = {f.name: getattr(base, f.name) for f in dataclasses.fields(base)
              if f.init and f.name != "env_id"}
    if isinstance(base, B.Combined) and law in COMBINED:
        for part, name in zip(PARTS, COMBINED[law], strict=True):
            params[part] = {"law": name, **_plain_params(params[part], name)}
    params["observations"] = list(params["observations"])
    bad = [k for k, v in params.items() if k not in ("observations", *PARTS) and
           not isinstance(v, scalar)]
    bad += [k for k in PARTS if k in params and not isinstance(params[k], dict)]
    if bad:
        raise TetherEnvError(f"residual.baseline {law!r}: its parameters {', '.join(bad)} are "
                             f"not plain values; residual PPO needs a single-law baseline or a "
                             f"damper-tensioner combination")
    return params


class ResidualVecEnv(VecEnvWrapper):
    """The SB3 VecEnv `venv` seen through the residual: actions are PPO's corrections; the
    laws run on the raw observations, reset for all members at `reset()` and for each
    member whose episode ends (the wrapped env resets it in the same step). With
    `observe_baseline`, `observe_subharmonic` or `observe_margins` the observations, terminal
    ones included, carry b or the estimates. With decision_steps k > 1 one step is k control
    steps under the held correction, its reward their sum; a member whose episode ends
    within them reports that step's terminal observation and info, and its new episode
    runs the rest of them from a zero correction (episodes of a multiple of k steps, as the
    config checks, never do this unless they end early)."""

    def __init__(self, venv, spec: ResidualSpec):
        # not `spec`: SB3 VecEnvs have a gymnasium `spec` attribute
        self.residual, self.laws = spec, spec.build_laws()
        self._env_actions = venv.action_space.shape[0]
        space = spec.observation_space(venv.observation_space, self._env_actions)
        m = spec.correction_dim(self._env_actions)
        super().__init__(venv, observation_space=space,
                         action_space=spaces.Box(-1.0, 1.0, (m,), np.float32))
        self._reshaped = spec.extra_observations(self._env_actions) > 0 or \
            spec.channels is not None  # PPO's observation is not the env's
        self._base: np.ndarray | None = None
        self._held = self._lagged = None

    def reset(self) -> np.ndarray:
        obs = self.venv.reset()
        self.laws.reset(self.num_envs)
        k = self.action_space.shape[0]
        self._lagged = np.zeros((self.num_envs, k))
        self._base, seen = self.residual.observe(self.laws, obs)
        return seen

    def step_async(self, actions: np.ndarray) -> None:
        if self._base is None:
            raise RuntimeError("ResidualVecEnv: step_async() before reset()")
        self._held = np.array(actions, np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        total = np.zeros(self.num_envs, np.float32)
        ended = np.zeros(self.num_envs, bool)
        kept: list = [None] * self.num_envs
        for _ in range(self.residual.decision_steps):
            u = self.residual.lag_step(self._lagged, self._held)
            self.venv.step_async(self.residual.compose(self._base, u))
            seen, rewards, dones, infos = self._control_step()
            total += np.where(ended, 0.0, rewards).astype(np.float32)
            for i in np.flatnonzero(dones & ~ended):
                kept[i] = infos[i]
            ended |= dones
            if ended.all():
                break
        infos = [kept[i] if kept[i] is not None else infos[i] for i in range(self.num_envs)]
        return seen, total, ended, infos

    def _control_step(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        done = np.flatnonzero(dones)
        if done.size and self._reshaped:
            # the terminal observations as PPO sees them, from a copy of the laws that
            # continue the old episodes
            ending = np.array(obs)
            for i in done:
                ending[i] = infos[i]["terminal_observation"]
            _, seen = self.residual.observe(copy.deepcopy(self.laws), ending)
            for i in done:
                infos[i]["terminal_observation"] = seen[i]
        if done.size:
            self.laws.reset_members(done)
            self._lagged[done] = 0.0
            self._held[done] = 0.0
        self._base, seen = self.residual.observe(self.laws, obs)
        return seen, rewards, dones, infos


class ResidualPolicy:
    """The composite as a batch policy: the laws on the observations, `correction` (PPO's
    deterministic actions on PPO's observation) scaled on top (`ResidualSpec`); with
    decision_steps k, PPO's correction is asked for at the episode's steps 0, k, 2k, ... and
    held (through the lag) in between, as in training."""

    def __init__(self, spec: ResidualSpec, correction: Callable[[np.ndarray], np.ndarray]):
        self.spec, self.correction = spec, correction
        self.laws = spec.build_laws()
        self._step, self._held, self._lagged = 0, None, None

    def reset(self, n: int = 1) -> None:
        self.laws.reset(n)
        self._step, self._held, self._lagged = 0, None, None

    def __call__(self, obs) -> np.ndarray:
        x = np.asarray(obs, np.float32).reshape(-1, np.shape(obs)[-1])
        base, seen = self.spec.observe(self.laws, x)
        if self._step % self.spec.decision_steps == 0 or self._held is None:
            self._held = np.asarray(self.correction(seen), np.float64).reshape(x.shape[0], -1)
        if self._lagged is None:
            self._lagged = np.zeros_like(self._held)
        self._step += 1
        action = self.spec.compose(base, self.spec.lag_step(self._lagged, self._held))
        return action if np.ndim(obs) == 2 else action[0]
