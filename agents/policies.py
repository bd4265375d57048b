"""The policy registry: `load_policy(NAME)` and the list `tether-agents policies` prints.

NAME is "<env_id>/<baseline>" (e.g. "SPMDamper-v1/skyhook"; a "tether_env:" prefix on the id
is accepted) for a built-in baseline (`agents.baselines`), "<env_id>/ppo" for the trained
policy shipped with the package (`agents/shipped/<env_id>/`: model, statistics, sidecar, the
config that trained it and `shipped.json`, its command, revision and results), or a path to
a saved SB3 PPO model `.zip` (loaded with its same-step statistics beside it,
`agents.ppo_policy`; loading runs pickle: trusted files only; a residual model,
`agents.residual`, runs as the tuned baseline plus its scaled correction, as trained). The
directory is `shipped/`, not `policies/`, which would shadow this module. Every env id has
`passive` and at least two baselines besides it: the damper ids constant, constant_half,
skyhook, pitch_scheduled; the tensioner ids detuning, tension_regulation, anti_pumping; the
both-actuator ids all of those (each leaving the other actuator passive) and the
combinations skyhook_detuning and skyhook_anti_pumping. The tunable baselines take their
gains from `agents/gains.json` (written by `tether-agents tune --out`, `agents.tuning`);
constant and constant_half are fixed references.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path

from agents import baselines as B
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import CONTROLS, OBSERVATIONS
from tether_env.errors import TetherEnvError

DAMPER = {  # name -> (class, fixed parameters, description); tuned gains from gains.json
    "constant": (B.ConstantDamper, {"fraction": 1.0}, "damper held at c_max"),
    "constant_half": (B.ConstantDamper, {"fraction": 0.5}, "damper held at c_max / 2"),
    "skyhook": (B.SkyhookDamper, {}, "on-off skyhook damper: on while the hinge moment "
                "opposes the sub-harmonic pitch rate beyond a deadband (tuned)"),
    "pitch_scheduled": (B.PitchScheduledDamper, {}, "damper scheduled on the sub-harmonic "
                        "pitch amplitude, with a deadband (tuned)"),
}
TENSIONER = {
    "detuning": (B.Detuning, {}, "stroke offset out of the Floquet tongue of the estimated "
                 "wave frequency and installation pretension (tuned)"),
    "tension_regulation": (B.TensionRegulation, {}, "stroke against the measured dynamic "
                           "tension, within the ram's stroke and rate limits (tuned)"),
    "anti_pumping": (B.AntiPumping, {}, "stroke -s_max clip(gain theta theta'), sub-harmonic "
                     "band, phase lead: stiffness modulation against the pitch (tuned)"),
}
COMBINED = {  # both-actuator ids: (damper baseline, tensioner baseline)
    "skyhook_detuning": ("skyhook", "detuning"),
    "skyhook_anti_pumping": ("skyhook", "anti_pumping"),
}
PASSIVE = (B.Passive, {}, "every actuator passive (damper off, stroke 0)")


GAINS = Path(__file__).with_name("gains.json")  # the tuned gains (agents.tuning)
SHIPPED = Path(__file__).with_name("shipped")  # the shipped trained policies, one dir per id
SHIPPED_INFO = "shipped.json"  # beside each shipped model: how it was made, its results
TRAINED = "ppo"  # a shipped policy's name on its id: "<env_id>/ppo"


@lru_cache(maxsize=1)
def shipped_gains() -> dict:
    """{"<env_id>/<baseline>": {"params": {...}, ...}} of `agents/gains.json` ({} if absent)."""
    if not GAINS.is_file():
        return {}
    return json.loads(GAINS.read_text())


def tuned_params(env_id: str, name: str) -> dict:
    """The shipped tuned parameters of baseline `name` on `env_id` ({} if not tuned)."""
    return dict(shipped_gains().get(f"{env_id}/{name}", {}).get("params", {}))


def _build(entry: tuple, env_id: str, env: dict, name: str):
    """One baseline `name` of `entry` for `env_id`: its fixed parameters, then its tuned
    gains, then the env keywords its class has."""
    cls, params, _ = entry
    fields = {f.name for f in dataclasses.fields(cls) if f.init}
    return cls(env_id=env_id, **{**params, **tuned_params(env_id, name)},
               **{k: v for k, v in env.items() if k in fields})


def _combined(damper: str, tensioner: str) -> tuple[Callable, str]:
    """(factory(env_id, env keywords), description) of a damper and a tensioner law, each
    with its own tuned gains on the id."""
    def make(env_id: str, env: dict):
        return B.Combined(env_id=env_id, damper=_build(DAMPER[damper], env_id, env, damper),
                          tensioner=_build(TENSIONER[tensioner], env_id, env, tensioner),
                          **{k: v for k, v in env.items() if k != "pretension"})
    return make, f"{DAMPER[damper][2]}; and {TENSIONER[tensioner][2]}"


def _entries(control: str) -> dict[str, tuple[Callable, str]]:
    """{baseline name: (factory(env_id, env keywords), description)} for a control mode."""
    single = {"passive": PASSIVE}
    if "damper" in CONTROLS[control]:
        single.update(DAMPER)
    if "tensioner" in CONTROLS[control]:
        single.update(TENSIONER)
    out = {name: (lambda env_id, env, e=entry, n=name: _build(e, env_id, env, n), entry[2])
           for name, entry in single.items()}
    if control == "damper_tensioner":
        out.update({name: _combined(*parts) for name, parts in COMBINED.items()})
    return out


def registry() -> dict[str, tuple[str, Callable, str]]:
    """{name: (env_id, factory(env_id, env keywords), description)} of every baseline."""
    return {f"{env_id}/{name}": (env_id, factory, text)
            for env_id, (_, control) in ENVS.items()
            for name, (factory, text) in _entries(control).items()}


def shipped() -> dict[str, tuple[str, Path, dict]]:
    """{"<env_id>/ppo": (env_id, model path, its shipped.json)} of the shipped trained
    policies (the ids with `agents/shipped/<env_id>/model.zip` and its shipped.json)."""
    out = {}
    for env_id in ENVS:
        folder = SHIPPED / env_id
        if (folder / "model.zip").is_file() and (folder / SHIPPED_INFO).is_file():
            info = json.loads((folder / SHIPPED_INFO).read_text())
            out[f"{env_id}/{TRAINED}"] = (env_id, folder / "model.zip", info)
    return out


def policy_list() -> list[dict]:
    """[{"name", "kind": "baseline" | "trained", "env_id", "description"}] of every built-in
    policy: the baselines, then the shipped trained policies."""
    rows = [{"name": name, "kind": "baseline", "env_id": env_id, "description": text}
            for name, (env_id, _, text) in registry().items()]
    return rows + [{"name": name, "kind": "trained", "env_id": env_id,
                    "description": info["description"]}
                   for name, (env_id, _, info) in shipped().items()]


def load_policy(name: str, env=None, **params):
    """The policy called `name` ("<env_id>/<baseline>", "<env_id>/ppo" or a saved model's
    path).

    `params`: a baseline's parameters (its dataclass fields, e.g. `gain=2.0`) in place of
    its defaults; ValueError naming an unknown one (a trained policy takes none).

    `env` (optional): the env (or its EnvSettings) the baseline will run on; the baseline
    then reads that env's observation channels, control_dt and pitch_scale, and a fixed
    `pretension` (N) for the laws that use the installation's. ValueError for an unknown
    name (listing the valid ones) or an env of another id.
    """
    if not isinstance(name, (str, Path)):
        raise ValueError(f"policy name must be a string, got {type(name).__name__}")
    text = str(name)
    if text.endswith(".zip") or Path(text).is_file():
        return trained_policy(text)
    key = text.split(":", 1)[1] if text.startswith("tether_env:") else text
    table, trained = registry(), shipped()
    if key in trained:
        env_id, path, info = trained[key]
        if params:
            raise ValueError(f"{text}: a trained policy takes no parameters, got "
                             f"{', '.join(sorted(params))}")
        _env_keywords(env, env_id)  # an env of another id is an error
        return trained_policy(path, info)
    if key not in table:
        raise ValueError(f"unknown policy {text!r}; valid: {', '.join([*table, *trained])}, "
                         f"or a path to a saved model .zip")
    env_id, factory, _ = table[key]
    policy = factory(env_id, _env_keywords(env, env_id))
    return _with_params(policy, params, text) if params else policy


def _with_params(policy, params: dict, name: str):
    """A copy of the baseline `policy` with its `params` fields replaced."""
    fields = {f.name for f in dataclasses.fields(policy) if f.init} \
        if dataclasses.is_dataclass(policy) else set()
    unknown = sorted(set(params) - fields)
    if unknown:
        raise ValueError(f"{name}: unknown parameter(s) {', '.join(unknown)} (parameters: "
                         f"{', '.join(sorted(fields)) or 'none'})")
    return dataclasses.replace(policy, **params)


def _env_keywords(env, env_id: str) -> dict:
    """The keywords a baseline takes from the env (or EnvSettings) it is for."""
    if env is None:
        return {}
    settings = getattr(getattr(env, "unwrapped", env), "settings", env)
    if not dataclasses.is_dataclass(settings) or not hasattr(settings, "channels"):
        raise ValueError(f"env must be a tether_env environment or EnvSettings, got "
                         f"{type(env).__name__}")
    floater, control = ENVS[env_id]
    if (settings.floater, settings.control) != (floater, control):
        raise ValueError(f"the policy is for {env_id} ({floater}, {control}); the env is "
                         f"({settings.floater}, {settings.control})")
    keywords = {"observations": tuple(settings.channels), "control_dt": settings.control_dt,
                "pitch_scale": settings.pitch_scale}
    if settings.pretension is not None:
        keywords["pretension"] = settings.pretension
    return keywords


def trained_policy(path: str | Path, metadata: dict | None = None):
    """A saved SB3 PPO model as a policy (`TrainedPolicy`); `metadata`: a shipped one's
    shipped.json."""
    from agents.ppo_policy import PPOPolicy
    from tether_env.extras import require

    require("stable_baselines3", "train", "loading a trained policy")
    return TrainedPolicy(PPOPolicy.from_path(path), metadata)


def _trained_channels(info: dict | None, model_path) -> tuple[str, ...] | None:
    """The observation channels of a sidecar's training env settings (None: all)."""
    config = (info or {}).get("training_config")
    env = config.get("env") if isinstance(config, dict) else None
    channels = env.get("observations") if isinstance(env, dict) else None
    if channels is None:
        return None
    if not isinstance(channels, list) or not all(isinstance(c, str) for c in channels):
        raise TetherEnvError(f"{model_path}: the sidecar's training_config.env.observations "
                             f"must be a list of channel names, got {channels!r}")
    return None if tuple(channels) == OBSERVATIONS else tuple(channels)


class TrainedPolicy:
    """A PPO model with the policy protocol: `env_id` from its sidecar (None if it has
    none), `observations` (the channels it was trained to see, from its sidecar's training
    env settings; None: all), `reset(n)` (a residual model's baseline; a plain model has no
    memory), and the model's deterministic actions. `metadata`: a shipped policy's
    shipped.json (command, revision, timesteps, results), None for a model loaded by
    path."""

    def __init__(self, model, metadata: dict | None = None):
        from agents import checkpoint

        self.model = model
        self.metadata = metadata
        info = checkpoint.read_sidecar(model.model_path)
        env_id = info["env_id"] if info else None
        self.env_id = env_id.split(":", 1)[1] if env_id and env_id.startswith("tether_env:") \
            else env_id
        self.observations = _trained_channels(info, model.model_path)

    def reset(self, n: int = 1) -> None:
        self.model.reset(n)

    def __call__(self, obs):
        return self.model(obs)

    def identity(self) -> dict:
        return self.model.identity()

    def check_spaces(self, obs_dim: int, action_dim: int) -> None:
        self.model.check_spaces(obs_dim, action_dim)

    def __repr__(self) -> str:
        return f"TrainedPolicy({self.model!r})"
