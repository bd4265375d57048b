"""Controllers for the tether_env environments: baseline policies (`baselines`), PPO training
(`train`, stable-baselines3, the `[train]` extra), the benchmark runner (`benchmark`,
`metrics`), the report (`report`) and the `tether-agents` command (`cli`).
`load_policy(NAME)` gives a baseline ("<env_id>/<baseline>") or a saved model (`policies`)."""

from agents.policies import load_policy

__all__ = ["load_policy"]
