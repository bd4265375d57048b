"""Controllers for the tether_env environments: baseline policies now, PPO training and the
benchmark runner next (see design.md)."""
