# PPO on the SPM buoy's semi-active keel damper, benchmarked against the baseline dampers.
# Sized for a 2-core machine: `tether-agents run spm_damper` took 7.4 minutes there
# (14k steps/s; PPO's own updates, not the simulator, dominate the training time).
env_id: tether_env:SPMDamper-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 120.0  # s: 2400 control steps of 0.05 s, time for sub-harmonic growth
n_envs: 16
total_timesteps: 6000000
seed: 0
torch_threads: 1           # one torch thread: reproducible on CPU
checkpoint_every: 500000
ppo:
  learning_rate: 3.0e-4
  n_steps: 512             # 8192 steps per rollout
  batch_size: 1024
  n_epochs: 10
  gamma: 0.995             # ~10 s horizon at 0.05 s per step
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
  log_std_init: -1.0
  normalize: true
benchmark:
  first_seed: 1000000      # episode k: reset(seed=first_seed + k), disjoint from training
  episodes: 64
  representative: -1       # the report's time series: the episode where Passive shows the
                           # most sub-harmonic pitch (chosen on Passive alone)
  band: 0.25
