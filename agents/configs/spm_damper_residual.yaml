# The main job of sessions 12-15 (now spm_tensioner.yaml) and the shipped policy
# SPMDamper-v1/ppo (agents/shipped/SPMDamper-v1/, trained by `tether-agents train
# agents/configs/spm_damper_residual.yaml --out DIR`): residual PPO on the SPM buoy's
# semi-active keel damper, on top of the id's best tuned baseline (skyhook), benchmarked on
# the `quick` suite's SPM cells beside the tuned damper baselines, with a validation
# learning curve.
# Flagship id until session 16: the shipped policies on the `full` suite (README "Shipped
# policies") left PPO's largest margin over the best tuned baseline here (mean tongue score 0.0140 against
# the skyhook's 0.0164; the TLSPAR damper's PPO loses, 0.0274 against 0.0265, and so do the
# tensioner ids' against detuning). PPO settings, reward and budget as tlspar_damper.yaml
# (the main job's config until session 12, whose comments say how they were chosen); the
# seas aimed at this floater's tongue.
env_id: tether_env:SPMDamper-v1
env:                       # EnvSettings overrides (the env's defaults otherwise)
  episode_duration: 60.0   # s, as the quick suite: 1200 control steps of 0.05 s
  # Training seas aimed at the SPM tongue (w1 = 4.8180 rad/s, a_c = 2.257 cm; quick.yaml):
  # 80 % regular waves at w/w1 1.93-2.07 (the buoy's tongue grows within 60 s at 1.95-2.05,
  # narrower than the spar's) and a = 2.71-4.00 cm (a/a_c 1.2-1.77: quick's a/a_c 2 cells are
  # capped at 0.9 of the breaking limit, 4.03 cm at w/w1 2.05, which 4.00 cm stays under up to
  # 2.07), 20 % JONSWAP peaked at 1.92-2.1 w1 (Tp 0.62-0.69 s, Hs 1.8-4.0 cm: the spar's
  # 0.38-0.85 of the env's Hs limit, about 4.7 cm at the tongue's Tp; gamma 1-10), no
  # parametric growth there: they teach the policy not to spend energy where none is needed.
  # Each number is drawn uniformly per episode (tether_env/envs/tasks.py).
  sea:
    kind: mixture
    seas:
      - {kind: regular, omega_ratio: [1.93, 2.07], amplitude: [0.0271, 0.0400]}
      - {kind: jonswap, hs: [0.018, 0.040], tp: [0.62, 0.69], gamma: [1.0, 10.0]}
    weights: [0.8, 0.2]
  pretension_range: [0.85, 1.15]  # installation pretension drawn per episode: T0 +-15 %
  initial_pitch: 0.01      # rad, std of the random initial pitch (the suite's 0.005-0.015)
  reward: subharmonic      # the pitch band-passed around w1 and the actuator energy
                           # (tlspar_damper.yaml: the default "pitch" reward failed there)
  action_cost: 0.01        # as tlspar_damper.yaml (not varied on this id)
# Residual PPO (agents/residual.py): the env gets clip(b + 0.5 u, -1, 1), b the action of
# the tuned skyhook (gains from agents/gains.json, saved with the model), u PPO's action
# (the damper); at u = 0 it is the baseline, so training starts at its score.
residual:
  baseline: skyhook
  scale: 0.5
  observe_baseline: false  # PPO sees the env's observations only
n_envs: 16
total_timesteps: 500000    # the shipped policy's budget (agents/shipped/<env_id>/README.md)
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
  log_std_init: -2.0       # std 0.14 x scale 0.5: exploration of +-0.07 in the action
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
