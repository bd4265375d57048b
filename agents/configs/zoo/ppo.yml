# PPO hyperparameters in rl-zoo3's format, keyed by environment id (the registry's plain id:
# `--gym-packages tether_env` registers them). Train one with
#   python -m rl_zoo3.train --algo ppo --gym-packages tether_env --env TLSPARDamper-v1 \
#       --conf-file agents/configs/zoo/ppo.yml -f logs
# The damper ids carry agents/configs/{spm,tlspar}_damper.yaml's settings (tests/test_zoo.py
# checks that they agree); the tensioner ids reuse them untuned. rl-zoo3 builds its envs
# from the scalar entry point (SB3's DummyVecEnv), not the native vector env that
# `tether-agents train` uses: about 2,500 steps/s on 2 cores against about 15,000.

default: &ppo
  n_envs: 16
  n_timesteps: !!float 6e6
  policy: MlpPolicy
  normalize: true            # VecNormalize on observations and rewards (gamma below)
  env_kwargs:
    episode_duration: 120.0  # s: 2400 control steps of 0.05 s
  learning_rate: !!float 3e-4
  n_steps: 512               # 8192 steps per rollout
  batch_size: 1024
  n_epochs: 10
  gamma: 0.995               # ~10 s horizon at 0.05 s per step
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0

SPMDamper-v1: *ppo
TLSPARDamper-v1:             # the TLSPAR residual config (agents/configs/tlspar_damper.yaml), but
                             # plain PPO: rl-zoo3 does not run the residual
                             # wrapper (agents/residual.py), so it trains from zero action
  <<: *ppo
  n_timesteps: !!float 5e5
  env_kwargs:
    episode_duration: 60.0
    sea:
      kind: mixture
      seas:
        - {kind: regular, omega_ratio: [1.9, 2.1], amplitude: [0.0286, 0.0714]}
        - {kind: jonswap, hs: [0.04, 0.09], tp: [0.93, 1.03], gamma: [1.0, 10.0]}
      weights: [0.8, 0.2]
    pretension_range: [0.85, 1.15]
    initial_pitch: 0.01
    reward: subharmonic
    action_cost: 0.01
  learning_rate: !!float 3e-4
  n_steps: 256               # 4096 steps per rollout
  n_epochs: 5
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -2.0
SPMTensioner-v1: *ppo
SPMDamperTensioner-v1: *ppo
TLSPARTensioner-v1: *ppo
TLSPARDamperTensioner-v1: *ppo
