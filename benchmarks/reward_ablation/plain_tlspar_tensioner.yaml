# Reward ablation, session 16 (README.md, "Plain PPO on the tensioner"): plain PPO on the
# TLSPAR tensioner with the seas agents/configs/tlspar_tensioner.yaml had until session 18, 1.5M steps.
env_id: tether_env:TLSPARTensioner-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 60.0   # s, as the quick suite: 1200 control steps of 0.05 s
  # Training seas as tlspar_damper.yaml's (w1 = 3.2171 rad/s, a_c = 2.381 cm): 80 % regular
  # waves at w/w1 1.9-2.1, a = 2.86-7.14 cm (a/a_c 1.2-3.0), 20 % JONSWAP peaked at 1.9-2.1 w1
  # (Tp 0.93-1.03 s, Hs 4-9 cm, gamma 1-10), each number drawn uniformly per episode.
  sea:
    kind: mixture
    seas:
      - {kind: regular, omega_ratio: [1.9, 2.1], amplitude: [0.0286, 0.0714]}
      - {kind: jonswap, hs: [0.04, 0.09], tp: [0.93, 1.03], gamma: [1.0, 10.0]}
    weights: [0.8, 0.2]
  pretension_range: [0.85, 1.15]  # installation pretension drawn per episode: T0 +-15 %
  initial_pitch: 0.01      # rad, std of the random initial pitch (the suite's 0.005-0.015)
  reward: subharmonic      # the pitch band-passed around w1 and the actuator energy
                           # (tlspar_damper.yaml: the default "pitch" reward failed there)
  action_cost: 0.01
n_envs: 16
total_timesteps: 1500000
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
