"""Results folders in the suite runner's format (benchmark.json, series.json) for the report.

`synthetic_folder` writes a small random one quickly (for the tests); running this file
writes one from real episodes (`agents.benchmark.run_episodes`, SPM, 120-s regular-wave
episodes around 2 w1 and one JONSWAP sea), so the report's figures show real behaviour:

    python tests/suite_fixture.py OUT_DIR
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from agents import score as S

A_C = {"spm": 0.02279}  # m: `tether-env stability spm --omegas 9.64:9.65:0.02` (Floquet)
W1 = {"spm": 4.818}  # rad/s, plant("spm").w1
C_MAX = {"spm": 0.01}  # N m s/rad
ROW_KEYS = ("policy", "case", "seed", "env_id", "in_tongue", "subharmonic_reduction",
            "harmonic_change", "actuator_energy", "max_tension", "min_tension", "slack_time",
            "score", "subharmonic_pitch", "passive_subharmonic_pitch", "harmonic_pitch",
            "rms_pitch", "max_abs_pitch", "termination", "return", "energy_reference", "sweep")


def grid_cases(floater: str = "spm", omega_ratios=(1.9, 2.0, 2.1),
               amplitude_ratios=(0.8, 1.3, 1.8)) -> list[dict]:
    """Regular-grid cases at w = ratio w1, a = ratio a_c."""
    return [{"name": f"{floater}_grid_w{wr:g}_a{ar:g}", "floater": floater, "tether": "elastic",
             "group": "regular_grid",
             "sea": {"kind": "regular", "omega": wr * W1[floater],
                     "amplitude": ar * A_C[floater]},
             "pretension_fraction": 1.0, "initial_pitch": 0.01, "omega_ratio": wr,
             "amplitude_ratio": ar, "critical_amplitude": A_C[floater]}
            for wr in omega_ratios for ar in amplitude_ratios]


def other_cases(floater: str = "spm") -> list[dict]:
    """A JONSWAP case and a pretension-error case (no grid ratios)."""
    w1 = W1[floater]
    return [{"name": f"{floater}_jonswap_narrow", "floater": floater, "tether": "elastic",
             "group": "jonswap", "sea": {"kind": "jonswap", "hs": 0.045,
                                         "tp": 2 * np.pi / (2 * w1), "gamma": 7.0},
             "pretension_fraction": 1.0, "initial_pitch": 0.01, "omega_ratio": None,
             "amplitude_ratio": None, "critical_amplitude": None},
            {"name": f"{floater}_pretension_0.85", "floater": floater, "tether": "elastic",
             "group": "pretension", "sea": {"kind": "regular", "omega": 2 * w1,
                                            "amplitude": 1.5 * A_C[floater]},
             "pretension_fraction": 0.85, "initial_pitch": 0.01, "omega_ratio": None,
             "amplitude_ratio": None, "critical_amplitude": None}]


def make_row(policy: str, env_id: str, case: dict, seed: int, m: dict, passive: dict,
             duration: float, sweep: dict | None = None) -> dict:
    """A result row as the suite runner writes it, from episode metrics `m` and the passive
    episode's metrics of the same case and seed."""
    fl = case["floater"]
    ref = S.energy_reference(C_MAX[fl], W1[fl], duration)
    ps = passive["subharmonic_pitch"]
    row = {"policy": policy, "case": case["name"], "seed": seed, "env_id": env_id,
           "in_tongue": S.in_tongue(ps),
           "subharmonic_reduction": S.subharmonic_reduction(m["subharmonic_pitch"], ps),
           "harmonic_change": m["harmonic_pitch"] / passive["harmonic_pitch"] - 1,
           "score": S.score(m["subharmonic_pitch"], ps, m["actuator_energy"], ref),
           "passive_subharmonic_pitch": ps, "energy_reference": ref, "sweep": sweep}
    row.update({k: m[k] for k in ROW_KEYS if k not in row})
    return row


def write_folder(out: Path, cases: list, policies: list, rows: list, seeds: list,
                 duration: float, series: list | None = None, failed: dict | None = None
                 ) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    payload = {"suite": {"name": "fixture", "description": "report test fixture",
                         "seeds": list(seeds), "episode_duration": duration,
                         "source": "tests/suite_fixture.py"},
               "git_revision": "fixture", "version": "0", "git_dirty": False,
               "score": {"threshold": S.TONGUE_THRESHOLD, "energy_weight": S.ENERGY_WEIGHT,
                         "definition": "agents.score"},
               "cases": cases, "policies": policies, "results": rows, "failed": failed,
               "kept_cells": []}
    (out / "benchmark.json").write_text(json.dumps(payload, allow_nan=False))
    if series is not None:
        (out / "series.json").write_text(json.dumps({"series": series}, allow_nan=False))
    return out


def policy_entry(name: str, env_id: str, sweep: dict | None = None) -> dict:
    return {"name": name, "env_id": env_id, "kind": "baseline", "description": name,
            "sweep": sweep}


def synthetic_folder(out: Path, seeds=(0, 1, 2), series: bool = True, grid: bool = True,
                     failed: bool = False, rng_seed: int = 0) -> Path:
    """A random results folder in the format: two env ids, a sweep, optional series."""
    rng = np.random.default_rng(rng_seed)
    duration = 60.0
    cases = (grid_cases(omega_ratios=(1.9, 2.0), amplitude_ratios=(1.0, 2.0)) if grid else []) \
        + other_cases()
    ids = {"SPMDamper-v1": ["passive", "constant", "pitch_scheduled"],
           "SPMTensioner-v1": ["passive", "detuning"],
           "SPMDamperTensioner-v1": ["passive", "skyhook_detuning"]}
    policies, rows = [], []
    sweep_of = "SPMDamper-v1/pitch_scheduled"
    sweeps = [{"of": sweep_of, "param": "threshold", "value": v} for v in (0.1, 0.5, 2.0)]
    for env_id, names in ids.items():
        entries = [(f"{env_id}/{n}", None) for n in names]
        if env_id == "SPMDamper-v1":
            entries += [(f"{sweep_of}[threshold={s['value']:g}]", s) for s in sweeps]
        for name, sweep in entries:
            policies.append(policy_entry(name, env_id, sweep))
        for case in cases:
            for seed in seeds:
                passive = _random_metrics(rng, 1.0, 0.0)
                for name, sweep in entries:
                    if name.endswith("/passive"):
                        m = passive
                    else:
                        m = _random_metrics(rng, rng.uniform(0.0, 0.5), rng.uniform(0.01, 0.1))
                        m["subharmonic_pitch"] *= passive["subharmonic_pitch"]
                    rows.append(make_row(name, env_id, case, seed, m, passive, duration, sweep))
    fail = None
    if failed:
        fail = {"policy": "SPMTensioner-v1/detuning", "error": "RuntimeError: fixture"}
        rows = [r for r in rows if not (r["policy"] == fail["policy"] and r["seed"] == seeds[-1])]
    kept = None
    if series:
        kept = [_random_series(rng, p["name"], p["env_id"], cases[0]["name"], seeds[0])
                for p in policies if p["sweep"] is None]
    return write_folder(out, cases, policies, rows, list(seeds), duration, kept, fail)


def _random_metrics(rng, sub_scale: float, energy: float) -> dict:
    sub = sub_scale * rng.uniform(0.0, 0.12)
    return {"subharmonic_pitch": sub, "harmonic_pitch": rng.uniform(0.03, 0.1),
            "rms_pitch": rng.uniform(0.02, 0.1), "max_abs_pitch": rng.uniform(0.05, 0.2),
            "actuator_energy": energy, "max_tension": rng.uniform(1.6, 2.4),
            "min_tension": rng.uniform(0.0, 1.2), "slack_time": rng.choice([0.0, 0.5]),
            "termination": rng.choice(["time_limit", "time_limit", "capsize"]),
            "return": -rng.uniform(100, 2000)}


def _random_series(rng, policy, env_id, case, seed, dt=0.05, n=1200) -> dict:
    t = np.arange(1, n + 1) * dt
    pitch = rng.uniform(0.01, 0.1) * np.sin(4.818 * t) + 0.05 * np.sin(9.64 * t)
    return {"policy": policy, "env_id": env_id, "case": case, "seed": seed, "control_dt": dt,
            "time": t.tolist(), "pitch": pitch.tolist(),
            "elevation": (0.03 * np.sin(9.64 * t)).tolist(),
            "damper_command": (0.01 * (rng.uniform(size=n) > 0.5)).tolist(),
            "stroke": (0.004 * np.sin(4.818 * t)).tolist(),
            "tension": (1.4 + 0.2 * np.sin(9.64 * t)).tolist()}


# ----------------------------------------------------------------- real episodes (slow)
REAL = {"SPMDamper-v1": ("passive", "constant", "constant_half", "pitch_scheduled", "skyhook"),
        "SPMTensioner-v1": ("passive", "tension_regulation", "anti_pumping")}
REAL_SWEEPS = [("SPMDamper-v1/pitch_scheduled", "threshold", (0.05, 0.2, 0.5, 1.0, 3.0)),
               ("SPMDamper-v1/constant", "fraction", (0.03, 0.1, 0.3))]


def real_folder(out: Path, seeds=(0, 1), duration: float = 120.0) -> Path:
    """Real episodes of the REAL policies and sweeps on the grid and other cases."""
    from agents.benchmark import run_episodes
    from agents.policies import load_policy
    from tether_env.envs.registration import ENVS
    from tether_env.envs.settings import EnvSettings

    cases = grid_cases() + other_cases()
    seeds = list(seeds)
    options = [{k: c[k] for k in ("sea", "pretension_fraction", "initial_pitch")}
               for c in cases for _ in seeds]
    cell_seeds = [s for _ in cases for s in seeds]
    policies, rows, series = [], [], []
    runs = [(env_id, f"{env_id}/{n}", {}, None) for env_id, names in REAL.items()
            for n in names]
    runs += [(of.split("/")[0], f"{of}[{param}={v:g}]", {param: v},
              {"of": of, "param": param, "value": v})
             for of, param, values in REAL_SWEEPS for v in values]
    passive, rep = None, None
    for env_id, name, params, sweep in runs:
        floater, control = ENVS[env_id]
        settings = EnvSettings(floater=floater, control=control, episode_duration=duration)
        policy = load_policy(name.split("[")[0], env=settings, **params)
        print(f"fixture: {name}", file=sys.stderr)
        episodes, _ = run_episodes(policy, settings, cell_seeds, 0.25, options=options)
        if passive is None:
            passive = episodes
            tongue = [i for i, e in enumerate(episodes) if cases[i // len(seeds)]["group"]
                      == "regular_grid"]
            rep = max(tongue, key=lambda i: episodes[i]["subharmonic_pitch"])
        policies.append(policy_entry(name, env_id, sweep))
        for i, m in enumerate(episodes):
            rows.append(make_row(name, env_id, cases[i // len(seeds)], cell_seeds[i], m,
                                 passive[i], duration, sweep))
        if sweep is None:
            series.append(_record(policy, settings, options[rep], cell_seeds[rep], name,
                                  env_id, cases[rep // len(seeds)]["name"]))
    return write_folder(out, cases, policies, rows, seeds, duration, series)


def _record(policy, settings, options, seed, name, env_id, case) -> dict:
    """One episode's series at the control rate, from the (scaled) observations."""
    from tether_env.config.floater import load_floater
    from tether_env.envs.floater_env import TetheredFloaterVectorEnv
    from tether_env.envs.settings import CONTROLS, OBSERVATIONS

    cfg = load_floater(settings.floater)
    r_wl = float(np.sqrt(cfg.waterplane_area / np.pi))
    venv = TetheredFloaterVectorEnv(1, settings=settings)
    obs, _ = venv.reset(seed=[seed], options=[options])
    t0 = venv.describe(0)["pretension"]
    policy.reset(1)
    controls = CONTROLS[settings.control]
    out = {k: [] for k in ("time", "pitch", "elevation", "damper_command", "stroke", "tension")}
    col = {c: OBSERVATIONS.index(c) for c in ("pitch", "elevation", "stroke", "tension")}
    for k in range(settings.max_steps):
        a = np.clip(np.asarray(policy(obs), float), -1, 1)
        obs, _, term, trunc, _ = venv.step(a.astype(np.float32))
        o = obs[0].astype(float)
        out["time"].append((k + 1) * settings.control_dt)
        out["pitch"].append(o[col["pitch"]] * settings.pitch_scale)
        out["elevation"].append(o[col["elevation"]] * r_wl)
        out["stroke"].append(o[col["stroke"]] * (cfg.actuators.tensioner_stroke or 0.0))
        out["tension"].append((o[col["tension"]] + 1) * t0)
        out["damper_command"].append(0.5 * (a[0, controls.index("damper")] + 1)
                                     * cfg.actuators.damper_max if "damper" in controls
                                     else 0.0)
        if term[0] or trunc[0]:
            break
    venv.close()
    return {"policy": name, "env_id": env_id, "case": case, "seed": seed,
            "control_dt": settings.control_dt, **out}


if __name__ == "__main__":
    real_folder(Path(sys.argv[1]))
