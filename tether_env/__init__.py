"""tether_env: simulator, Gymnasium environments and benchmarks for tethered floaters."""

from tether_env.envs.registration import register_envs

__version__ = "0.1.0"

register_envs()
