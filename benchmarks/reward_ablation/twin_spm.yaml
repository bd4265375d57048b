# Twin-relative reward (benchmarks/reward_ablation/README.md): residual PPO on the SPM damper
# rewarded against a skyhook-driven twin in the same sea (agents/twin.py), energy weight
# 0.001, gamma 0.999, 2,000,000 steps; agents/configs/spm_damper_residual.yaml otherwise.
env_id: tether_env:SPMDamper-v1
env:
  episode_duration: 60.0
  sea:
    kind: mixture
    seas:
    - kind: regular
      omega_ratio:
      - 1.93
      - 2.07
      amplitude:
      - 0.0271
      - 0.04
    - kind: jonswap
      hs:
      - 0.018
      - 0.04
      tp:
      - 0.62
      - 0.69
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
  action_cost: 0.001
residual:
  baseline: skyhook
  scale: 0.5
  observe_baseline: false
  twin_reward: true
n_envs: 16
total_timesteps: 2000000
seed: 0
torch_threads: 1
checkpoint_every: 500000
ppo:
  learning_rate: 0.0003
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.999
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
  evaluations: 5
benchmark:
  suite: quick
  first_seed: 1000000
  episodes: 64
  representative: -1
  band: 0.25
