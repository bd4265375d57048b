"""Environment ids: one per floater and control mode, registered with Gymnasium."""

from __future__ import annotations

ENVS = {  # id -> (floater, control)
    "SPMDamper-v1": ("spm", "damper"),
    "SPMTensioner-v1": ("spm", "tensioner"),
    "SPMDamperTensioner-v1": ("spm", "damper_tensioner"),
    "TLSPARDamper-v1": ("tlspar", "damper"),
    "TLSPARTensioner-v1": ("tlspar", "tensioner"),
    "TLSPARDamperTensioner-v1": ("tlspar", "damper_tensioner"),
}
_MODULE = "tether_env.envs.floater_env"


def default_max_steps() -> int:
    """Control steps of the default episode (EnvSettings' episode_duration / control_dt)."""
    from tether_env.envs.settings import EnvSettings

    return EnvSettings().max_steps


def register_envs() -> None:
    """Register every id (idempotent: ids already in the registry are left alone)."""
    import gymnasium as gym

    steps = default_max_steps()
    for env_id, (floater, control) in ENVS.items():
        if env_id in gym.registry:
            continue
        gym.register(id=env_id, entry_point=f"{_MODULE}:TetheredFloaterEnv",
                     vector_entry_point=f"{_MODULE}:TetheredFloaterVectorEnv",
                     max_episode_steps=steps, kwargs={"floater": floater, "control": control})
