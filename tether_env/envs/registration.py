"""Environment ids: one per floater and control mode, registered with Gymnasium."""

from __future__ import annotations

ENVS = {  # id -> (floater, control)
    "SPMDamper-v0": ("spm", "damper"),
    "SPMTensioner-v0": ("spm", "tensioner"),
    "SPMDamperTensioner-v0": ("spm", "damper_tensioner"),
    "TLSPARDamper-v0": ("tlspar", "damper"),
    "TLSPARTensioner-v0": ("tlspar", "tensioner"),
    "TLSPARDamperTensioner-v0": ("tlspar", "damper_tensioner"),
}
_MODULE = "tether_env.envs.floater_env"


def register_envs() -> None:
    """Register every id (idempotent: ids already in the registry are left alone)."""
    import gymnasium as gym

    for env_id, (floater, control) in ENVS.items():
        if env_id in gym.registry:
            continue
        gym.register(id=env_id, entry_point=f"{_MODULE}:TetheredFloaterEnv",
                     vector_entry_point=f"{_MODULE}:TetheredFloaterVectorEnv",
                     kwargs={"floater": floater, "control": control})
