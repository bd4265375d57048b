# Reward ablation, session 16 (README.md, "Plain PPO on the tensioner"): the shipped
# agents/configs/spm_tensioner.yaml with a breaking load of 3 T0 (4.2 N) in training, so that
# a snap load ends the episode with the failure penalty, 900k steps.
env_id: tether_env:SPMTensioner-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 60.0   # s, as the quick suite: 1200 control steps of 0.05 s
  # Seas: agents/configs/spm_tensioner.yaml's (in and around the tongue).
  sea:
    kind: mixture
    seas:
      - {kind: regular, omega_ratio: [1.9, 2.1], amplitude: [0.0226, 0.0430]}
      - {kind: regular, omega_ratio: [1.4, 1.8], amplitude: [0.015, 0.035]}
      - {kind: regular, omega_ratio: [2.2, 2.6], amplitude: [0.015, 0.035]}
      - {kind: jonswap, hs: [0.018, 0.040], tp: [0.62, 0.69], gamma: [1.0, 10.0]}
    weights: [0.4, 0.25, 0.15, 0.2]
  pretension_range: [0.85, 1.15]  # installation pretension drawn per episode: T0 +-15 %
  initial_pitch: 0.01      # rad, std of the random initial pitch (the suite's 0.005-0.015)
  reward: subharmonic      # the pitch band-passed around w1 and the actuator energy
                           # (tlspar_damper.yaml: the default "pitch" reward failed there)
  breaking_load: 4.2       # N, 3 T0: a snap load above it ends the episode
  action_cost: 0.01
n_envs: 16
total_timesteps: 900000
seed: 0
torch_threads: 1           # one torch thread: reproducible on CPU
checkpoint_every: 250000
ppo:
  learning_rate: 3.0e-4
  n_steps: 256             # 4096 steps per rollout
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995             # ~10 s horizon at 0.05 s per step
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
  log_std_init: -1.0       # std 0.37
  normalize: true
validation:                # the learning curve (agents/validation.py)
  suite: quick             # its regular-wave tongue cells of the id's floater
  seeds: [7001, 7002]      # not quick's seed 0; training draws from its own generator
  evaluations: 5
benchmark:
  suite: quick
  first_seed: 1000000      # `tether-agents benchmark CONFIG` (the config's own episodes)
  episodes: 64
  representative: -1
  band: 0.25
