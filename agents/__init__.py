"""Controllers for the tether_env environments: baseline policies (`baselines`), PPO training
(`train`, stable-baselines3, the `[train]` extra), the benchmark runner (`benchmark`,
`metrics`), the report (`report`) and the `tether-agents` command (`cli`)."""
