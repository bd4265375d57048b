# Reward ablation of the main job (benchmarks/reward_ablation/README.md): no energy term: the band-passed pitch alone.
# agents/configs/tlspar_damper.yaml otherwise, 200,000 steps.
env_id: tether_env:TLSPARDamper-v1
env:
  episode_duration: 60.0
  sea:
    kind: mixture
    seas:
    - kind: regular
      omega_ratio:
      - 1.9
      - 2.1
      amplitude:
      - 0.0286
      - 0.0714
    - kind: jonswap
      hs:
      - 0.04
      - 0.09
      tp:
      - 0.93
      - 1.03
      gamma:
      - 1.0
      - 10.0
    weights:
    - 0.8
    - 0.2
  pretension_range:
  - 0.85
  - 1.15
  initial_pitch: 0.01
  reward: subharmonic
  action_cost: 0.0
residual:
  baseline: skyhook
  scale: 0.5
  observe_baseline: false
n_envs: 16
total_timesteps: 200000
seed: 0
torch_threads: 1
checkpoint_every: 250000
ppo:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch:
  - 64
  - 64
  log_std_init: -2.0
  normalize: true
validation:
  suite: quick
  seeds:
  - 7001
  - 7002
  evaluations: 8
benchmark:
  suite: quick
  first_seed: 1000000
  episodes: 64
  representative: -1
  band: 0.25
