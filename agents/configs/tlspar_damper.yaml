# The shipped policy TLSPARDamper-v1/ppo (and the main job until session 12; now
# spm_damper_residual.yaml): residual PPO on the TLSPAR spar's semi-active keel damper (a
# correction learned from scratch on top of the tuned skyhook, `residual` below),
# benchmarked on the `quick` suite's TLSPAR cells beside the tuned damper baselines, with a
# validation learning curve.
# Chosen as the flagship in session 9 by the best tuned baseline's score on the validation
# cells (quick's regular tongue cells, seeds 7001-7002; lower is better, passive 1):
# SPMDamper 0.013 (skyhook), TLSPARDamper 0.038 (skyhook), SPMTensioner 0.023 (detuning),
# TLSPARTensioner 0.027 (detuning with the tension-ripple pretension; 0.030 with session 9's
# rules, 0.068 before them). The TLSPAR damper seemed to leave the most room over the best
# baseline (a damper's score is mostly its energy: the spar's baselines spend 0.15-5.5 J
# there); the shipped policies on the `full` suite then showed PPO losing here.
env_id: tether_env:TLSPARDamper-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 60.0   # s, as the quick suite: 1200 control steps of 0.05 s
  # Training seas aimed at the tongue (w1 = 3.2171 rad/s, a_c = 2.381 cm): 80 % regular waves
  # across the principal tongue, w/w1 1.9-2.1 and a = 2.86-7.14 cm (a/a_c 1.2-3.0: the spar's
  # tongue edges at w/w1 1.9 and 2.1 only grow within 60 s at a/a_c 3, see quick.yaml), 20 %
  # JONSWAP seas peaked at 1.9-2.1 w1 (Tp 0.93-1.03 s, Hs 4-9 cm, gamma 1-10: no parametric
  # growth, they teach the policy not to spend energy where there is none to remove). Each
  # number is drawn uniformly per episode (tether_env/envs/tasks.py).
  sea:
    kind: mixture
    seas:
      - {kind: regular, omega_ratio: [1.9, 2.1], amplitude: [0.0286, 0.0714]}
      - {kind: jonswap, hs: [0.04, 0.09], tp: [0.93, 1.03], gamma: [1.0, 10.0]}
    weights: [0.8, 0.2]
  pretension_range: [0.85, 1.15]  # installation pretension drawn per episode: T0 +-15 %
  initial_pitch: 0.01      # rad, std of the random initial pitch (the suite's 0.005-0.015)
  # The reward aimed at the score (floater_env "Rewards"): the pitch band-passed around w1
  # and the actuator energy. The default "pitch" reward is dominated by the wave-frequency
  # pitch no damper removes: on the validation cells it gives skyhook -251.5 and
  # constant_half -251.9 (scores 0.038 and 0.243), and PPO stayed at its initial
  # constant_half-like policy (score 0.242 after 2 M steps).
  reward: subharmonic
  action_cost: 0.01        # per step, times the energy over a fully-on damper's at
                           # pitch_scale. Plain PPO's validation score after 300k steps (one
                           # seed, gamma 0.995, learning rate 3e-4): 0.26 at 0.01, 0.31 at
                           # 0.03, 0.38 at 0.05 (about the score's own weight); initial
                           # policy 0.24 (residual PPO kept 0.01, not varied)
# Residual PPO (agents/residual.py): the env gets clip(skyhook + 0.5 u, -1, 1), u PPO's
# action, the skyhook with its tuned gains (agents/gains.json, saved with the model); at u = 0
# it is the tuned skyhook, so training starts at its score. Plain PPO from scratch reached
# 0.19-0.23 on the validation cells after 500k steps (skyhook 0.038). Validation score
# (one seed each, 0 / 100k / 200k steps): scale 0.5, lr 3e-4, log_std -2: 0.0374, 0.0343,
# 0.0328; scale 0.25, lr 3e-4, log_std -1.5: 0.0372, 0.0382, 0.0356; scale 0.5, lr 1e-3,
# log_std -1.5: 0.0374, 0.0360, 0.0340 (0.0367 at 300k); scale 1 with the skyhook's action
# observed, lr 1e-3: 0.0373, 0.0362, 0.0410 (0.0390 at 300k). Caveat: the skyhook's level
# was tuned on a coarse grid (0.1-1, 5 points); level 0.9 scores 0.032 on the same
# validation cells, about what the residual reaches.
residual:
  baseline: skyhook
  scale: 0.5               # env action units per unit PPO action: c moves by up to c_max / 4
  observe_baseline: false  # PPO sees the env's observations only
n_envs: 16
total_timesteps: 500000    # 228 s of training in the main job (2,200 steps/s on 2 cores
                           # shared with other jobs; 255 s for the whole job)
seed: 0
torch_threads: 1           # one torch thread: reproducible on CPU
checkpoint_every: 250000
ppo:
  learning_rate: 3.0e-4    # residual: 0.0328 after 200k steps against 0.0340 at 1e-3
  n_steps: 256             # 4096 steps per rollout
  batch_size: 1024
  n_epochs: 5
  gamma: 0.995             # ~10 s horizon at 0.05 s per step (plain PPO, 0.99: 0.29 against
                           # 0.26 after 300k steps): the sub-harmonic grows over tens of seconds
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  net_arch: [64, 64]
  log_std_init: -2.0       # std 0.14 x scale 0.5: exploration of +-0.07 in the action
  normalize: true
validation:                # the learning curve (agents/validation.py)
  suite: quick             # its regular-wave tongue cells of the TLSPAR floater
  seeds: [7001, 7002]      # not quick's seed 0; training draws from its own generator
  evaluations: 5
benchmark:
  suite: quick             # the main job's benchmark: quick's TLSPAR cells
  first_seed: 1000000      # `tether-agents benchmark CONFIG` (the config's own episodes)
  episodes: 64
  representative: -1
  band: 0.25
