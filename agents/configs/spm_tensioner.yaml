# Plain PPO on the SPM buoy's tether tensioner: the shipped policy SPMTensioner-v1/ppo
# (agents/shipped/SPMTensioner-v1/, trained by `tether-agents train agents/configs/spm_tensioner.yaml
# --out DIR`) and the main job (`tether-agents run spm_tensioner --out DIR`).
# Flagship id (session 16): PPO's margin over the best tuned baseline is the largest of the
# six ids here. The tuned detuning law pulls the line in (ram work, the score's energy) to
# move the pitch frequency out of the tongue; paying the whole stroke out costs nothing
# (only pull-in is work) and takes this buoy out of every tongue cell of the suites. Plain
# PPO finds that within 300,000 steps; residual PPO on the detuning (sessions 11-15) never
# left the law's pull-in. What it loses: it pays out in every sea, also where that detunes
# the buoy INTO a tongue (a wave at 1.45-1.65 w1, a wave near w1 itself, an installation
# 30 % over its nominal pretension in the nominal tongue wave): an MLP of the instantaneous
# channels cannot tell the wave's frequency (agents/shipped/SPMTensioner-v1/README.md).
# Paid out, the line stays taut in the tongue cells it wins, apart from 0.15-0.28 s at the
# start, where the command jumps to +s_max (peak 4 T0); long slack comes only at 0.7 T0 and
# in the waves where it loses (same README; corrected in session 17).
env_id: tether_env:SPMTensioner-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 60.0   # s, as the quick suite: 1200 control steps of 0.05 s
  # Training seas (w1 = 4.8180 rad/s, a_c = 2.257 cm; quick.yaml), each number drawn
  # uniformly per episode (tether_env/envs/tasks.py):
  # - 40 % regular waves in the tongue region, w/w1 1.9-2.1, a = 2.26-4.30 cm (a/a_c 1-1.9);
  # - 25 % regular at w/w1 1.4-1.8 and 15 % at 2.2-2.6, a = 1.5-3.5 cm: outside the tongue,
  #   where paying out can detune the buoy into it (in session 16 this did not teach the
  #   policy to tell them apart, see above);
  # - 20 % JONSWAP peaked at 1.92-2.1 w1 (Tp 0.62-0.69 s, Hs 1.8-4.0 cm, gamma 1-10), no
  #   parametric growth: where no energy is needed.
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
  action_cost: 0.01        # as the other configs (0.03 gave the same validation score)
# Plain PPO: the env gets PPO's action (the stroke command, s / s_max) itself.
n_envs: 16
total_timesteps: 600000    # the shipped policy's and the main job's budget: the validation
                           # score is flat from 300,000 steps on (session 16)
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
  log_std_init: -1.0       # std 0.37 in the stroke, wide enough to find the free pay-out
                           # (a scratch run with SB3's gSDE at -2.0 ended at 3x the score)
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
