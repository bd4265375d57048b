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
from tether_env.envs.settings import CONTROLS, EnvSettings
from tether_env.errors import ConfigError, TetherEnvError
from tether_env.files import read_text

BUILTIN_DIR = Path(__file__).resolve().parent / "configs"
ENV_NOT_OVERRIDABLE = ("floater", "control")  # given by the env id
# Upper bounds, generous for real use, checked before anything is allocated.
MAX_INT = 2**63  # any integer in the YAML
MAX_DEPTH = 20  # nesting of the YAML
MAX_SEED = 2**32 - 1  # numpy / torch seeds
MAX_TIMESTEPS = 10**11  # training timesteps (all envs)
MAX_ENVS = 65_536  # training floaters integrated together
MAX_ROLLOUT = 2**22  # n_steps * n_envs: the rollout buffer, about 0.3 GB of floats
MAX_EPOCHS = 1000
MAX_THREADS = 256
MAX_LAYERS = 16
MAX_WIDTH = 4096
LOG_STD_BOUND = 20.0  # |log std| of the Gaussian policy (actions live in [-1, 1])
MAX_EPISODES = 65_536  # benchmark episodes, integrated together
MAX_SERIES = 2**24  # benchmark episodes x control steps (three float64 series each)
MAX_EVALUATIONS = 1000  # validation evaluations per run
MAX_LAG = 60.0  # s: residual.correction_lag
MAX_VALIDATION_CELLS = 4096  # validation seeds (episodes per case)
MAX_PRETENSION = 3.0  # env.pretension_range, fraction of the nominal pretension
COUNTS = {"total_timesteps": (1, MAX_TIMESTEPS), "n_envs": (1, MAX_ENVS), "seed": (0, MAX_SEED),
          "torch_threads": (1, MAX_THREADS), "checkpoint_every": (1, MAX_TIMESTEPS),
          "ppo.n_steps": (2, MAX_ROLLOUT), "ppo.batch_size": (2, MAX_ROLLOUT),
          "ppo.n_epochs": (1, MAX_EPOCHS), "benchmark.episodes": (1, MAX_EPISODES),
          "benchmark.first_seed": (0, MAX_SEED), "validation.evaluations": (0, MAX_EVALUATIONS)}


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
    suite: str = "quick"  # the suite `tether-agents run` benchmarks the trained model on


@dataclass(frozen=True)
class ValidationSettings:
    """The learning curve's fixed validation cells (`agents.validation`): evaluated
    `evaluations` times over the run (and at its end) with the policy of that moment."""

    suite: str = "quick"  # suite whose regular-wave tongue cells of the floater are used
    cases: tuple[str, ...] = ()  # case names of that suite instead (elastic tether)
    seeds: tuple[int, ...] = (7001, 7002)  # reset seeds, disjoint from the suite's
    evaluations: int = 8  # evaluations during training (0: no validation)


@dataclass(frozen=True)
class ResidualSettings:
    """Residual PPO (`agents.residual`): the env gets clip(b + scale * u, -1, 1), b the
    tuned baseline's action, u PPO's; empty `baseline`: plain PPO."""

    baseline: str = ""  # a baseline of the env id (e.g. "skyhook"), "": no residual
    scale: float = 0.5  # env action units per unit PPO action, in (0, 2]
    observe_baseline: bool = False  # PPO also sees b (appended to the observation)
    twin_reward: bool = False  # reward less that of a baseline-driven twin (agents.twin)
    observe_subharmonic: bool = False  # PPO also sees the baseline's sub-harmonic estimate
    twin_log_tau: float = 0.0  # s; > 0: the twin reward's pitch part as a log ratio
    observe_margins: bool = False  # PPO also sees the detuning map's margins (agents.residual)
    channels: tuple[str, ...] = ()  # the env channels PPO sees ((): all of the env's)
    decision_interval: float = 0.0  # s between PPO's decisions (0: every control step)
    correction_lag: float = 0.0  # s, first-order lag on PPO's correction (0: none)
    actuators: tuple[str, ...] = ()  # the actuators PPO drives ((): all; the others: baseline)


@dataclass(frozen=True)
class AgentConfig:
    """One training-and-benchmark job."""

    env_id: str  # registered Gymnasium id, e.g. tether_env:SPMDamper-v1
    total_timesteps: int  # PPO environment steps (all envs together)
    n_envs: int = 16  # floaters integrated together by the batched kernel
    seed: int = 0  # PPO, torch and training-env seed
    torch_threads: int = 1  # torch intra-op threads (1: deterministic on CPU)
    checkpoint_every: int = 100_000  # timesteps between checkpoints
    ppo: PPOSettings = field(default_factory=PPOSettings)
    benchmark: BenchmarkSettings = field(default_factory=BenchmarkSettings)
    validation: ValidationSettings = field(default_factory=ValidationSettings)
    residual: ResidualSettings = field(default_factory=ResidualSettings)
    env: dict = field(default_factory=dict)  # EnvSettings overrides
    source: str = ""  # file the config was loaded from

    @property
    def eval_seeds(self) -> list[int]:
        b = self.benchmark
        return [b.first_seed + k for k in range(b.episodes)]

    def to_dict(self) -> dict:
        """The fields as a dict; `residual` only when set (plain PPO runs keep the hashes
        they had before residual PPO existed)."""
        out = dataclasses.asdict(self)
        if not self.residual.baseline:
            out.pop("residual")
        else:  # configs from before these options keep their hashes
            for key in ("twin_reward", "observe_subharmonic", "twin_log_tau",
                        "observe_margins", "channels", "decision_interval", "correction_lag",
                        "actuators"):
                if not out["residual"][key]:
                    out["residual"].pop(key)
        return out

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
        text = read_text(path, "YAML agent config")
    except TetherEnvError as exc:
        raise ConfigError(str(exc)) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{source}: not valid YAML ({str(exc).splitlines()[0]})") from None
    except RecursionError:
        raise ConfigError(f"{source}: YAML nested too deeply") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the file must hold a mapping of agent config keys")
    _check_numbers(data, "", source)
    _check_counts(data, source)
    data = dict(data)
    data.pop("source", None)
    env = _env_overrides(data.pop("env", None) or {}, source)
    cfg = build(AgentConfig, data, "", source)
    cfg = dataclasses.replace(cfg, env=env, source=source)
    validate(cfg)
    return cfg


def _check_numbers(data: Any, where: str, source: str, depth: int = 0) -> None:
    """Integers beyond +-2^63 and nesting deeper than MAX_DEPTH are rejected up front (no
    field of an agent config needs either; a float conversion of such an int overflows)."""
    if depth > MAX_DEPTH:
        raise ConfigError(f"{source}: '{where}' is nested deeper than {MAX_DEPTH} levels")
    items = data.items() if isinstance(data, dict) else \
        enumerate(data) if isinstance(data, list) else ()
    for key, value in items:
        path = f"{where}[{key}]" if isinstance(data, list) else \
            f"{where}.{key}" if where else str(key)
        if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_INT:
            raise ConfigError(f"{source}: '{path}' = {_short(value)} is out of range "
                              f"(integers up to 2^63)")
        _check_numbers(value, path, source, depth + 1)


def _short(value: int) -> str:
    text = str(value)
    return text if len(text) <= 24 else f"{text[:10]}...({len(text)} digits)"


def _env_overrides(data: Any, source: str) -> dict:
    """EnvSettings overrides (only the keys given), checked by EnvSettings itself."""
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: 'env' must be a mapping of EnvSettings fields")
    for key in ENV_NOT_OVERRIDABLE:
        if key in data:
            raise ConfigError(f"{source}: 'env.{key}' cannot be set here (the env id gives "
                              f"floater and control)")
    fields = [f.name for f in dataclasses.fields(EnvSettings)]
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ConfigError(f"{source}: unknown key 'env.{unknown[0]}' (allowed here: "
                          f"{', '.join(f for f in fields if f not in ENV_NOT_OVERRIDABLE)})")
    try:
        built = EnvSettings().replace(**data)
    except ConfigError as exc:
        raise ConfigError(f"{source}: env.{exc}") from None
    out = {key: getattr(built, key) for key in data}
    if "pretension_range" in out and out["pretension_range"][1] > MAX_PRETENSION:
        raise ConfigError(f"{source}: 'env.pretension_range' must be [low, high] with "
                          f"high <= {MAX_PRETENSION:g} (fractions of the nominal "
                          f"pretension), got {list(out['pretension_range'])}")
    return out


def _require(ok: bool, source: str, key: str, message: str) -> None:
    if not ok:
        raise ConfigError(f"{source}: '{key}' {message}")


def _within(value, lo, hi, source: str, key: str, lo_open: bool = False) -> None:
    """`value` in [lo, hi] (or (lo, hi] with lo_open), else a ConfigError stating the range."""
    ok = (value > lo if lo_open else value >= lo) and value <= hi
    _require(ok, source, key, f"must lie in {'(' if lo_open else '['}{_num(lo)}, {_num(hi)}], "
                              f"got {value!r}")


def _num(x) -> str:
    return str(x) if isinstance(x, int) else f"{x:g}"


def _check_counts(data: dict, source: str) -> None:
    """Counts given as non-integers (`n_envs: 1e9`): a message that states the allowed range."""
    for dotted, (lo, hi) in COUNTS.items():
        node = data
        for part in dotted.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, float) or isinstance(node, bool):
            raise ConfigError(f"{source}: '{dotted}' must be an integer in [{lo}, {hi}], got "
                              f"{node!r}")


def validate(cfg: AgentConfig) -> None:
    """Value checks beyond types: counts and sizes with upper bounds (checked before anything
    is allocated), rates, the env id and the episode length."""
    s, p, b = cfg.source or "config", cfg.ppo, cfg.benchmark
    _within(cfg.total_timesteps, 1, MAX_TIMESTEPS, s, "total_timesteps")
    _within(cfg.n_envs, 1, MAX_ENVS, s, "n_envs")
    _within(cfg.seed, 0, MAX_SEED, s, "seed")
    _within(cfg.torch_threads, 1, MAX_THREADS, s, "torch_threads")
    _within(cfg.checkpoint_every, 1, MAX_TIMESTEPS, s, "checkpoint_every")
    _within(p.n_steps, 2, MAX_ROLLOUT, s, "ppo.n_steps")
    _require(p.n_steps * cfg.n_envs <= MAX_ROLLOUT, s, "ppo.n_steps",
             f"times n_envs ({p.n_steps} * {cfg.n_envs}) must be at most {MAX_ROLLOUT} "
             f"steps per rollout")
    _require(p.batch_size >= 2, s, "ppo.batch_size", f"must be at least 2, got {p.batch_size}")
    _require((p.n_steps * cfg.n_envs) % p.batch_size == 0, s, "ppo.batch_size",
             f"must divide n_steps * n_envs = {p.n_steps * cfg.n_envs}, got {p.batch_size}")
    _within(p.n_epochs, 1, MAX_EPOCHS, s, "ppo.n_epochs")
    _within(p.learning_rate, 0, 1, s, "ppo.learning_rate", lo_open=True)
    _within(p.gamma, 0, 1, s, "ppo.gamma", lo_open=True)
    _within(p.gae_lambda, 0, 1, s, "ppo.gae_lambda")
    _within(p.clip_range, 0, 10, s, "ppo.clip_range", lo_open=True)
    _within(p.ent_coef, 0, 100, s, "ppo.ent_coef")
    _within(p.vf_coef, 0, 100, s, "ppo.vf_coef")
    _within(p.max_grad_norm, 0, 1e6, s, "ppo.max_grad_norm", lo_open=True)
    _within(p.log_std_init, -LOG_STD_BOUND, LOG_STD_BOUND, s, "ppo.log_std_init")
    _within(len(p.net_arch), 1, MAX_LAYERS, s, "ppo.net_arch (number of layers)")
    for k, width in enumerate(p.net_arch):
        _within(width, 1, MAX_WIDTH, s, f"ppo.net_arch[{k}]")
    _within(b.episodes, 1, MAX_EPISODES, s, "benchmark.episodes")
    _require(-1 <= b.representative < b.episodes, s, "benchmark.representative",
             f"must index one of the {b.episodes} episodes, or be -1 (automatic), got "
             f"{b.representative}")
    _within(b.band, 0, 0.5, s, "benchmark.band", lo_open=True)
    _within(b.first_seed, 0, MAX_SEED + 1 - b.episodes, s, "benchmark.first_seed")
    v = cfg.validation
    _within(v.evaluations, 0, MAX_EVALUATIONS, s, "validation.evaluations")
    _within(len(v.seeds), 1 if v.evaluations else 0, MAX_VALIDATION_CELLS, s,
            "validation.seeds (number of seeds)")
    for k, seed in enumerate(v.seeds):
        _within(seed, 0, MAX_SEED, s, f"validation.seeds[{k}]")
    env_spec(cfg)
    _check_residual(cfg)
    _check_episode_length(cfg)


def _check_residual(cfg: AgentConfig) -> None:
    """The residual's baseline is one of the env id's (passive too: then u = 0 is every
    actuator off and the residual is plain PPO about that point); its scale in (0, 2];
    a twin reward needs that baseline (it steers the twin), as does observing its
    sub-harmonic estimate."""
    r, s = cfg.residual, cfg.source or "config"
    _require(r.twin_log_tau == 0 or r.twin_reward, s, "residual.twin_log_tau",
             "needs residual.twin_reward: it is a form of the twin's reward")
    _require(r.twin_log_tau >= 0, s, "residual.twin_log_tau", f"must be >= 0 s, got "
             f"{r.twin_log_tau!r}")
    if not r.baseline:
        _require(not r.twin_reward, s, "residual.twin_reward",
                 "needs residual.baseline: the baseline steers the twin")
        _require(not r.observe_subharmonic, s, "residual.observe_subharmonic",
                 "needs residual.baseline: the estimate is the baseline's")
        for key in ("observe_margins", "channels", "decision_interval", "correction_lag",
                    "actuators"):
            _require(not getattr(r, key), s, f"residual.{key}",
                     "needs residual.baseline (it is an option of residual PPO)")
        return
    from agents.policies import registry

    key = cfg.env_id.split(":", 1)[-1]
    names = [n.split("/", 1)[1] for n in registry() if n.startswith(key + "/")]
    _require(r.baseline in names, s, "residual.baseline",
             f"must be a baseline of {key} ({', '.join(names)}), got {r.baseline!r}")
    _within(r.scale, 0, 2, s, "residual.scale", lo_open=True)
    _check_decisions(cfg)
    _check_margins(cfg, key, names)


def _check_decisions(cfg: AgentConfig) -> None:
    """decision_interval: 0 or a whole number of control steps that divides the episode;
    correction_lag in [0, MAX_LAG] s; channels: distinct channels the env observes."""
    r, s, settings = cfg.residual, cfg.source or "config", env_settings(cfg)
    dt = settings.control_dt
    _within(r.decision_interval, 0, settings.episode_duration, s, "residual.decision_interval")
    if r.decision_interval:
        k = r.decision_interval / dt
        steps = settings.episode_duration / dt
        _require(abs(k - round(k)) < 1e-6 and round(k) >= 1, s, "residual.decision_interval",
                 f"must be a whole number of control steps ({dt:g} s), got "
                 f"{r.decision_interval:g} s")
        _require(abs(steps / round(k) - round(steps / round(k))) < 1e-6, s,
                 "residual.decision_interval", f"must divide env.episode_duration "
                 f"({settings.episode_duration:g} s) so that decisions fall at the same "
                 f"steps of every episode, got {r.decision_interval:g} s")
    _within(r.correction_lag, 0, MAX_LAG, s, "residual.correction_lag")
    seen = list(settings.channels)
    bad = [c for c in r.channels if c not in seen]
    _require(not bad, s, "residual.channels", f"must be channels the env observes "
             f"({', '.join(seen)}), got {bad[0] if bad else ''!r}")
    _require(len(set(r.channels)) == len(r.channels), s, "residual.channels",
             "must not repeat a channel")
    controls = CONTROLS[settings.control]
    bad = [a for a in r.actuators if a not in controls]
    _require(not bad, s, "residual.actuators", f"must be actuators of the env id "
             f"({', '.join(controls)}), got {bad[0] if bad else ''!r}")
    _require(len(set(r.actuators)) == len(r.actuators), s, "residual.actuators",
             "must not repeat an actuator")


def _check_margins(cfg: AgentConfig, key: str, names: list[str]) -> None:
    """observe_margins needs the env id's detuning law and the channels it estimates from."""
    from agents.residual import ESTIMATOR

    r, s = cfg.residual, cfg.source or "config"
    if not r.observe_margins:
        return
    _require(ESTIMATOR in names, s, "residual.observe_margins",
             f"needs a tensioner env id (the {ESTIMATOR} law's map); {key} has none")
    from agents.policies import load_policy

    need = load_policy(f"{key}/{ESTIMATOR}").needs()
    missing = [c for c in need if c not in env_settings(cfg).channels]
    _require(not missing, s, "residual.observe_margins",
             f"needs the env to observe {', '.join(need)} (the {ESTIMATOR} law's "
             f"estimates); env.observations lacks {', '.join(missing)}")


def _check_episode_length(cfg: AgentConfig) -> None:
    """Control steps per episode: at least 1, and the benchmark's series (episodes x steps)
    within MAX_SERIES values."""
    s, settings = cfg.source or "config", env_settings(cfg)
    ratio = settings.episode_duration / settings.control_dt
    _require(1 <= ratio <= MAX_SERIES, s, "env.episode_duration",
             f"/ env.control_dt must give 1 to {MAX_SERIES} control steps, got "
             f"{settings.episode_duration:g} s / {settings.control_dt:g} s")
    cells = cfg.benchmark.episodes * int(round(ratio))
    _require(cells <= MAX_SERIES, s, "benchmark.episodes",
             f"times the control steps per episode ({cfg.benchmark.episodes} * "
             f"{int(round(ratio))}) must be at most {MAX_SERIES} recorded steps")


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
