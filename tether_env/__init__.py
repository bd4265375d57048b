"""tether_env: simulator, Gymnasium environments and benchmarks for tethered floaters."""

__version__ = "0.1.0"
