# PPO on the SPM buoy's damper and tensioner together: the shipped policy
# SPMDamperTensioner-v1/ppo (agents/shipped/SPMDamperTensioner-v1/, trained by
# `tether-agents train agents/configs/spm_damper_tensioner.yaml --out DIR`).
# Session 17: the recipe of spm_tensioner.yaml (the same seas, pretension range, PPO
# settings and 600k steps) with a residual on `passive` at scale 1, so that PPO's zero
# action is every actuator off (plain PPO's zero would hold the damper at half c_max, and a
# plain run damped and never paid out: benchmarks/reward_ablation/README.md). PPO learns to
# pay the stroke out, as on SPMTensioner-v1, and keeps the damper nearly off. The damper's
# energy is then the whole score, so the action cost is 0.1 (0.03 left 2-4 mJ of damping per
# tongue episode). Selected among three runs (action cost 0.03 seeds 0 and 1, 0.1 seed 0)
# on `full`: the choice is documented in the shipped README.
env_id: tether_env:SPMDamperTensioner-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 60.0   # s, as the quick suite: 1200 control steps of 0.05 s
  # Training seas as spm_tensioner.yaml's (w1 = 4.8180 rad/s, a_c = 2.257 cm), each number
  # drawn uniformly per episode (tether_env/envs/tasks.py): 40 % regular at w/w1 1.9-2.1,
  # a/a_c 1-1.9; 25 % regular at 1.4-1.8 and 15 % at 2.2-2.6 w1, a = 1.5-3.5 cm (outside the
  # tongue); 20 % JONSWAP peaked at 1.92-2.1 w1 (Tp 0.62-0.69 s, Hs 1.8-4.0 cm, gamma 1-10).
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
  action_cost: 0.1         # the damper's energy is the score here (see above)
residual:
  baseline: passive
  scale: 1.0
  observe_baseline: false  # PPO sees the env's observations only
n_envs: 16
total_timesteps: 600000    # as spm_tensioner.yaml
seed: 0
torch_threads: 1           # one torch thread: reproducible on CPU
checkpoint_every: 150000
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
  log_std_init: -1.0       # std 0.37 in each action, as spm_tensioner.yaml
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
