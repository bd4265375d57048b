"""Agent configuration: environment, PPO hyper-parameters and benchmark episodes, from YAML.

A config names a registered environment id, EnvSettings overrides for it (`env`), the PPO
settings and the fixed benchmark episodes. Unknown keys, wrong types and impossible values
are `ConfigError`s naming the key and the file. Built-in configs live in `agents/configs/`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from tether_env.config.schema import build, resolve_yaml
from tether_env.envs.core import EnvSettings
from tether_env.errors import ConfigError

BUILTIN_DIR = Path(__file__).resolve().parent / "configs"
ENV_NOT_OVERRIDABLE = ("floater", "control", "sea")  # given by the env id / not YAML-able


@dataclass(frozen=True)
class PPOSettings:
    """stable-baselines3 PPO hyper-parameters ("MlpPolicy"); see SB3's PPO documentation."""

    learning_rate: float = 3e-4
    n_steps: int = 256  # steps per env per rollout
    batch_size: int = 512  # minibatch (must divide n_steps * n_envs)
    n_epochs: int = 10
    gamma: float = 0.99  # discount per control step
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    net_arch: tuple[int, ...] = (64, 64)  # hidden layers of the policy and value networks
    log_std_init: float = 0.0  # initial log std of the Gaussian policy
    normalize: bool = True  # VecNormalize observations and rewards during training


@dataclass(frozen=True)
class BenchmarkSettings:
    """The fixed, seeded benchmark episodes shared by every policy."""

    first_seed: int = 1_000_000  # episode k uses reset(seed=first_seed + k)
    episodes: int = 32
    # index of the episode whose time series the report plots; -1: the episode where the
    # first policy (Passive) shows the most sub-harmonic pitch
    representative: int = -1
    band: float = 0.25  # half-width of the sub-harmonic band around w1, fraction of w1


@dataclass(frozen=True)
class AgentConfig:
    """One training-and-benchmark job."""

    env_id: str  # registered Gymnasium id, e.g. tether_env:SPMDamper-v0
    total_timesteps: int  # PPO environment steps (all envs together)
    n_envs: int = 16  # floaters integrated together by the batched kernel
    seed: int = 0  # PPO, torch and training-env seed
    torch_threads: int = 1  # torch intra-op threads (1: deterministic on CPU)
    checkpoint_every: int = 100_000  # timesteps between checkpoints
    ppo: PPOSettings = field(default_factory=PPOSettings)
    benchmark: BenchmarkSettings = field(default_factory=BenchmarkSettings)
    env: dict = field(default_factory=dict)  # EnvSettings overrides
    source: str = ""  # file the config was loaded from

    @property
    def eval_seeds(self) -> list[int]:
        b = self.benchmark
        return [b.first_seed + k for k in range(b.episodes)]

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def with_timesteps(self, total_timesteps: int) -> AgentConfig:
        return dataclasses.replace(self, total_timesteps=int(total_timesteps))

    def with_episodes(self, episodes: int) -> AgentConfig:
        bench = dataclasses.replace(self.benchmark, episodes=int(episodes),
                                    representative=min(self.benchmark.representative,
                                                       int(episodes) - 1))
        return dataclasses.replace(self, benchmark=bench)


def load_config(name_or_path: str | Path) -> AgentConfig:
    """Load and validate an agent config from a built-in name or a YAML path."""
    path = resolve_yaml(str(name_or_path), BUILTIN_DIR, "agent config")
    source = str(path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{source}: not valid YAML ({str(exc).splitlines()[0]})") from None
    except OSError as exc:
        raise ConfigError(f"{source}: cannot read ({exc.strerror})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the file must hold a mapping of agent config keys")
    data = dict(data)
    data.pop("source", None)
    env = _env_overrides(data.pop("env", None) or {}, source)
    cfg = build(AgentConfig, data, "", source)
    cfg = dataclasses.replace(cfg, env=env, source=source)
    validate(cfg)
    return cfg


def _env_overrides(data: Any, source: str) -> dict:
    """Type-checked EnvSettings overrides (only the keys given)."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: 'env' must be a mapping of EnvSettings fields")
    for key in ENV_NOT_OVERRIDABLE:
        if key in data:
            raise ConfigError(f"{source}: 'env.{key}' cannot be set here (the env id gives "
                              f"floater and control; sea states are the env's default)")
    built = build(EnvSettings, data, "env", source)
    out = {key: getattr(built, key) for key in data}
    if "pretension_range" in out:
        lo_hi = out["pretension_range"]
        if len(lo_hi) != 2 or not 0 < lo_hi[0] <= lo_hi[1]:
            raise ConfigError(f"{source}: 'env.pretension_range' must be [low, high] with "
                              f"0 < low <= high, got {list(lo_hi)}")
    for key in ("control_dt", "episode_duration", "pitch_scale"):
        if key in out and not out[key] > 0:
            raise ConfigError(f"{source}: 'env.{key}' must be positive, got {out[key]}")
    for key in ("ramp", "action_cost", "initial_pitch"):
        if key in out and out[key] < 0:
            raise ConfigError(f"{source}: 'env.{key}' must be non-negative, got {out[key]}")
    return out


def _require(ok: bool, source: str, key: str, message: str) -> None:
    if not ok:
        raise ConfigError(f"{source}: '{key}' {message}")


def validate(cfg: AgentConfig) -> None:
    """Value checks beyond types: counts, rates, the env id."""
    s, p, b = cfg.source or "config", cfg.ppo, cfg.benchmark
    _require(cfg.total_timesteps >= 1, s, "total_timesteps", "must be at least 1")
    _require(cfg.n_envs >= 1, s, "n_envs", "must be at least 1")
    _require(cfg.torch_threads >= 1, s, "torch_threads", "must be at least 1")
    _require(cfg.checkpoint_every >= 1, s, "checkpoint_every", "must be at least 1")
    _require(p.n_steps >= 2, s, "ppo.n_steps", "must be at least 2")
    _require(p.batch_size >= 2, s, "ppo.batch_size", "must be at least 2")
    _require((p.n_steps * cfg.n_envs) % p.batch_size == 0, s, "ppo.batch_size",
             f"must divide n_steps * n_envs = {p.n_steps * cfg.n_envs}")
    _require(p.n_epochs >= 1, s, "ppo.n_epochs", "must be at least 1")
    _require(p.learning_rate > 0, s, "ppo.learning_rate", "must be positive")
    _require(0 < p.gamma <= 1, s, "ppo.gamma", "must lie in (0, 1]")
    _require(0 <= p.gae_lambda <= 1, s, "ppo.gae_lambda", "must lie in [0, 1]")
    _require(p.clip_range > 0, s, "ppo.clip_range", "must be positive")
    _require(len(p.net_arch) >= 1 and min(p.net_arch) >= 1, s, "ppo.net_arch",
             "must list at least one positive layer width")
    _require(b.episodes >= 1, s, "benchmark.episodes", "must be at least 1")
    _require(-1 <= b.representative < b.episodes, s, "benchmark.representative",
             f"must index one of the {b.episodes} episodes, or be -1 (automatic)")
    _require(0 < b.band < 0.5, s, "benchmark.band", "must lie in (0, 0.5)")
    _require(b.first_seed >= 0, s, "benchmark.first_seed", "must be non-negative")
    env_spec(cfg)


def env_spec(cfg: AgentConfig):
    """The Gymnasium spec of cfg.env_id (ConfigError if it is not registered)."""
    import gymnasium as gym

    import tether_env  # noqa: F401  (registers the ids)

    name = cfg.env_id.split(":", 1)[1] if cfg.env_id.startswith("tether_env:") else cfg.env_id
    try:
        spec = gym.spec(name)
    except gym.error.Error:
        raise ConfigError(f"{cfg.source or 'config'}: 'env_id' {cfg.env_id!r} is not a "
                          f"registered environment (see `tether-env envs`)") from None
    if not str(spec.vector_entry_point or "").startswith("tether_env."):
        raise ConfigError(f"{cfg.source or 'config'}: 'env_id' {cfg.env_id!r} is not a "
                          f"tether_env environment")
    return spec


def env_settings(cfg: AgentConfig) -> EnvSettings:
    """EnvSettings of the config's env id with its overrides applied."""
    spec = env_spec(cfg)
    return EnvSettings(**{**spec.kwargs, **cfg.env})
