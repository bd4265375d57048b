# PPO on the SPM buoy's semi-active keel damper seeing only pitch, pitch rate and tension
# (the reduced-sensing variant of the environments issue: a buoy without a keel-joint angle
# sensor, wave probe or actuator feedback). Plain PPO from scratch: no residual, because
# every tuned damper baseline needs the tether angle (the skyhook damps the hull's rotation
# relative to the tether) and the detuning law the stroke and the elevation. Seas, reward
# and budget as spm_damper_residual.yaml (the main job); the baselines it is drawn against
# on the validation cells sense every channel. `tether-agents run spm_damper_reduced --out
# DIR` trains it and benchmarks it on quick's SPM cells on the same three channels.
# Measured (session 12, about 1 min on 2 cores): validation score 0.043 (the initial policy,
# about constant_half), 0.025, 0.112, 0.057, 0.427, 0.102 at 500k steps, against the skyhook's
# 0.0143 with every channel; on quick's 4 SPM tongue episodes 0.230 (reduction 0.78) against
# 0.022. Plain PPO finds a better law early and then drifts to switching the damper off, as
# it does with every channel (issue 14); no reduced-sensing policy is shipped.
env_id: tether_env:SPMDamper-v1
env:
  episode_duration: 60.0
  sea:
    kind: mixture
    seas:
      - {kind: regular, omega_ratio: [1.93, 2.07], amplitude: [0.0271, 0.0400]}
      - {kind: jonswap, hs: [0.018, 0.040], tp: [0.62, 0.69], gamma: [1.0, 10.0]}
    weights: [0.8, 0.2]
  pretension_range: [0.85, 1.15]
  initial_pitch: 0.01
  observations: [pitch, pitch_rate, tension]
  reward: subharmonic
  action_cost: 0.01
n_envs: 16
total_timesteps: 500000
seed: 0
torch_threads: 1
checkpoint_every: 250000
ppo:
  learning_rate: 3.0e-4
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
  log_std_init: -1.0       # plain PPO explores in env action units (std 0.37)
  normalize: true
validation:
  suite: quick
  seeds: [7001, 7002]
  evaluations: 5
benchmark:
  suite: quick
  first_seed: 1000000
  episodes: 64
  representative: -1
  band: 0.25
