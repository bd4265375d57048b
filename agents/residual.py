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
the baseline's filters can, so this hands PPO what the baseline knows.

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


def subharmonic_features(y: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(n, 3) float32: the phase (y / A, v / A; 0 at A = 0) and log10 A (clipped to
    LOG_AMPLITUDE) of a sub-harmonic estimate, y the band-passed pitch (pitch_scale), v its
    rate (pitch_scale w1), A = hypot(y, v)."""
    amp = np.hypot(y, v)
    safe = np.where(amp > 0, amp, 1.0)
    log = np.clip(np.log10(np.maximum(amp, 10.0 ** LOG_AMPLITUDE[0])), *LOG_AMPLITUDE)
    return np.stack([y / safe, v / safe, log], axis=1).astype(np.float32)


@dataclass(frozen=True)
class ResidualSpec:
    """The composite's definition (module docstring)."""

    baseline: str  # registry name, "<env_id>/<baseline>"
    params: dict  # the baseline's parameters (JSON values; observations as a list)
    scale: float  # env action units per unit PPO action
    observe_baseline: bool
    observe_subharmonic: bool = False

    @classmethod
    def for_config(cls, config) -> ResidualSpec | None:
        """The spec of an AgentConfig (None without a residual): its baseline as
        `load_policy` builds it on the config's env settings."""
        from agents.config import env_settings
        from agents.policies import load_policy

        r = config.residual
        if not r.baseline:
            return None
        name = f"{config.env_id.split(':', 1)[-1]}/{r.baseline}"
        base = load_policy(name, env_settings(config))
        spec = cls(name, _plain_params(base, r.baseline), float(r.scale),
                   bool(r.observe_baseline), bool(r.observe_subharmonic))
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
            isinstance(data.get("observe_subharmonic", False), bool)
        if not ok:
            raise TetherEnvError(f"{where}: 'residual' must be an object with baseline (str), "
                                 f"params (object), scale (number), observe_baseline (bool) "
                                 f"and optionally observe_subharmonic (bool)")
        if not 0 < data["scale"] <= 2:
            raise TetherEnvError(f"{where}: residual scale must lie in (0, 2], got "
                                 f"{data['scale']!r}")
        return cls(data["baseline"], dict(data["params"]), float(data["scale"]),
                   data["observe_baseline"], data.get("observe_subharmonic", False))

    def to_dict(self) -> dict:
        """The fields; `observe_subharmonic` only when set (earlier models keep their
        identities)."""
        out = dataclasses.asdict(self)
        if not self.observe_subharmonic:
            out.pop("observe_subharmonic")
        return out

    def extra_observations(self, action_dim: int) -> int:
        """How many values PPO's observation has beyond the env's."""
        return action_dim * self.observe_baseline + SUBHARMONIC_FEATURES * \
            self.observe_subharmonic

    def observation_space(self, space: spaces.Box, action_dim: int) -> spaces.Box:
        """PPO's observation space around the env's `space`."""
        low, high = [space.low], [space.high]
        if self.observe_baseline:
            low.append(-np.ones(action_dim, np.float32))
            high.append(np.ones(action_dim, np.float32))
        if self.observe_subharmonic:
            low.append(np.array([-1.0, -1.0, LOG_AMPLITUDE[0]], np.float32))
            high.append(np.array([1.0, 1.0, LOG_AMPLITUDE[1]], np.float32))
        return spaces.Box(np.concatenate(low), np.concatenate(high), dtype=np.float32)

    def observe(self, baseline, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(b, PPO's observation) of env observations (n, d): `baseline` steps once, and
        PPO sees (n, d [+ k] [+ 3]): obs, then b (n, k), then the sub-harmonic estimate
        `baseline` holds after giving b, as each option asks."""
        base = baseline(obs)
        parts = [obs]
        if self.observe_baseline:
            parts.append(base)
        if self.observe_subharmonic:
            parts.append(subharmonic_features(*baseline.subharmonic_estimate()))
        if len(parts) == 1:
            return base, obs
        return base, np.concatenate(parts, axis=1).astype(np.float32)

    def build_baseline(self):
        """A fresh baseline with the saved parameters (a two-law baseline: each law with
        its own)."""
        from agents import baselines as B
        from agents.policies import load_policy

        def build(name: str, params: dict):
            params = {**params, "observations": tuple(params["observations"])}
            return load_policy(name, **params)

        try:
            parts = {k: v for k, v in self.params.items() if k in PARTS}
            if not parts:
                return build(self.baseline, self.params)
            env_id, _ = self.baseline.split("/", 1)
            laws = {k: build(f"{env_id}/{v['law']}", {n: x for n, x in v.items() if n != "law"})
                    for k, v in parts.items()}
            own = {k: v for k, v in self.params.items() if k not in PARTS}
            own["observations"] = tuple(own["observations"])
            return B.Combined(env_id=env_id, **laws, **own)
        except (ValueError, KeyError, TypeError) as exc:
            raise TetherEnvError(f"residual baseline {self.baseline}: {exc}") from None

    def compose(self, base: np.ndarray, correction: np.ndarray) -> np.ndarray:
        """The env's action: clip(b + scale * clip(u, -1, 1), -1, 1), float32."""
        u = np.clip(np.asarray(correction, np.float64), -1.0, 1.0)
        return np.clip(np.asarray(base, np.float64) + self.scale * u, -1.0,
                       1.0).astype(np.float32)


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
    baseline runs on the raw observations, reset for all members at `reset()` and for each
    member whose episode ends (the wrapped env resets it in the same step). With
    `observe_baseline` or `observe_subharmonic` the observations, terminal ones included,
    carry b or the estimate."""

    def __init__(self, venv, spec: ResidualSpec):
        # not `spec`: SB3 VecEnvs have a gymnasium `spec` attribute
        self.residual, self.baseline = spec, spec.build_baseline()
        space = spec.observation_space(venv.observation_space, venv.action_space.shape[0])
        super().__init__(venv, observation_space=space)
        self._base: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        obs = self.venv.reset()
        self.baseline.reset(self.num_envs)
        self._base, seen = self.residual.observe(self.baseline, obs)
        return seen

    def step_async(self, actions: np.ndarray) -> None:
        if self._base is None:
            raise RuntimeError("ResidualVecEnv: step_async() before reset()")
        self.venv.step_async(self.residual.compose(self._base, actions))

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        done = np.flatnonzero(dones)
        if done.size and self.residual.extra_observations(self.action_space.shape[0]):
            # the terminal observations as PPO sees them, from a copy of the baseline that
            # continues the old episodes
            ending = np.array(obs)
            for i in done:
                ending[i] = infos[i]["terminal_observation"]
            _, seen = self.residual.observe(copy.deepcopy(self.baseline), ending)
            for i in done:
                infos[i]["terminal_observation"] = seen[i]
        if done.size:
            self.baseline.reset_members(done)
        self._base, seen = self.residual.observe(self.baseline, obs)
        return seen, rewards, dones, infos


class ResidualPolicy:
    """The composite as a batch policy: the baseline on the observations, `correction`
    (PPO's deterministic actions on PPO's observation) scaled on top (`ResidualSpec`)."""

    def __init__(self, spec: ResidualSpec, correction: Callable[[np.ndarray], np.ndarray]):
        self.spec, self.correction = spec, correction
        self.baseline = spec.build_baseline()

    def reset(self, n: int = 1) -> None:
        self.baseline.reset(n)

    def __call__(self, obs) -> np.ndarray:
        x = np.asarray(obs, np.float32).reshape(-1, np.shape(obs)[-1])
        base, seen = self.spec.observe(self.baseline, x)
        action = self.spec.compose(base, self.correction(seen))
        return action if np.ndim(obs) == 2 else action[0]
