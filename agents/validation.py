"""The validation set of a training run: fixed suite cells scored against the passive floater.

The cells are the regular-wave tongue cells of one suite (default `quick`) for the trained
id's floater (or the cases a config names), each with the config's validation seeds,
which must differ from the suite's own seeds (training draws its episodes from the env's
generator, seeded from the training seed, never from these reset seeds). The passive
floater runs once on every (case, seed): cells where it stays out of the tongue
(`agents.score.in_tongue`) are dropped, the others keep its sub-harmonic pitch as the
reference. A policy is scored on all kept cells in one vector env
(`agents.benchmark.run_episodes`, one reset option dict per episode), exactly as the suite
runner scores its rows: the mean score (lower is better, passive = 1), mean reduction of
the sub-harmonic and mean actuator energy (J). A policy trained on fewer observation channels
is scored on those; passive and the tuned baselines drawn beside it sense every channel.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from agents import score as S
from agents.benchmark import run_episodes
from agents.suite_runner import BAND
from tether_env.envs.registration import ENVS
from tether_env.envs.settings import EnvSettings
from tether_env.errors import TetherEnvError

COLUMNS = ("timesteps", "score", "reduction", "energy")
UNITS = {"timesteps": "control steps (all envs)", "score": "mean score (lower is better, "
         "passive 1)", "reduction": "mean fraction of the passive sub-harmonic removed",
         "energy": "J, mean actuator energy per episode"}


@dataclass(frozen=True)
class Cell:
    case: str
    seed: int
    options: dict
    wave_ratio: float
    passive_subharmonic: float  # rad


class ValidationSet:
    """The kept cells of `suite` for `env_id`, the passive reference and the scorer."""

    def __init__(self, env_id: str, suite_name: str, seeds: tuple[int, ...],
                 cases: tuple[str, ...] = (), observations: tuple[str, ...] | None = None):
        from agents.baselines import plant
        from agents.policies import load_policy
        from agents.suites import load_suite

        key = env_id.split(":", 1)[1] if env_id.startswith("tether_env:") else env_id
        if key not in ENVS:
            raise TetherEnvError(f"validation: unknown env id {env_id!r}")
        self.env_id = key
        floater, control = ENVS[key]
        suite = load_suite(suite_name)
        clash = sorted(set(seeds) & set(suite.seeds))
        if clash:
            raise TetherEnvError(f"validation.seeds {clash} are seeds of the suite "
                                 f"{suite.name}: validation seeds must differ from them")
        chosen = _cases(suite, floater, cases)
        # the trained policy's channels; the baselines and passive sense every channel
        self.full_settings = EnvSettings(floater=floater, control=control, tether="elastic",
                                         episode_duration=suite.episode_duration)
        self.settings = self.full_settings if observations is None else \
            self.full_settings.replace(observations=tuple(observations))
        p = plant(floater)
        self.reference = S.energy_reference(p.c_max, p.w1, suite.episode_duration)
        candidates = [(c, s) for c in chosen for s in seeds]
        passive = load_policy(f"{key}/passive", self.full_settings)
        rows = self._episodes(passive, [(c.name, s, c.options(s)) for c, s in candidates],
                              self.full_settings)
        self.cells = [Cell(c.name, s, c.options(s), c.wave_ratio, r["subharmonic_pitch"])
                      for (c, s), r in zip(candidates, rows, strict=True)
                      if S.in_tongue(r["subharmonic_pitch"], c.wave_ratio)]
        if not self.cells:
            raise TetherEnvError(f"validation: no tongue cell for {key} among "
                                 f"{len(candidates)} cells of the suite {suite.name}")

    @staticmethod
    def _episodes(policy, cells, settings: EnvSettings) -> list[dict]:
        seeds = [s for _, s, _ in cells]
        return run_episodes(policy, settings, seeds, BAND,
                            options=[o for _, _, o in cells])[0]

    def evaluate(self, policy, settings: EnvSettings | None = None) -> dict:
        """{"score", "reduction", "energy"}: means over the kept cells (see COLUMNS) of
        `policy` on `settings` (default: the trained policy's, `self.settings`)."""
        rows = self._episodes(policy, [(c.case, c.seed, c.options) for c in self.cells],
                              settings or self.settings)
        scores, reductions = [], []
        for cell, row in zip(self.cells, rows, strict=True):
            sub = row["subharmonic_pitch"]
            scores.append(S.score(sub, cell.passive_subharmonic, row["actuator_energy"],
                                  self.reference))
            reductions.append(S.subharmonic_reduction(sub, cell.passive_subharmonic,
                                                      cell.wave_ratio))
        return {"score": float(np.mean(scores)), "reduction": float(np.mean(reductions)),
                "energy": float(np.mean([r["actuator_energy"] for r in rows]))}

    def baselines(self) -> dict[str, dict]:
        """{baseline name: evaluate(baseline)} of every tuned baseline of the env id (not
        passive, whose score is 1 by construction)."""
        from agents.policies import load_policy, registry

        names = [n for n, (e, _, _) in registry().items()
                 if e == self.env_id and not n.endswith("/passive")]
        return {n: self.evaluate(load_policy(n, self.full_settings), self.full_settings)
                for n in names}

    def describe(self) -> dict:
        return {"env_id": self.env_id, "cells": [dataclasses.asdict(c) for c in self.cells],
                "episode_duration": self.settings.episode_duration,
                "energy_reference": self.reference}


def _cases(suite, floater: str, names: tuple[str, ...]) -> list:
    """The named cases of `suite`, or its regular-wave grid cells of `floater` (massless
    or elastic tether)."""
    if names:
        known = {c.name: c for c in suite.cases}
        missing = [n for n in names if n not in known]
        if missing:
            raise TetherEnvError(f"validation.cases: {missing[0]!r} is not a case of the "
                                 f"suite {suite.name}")
        out = [known[n] for n in names]
        wrong = [c.name for c in out if c.floater != floater or c.tether != "elastic"]
        if wrong:
            raise TetherEnvError(f"validation.cases: {wrong[0]!r} is not an elastic-tether "
                                 f"case of the {floater} floater")
        return out
    return [c for c in suite.cases if c.floater == floater and c.group == "regular_grid"
            and c.tether == "elastic"]


class LivePolicy:
    """The deterministic actions of a PPO model being trained, on observations normalised
    with the VecNormalize statistics of this moment (`normalizer`, not updated; None:
    unnormalised), computed as `agents.ppo_policy.PPOPolicy` computes them from the saved
    model."""

    def __init__(self, model, normalizer=None):
        self.model, self.normalizer = model, normalizer

    def reset(self, n: int = 1) -> None:
        """No memory."""

    def __call__(self, obs):
        x = np.asarray(obs, np.float32).reshape(-1, np.shape(obs)[-1])
        if self.normalizer is not None:
            x = self.normalizer.normalize_obs(x).astype(np.float32)
        actions, _ = self.model.predict(x, deterministic=True)
        return np.asarray(actions, np.float32)
